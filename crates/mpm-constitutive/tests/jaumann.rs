//! Property tests of the objective update the step makes
//! ([`objective_update`]: the old stress rotated with the Hughes–Winget
//! rotation by its spin increment, then the law's `update_block`;
//! docs/equations.md §Objective stress rate). 256 cases each.
//!
//! The rotation is exactly orthogonal: `Q = (I − ½Δω)⁻¹(I + ½Δω)` of the
//! in-plane spin increment `x = Δω_xy` is `[[c, s], [−s, c]]` with
//! `c = (1 − x²/4)/(1 + x²/4)`, `s = x/(1 + x²/4)`, and `c² + s² = 1`
//! identically. So the invariants of a rotated stress are the old ones to
//! rounding, not to an error of the scheme, and the tolerances below are
//! rounding bounds: `c` and `s` carry at most 4 roundings, each component
//! of `Q σ Qᵀ` is a sum of three products of them with the old components
//! (at most `|σ_xx| + 2|σ_xy| + |σ_yy| ≤ 2‖σ‖`), so it is off by at most
//! about `16 ε · 2‖σ‖ = 32 ε ‖σ‖`; [`ROUND`] is four times that (the
//! eigenvalue formula's own square root and sums). By Weyl's theorem the
//! eigenvalues move by at most the perturbation's norm.
//!
//! What the scheme gets wrong is the angle: `Q` turns by
//! `θ = 2 atan(x/2) = x − x³/12 + …` where the exact solution of
//! `σ̇ = Wσ − σW` over the step (constant `W`) turns by `x`. A stress turned
//! by `θ` moves each component at a rate of at most `2r` (`r` the radius of
//! its in-plane Mohr circle, `σ_xx(θ) = m + d cos 2θ + σ_xy sin 2θ`), so
//! one step is off the exact rotation by at most `2r |x|³/12 = r |x|³/6`:
//! third order in `|W| Δt` per step, second order over a fixed time.
//!
//! Any stress here is `stress(-3, 7)` of the kit's inputs: each component
//! of either sign, up to `10^k` Pa for `k` in `-3..7`, the out-of-plane one
//! included. That a superposed rigid rotation of the problem turns the
//! step's result and changes nothing else is the kit's objectivity check,
//! which tests/properties.rs runs for every shipped law.

use mpm_constitutive::jaumann::hughes_winget;
use mpm_constitutive::*;
use nalgebra::Matrix3;
use proptest::prelude::*;

use mpm_constitutive::testing::inputs::{spin, stress};

use crate::properties::{compressive, dp_law, hostun, hostun_void_ratio, perzyna_law};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        ..ProptestConfig::default()
    }
}

/// The rounding bound of one rotation, relative to `‖σ‖` (see the module
/// docs): `4 · 32 ε ≈ 2.8e-14`.
const ROUND: f64 = 128.0 * f64::EPSILON;

/// A law's update after a rotation by rounding (`ROUND ‖σ‖`): relative
/// 1e-9, the isotropy tolerance of tests/properties.rs (Kolymbas chains up
/// to a few hundred sub-steps, each of which may amplify the difference).
const LAW: f64 = 1e-9;

/// `(I₁, J₂, J₃)`: the trace, and the second and third invariants of the
/// deviator (`½ s:s`, `det s`).
fn invariants(s: &Sym3) -> [f64; 3] {
    let d = s.deviator();
    [
        s.trace(),
        0.5 * d.ddot(&d),
        d.zz * (d.xx * d.yy - d.xy * d.xy),
    ]
}

/// The invariants and eigenvalues of `a` are those of `b` for components
/// within `δ = tol·scale` of each other (`scale ≥ ‖σ‖`): `I₁` moves by at
/// most `3δ`, `J₂` by `‖s‖ ‖δs‖ ≤ √5 scale δ`, `J₃` (its gradient the
/// cofactor, norm `≤ ‖s‖²`) by `√5 scale² δ`, each bounded with 3 for
/// `√5`; an eigenvalue by `δ` (Weyl).
fn same_invariants(a: &Sym3, b: &Sym3, tol: f64, scale: f64) -> Result<(), TestCaseError> {
    let d = tol * scale;
    let (ia, ib) = (invariants(a), invariants(b));
    let bounds = [3.0 * d, 3.0 * scale * d, 3.0 * scale * scale * d];
    for k in 0..3 {
        prop_assert!(
            (ia[k] - ib[k]).abs() <= bounds[k],
            "invariant {}: {:e} vs {:e} ({a:?} vs {b:?})",
            k + 1,
            ia[k],
            ib[k]
        );
    }
    for (x, y) in a.eigenvalues().iter().zip(b.eigenvalues()) {
        prop_assert!(
            (x - y).abs() <= d,
            "eigenvalues {:?} vs {:?}",
            a.eigenvalues(),
            b.eigenvalues()
        );
    }
    Ok(())
}

/// The radius of the in-plane Mohr circle.
fn mohr_radius(s: &Sym3) -> f64 {
    (0.25 * (s.xx - s.yy).powi(2) + s.xy * s.xy).sqrt()
}

