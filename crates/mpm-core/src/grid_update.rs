//! The grid update (EQUATIONS.md §One explicit time step, 2):
//! `v* = v + Δt f / m` at nodes with enough mass, then the kinematic
//! conditions. Nodes below the small-mass cutoff are left at rest.

use mpm_mesh::Vec2;
use rayon::prelude::*;

use crate::constraints::NodeConstraints;
use crate::damping::Damping;
use crate::grid::Grid;

/// What the grid update needs besides the grid.
pub struct GridUpdate<'a> {
    pub dt: f64,
    /// Absolute mass cutoff `m_min` (EQUATIONS.md: `1e-9 × max m_I`).
    pub mass_cutoff: f64,
    /// Constant external nodal forces (surface tractions), if any.
    pub external: Option<&'a [Vec2]>,
    pub damping: Damping,
    pub constraints: &'a NodeConstraints,
}

pub fn update_grid(grid: &mut Grid, u: &GridUpdate) {
    let Grid {
        sums,
        velocity,
        acceleration,
        active,
        ..
    } = grid;
    velocity
        .par_iter_mut()
        .zip(acceleration.par_iter_mut())
        .zip(active.par_iter_mut())
        .enumerate()
        .for_each(|(i, ((vs, a), act))| {
            let m = sums.mass[i];
            if m <= u.mass_cutoff {
                *vs = Vec2::zeros();
                *a = Vec2::zeros();
                *act = false;
                return;
            }
            let v = sums.momentum[i] / m;
            let mut f = sums.force[i];
            if let Some(ext) = u.external {
                f += ext[i];
            }
            let f = u.damping.apply(f, m, v);
            let mut v_new = v + f * (u.dt / m);
            u.constraints.apply(i, &mut v_new);
            *vs = v_new;
            *a = (v_new - v) / u.dt;
            *act = true;
        });
}

/// Turn re-mapped momentum into constrained nodal velocities (MUSL), in
/// `grid.remapped`.
pub fn remap_velocity(grid: &mut Grid, mass_cutoff: f64, constraints: &NodeConstraints) {
    let Grid { sums, remapped, .. } = grid;
    remapped.resize(sums.mass.len(), Vec2::zeros());
    remapped.par_iter_mut().enumerate().for_each(|(i, v)| {
        let m = sums.mass[i];
        if m <= mass_cutoff {
            *v = Vec2::zeros();
        } else {
            *v = sums.momentum[i] / m;
            constraints.apply(i, v);
        }
    });
}

/// The largest nodal mass (for the relative cutoff).
pub fn max_mass(grid: &Grid) -> f64 {
    grid.sums.mass.iter().copied().fold(0.0, f64::max)
}
