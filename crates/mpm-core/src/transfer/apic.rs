//! The affine particle-in-cell transfer (Jiang, Schroeder, Selle, Teran &
//! Stomakhin, *The affine particle-in-cell method*, SIGGRAPH 2015;
//! docs/equations.md §Transfer schemes), on linear triangles.
//!
//! Each particle keeps `B_P = Σ_I N_I v_I (x_I − x_P)ᵀ` from the last G2P
//! and carries the affine velocity field `V_P + C_P (x − x_P)` to its nodes,
//! `C_P = B_P D_P⁻¹` with `D_P = Σ_I N_I (x_I − x_P)(x_I − x_P)ᵀ`:
//!
//! ```text
//! P2G:  (m v)_I += N_I M_P (V_P + B_P D_P⁻¹ (x_I − x_P))
//! G2P:  V_P = Σ N_I v*_I,   B_P = Σ N_I v*_I (x_I − x_P)ᵀ,   x_P += Δt V_P
//! ```
//!
//! # Which form: `B_P D_P⁻¹`, not the velocity gradient
//!
//! For B-splines `D_P` is a constant (`h²/4` for quadratics), and on a
//! linear element `B_P D_P⁻¹` equals the element's velocity gradient
//! `Σ v_I ⊗ ∇N_I` at the step it was gathered. But the linear hat
//! functions make `D_P` depend on where the particle sits in its triangle
//! (`tr D_P = Σ N_I |x_I|² − |x_P|²`): storing the gradient and using it
//! after the particle moved changes the particle's spin `M (C D)_{yx−xy}`
//! by `M ω Δ tr D_P`, a relative error of order `h²/r²` per element
//! crossing (measured: the spinning disc of `tests/transfer.rs` loses
//! angular momentum at 1e-3 over 1000 steps that way). Storing `B_P` and
//! forming `C_P` with the `D_P` of the particle's current position keeps
//! `Σ M (x × V) + M (B_yx − B_xy)` exactly through P2G, the grid update
//! (whose internal forces have no torque) and G2P, as Jiang et al. prove;
//! this is the form used here.
//!
//! `D_P` is singular where a particle sits on an edge or a vertex of its
//! triangle (all offsets along one line). `B_P` then has no component
//! across the edge either (it was gathered with the same geometry), but a
//! particle that has just crossed into a new triangle brings the `B_P` of
//! the old one. The inverse is therefore taken with the determinant
//! floored at `DET_FLOOR (tr D_P)²`: below it (eigenvalue ratio about
//! `1e-12`) the affine part across the edge is reduced rather than
//! divided by zero.

use mpm_mesh::{ShapeStencil, Vec2};
use nalgebra::Matrix2;

use super::{interpolate, Transfer};

/// `det D_P` is floored at this times `(tr D_P)²` (module docs).
pub const DET_FLOOR: f64 = 1e-12;

/// The affine transfer; it has no parameter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Apic;

/// `C_P = B_P D_P⁻¹`: the affine velocity field a particle carries.
#[derive(Clone, Copy, Debug)]
pub struct AffineVelocity(pub Matrix2<f64>);

impl Transfer for Apic {
    /// `B_P`.
    type State = Matrix2<f64>;
    type Carried = AffineVelocity;
    const AFFINE: bool = true;

    fn describe(&self) -> String {
        "APIC".into()
    }

    #[inline]
    fn carried<S: ShapeStencil>(
        b: &Matrix2<f64>,
        st: &S,
        nodes: &[Vec2],
        x: Vec2,
    ) -> AffineVelocity {
        let (mut dxx, mut dxy, mut dyy) = (0.0, 0.0, 0.0);
        for (&k, &n) in st.nodes().iter().zip(st.values()) {
            let d = nodes[k as usize] - x;
            dxx += n * d.x * d.x;
            dxy += n * d.x * d.y;
            dyy += n * d.y * d.y;
        }
        let tr = dxx + dyy;
        if tr <= 0.0 || !tr.is_finite() {
            return AffineVelocity(Matrix2::zeros());
        }
        let det = (dxx * dyy - dxy * dxy).max(DET_FLOOR * tr * tr);
        let inv = Matrix2::new(dyy, -dxy, -dxy, dxx) / det;
        AffineVelocity(b * inv)
    }

    #[inline(always)]
    fn node_velocity(c: &AffineVelocity, v: Vec2, d: Vec2) -> Vec2 {
        v + c.0 * d
    }

    #[inline]
    fn gather<S: ShapeStencil>(
        &self,
        st: &S,
        nodes: &[Vec2],
        x: Vec2,
        v: &mut Vec2,
        b: &mut Matrix2<f64>,
        velocity: &[Vec2],
        _acceleration: &[Vec2],
        _dt: f64,
    ) {
        *v = interpolate(st, velocity);
        let mut acc = Matrix2::zeros();
        for (&k, &n) in st.nodes().iter().zip(st.values()) {
            let vi = velocity[k as usize];
            let d = nodes[k as usize] - x;
            acc += (vi * n) * d.transpose();
        }
        *b = acc;
    }

    #[inline(always)]
    fn spin(b: &Matrix2<f64>) -> f64 {
        b[(1, 0)] - b[(0, 1)]
    }
}
