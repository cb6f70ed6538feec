//! The run loop: step a built scenario to its end time and write what a run
//! writes (see [`crate::output`]). A run that fails keeps every file it had
//! written, and its `summary.json` says at which step, which particle and
//! why.

use std::path::{Path, PathBuf};
use std::time::Instant;

use mpm_constitutive::{Sym3, UpdateCounts};
use mpm_core::{KinematicsInfo, Observables, Solver, StepError};
use mpm_mesh::{Mesh, Vec2};

use crate::build::{BuildInfo, Built};
use crate::output::{
    write_atomic_bytes, write_json, write_mesh_vtu, write_particles_vtu, OutputError,
    ParticleFrame, PvdCollection, Series,
};
use crate::scenario::ReferenceSpec;

/// Columns of `series.csv`.
pub const SERIES_COLUMNS: &[&str] = &[
    "t",
    "kinetic_energy",
    "strain_energy",
    "potential_energy",
    "total_energy",
    "com_x",
    "com_y",
    "vcom_x",
    "vcom_y",
    "mass",
    "mass_removed",
    "mass_discharged",
    "flow_rate",
];

/// Where the run stands, for a progress display.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    pub step: u64,
    pub steps: u64,
    pub time: f64,
    pub t_end: f64,
}

/// What `summary.json` holds.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Summary {
    pub name: String,
    pub kinematics: &'static str,
    pub completed: bool,
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
    pub particles: usize,
    pub particles_final: usize,
    pub nodes: usize,
    pub cells: usize,
    pub steps: u64,
    pub dt: f64,
    /// The time reached (the scenario's end time if completed).
    pub t_end: f64,
    pub wall_s: f64,
    /// Wall time spent in the steps alone (no output).
    pub step_wall_s: f64,
    pub threads: usize,
    /// Particle-steps per second of stepping (one particle through one
    /// whole step).
    pub particle_steps_per_s: f64,
    pub mass_initial: f64,
    pub mass_final: f64,
    pub mass_removed: f64,
    pub updates: UpdateCounts,
    pub snapshots: usize,
    /// Mass through the outlet (scaled to the whole silo).
    pub mass_discharged: f64,
    /// Mean flow rate over the scenario's window: kg/(m s) in plane
    /// strain (per metre of depth), kg/s in axisymmetry; scaled to the
    /// whole silo by the outlet's symmetry factor.
    pub flow_rate_mean: Option<f64>,
    pub flow_rate_unit: &'static str,
    /// The outlet's factor from the model to the whole silo (2 for a half
    /// model).
    pub symmetry_factor: f64,
    /// Largest wall tractions (Pa, compression positive) at each output.
    pub traction_max: Vec<TractionMax>,
    /// Beverloo's rate for the outlet (same unit as the flow rate).
    pub beverloo: Option<f64>,
    /// The flow pattern in numbers: at each output time, the mean vertical
    /// velocity of the particles above the outlet level (`y > 0`, or
    /// `output.profile_above`) in eight
    /// vertical strips across the bin. Funnel flow shows as outer strips
    /// at rest; mass flow as all strips moving.
    pub velocity_profile: Vec<VelocityProfile>,
    /// Figures to compare with (from the scenario).
    pub reference: Option<ReferenceSpec>,
}

/// Mean vertical velocity per vertical strip at one output time.
#[derive(Debug, Clone, serde::Serialize)]
pub struct VelocityProfile {
    pub t: f64,
    /// `(x of the strip's centre, mean v_y (m/s), particles in it)`.
    pub strips: Vec<(f64, f64, usize)>,
}

/// The strips of [`VelocityProfile`] for the particles in `g` that lie
/// above `y = above`, across the bounding box `(x0, x1)`.
fn velocity_profile(
    t: f64,
    g: &GatheredParticles,
    (x0, x1): (f64, f64),
    above: f64,
) -> VelocityProfile {
    const STRIPS: usize = 8;
    let width = (x1 - x0) / STRIPS as f64;
    let mut sum = [(0.0, 0usize); STRIPS];
    for (x, v) in g.positions.iter().zip(&g.velocities) {
        if x.y > above {
            let k = (((x.x - x0) / width) as usize).min(STRIPS - 1);
            sum[k].0 += v.y;
            sum[k].1 += 1;
        }
    }
    VelocityProfile {
        t,
        strips: (0..STRIPS)
            .map(|k| {
                let (s, n) = sum[k];
                (
                    x0 + (k as f64 + 0.5) * width,
                    if n > 0 { s / n as f64 } else { 0.0 },
                    n,
                )
            })
            .collect(),
    }
}