/// The exact solution of `σ̇ = Wσ − σW` with `W = [[0, w], [−w, 0]]` over a
/// step with `w Δt = x`: `σ` turned by `x`, `exp(Wt) σ exp(Wt)ᵀ`, written
/// on the Mohr circle (centre `m`, `d = ½(σ_xx − σ_yy)`) rather than with
/// the `rotate` under test.
fn exact(s: &Sym3, x: f64) -> Sym3 {
    let (m, d) = (0.5 * (s.xx + s.yy), 0.5 * (s.xx - s.yy));
    let (c2, s2) = ((2.0 * x).cos(), (2.0 * x).sin());
    Sym3::new(
        m + d * c2 + s.xy * s2,
        m - d * c2 - s.xy * s2,
        s.zz,
        -d * s2 + s.xy * c2,
    )
}

/// The largest component of `a − b`.
fn max_diff(a: &Sym3, b: &Sym3) -> f64 {
    (*a - *b)
        .to_array()
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The step's update of one particle ([`objective_update_one`]).
fn step<M: Material>(law: &M, state: &mut M::State, s: &mut Sym3, de: &Sym3, dw: f64, dt: f64) {
    objective_update_one(law, state, s, de, dw, dt);
}

/// Pure spin, no strain, through the law's whole update: the result has
/// the invariants of the same update without the spin (for the laws whose
/// zero increment keeps an admissible stress, the old stress's: elastic,
/// Drucker–Prager inside the cone, the hypoplastic laws; Perzyna and μ(I)
/// relax an overstress, the filling model follows its density), and it is
/// that result turned by `x` to the scheme's `r |x|³/6` (module docs)
/// plus the law's rounding.
fn check_pure_spin<M: Material>(
    law: &M,
    state: M::State,
    s: Sym3,
    x: f64,
    dt: f64,
) -> Result<(), TestCaseError> {
    let (mut st_a, mut a) = (state.clone(), s);
    step(law, &mut st_a, &mut a, &Sym3::ZERO, x, dt);
    let (mut st_b, mut b) = (state, s);
    step(law, &mut st_b, &mut b, &Sym3::ZERO, 0.0, dt);
    let scale = s.norm().max(b.norm()).max(1.0);
    same_invariants(&a, &b, LAW, scale)?;
    let bound = mohr_radius(&b) * x.abs().powi(3) / 6.0 + LAW * scale;
    let err = max_diff(&a, &exact(&b, x));
    prop_assert!(err <= bound, "{}: {err:e} > {bound:e}", law.name());
    Ok(())
}

/// Every shipped law through `check`, with its state where it has one.
macro_rules! every_law {
    ($check:ident, $s:expr, $eps_vol:expr, $e:expr $(, $arg:expr)*) => {{
        let s: Sym3 = $s;
        $check(&LinearElastic::new(1e7, 0.3).unwrap(), (), s $(, $arg)*)?;
        $check(&dp_law(30.0), (), s $(, $arg)*)?;
        $check(&perzyna_law(1.0), (), s $(, $arg)*)?;
        $check(&perzyna_law(2.5), (), s $(, $arg)*)?;
        $check(&KolymbasParams::seed().build().unwrap(), (), s $(, $arg)*)?;
        $check(&crate::mu_i::beads(1e6), (), s $(, $arg)*)?;
        let filling = FillingParams::seed().build().unwrap();
        $check(&filling, FillingState { eps_vol: $eps_vol }, s * 1e-2 $(, $arg)*)?;
        $check(&hostun(), WolffersdorffState { void_ratio: $e }, s $(, $arg)*)?;
    }};
}

proptest! {
    #![proptest_config(config())]

    /// (a) The step's rotation keeps the trace, `J₂`, `J₃` and the
    /// eigenvalues of any stress, for any spin, to rounding ([`ROUND`]:
    /// the rotation is exactly orthogonal, module docs).
    #[test]
    fn the_rotation_keeps_the_invariants_to_rounding(s in stress(-3, 7), x in spin()) {
        let mut r = s;
        step(&LinearElastic::new(1e7, 0.3).unwrap(), &mut (), &mut r, &Sym3::ZERO, x, 1e-3);
        same_invariants(&r, &s, ROUND, s.norm())?;
        prop_assert_eq!(r.zz, s.zz);
    }

    /// (a) It is the exact solution of the Jaumann rate `σ̇ = Wσ − σW` over
    /// the step (constant `W`, `w Δt = x`) within `r |x|³/6` (module
    /// docs) plus rounding: consistent, with the rate's sign.
    #[test]
    fn the_rotation_is_the_jaumann_rate_to_third_order_per_step(s in stress(-3, 7), x in spin()) {
        let r = jaumann_rotate(&s, x);
        let bound = mohr_radius(&s) * x.abs().powi(3) / 6.0 + ROUND * s.norm();
        let err = max_diff(&r, &exact(&s, x));
        prop_assert!(err <= bound, "{err:e} > {bound:e}");
    }

    /// (a) Over a fixed rotation `X` in `n` and `2n` steps the error
    /// against the exact rotation falls by 4 (second order in `Δt`): the
    /// angle is off by `n·2 atan(X/2n) − X = −X³/(12n²) + O(n⁻⁴)`, so the
    /// ratio is `4 (1 + O(X²/n²))`, within 2 % for `|X| ≤ 1`, `n ≥ 8`.
    #[test]
    fn the_rotation_converges_at_second_order(
        s in stress(-3, 7), big_x in prop_oneof![-1.0f64..-0.1, 0.1f64..1.0], n in 8usize..40,
    ) {
        // The error (`≥ r·2.6e-8` at `X = 0.1`, `2n = 80`) well above the
        // rounding of 80 rotations (`80 ROUND ‖σ‖ ≈ 2e-12 ‖σ‖`).
        prop_assume!(mohr_radius(&s) > 0.1 * s.norm());
        let turned = |n: usize| {
            let mut r = s;
            for _ in 0..n {
                r = jaumann_rotate(&r, big_x / n as f64);
            }
            max_diff(&r, &exact(&s, big_x))
        };
        let ratio = turned(n) / turned(2 * n);
        prop_assert!((ratio - 4.0).abs() <= 0.08, "ratio {ratio}");
    }

    /// (b) An isotropic stress `−p I` is unchanged by any spin: `xy` and
    /// `zz` exactly, the diagonal to rounding (`c² + s²` is 1 to
    /// rounding).
    #[test]
    fn an_isotropic_stress_is_unchanged_by_any_spin(
        p in prop_oneof![-1e7f64..1e7, Just(0.0)], x in spin(),
    ) {
        let s = Sym3::isotropic(-p);
        let r = jaumann_rotate(&s, x);
        prop_assert_eq!(r.xy, 0.0);
        prop_assert_eq!(r.zz, -p);
        prop_assert!((r.xx + p).abs() <= ROUND * p.abs(), "{r:?}");
        prop_assert!((r.yy + p).abs() <= ROUND * p.abs(), "{r:?}");
    }

    /// (c) The stored rotation is the full product `Q σ Qᵀ` of 3×3
    /// matrices with `Q = (I − ½Δω)⁻¹(I + ½Δω)` (`Δω = [[0, x], [−x, 0]]`,
    /// inverted by nalgebra), which is symmetric with no out-of-plane
    /// shear; and `Q` is orthogonal. To rounding (`ROUND`, and the
    /// inverse's: 8 ε more on each entry of `Q`).
    #[test]
    fn the_rotation_is_the_symmetric_product_with_the_cayley_rotation(
        s in stress(-3, 7), x in spin(),
    ) {
        let half = Matrix3::new(0.0, 0.5 * x, 0.0, -0.5 * x, 0.0, 0.0, 0.0, 0.0, 0.0);
        let id = Matrix3::identity();
        let q = (id - half).try_inverse().unwrap() * (id + half);
        prop_assert!((q.transpose() * q - id).abs().max() <= 8.0 * ROUND);
        let sigma = Matrix3::new(s.xx, s.xy, 0.0, s.xy, s.yy, 0.0, 0.0, 0.0, s.zz);
        let full = q * sigma * q.transpose();
        let tol = 2.0 * ROUND * s.norm();
        prop_assert!((full - full.transpose()).abs().max() <= tol);
        prop_assert!(full[(0, 2)].abs() <= tol && full[(1, 2)].abs() <= tol);
        let r = jaumann_rotate(&s, x);
        let want = Sym3::new(full[(0, 0)], full[(1, 1)], full[(2, 2)], full[(0, 1)]);
        prop_assert!(max_diff(&r, &want) <= tol, "{r:?} vs {want:?}");
        let (c, sn) = hughes_winget(x);
        prop_assert!((c - q[(0, 0)]).abs() <= 8.0 * ROUND && (sn - q[(0, 1)]).abs() <= 8.0 * ROUND);
    }

    /// (d) Every shipped law, through the step's whole update, under pure
    /// spin and no strain: the invariants of the update without the spin,
    /// and its result turned by the spin (`check_pure_spin`).
    #[test]
    fn every_law_keeps_the_invariants_under_pure_spin(
        s in compressive(), x in spin(), dt in 1e-5f64..1e-2,
        eps_vol in -0.05f64..0.05, e in hostun_void_ratio(),
    ) {
        every_law!(check_pure_spin, s, eps_vol, e, x, dt);
    }

    /// (b) Every shipped law, through the step's whole update: an
    /// isotropic stress under pure spin gives what it gives without the
    /// spin, to the rotation's rounding as the law carries it (`LAW`).
    #[test]
    fn every_law_leaves_an_isotropic_stress_to_the_spin(
        p in 1e3f64..1e6, x in spin(), dt in 1e-5f64..1e-2,
        eps_vol in -0.05f64..0.05, e in hostun_void_ratio(),
    ) {
        every_law!(check_pure_spin, Sym3::isotropic(-p), eps_vol, e, x, dt);
    }
}
