//! The grid update (docs/equations.md §One explicit time step, 2):
//! `v* = v + Δt f / m` at nodes with enough mass, then the kinematic
//! conditions. Nodes below the small-mass cutoff are left at rest.

use mpm_mesh::Vec2;
use rayon::prelude::*;

use crate::constraints::NodeConstraints;
use crate::damping::Damping;
use crate::grid::Grid;
use mpm_contact::WallPass;

/// What the grid update needs besides the grid.
pub struct GridUpdate<'a> {
    pub dt: f64,
    /// Absolute mass cutoff `m_min` (docs/equations.md: `1e-9 × max m_I`).
    pub mass_cutoff: f64,
    /// Constant external nodal forces (surface tractions), if any.
    pub external: Option<&'a [Vec2]>,
    pub damping: Damping,
    pub constraints: &'a NodeConstraints,
}

/// `p* = m v + Δt f` at every node with enough mass (zero elsewhere), then
/// the walls correct `p*` (contact, `mpm-contact`), then
/// `v* = p*/m` with the kinematic conditions, and `a = (v* − v)/Δt`.
pub fn update_grid(grid: &mut Grid, u: &GridUpdate, walls: &mut [&mut dyn WallPass]) {
    let Grid {
        sums,
        velocity,
        acceleration,
        active,
        momentum,
        ..
    } = grid;
    momentum.resize(sums.mass.len(), Vec2::zeros());
    momentum
        .par_iter_mut()
        .zip(active.par_iter_mut())
        .enumerate()
        .with_min_len(crate::NODE_MIN_LEN)
        .for_each(|(i, (p, act))| {
            let m = sums.mass[i];
            *act = m > u.mass_cutoff;
            if !*act {
                *p = Vec2::zeros();
                return;
            }
            let mut f = sums.force[i];
            if let Some(ext) = u.external {
                f += ext[i];
            }
            *p = sums.momentum[i] + u.damping.apply(f, m, sums.momentum[i] / m) * u.dt;
        });
    for w in walls.iter_mut() {
        w.apply(&sums.mass, momentum, u.mass_cutoff, u.dt);
    }
    velocity
        .par_iter_mut()
        .zip(acceleration.par_iter_mut())
        .enumerate()
        .with_min_len(crate::NODE_MIN_LEN)
        .for_each(|(i, (vs, a))| {
            if !active[i] {
                *vs = Vec2::zeros();
                *a = Vec2::zeros();
                return;
            }
            let m = sums.mass[i];
            let mut v_new = momentum[i] / m;
            u.constraints.apply(i, &mut v_new);
            *vs = v_new;
            *a = (v_new - sums.momentum[i] / m) / u.dt;
        });
}

/// Remove the velocity component into each wall at its nodes (a
/// frictionless, history-free projection: the MUSL re-map must not carry
/// material into a wall that the contact pass had stopped).
pub fn project_off_walls<'a>(
    velocity: &mut [Vec2],
    walls: impl IntoIterator<Item = &'a dyn WallPass>,
) {
    for w in walls {
        for node in w.nodes() {
            let v = &mut velocity[node.node as usize];
            let vn = v.dot(&node.normal);
            if vn > 0.0 {
                *v -= node.normal * vn;
            }
        }
    }
}

/// Turn re-mapped momentum into constrained nodal velocities (MUSL), in
/// `grid.remapped`.
pub fn remap_velocity(grid: &mut Grid, mass_cutoff: f64, constraints: &NodeConstraints) {
    let Grid { sums, remapped, .. } = grid;
    remapped.resize(sums.mass.len(), Vec2::zeros());
    remapped
        .par_iter_mut()
        .enumerate()
        .with_min_len(crate::NODE_MIN_LEN)
        .for_each(|(i, v)| {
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