/// `σ_max` and `τ_max` over all walls at one output time: over every wall
/// node, and over the interior ones (not at a corner, nor at a wall's end
/// such as the orifice edge), where a nodal reaction is not that of a
/// stress singularity shared out over half an edge.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct TractionMax {
    pub t: f64,
    pub sigma_max: f64,
    pub tau_max: f64,
    pub sigma_max_interior: f64,
    pub tau_max_interior: f64,
}

/// A run that could not write its files (a failed step is not an error of
/// the run loop: it ends the run and is reported in the summary).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Step `built` to its end time, writing into `out` (created if needed).
/// `scenario_text` is copied to `out/scenario.ron`.
pub fn run(
    built: &mut Built,
    scenario_text: &str,
    out: &Path,
    progress: &mut dyn FnMut(Progress),
) -> Result<(Summary, Option<StepError>), RunError> {
    let started = Instant::now();
    std::fs::create_dir_all(out).map_err(|source| OutputError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    write_atomic_bytes(&out.join("scenario.ron"), scenario_text.as_bytes()).map_err(|source| {
        OutputError::Write {
            path: out.join("scenario.ron"),
            source,
        }
    })?;
    write_mesh_vtu(
        &out.join("mesh.vtu"),
        built.mesh.nodes(),
        built.mesh.cells(),
    )?;

    let solver = built.solver.as_mut();
    let info = built.info.clone();
    let t_end = built.t_end;
    let dt = solver.dt();
    let steps = info.steps;
    let snap_every = built.output.every;
    let window = built.output.traction_window.max(0.0);
    let series_every = built.output.series_every;

    let factor = built.outlet.map_or(1.0, |o| o.symmetry_factor);
    let mut writer = Writer {
        out: out.to_path_buf(),
        pvd: PvdCollection::new(out.join("particles.pvd")),
        series: Series::new(SERIES_COLUMNS),
        particles: built.output.particles,
        flow: FlowRate::new(built.outlet.map_or(0.1, |o| o.flow_window), factor),
        tractions: String::from("t,wall,s,x,y,sigma_n,tau\n"),
        traction_max: Vec::new(),
        force_sum: Vec::new(),
        force_steps: 0,
        profiles: Vec::new(),
        x_range: {
            let ((x0, _), (x1, _)) = built.geometry.bounding_box;
            (x0, x1)
        },
        kinematics: solver.kinematics(),
        profile_above: built.output.profile_above,
    };
    let first = solver.observe();
    writer.flow.sample(0.0, 0.0);
    writer.record(&first, solver);
    writer.snapshot(solver)?;
    let mut next_snap = snap_every;
    let mut next_row = series_every;

    let mut step_wall = 0.0;
    let mut particle_steps = 0.0;
    let mut failure = None;
    for k in 1..=steps {
        let count = solver.particle_count() as f64;
        let t0 = Instant::now();
        let result = solver.step();
        step_wall += t0.elapsed().as_secs_f64();
        particle_steps += count;
        if let Err(e) = result {
            failure = Some(e);
            break;
        }
        let t = solver.time();
        writer.flow.sample(t, solver.mass_discharged());
        let next_output = if snap_every > 0.0 {
            next_snap.min(t_end)
        } else {
            t_end
        };
        // The initial state's tractions (the step-0 snapshot has no contact
        // forces yet): averaged over the first window, recorded at its end.
        let initial = t <= window + 0.5 * dt && k < steps;
        if initial || t >= next_output - window - 0.5 * dt {
            writer.accumulate_forces(solver);
        }
        if initial && t + dt > window + 0.5 * dt {
            writer.wall_tractions(solver)?;
        }
        let last = k == steps;
        if last || series_every <= 0.0 || t >= next_row - 0.5 * dt {
            writer.record(&solver.observe(), solver);
            next_row += series_every;
        }
        if last || (snap_every > 0.0 && t >= next_snap - 0.5 * dt) {
            writer.snapshot(solver)?;
            writer.series.write(&out.join("series.csv"))?;
            next_snap += snap_every;
        }
        progress(Progress {
            step: k,
            steps,
            time: t,
            t_end,
        });
    }
    if failure.is_some() {
        // Keep the state the run reached: one last row and snapshot.
        writer.record(&solver.observe(), solver);
        writer.snapshot(solver)?;
    }
    writer.series.write(&out.join("series.csv"))?;

    let last = solver.observe();
    let mean_window = built
        .outlet
        .and_then(|o| o.mean_over)
        .unwrap_or((0.5 * t_end, t_end));
    let summary = Summary {
        name: info.name.clone(),
        kinematics: info.kinematics,
        completed: failure.is_none(),
        error: failure.as_ref().map(|e| e.to_string()),
        particles: info.particles,
        particles_final: solver.particle_count(),
        nodes: info.nodes,
        cells: info.cells,
        steps: solver.steps(),
        dt,
        t_end: solver.time(),
        wall_s: started.elapsed().as_secs_f64(),
        step_wall_s: step_wall,
        threads: rayon::current_num_threads(),
        particle_steps_per_s: if step_wall > 0.0 {
            particle_steps / step_wall
        } else {
            0.0
        },
        mass_initial: first.mass,
        mass_final: last.mass,
        mass_removed: solver.mass_removed(),
        updates: solver.counts(),
        snapshots: writer.pvd.entries().len(),
        mass_discharged: factor * solver.mass_discharged(),
        flow_rate_mean: built.outlet.and_then(|_| writer.flow.mean(mean_window)),
        flow_rate_unit: writer.kinematics.flow_rate_unit,
        symmetry_factor: factor,
        traction_max: writer.traction_max.clone(),
        beverloo: built.beverloo,
        velocity_profile: writer.profiles.clone(),
        reference: built.reference.clone(),
    };
    write_json(&out.join("summary.json"), &summary)?;
    Ok((summary, failure))
}

/// Accumulates the series and the snapshot collection of a run.
struct Writer {
    out: PathBuf,
    pvd: PvdCollection,
    series: Series,
    particles: bool,
    flow: FlowRate,
    /// `wall_tractions.csv` so far.
    tractions: String,
    traction_max: Vec<TractionMax>,
    /// Per wall and entry, `Σ (F_cN, F_T)` over the steps of the averaging
    /// window before the next output, and how many steps.
    force_sum: Vec<Vec<(f64, f64)>>,
    force_steps: usize,
    profiles: Vec<VelocityProfile>,
    /// The x range of the velocity profile's strips.
    x_range: (f64, f64),
    /// Only particles above this height enter the profile.
    profile_above: f64,
    kinematics: KinematicsInfo,
}

impl Writer {
    fn record(&mut self, o: &Observables, solver: &dyn Solver) {
        let removed = solver.mass_removed();
        let discharged = self.flow.factor * solver.mass_discharged();
        let rate = self.flow.rate();
        self.series.push_row(&[
            o.time,
            o.kinetic_energy,
            o.strain_energy,
            o.potential_energy,
            o.total_energy(),
            o.centre_of_mass.x,
            o.centre_of_mass.y,
            o.centre_of_mass_velocity.x,
            o.centre_of_mass_velocity.y,
            o.mass,
            removed,
            discharged,
            rate,
        ]);
    }

    /// Append the wall tractions at this instant and rewrite the file.
    /// Add this step's wall forces to the averaging window.
    fn accumulate_forces(&mut self, solver: &dyn Solver) {
        let walls = solver.walls();
        self.force_sum.resize_with(walls.len(), Vec::new);
        for (sum, w) in self.force_sum.iter_mut().zip(walls) {
            sum.resize(w.forces().len(), (0.0, 0.0));
            for (s, f) in sum.iter_mut().zip(w.forces()) {
                s.0 += f.normal;
                s.1 += f.tangential;
            }
        }
        self.force_steps += 1;
    }

    /// Append the wall tractions at this instant (averaged over the window
    /// before it) and rewrite the file.
    fn wall_tractions(&mut self, solver: &dyn Solver) -> Result<(), OutputError> {
        // Before the first step no contact force exists yet: the initial
        // state's tractions are recorded at the end of the first window.
        if solver.walls().is_empty() || solver.steps() == 0 {
            return Ok(());
        }
        let t = solver.time();
        let (mut smax, mut tmax, mut smax_in, mut tmax_in) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (k, w) in solver.walls().iter().enumerate() {
            let length = w.nodes().iter().map(|n| n.arc_length).fold(0.0, f64::max);
            for (i, (node, f)) in w.nodes().iter().zip(w.forces()).enumerate() {
                let (normal, tangential) = match self.force_sum.get(k).and_then(|s| s.get(i)) {
                    Some(&(n, t)) if self.force_steps > 0 => {
                        (n / self.force_steps as f64, t / self.force_steps as f64)
                    }
                    _ => (f.normal, f.tangential),
                };
                let area = (self.kinematics.tributary_area)(node.length, node.ring_radius);
                // Reported compression positive, as the seed's diagrams.
                let (sigma, tau) = (-normal / area, tangential / area);
                smax = smax.max(sigma);
                tmax = tmax.max(tau.abs());
                let end = 1e-9 * length.max(1.0);
                if node.corner == mpm_contact::Corner::None
                    && node.arc_length > end
                    && node.arc_length < length - end
                {
                    smax_in = smax_in.max(sigma);
                    tmax_in = tmax_in.max(tau.abs());
                }
                self.tractions.push_str(&format!(
                    "{t},{},{},{},{},{sigma},{tau}\n",
                    w.name(),
                    node.arc_length,
                    node.position.x,
                    node.position.y,
                ));
            }
        }
        self.force_sum.clear();
        self.force_steps = 0;
        self.traction_max.push(TractionMax {
            t,
            sigma_max: smax,
            tau_max: tmax,
            sigma_max_interior: smax_in,
            tau_max_interior: tmax_in,
        });
        let path = self.out.join("wall_tractions.csv");
        write_atomic_bytes(&path, self.tractions.as_bytes())
            .map_err(|source| OutputError::Write { path, source })
    }

    fn snapshot(&mut self, solver: &dyn Solver) -> Result<(), OutputError> {
        self.wall_tractions(solver)?;
        let frame = gather(solver);
        self.profiles.push(velocity_profile(
            solver.time(),
            &frame,
            self.x_range,
            self.profile_above,
        ));
        if !self.particles {
            return Ok(());
        }
        let name = format!("particles_{:04}.vtu", self.pvd.entries().len());
        write_particles_vtu(
            &self.out.join(&name),
            &ParticleFrame {
                positions: &frame.positions,
                velocities: &frame.velocities,
                stress: &frame.stress,
                material_id: &frame.material_id,
                layer_id: &frame.layer_id,
            },
        )?;
        self.pvd.push(solver.time(), name)
    }
}

/// The discharge rate over a moving window, from the discharged mass
/// sampled every step.
struct FlowRate {
    window: f64,
    /// Model → whole silo (2 for a half model).
    factor: f64,
    /// `(t, discharged mass of the model)`, every step.
    history: Vec<(f64, f64)>,
}

impl FlowRate {
    fn new(window: f64, factor: f64) -> Self {
        FlowRate {
            window,
            factor,
            history: Vec::new(),
        }
    }

    fn sample(&mut self, t: f64, discharged: f64) {
        self.history.push((t, discharged));
    }

    /// The first sample at or after `t` (the last one if none).
    fn at(&self, t: f64) -> Option<(f64, f64)> {
        let k = self.history.partition_point(|s| s.0 < t - 1e-12);
        self.history.get(k).or(self.history.last()).copied()
    }

    /// `factor × (M(t) − M(t − w)) / w` at the last sample (over the time
    /// covered so far while `t < w`).
    fn rate(&self) -> f64 {
        let Some(&(t, m)) = self.history.last() else {
            return 0.0;
        };
        match self.at(t - self.window) {
            Some((ta, ma)) if t > ta => self.factor * (m - ma) / (t - ta),
            _ => 0.0,
        }
    }

    /// The mean discharge rate over `(t0, t1)`: the mass discharged between
    /// the two instants over their distance.
    fn mean(&self, (t0, t1): (f64, f64)) -> Option<f64> {
        let (ta, ma) = self.at(t0)?;
        let (tb, mb) = self.at(t1)?;
        (tb > ta).then(|| self.factor * (mb - ma) / (tb - ta))
    }
}

/// All particles of all groups, concatenated.
#[derive(Default)]
pub struct GatheredParticles {
    pub positions: Vec<Vec2>,
    pub velocities: Vec<Vec2>,
    pub stress: Vec<Sym3>,
    pub material_id: Vec<u32>,
    pub layer_id: Vec<u32>,
}

pub fn gather(solver: &dyn Solver) -> GatheredParticles {
    let mut g = GatheredParticles::default();
    for group in solver.groups() {
        let p = group.particles();
        g.positions.extend_from_slice(&p.position);
        g.velocities.extend_from_slice(&p.velocity);
        g.stress.extend_from_slice(&p.stress);
        g.material_id
            .extend(std::iter::repeat_n(group.material_id(), p.len()));
        g.layer_id.extend_from_slice(&p.layer);
    }
    g
}

/// What `mpm check` shows.
pub fn describe(info: &BuildInfo) -> String {
    format!(
        "{name}\n  kinematics  {kin}\n  mesh        {nodes} nodes, {cells} triangles, min angle {angle:.1}°\n  particles   {p}  (mass {mass:.6e})\n  materials   {mats}\n  solver      {solver}\n  time step   {dt:.4e} s  (stable limit h_min/c = {dts:.4e} s)\n  steps       {steps}  →  {ps:.3e} particle-steps",
        name = if info.name.is_empty() { "(unnamed scenario)" } else { &info.name },
        kin = info.kinematics,
        nodes = info.nodes,
        cells = info.cells,
        angle = info.min_angle_deg,
        p = info.particles,
        mass = info.mass,
        mats = info.materials.join("; "),
        solver = info.solver,
        dt = info.dt,
        dts = info.dt_stable,
        steps = info.steps,
        ps = info.particle_steps,
    )
}
