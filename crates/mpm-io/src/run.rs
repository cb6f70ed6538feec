//! The run loop: step a built scenario to its end time and write what a run
//! writes (see [`crate::output`]). A run that fails keeps every file it had
//! written, and its `summary.json` says at which step, which particle and
//! why.

use std::path::{Path, PathBuf};
use std::time::Instant;

use mpm_constitutive::{Sym3, UpdateCounts};
use mpm_core::{Observables, Solver, StepError};
use mpm_mesh::{Mesh, Vec2};

use crate::build::{BuildInfo, Built};
use crate::output::{
    write_atomic_bytes, write_json, write_mesh_vtu, write_particles_vtu, OutputError,
    ParticleFrame, PvdCollection, Series,
};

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
    let series_every = built.output.series_every;

    let mut writer = Writer {
        out: out.to_path_buf(),
        pvd: PvdCollection::new(out.join("particles.pvd")),
        series: Series::new(SERIES_COLUMNS),
        particles: built.output.particles,
    };
    let first = solver.observe();
    writer.record(&first, solver.mass_removed());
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
        let last = k == steps;
        if last || series_every <= 0.0 || t >= next_row - 0.5 * dt {
            writer.record(&solver.observe(), solver.mass_removed());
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
        writer.record(&solver.observe(), solver.mass_removed());
        writer.snapshot(solver)?;
    }
    writer.series.write(&out.join("series.csv"))?;

    let last = solver.observe();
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
}

impl Writer {
    fn record(&mut self, o: &Observables, removed: f64) {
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
        ]);
    }

    fn snapshot(&mut self, solver: &dyn Solver) -> Result<(), OutputError> {
        if !self.particles {
            return Ok(());
        }
        let name = format!("particles_{:04}.vtu", self.pvd.entries().len());
        let frame = gather(solver);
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
        "{name}\n  kinematics  {kin}\n  mesh        {nodes} nodes, {cells} triangles, min angle {angle:.1}°\n  particles   {p}  (mass {mass:.6e})\n  materials   {mats}\n  time step   {dt:.4e} s  (stable limit h_min/c = {dts:.4e} s)\n  steps       {steps}  →  {ps:.3e} particle-steps",
        name = if info.name.is_empty() { "(unnamed scenario)" } else { &info.name },
        kin = info.kinematics,
        nodes = info.nodes,
        cells = info.cells,
        angle = info.min_angle_deg,
        p = info.particles,
        mass = info.mass,
        mats = info.materials.join("; "),
        dt = info.dt,
        dts = info.dt_stable,
        steps = info.steps,
        ps = info.particle_steps,
    )
}
