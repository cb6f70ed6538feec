//! The simulation: a mesh, particle groups and the explicit step of
//! EQUATIONS.md §One explicit time step, composed from what the scene holds.
//!
//! Data flow of one step (one direction, each phase in its own file):
//! stencils → P2G (`p2g.rs`) → grid update (`grid_update.rs`) →
//! particle velocities, [MUSL re-map], strain and move (`g2p.rs`) →
//! [nodal average of the volumetric strain (`smoothing.rs`)] → volumes and
//! stress update (`group.rs`) → relocation in the mesh.

use std::marker::PhantomData;

use mpm_constitutive::UpdateCounts;
use mpm_mesh::{Mesh, Vec2};
use rayon::prelude::*;

use crate::constraints::NodeConstraints;
use crate::damping::Damping;
use crate::error::{SetupError, StepError};
use crate::g2p;
use crate::grid::Grid;
use crate::grid_update::{self, GridUpdate};
use crate::group::MaterialGroup;
use crate::observers::{self, Observables};
use crate::outlet::Outlet;
use crate::p2g;
use crate::particles::ParticleInit;
use crate::smoothing::{Smoother, VolumetricStrain};
use crate::Kinematics;
use mpm_contact::WallPass;

/// When the strain increment is computed (EQUATIONS.md §One explicit time
/// step, 4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scheme {
    /// Update stress last, from the grid velocities `v*`.
    #[default]
    Usl,
    /// Modified USL: re-map the updated particle momentum to the grid first.
    Musl,
}

/// What happens to a particle that leaves the mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LostParticles {
    /// Stop the run with an error naming the particle.
    #[default]
    Error,
    /// Delete it and count its mass as removed.
    Remove,
}

/// Solver settings.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverParams {
    pub dt: f64,
    /// Body force per unit mass, e.g. `(0, −9.81)`.
    pub gravity: Vec2,
    pub scheme: Scheme,
    /// PIC/FLIP blend: `0` = PIC (what the seed writes), `1` = FLIP.
    pub flip: f64,
    /// Small-mass cutoff relative to the largest nodal mass
    /// (EQUATIONS.md: `1e-9`).
    pub relative_mass_cutoff: f64,
    pub damping: Damping,
    /// Damping acts while `t < damping_until`.
    pub damping_until: f64,
    /// Gravity grows linearly from zero to its full value over this time
    /// (s; `0`: full from the start). A slow ramp loads a body
    /// monotonically, as the seed's gravity in increments does.
    pub gravity_ramp: f64,
    pub lost_particles: LostParticles,
    /// Volumetric strain per element (the seed) or averaged at the nodes
    /// (against locking; `smoothing.rs`).
    pub volumetric: VolumetricStrain,
    /// A particle's density stays above this fraction of its initial one
    /// (`0`: no floor; `g2p::update_volumes`).
    pub density_floor: f64,
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            dt: 1e-4,
            gravity: Vec2::new(0.0, -9.81),
            scheme: Scheme::Usl,
            flip: 1.0,
            relative_mass_cutoff: 1e-9,
            damping: Damping::None,
            damping_until: f64::INFINITY,
            gravity_ramp: 0.0,
            lost_particles: LostParticles::Error,
            volumetric: VolumetricStrain::Element,
            density_floor: 0.0,
        }
    }
}

/// What one step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    pub counts: UpdateCounts,
    /// Particles removed this step (lost from the mesh or discharged).
    pub removed: usize,
}

/// An explicit MPM simulation with kinematics `K` on mesh `M`.
pub struct Simulation<K: Kinematics, M: Mesh> {
    mesh: M,
    params: SolverParams,
    groups: Vec<Box<dyn MaterialGroup>>,
    constraints: NodeConstraints,
    /// Constant nodal forces from surface tractions (`None`: no pass).
    external: Option<Vec<Vec2>>,
    /// Walls with contact (empty: no pass).
    walls: Vec<Box<dyn WallPass>>,
    /// Regions where particles are removed as discharge (empty: no pass).
    outlets: Vec<Outlet>,
    grid: Grid,
    stencils: Vec<Vec<M::Stencil>>,
    smoother: Smoother,
    time: f64,
    steps: u64,
    counts: UpdateCounts,
    next_id: u32,
    mass_removed: f64,
    mass_discharged: f64,
    _kinematics: PhantomData<K>,
}

