//! How particle and grid velocities exchange (docs/equations.md §Transfer
//! schemes): the one choice P2G, the MUSL re-map and G2P share.
//!
//! A [`Transfer`] says what velocity a particle carries to each node of its
//! stencil, and how it takes its new velocity (and whatever state the
//! scheme keeps) back from the grid. The step is generic over it, so the
//! per-node work is monomorphised: [`PicFlip`] carries `V_P` to every node
//! and keeps nothing; [`Apic`] carries the affine field `V_P + C_P (x_I −
//! x_P)` and keeps the matrix `B_P` per particle.
//!
//! Per-particle state ([`Transfer::State`]) is kept by the simulation in
//! one vector per material group, beside the group's particles and in the
//! same order; particles that are added start at [`Default`] (a particle at
//! rest or in uniform motion), particles that leave take theirs with them.

mod apic;
mod pic_flip;

pub(crate) use apic::gradient_velocity;
pub use apic::{AffineVelocity, Apic};
pub use pic_flip::PicFlip;

use mpm_mesh::{ShapeStencil, Vec2};

/// A particle–grid velocity transfer (module docs).
pub trait Transfer: Send + Sync + 'static {
    /// What the scheme keeps per particle between steps.
    type State: Copy + Default + Send + Sync + std::fmt::Debug + mpm_checkpoint::Record + 'static;
    /// What a particle carries to its nodes in one scatter, prepared once
    /// per particle from its state and stencil.
    type Carried: Copy;

    /// Whether [`Transfer::node_velocity`] depends on the node's offset
    /// (so the scatter computes it only then).
    const AFFINE: bool;

    /// Whether the scheme needs the MUSL re-map (its strain field).
    const NEEDS_MUSL: bool = false;

    /// A short description for `mpm check` and the summary.
    fn describe(&self) -> String;

    /// Prepare the particle's carried field from its `state`, its stencil
    /// `st` at `x` and the node coordinates `nodes`.
    fn carried<S: ShapeStencil>(
        state: &Self::State,
        st: &S,
        nodes: &[Vec2],
        x: Vec2,
    ) -> Self::Carried;

    /// The velocity the particle gives the node at offset `d = x_I − x_P`.
    fn node_velocity(carried: &Self::Carried, v: Vec2, d: Vec2) -> Vec2;

    /// G2P: the particle's new velocity `v` (in place) and state from the
    /// updated nodal velocities `v*` (`velocity`) and accelerations
    /// `(v* − v)/Δt` (`acceleration`), at the stencil `st` at `x` where
    /// the step's P2G evaluated it.
    #[allow(clippy::too_many_arguments)]
    fn gather<S: ShapeStencil>(
        &self,
        st: &S,
        nodes: &[Vec2],
        x: Vec2,
        v: &mut Vec2,
        state: &mut Self::State,
        velocity: &[Vec2],
        acceleration: &[Vec2],
        dt: f64,
    );

    /// An affine scheme's particles take their velocity gradient from `v*`
    /// except at nodes with less than this fraction of the largest nodal
    /// mass, where the MUSL re-mapped velocity stands in.
    fn low_mass_fraction(&self) -> f64 {
        0.0
    }

    /// An affine scheme's velocity gradient at the particle's stencil `st`
    /// (its gradients from `gradients`) from the nodal velocities `field`
    /// (see [`Transfer::low_mass_fraction`]), after G2P.
    #[inline(always)]
    fn velocity_gradient<S: ShapeStencil>(
        _state: &mut Self::State,
        _st: &S,
        _gradients: &S::GradientTable,
        _field: &[Vec2],
    ) {
    }

    /// The particle's own angular momentum per unit mass about its centre,
    /// beyond `x_P × V_P` (APIC: `B_yx − B_xy`; PIC/FLIP: none), so that
    /// `Σ M (x × V + spin)` is the system's angular momentum.
    fn spin(state: &Self::State) -> f64;
}

/// `Σ N_I a_I` for a stencil.
#[inline]
pub(crate) fn interpolate<S: ShapeStencil>(st: &S, field: &[Vec2]) -> Vec2 {
    st.nodes()
        .iter()
        .zip(st.values())
        .fold(Vec2::zeros(), |acc, (&k, &n)| acc + field[k as usize] * n)
}
