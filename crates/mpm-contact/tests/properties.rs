//! Property tests of the contact laws over random free momenta, masses,
//! steps, friction coefficients, penalties, wall orientations and (for the
//! penalty law) prior histories. The properties are those of docs/equations.md
//! §Frictional wall contact: after the correction the node does not move
//! into the wall, the wall never pulls, and friction obeys Coulomb.

use mpm_contact::{
    tangent, ContactForce, ContactLaw, MomentumCoulomb, PenaltyCoulomb, PenaltyState, Rough,
    SlipVelocity, Smooth, Vec2, WallNode,
};
use proptest::prelude::*;

fn state() -> impl Strategy<Value = PenaltyState> {
    prop_oneof![
        Just(PenaltyState::Separated),
        (-1e3..1e3f64).prop_map(|f_t| PenaltyState::Sticking { f_t }),
        prop_oneof![Just(1.0), Just(-1.0)]
            .prop_map(|direction| PenaltyState::Sliding { direction }),
    ]
}

#[derive(Debug, Clone)]
struct Case {
    n: Vec2,
    p: Vec2,
    m: f64,
    dt: f64,
    mu: f64,
}

fn case() -> impl Strategy<Value = Case> {
    (
        0.0..std::f64::consts::TAU,
        -1e3..1e3f64,
        -1e3..1e3f64,
        -6.0..3.0f64,
        -6.0..-2.0f64,
        0.0..2.0f64,
    )
        .prop_map(|(a, px, py, lm, ldt, mu)| Case {
            n: Vec2::new(a.cos(), a.sin()),
            p: Vec2::new(px, py),
            m: 10f64.powf(lm),
            dt: 10f64.powf(ldt),
            mu,
        })
}

/// Shared checks; returns the corrected momentum.
fn check_unilateral(
    c: &Case,
    q: Vec2,
    f: ContactForce,
    coulomb: bool,
) -> Result<(), TestCaseError> {
    let scale = c.p.norm().max(1e-300);
    prop_assert!(
        q.dot(&c.n) <= 1e-12 * scale,
        "moves into the wall: p·n = {}",
        q.dot(&c.n)
    );
    prop_assert!(f.normal <= 0.0, "pulls: F_cN = {}", f.normal);
    if coulomb {
        prop_assert!(
            f.tangential.abs() <= c.mu * f.normal.abs() * (1.0 + 1e-12) + 1e-12 * scale / c.dt,
            "|F_T| = {} > μ|F_cN| = {}",
            f.tangential.abs(),
            c.mu * f.normal.abs()
        );
    }
    // The force is the momentum change per unit time.
    let d = (q - c.p) / c.dt - f.vector(c.n);
    prop_assert!(d.norm() <= 1e-9 * scale / c.dt, "F ≠ Δp/Δt by {}", d.norm());
    if c.p.dot(&c.n) <= 0.0 {
        prop_assert_eq!(f, ContactForce::default());
        prop_assert_eq!(q, c.p);
    }
    Ok(())
}

proptest! {
    #[test]
    fn penalty_law_never_penetrates_never_pulls_and_obeys_coulomb(
        c in case(), st in state(), ratio in 1e-3..10.0f64, implicit in any::<bool>()
    ) {
        let slip_velocity = if implicit { SlipVelocity::Final } else { SlipVelocity::Free };
        let law = PenaltyCoulomb { mu: c.mu, c_t: ratio * c.m / (c.dt * c.dt), slip_velocity };
        let mut st = st;
        let mut q = c.p;
        let f = law.apply(&WallNode::unit(c.n), &mut st, c.m, &mut q, c.dt);
        check_unilateral(&c, q, f, true)?;
    }

    #[test]
    fn momentum_law_never_penetrates_never_pulls_obeys_coulomb_and_never_reverses_slip(
        c in case()
    ) {
        let mut q = c.p;
        let f = MomentumCoulomb { mu: c.mu }.apply(&WallNode::unit(c.n), &mut (), c.m, &mut q, c.dt);
        check_unilateral(&c, q, f, true)?;
        let t = tangent(c.n);
        let (pt0, pt1) = (c.p.dot(&t), q.dot(&t));
        // Up to round-off of the vector arithmetic (a stopped node may keep
        // |p_T| ~ 1e-16 |p*| of either sign).
        let eps = 1e-12 * c.p.norm();
        prop_assert!(pt0 * pt1 >= 0.0 || pt1.abs() <= eps, "reversed: {} → {}", pt0, pt1);
        prop_assert!(pt1.abs() <= pt0.abs() + eps);
    }

    #[test]
    fn smooth_and_rough_never_penetrate_nor_pull(c in case()) {
        let mut q = c.p;
        let f = Smooth { bilateral: false }.apply(&WallNode::unit(c.n), &mut (), c.m, &mut q, c.dt);
        check_unilateral(&c, q, f, true)?;
        prop_assert_eq!(f.tangential, 0.0);
        let mut q = c.p;
        let f = Rough.apply(&WallNode::unit(c.n), &mut (), c.m, &mut q, c.dt);
        check_unilateral(&c, q, f, false)?;
    }

    #[test]
    fn bilateral_line_zeroes_the_normal_momentum_both_ways(c in case()) {
        let mut q = c.p;
        let f = Smooth { bilateral: true }.apply(&WallNode::unit(c.n), &mut (), c.m, &mut q, c.dt);
        prop_assert!(q.dot(&c.n).abs() <= 1e-12 * c.p.norm());
        prop_assert!((q.dot(&tangent(c.n)) - c.p.dot(&tangent(c.n))).abs() <= 1e-12 * c.p.norm());
        prop_assert_eq!(f.tangential, 0.0);
    }
}
