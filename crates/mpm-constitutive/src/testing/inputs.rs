//! The inputs the kit draws (proptest strategies), public so that a law's
//! own property tests draw from the same ones.

use proptest::prelude::*;

use crate::Sym3;

/// A number of either sign, `a · 10^k` with `a ∈ (−1, 1)` and `k ∈ lo..hi`:
/// magnitudes spread over decades, below `10^(hi − 1)`.
pub fn wide(lo: i32, hi: i32) -> impl Strategy<Value = f64> + Clone {
    (-1.0f64..1.0, lo..hi).prop_map(|(a, k)| a * 10f64.powi(k))
}

/// Any stress: each component [`wide`], of either sign (tension,
/// compression and shear of any size).
pub fn stress(lo: i32, hi: i32) -> impl Strategy<Value = Sym3> + Clone {
    (wide(lo, hi), wide(lo, hi), wide(lo, hi), wide(lo, hi))
        .prop_map(|(a, b, c, d)| Sym3::new(a, b, c, d))
}

/// A compressive stress: pressure in `[1 kPa, 1 MPa]` plus a deviator up
/// to `2 p` in each component (a granular material's range in a silo).
pub fn compressive() -> impl Strategy<Value = Sym3> + Clone {
    (
        1e3f64..1e6,
        -2.0f64..2.0,
        -2.0f64..2.0,
        -2.0f64..2.0,
        -2.0f64..2.0,
    )
        .prop_map(|(p, a, b, c, d)| {
            let dev = Sym3::new(a, b, c, d).deviator() * p;
            dev - Sym3::isotropic(p)
        })
}

/// Stresses of every kind a block of particles meets: any sign and size
/// ([`stress`]`(-3, 7)`, up to `1e6` Pa), compressive, isotropic (a deviator of
/// zero: `q = 0`) and zero.
pub fn any_stress() -> impl Strategy<Value = Sym3> + Clone {
    prop_oneof![
        stress(-3, 7),
        compressive(),
        wide(-3, 7).prop_map(Sym3::isotropic),
        Just(Sym3::ZERO),
    ]
}

/// A strain increment with each component in `[−scale, scale]`.
pub fn strain(scale: f64) -> impl Strategy<Value = Sym3> + Clone {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_map(move |(a, b, c, d)| Sym3::new(a, b, c, d) * scale)
}

/// A spin increment `Δω_xy = Δt · ½(∂v_x/∂y − ∂v_y/∂x)`: none, and from the
/// tiny to half a radian (at the Courant limit a step's is of the order of
/// the velocity jump across a cell over the wave speed, far below).
pub fn spin() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![Just(0.0), -1e-6f64..1e-6, -1e-2f64..1e-2, -0.5f64..0.5]
}