impl<K: Kinematics, M: Mesh> Simulation<K, M> {
    /// A simulation on `mesh` with no particles yet. In axisymmetry the nodes
    /// on the axis `x = 0` are held at `v_x = 0` in addition to
    /// `constraints`.
    pub fn new(
        mesh: M,
        params: SolverParams,
        mut constraints: NodeConstraints,
    ) -> Result<Self, SetupError> {
        if !(params.dt.is_finite() && params.dt > 0.0) {
            return Err(SetupError::BadTimeStep(params.dt));
        }
        if !(0.0..=1.0).contains(&params.flip) {
            return Err(SetupError::BadFlip(params.flip));
        }
        let n = mesh.node_count();
        assert_eq!(constraints.len(), n, "one constraint entry per node");
        let axis_tol = 1e-9 * mesh.min_height();
        for (i, x) in mesh.nodes().iter().enumerate() {
            if K::on_axis(*x, axis_tol) {
                constraints.fix_x(i);
            }
        }
        Ok(Simulation {
            grid: Grid::new(n),
            mesh,
            params,
            groups: Vec::new(),
            constraints,
            external: None,
            walls: Vec::new(),
            outlets: Vec::new(),
            stencils: Vec::new(),
            smoother: Smoother::default(),
            time: 0.0,
            steps: 0,
            counts: UpdateCounts::default(),
            next_id: 0,
            mass_removed: 0.0,
            mass_discharged: 0.0,
            _kinematics: PhantomData,
        })
    }

    /// Add an (empty or filled) material group; returns its index.
    pub fn add_group(&mut self, group: Box<dyn MaterialGroup>) -> usize {
        self.groups.push(group);
        self.stencils.push(Vec::new());
        self.next_id = self.next_id.max(
            self.groups
                .iter()
                .flat_map(|g| g.particles().id.iter().copied())
                .max()
                .map_or(0, |m| m + 1),
        );
        self.groups.len() - 1
    }

    /// Add particles to group `group`, locating each in the mesh.
    pub fn add_particles(
        &mut self,
        group: usize,
        particles: &[ParticleInit],
    ) -> Result<(), SetupError> {
        for p in particles {
            if !(p.mass > 0.0 && p.volume > 0.0 && p.mass.is_finite() && p.volume.is_finite()) {
                return Err(SetupError::BadParticle {
                    position: p.position,
                    mass: p.mass,
                    volume: p.volume,
                });
            }
            if !K::admits(p.position) {
                return Err(SetupError::ParticleOnAxis(p.position.x));
            }
            let cell = self
                .mesh
                .locate(p.position, None)
                .ok_or(SetupError::ParticleOutsideMesh(p.position))?;
            self.groups[group].push(self.next_id, p, cell);
            self.next_id += 1;
        }
        Ok(())
    }

    /// Constant surface-traction nodal forces, added every step.
    pub fn set_external_forces(&mut self, forces: Vec<Vec2>) {
        assert_eq!(forces.len(), self.mesh.node_count(), "one force per node");
        self.external = Some(forces);
    }

    /// Add a wall; its contact pass runs every step while it is active.
    pub fn add_wall(&mut self, wall: Box<dyn WallPass>) {
        self.walls.push(wall);
    }

    /// Add an outlet region: particles entering it are removed and their
    /// mass counted as discharged.
    pub fn add_outlet(&mut self, outlet: Outlet) {
        self.outlets.push(outlet);
    }

    pub fn walls(&self) -> &[Box<dyn WallPass>] {
        &self.walls
    }

    /// Mass removed through the outlets so far.
    pub fn mass_discharged(&self) -> f64 {
        self.mass_discharged
    }

    /// Change the time step (e.g. once the wave speed of the particles is
    /// known).
    pub fn set_dt(&mut self, dt: f64) {
        assert!(dt.is_finite() && dt > 0.0, "dt must be positive and finite");
        self.params.dt = dt;
    }

    pub fn mesh(&self) -> &M {
        &self.mesh
    }

    pub fn params(&self) -> &SolverParams {
        &self.params
    }

    pub fn groups(&self) -> &[Box<dyn MaterialGroup>] {
        &self.groups
    }

