//! Plane strain and axisymmetric kinematics (EQUATIONS.md §Kinematics),
//! chosen at compile time: the solver is generic over [`Kinematics`] and the
//! two zero-sized types below, so the hoop terms cost nothing in plane strain.

use mpm_mesh::Vec2;

/// What distinguishes plane strain from axisymmetry in the discrete equations.
pub trait Kinematics: Copy + Default + Send + Sync + 'static {
    /// `"plane_strain"` or `"axisymmetric"`.
    const NAME: &'static str;
    const AXISYMMETRIC: bool;

    /// Volume of a particle that represents `area` of the section at `x`:
    /// `area × 1 m` (plane strain) or `2π x area` (the whole ring).
    fn volume_of_area(area: f64, x: Vec2) -> f64;

    /// The out-of-plane row of `B` for a node with shape value `n` at a
    /// particle at `x`: `0` (plane strain, `d_zz = 0`) or `N_I / x`
    /// (axisymmetry, `d_θθ = v_x / x`).
    fn hoop_row(n: f64, x: Vec2) -> f64;

    /// The out-of-plane strain increment from `Δt Σ N_I v_xI hoop_row`:
    /// `0` in plane strain; in axisymmetry the exact ring strain
    /// `ln(x_new / x_old) = ln(1 + Δt v_x / x)` of the particle's move, so
    /// that its volume `2π x A` and its radius stay consistent however
    /// large the step (the linear `Δt v_x / x` is its first-order part).
    /// A step that would carry the particle across the axis gives `−∞`,
    /// which the stability check reports.
    fn hoop_increment(linear: f64) -> f64;

    /// The length factor of a boundary integral `∫ N t ds` at radius `r`:
    /// `1` (per metre of depth) or `2π r` (around the ring).
    fn ring_factor(r: f64) -> f64;
}

/// Plane strain: quantities per metre of depth, `d_zz = 0`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PlaneStrain;

/// Axisymmetry about `x = 0`: masses and volumes of whole rings, hoop strain
/// rate `v_x / x`, nodes on the axis held at `v_x = 0`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Axisymmetric;

impl Kinematics for PlaneStrain {
    const NAME: &'static str = "plane_strain";
    const AXISYMMETRIC: bool = false;

    #[inline(always)]
    fn volume_of_area(area: f64, _x: Vec2) -> f64 {
        area
    }

    #[inline(always)]
    fn hoop_row(_n: f64, _x: Vec2) -> f64 {
        0.0
    }

    #[inline(always)]
    fn hoop_increment(_linear: f64) -> f64 {
        0.0
    }

    #[inline(always)]
    fn ring_factor(_r: f64) -> f64 {
        1.0
    }
}

impl Kinematics for Axisymmetric {
    const NAME: &'static str = "axisymmetric";
    const AXISYMMETRIC: bool = true;

    #[inline(always)]
    fn volume_of_area(area: f64, x: Vec2) -> f64 {
        2.0 * std::f64::consts::PI * x.x * area
    }

    #[inline(always)]
    fn hoop_row(n: f64, x: Vec2) -> f64 {
        // Evaluated at the particle, which always has x_P > 0
        // (EQUATIONS.md §Kinematics).
        n / x.x
    }

    #[inline(always)]
    fn hoop_increment(linear: f64) -> f64 {
        if linear > -1.0 {
            linear.ln_1p()
        } else {
            f64::NEG_INFINITY
        }
    }

    #[inline(always)]
    fn ring_factor(r: f64) -> f64 {
        2.0 * std::f64::consts::PI * r
    }
}
