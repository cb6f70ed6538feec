//! Nodal arrays of the computational grid. The mesh never moves in storage
//! (docs/equations.md §One explicit time step, 6); these arrays are reset and
//! re-accumulated every step.

use mpm_mesh::Vec2;
use rayon::prelude::*;

/// Nodal sums that particles scatter into, chunk by chunk
/// ([`crate::p2g::parallel_scatter`]).
pub trait Sums: Send + Sync {
    /// Sums for `n` nodes, all zero.
    fn zeros(n: usize) -> Self;
    fn reset(&mut self);
    /// `self = Σ_k parts[k]`, summed in the order of `parts` at every node,
    /// so the result does not depend on how rayon schedules the work.
    fn sum_of(&mut self, parts: &[Self])
    where
        Self: Sized;
}

/// What particles scatter to nodes: lumped mass, momentum and force.
#[derive(Clone, Debug, Default)]
pub struct NodalSums {
    pub mass: Vec<f64>,
    pub momentum: Vec<Vec2>,
    pub force: Vec<Vec2>,
}

impl Sums for NodalSums {
    fn zeros(n: usize) -> Self {
        NodalSums {
            mass: vec![0.0; n],
            momentum: vec![Vec2::zeros(); n],
            force: vec![Vec2::zeros(); n],
        }
    }

    fn reset(&mut self) {
        self.mass.fill(0.0);
        self.momentum.fill(Vec2::zeros());
        self.force.fill(Vec2::zeros());
    }

    /// One pass over the nodes for the three sums (one parallel loop a
    /// step, not two).
    fn sum_of(&mut self, parts: &[NodalSums]) {
        self.mass
            .par_iter_mut()
            .zip(self.momentum.par_iter_mut().zip(self.force.par_iter_mut()))
            .enumerate()
            .with_min_len(crate::NODE_MIN_LEN)
            .for_each(|(i, (m, (mv, f)))| {
                *m = parts.iter().map(|p| p.mass[i]).sum();
                let mut a = Vec2::zeros();
                let mut b = Vec2::zeros();
                for p in parts {
                    a += p.momentum[i];
                    b += p.force[i];
                }
                *mv = a;
                *f = b;
            });
    }
}

/// The momentum alone, `Σ m N v` (MUSL's re-map: the masses are the
/// step's own, scattered from the same stencils, so only the momentum is
/// summed again).
#[derive(Clone, Debug, Default)]
pub struct MomentumSums {
    pub momentum: Vec<Vec2>,
}

impl Sums for MomentumSums {
    fn zeros(n: usize) -> Self {
        MomentumSums {
            momentum: vec![Vec2::zeros(); n],
        }
    }

    fn reset(&mut self) {
        self.momentum.fill(Vec2::zeros());
    }

    fn sum_of(&mut self, parts: &[MomentumSums]) {
        self.momentum
            .par_iter_mut()
            .enumerate()
            .with_min_len(crate::NODE_MIN_LEN)
            .for_each(|(i, mv)| {
                let mut a = Vec2::zeros();
                for p in parts {
                    a += p.momentum[i];
                }
                *mv = a;
            });
    }
}

/// The grid state of one step.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    pub sums: NodalSums,
    /// `v*`: the updated nodal velocity (after contact and constraints).
    pub velocity: Vec<Vec2>,
    /// `p* = m v + Δt f`, corrected by the walls (scratch of the update).
    pub momentum: Vec<Vec2>,
    /// MUSL: the velocity re-mapped from the updated particle momentum.
    pub remapped: Vec<Vec2>,
    /// `(v* − v)/Δt`: the nodal acceleration the particles receive (FLIP).
    pub acceleration: Vec<Vec2>,
    /// APIC: the nodal velocities its particles take their gradient from
    /// (scratch).
    pub gradient_field: Vec<Vec2>,
    /// Nodes with mass above the cutoff this step.
    pub active: Vec<bool>,
    /// Per-chunk partial sums for the deterministic parallel scatter.
    pub(crate) partials: Vec<NodalSums>,
    /// The re-map's momentum sums and their per-chunk partials (scratch).
    pub(crate) remap_sums: MomentumSums,
    pub(crate) remap_partials: Vec<MomentumSums>,
}

impl Grid {
    pub fn new(nodes: usize) -> Self {
        Grid {
            sums: NodalSums::zeros(nodes),
            velocity: vec![Vec2::zeros(); nodes],
            remapped: Vec::new(),
            momentum: Vec::new(),
            acceleration: vec![Vec2::zeros(); nodes],
            gradient_field: Vec::new(),
            active: vec![false; nodes],
            partials: Vec::new(),
            remap_sums: MomentumSums::zeros(nodes),
            remap_partials: Vec::new(),
        }
    }

    pub fn len(&self) -> usize {
        self.velocity.len()
    }

    pub fn is_empty(&self) -> bool {
        self.velocity.is_empty()
    }
}