    pub fn groups_mut(&mut self) -> &mut [Box<dyn MaterialGroup>] {
        &mut self.groups
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    pub fn constraints(&self) -> &NodeConstraints {
        &self.constraints
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub fn counts(&self) -> UpdateCounts {
        self.counts
    }

    pub fn mass_removed(&self) -> f64 {
        self.mass_removed
    }

    pub fn particle_count(&self) -> usize {
        self.groups.iter().map(|g| g.particles().len()).sum()
    }

    pub fn observe(&self) -> Observables {
        observers::observe(&self.groups, self.params.gravity, self.time)
    }

    /// The largest dilatational wave speed over all particles.
    pub fn max_wave_speed(&self) -> f64 {
        self.groups
            .iter()
            .map(|g| g.max_wave_speed())
            .fold(0.0, f64::max)
    }

    /// `C h_min / c_max` (EQUATIONS.md §One explicit time step).
    pub fn stable_dt(&self, courant: f64) -> f64 {
        courant * self.mesh.min_height() / self.max_wave_speed()
    }

    /// Advance one step of `params.dt`.
    pub fn step(&mut self) -> Result<StepReport, StepError> {
        let dt = self.params.dt;
        let chunks = rayon::current_num_threads();

        // Stencils of every particle (they do not move until the end).
        let mesh = &self.mesh;
        for (g, group) in self.groups.iter().enumerate() {
            let p = group.particles();
            let st = &mut self.stencils[g];
            p.cell
                .par_iter()
                .zip(p.position.par_iter())
                .map(|(&c, &x)| mesh.stencil(c, x))
                .collect_into_vec(st);
        }

        // P2G: mass, momentum, body and internal forces.
        let sets: Vec<_> = self.groups.iter().map(|g| g.particles()).collect();
        let stencils = &self.stencils;
        let ramp = self.params.gravity_ramp;
        let gravity = if ramp > 0.0 && self.time < ramp {
            self.params.gravity * (self.time / ramp)
        } else {
            self.params.gravity
        };
        let grid = &mut self.grid;
        let nodes = grid.len();
        p2g::parallel_scatter(
            &mut grid.sums,
            &mut grid.partials,
            nodes,
            &sets,
            chunks,
            |out, s, range| p2g::scatter_all::<K, _>(out, sets[s], &stencils[s], range, gravity),
        );

        // Grid update with tractions, damping and kinematic conditions.
        let mass_cutoff = self.params.relative_mass_cutoff * grid_update::max_mass(&self.grid);
        let damping = if self.time < self.params.damping_until {
            self.params.damping
        } else {
            Damping::None
        };
        let time = self.time;
        let mut walls: Vec<&mut dyn WallPass> = self
            .walls
            .iter_mut()
            .filter(|w| w.is_active(time))
            .map(|w| &mut **w as &mut dyn WallPass)
            .collect();
        grid_update::update_grid(
            &mut self.grid,
            &GridUpdate {
                dt,
                mass_cutoff,
                external: self.external.as_deref(),
                damping,
                constraints: &self.constraints,
            },
            &mut walls,
        );

        // G2P: velocities, [MUSL re-map], strain increments, positions.
        for (g, group) in self.groups.iter_mut().enumerate() {
            g2p::update_velocities(
                group.particles_mut(),
                &self.stencils[g],
                &self.grid.velocity,
                &self.grid.acceleration,
                dt,
                self.params.flip,
            );
        }
        if self.params.scheme == Scheme::Musl {
            let sets: Vec<_> = self.groups.iter().map(|g| g.particles()).collect();
            let grid = &mut self.grid;
            let nodes = grid.len();
            p2g::parallel_scatter(
                &mut grid.sums,
                &mut grid.partials,
                nodes,
                &sets,
                chunks,
                |out, s, range| p2g::scatter_momentum(out, sets[s], &stencils[s], range),
            );
            grid_update::remap_velocity(&mut self.grid, mass_cutoff, &self.constraints);
            grid_update::project_off_walls(&mut self.grid.remapped, &walls);
        }
        drop(walls);
        let strain_field = match self.params.scheme {
            Scheme::Usl => &self.grid.velocity,
            Scheme::Musl => &self.grid.remapped,
        };
        for (g, group) in self.groups.iter_mut().enumerate() {
            g2p::strain_and_move::<K, _>(
                group.particles_mut(),
                &self.stencils[g],
                strain_field,
                &self.grid.velocity,
                dt,
            );
        }
        if self.params.volumetric == VolumetricStrain::NodalAverage {
            let mut sets: Vec<_> = self.groups.iter_mut().map(|g| g.particles_mut()).collect();
            self.smoother
                .apply::<K, _>(&mut sets, &self.stencils, &self.grid.sums.mass, chunks);
        }
        let mut report = StepReport::default();
        for group in self.groups.iter_mut() {
            g2p::update_volumes(group.particles_mut(), self.params.density_floor);
            report.counts = report.counts.merge(group.update_stress(dt));
        }

        self.time = (self.steps + 1) as f64 * dt;
        self.steps += 1;
        self.counts = self.counts.merge(report.counts);
        self.check_stability()?;
        report.removed = self.relocate()?;
        if !self.outlets.is_empty() {
            report.removed += self.discharge();
        }
        Ok(report)
    }

    /// Stop on the first particle whose state is no longer finite or that
    /// moved farther than the smallest cell height in one step.
    fn check_stability(&self) -> Result<(), StepError> {
        let reach = self.mesh.min_height() / self.params.dt;
        for group in &self.groups {
            let p = group.particles();
            let bad = (0..p.len()).into_par_iter().find_first(|&i| {
                !(p.stress[i].is_finite() && p.velocity[i].norm() < reach && p.volume[i] > 0.0)
            });
            if let Some(i) = bad {
                let reason = if !p.stress[i].is_finite() {
                    "its stress is not finite".to_string()
                } else if p.volume[i].is_nan() || p.volume[i] <= 0.0 {
                    format!("its volume collapsed to {:e}", p.volume[i])
                } else {
                    format!(
                        "its speed {:.4e} m/s carries it across a whole cell in one step",
                        p.velocity[i].norm()
                    )
                };
                return Err(StepError::Unstable {
                    step: self.steps,
                    time: self.time,
                    particle: p.id[i],
                    position: p.position[i],
                    reason,
                });
            }
        }
        Ok(())
    }

    /// Remove the particles inside an outlet; returns how many.
    fn discharge(&mut self) -> usize {
        let mut removed = 0;
        for group in self.groups.iter_mut() {
            let p = group.particles();
            let inside = |x: &Vec2| self.outlets.iter().any(|o| o.contains(*x));
            if !p.position.par_iter().any(inside) {
                continue;
            }
            let keep: Vec<bool> = p.position.iter().map(|x| !inside(x)).collect();
            let gone = keep.iter().filter(|k| !**k).count();
            if gone == 0 {
                continue;
            }
            self.mass_discharged += p
                .mass
                .iter()
                .zip(&keep)
                .filter(|(_, k)| !**k)
                .map(|(m, _)| m)
                .sum::<f64>();
            removed += gone;
            group.retain(&keep);
        }
        removed
    }

    /// Find each particle's new cell, walking from its old one; handle the
    /// ones that left the mesh. Returns how many were removed.
    fn relocate(&mut self) -> Result<usize, StepError> {
        let mesh = &self.mesh;
        let mut removed = 0;
        for group in self.groups.iter_mut() {
            let p = group.particles_mut();
            let lost: Vec<usize> = p
                .cell
                .par_iter_mut()
                .zip(p.position.par_iter())
                .enumerate()
                .filter_map(|(i, (c, &x))| match mesh.locate(x, Some(*c)) {
                    Some(found) => {
                        *c = found;
                        None
                    }
                    None => Some(i),
                })
                .collect();
            if lost.is_empty() {
                continue;
            }
            match self.params.lost_particles {
                LostParticles::Error => {
                    let i = lost[0];
                    return Err(StepError::ParticleLeftMesh {
                        step: self.steps,
                        time: self.time,
                        particle: p.id[i],
                        position: p.position[i],
                    });
                }
                LostParticles::Remove => {
                    let mut keep = vec![true; p.len()];
                    for &i in &lost {
                        keep[i] = false;
                        self.mass_removed += p.mass[i];
                    }
                    removed += lost.len();
                    group.retain(&keep);
                }
            }
        }
        Ok(removed)
    }
}
