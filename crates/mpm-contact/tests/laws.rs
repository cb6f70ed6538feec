//! Single-node unit tests of each contact law. Every expected number is
//! worked out by hand from the law's formulas (docs/equations.md §Frictional
//! wall contact; the module docs of each law), on a floor `n = (0, −1)`,
//! `t = (1, 0)`, with `m = 2 kg`, `Δt = 0.01 s`.

use mpm_contact::{
    ContactForce, ContactLaw, MomentumCoulomb, PenaltyCoulomb, PenaltyState, Rough, SlipVelocity,
    Smooth, Vec2, WallNode,
};

const N: Vec2 = Vec2::new(0.0, -1.0);
const M: f64 = 2.0;
const DT: f64 = 0.01;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

fn apply<L: ContactLaw>(law: &L, st: &mut L::NodeState, p: Vec2) -> (Vec2, ContactForce) {
    let mut p = p;
    let f = law.apply(&WallNode::unit(N), st, M, &mut p, DT);
    (p, f)
}

/// Runs every law on one free momentum.
fn all_laws(p: Vec2) -> Vec<(&'static str, Vec2, ContactForce)> {
    let pen = PenaltyCoulomb::new(0.5, 1e3).unwrap();
    let mom = MomentumCoulomb { mu: 0.5 };
    let mut out = Vec::new();
    let (q, f) = apply(&pen, &mut PenaltyState::default(), p);
    out.push(("penalty", q, f));
    let (q, f) = apply(&mom, &mut (), p);
    out.push(("momentum", q, f));
    let (q, f) = apply(&Smooth { bilateral: false }, &mut (), p);
    out.push(("smooth", q, f));
    let (q, f) = apply(&Smooth { bilateral: true }, &mut (), p);
    out.push(("smooth bilateral", q, f));
    let (q, f) = apply(&Rough, &mut (), p);
    out.push(("rough", q, f));
    out
}

#[test]
fn every_law_cancels_motion_into_the_wall() {
    // p* = (0.3, −0.5): p*_N = 0.5 into the floor → F_cN = −0.5/0.01 = −50 N,
    // corrected p_y = 0.
    for (name, q, f) in all_laws(Vec2::new(0.3, -0.5)) {
        assert!(q.y.abs() < 1e-15, "{name}: p_y = {}", q.y);
        assert!(close(f.normal, -50.0), "{name}: F_cN = {}", f.normal);
    }
}

#[test]
fn unilateral_laws_let_a_node_separate_and_never_pull() {
    // p* = (0.3, +0.5): moving away from the floor: no force, p unchanged.
    for (name, q, f) in all_laws(Vec2::new(0.3, 0.5)) {
        if name == "smooth bilateral" {
            // A symmetry line holds v_N = 0 both ways: it pulls with +50 N.
            assert!(q.y.abs() < 1e-15 && close(f.normal, 50.0), "{name}");
            continue;
        }
        assert_eq!(f, ContactForce::default(), "{name}");
        assert_eq!(q, Vec2::new(0.3, 0.5), "{name}");
    }
    // Exactly tangential motion (p*_N = 0) separates too.
    for (name, q, f) in all_laws(Vec2::new(0.3, 0.0)) {
        assert_eq!(f, ContactForce::default(), "{name}");
        assert_eq!(q, Vec2::new(0.3, 0.0), "{name}");
    }
    let mut st = PenaltyState::Sticking { f_t: 3.0 };
    apply(
        &PenaltyCoulomb::new(0.5, 1e3).unwrap(),
        &mut st,
        Vec2::new(0.3, 0.5),
    );
    assert_eq!(
        st,
        PenaltyState::Separated,
        "separation forgets the history"
    );
}

#[test]
fn frictionless_and_rough_tangential_parts() {
    // Smooth: F_T = 0, p_T = 0.3 kept. Rough: p = 0, F_T = −0.3/0.01 = −30 N.
    let p = Vec2::new(0.3, -0.5);
    let (q, f) = apply(&Smooth::default(), &mut (), p);
    assert_eq!((q, f.tangential), (Vec2::new(0.3, 0.0), 0.0));
    let (q, f) = apply(&Rough, &mut (), p);
    assert_eq!(q, Vec2::zeros());
    assert!(close(f.tangential, -30.0) && close(f.normal, -50.0));
}

#[test]
fn penalty_sticks_below_the_coulomb_limit() {
    // c_T = 1000 N/m, μ = 0.5; p* = (0.01, −0.5): v_T = 0.005 m/s,
    // F_e = 0 − 1000 × 0.005 × 0.01 = −0.05 N, limit 0.5 × 50 = 25 N: sticks,
    // p_T = 0.01 − 0.01 × 0.05 = 0.0095.
    let law = PenaltyCoulomb::new(0.5, 1e3).unwrap();
    let mut st = PenaltyState::Separated;
    let (q, f) = apply(&law, &mut st, Vec2::new(0.01, -0.5));
    assert!(close(f.tangential, -0.05), "{f:?}");
    assert!(close(q.x, 0.0095) && q.y.abs() < 1e-15);
    assert_eq!(st, PenaltyState::Sticking { f_t: f.tangential });
    // Next step, same p*: the history adds up, F_e = −0.05 − 0.05 = −0.1 N.
    let (_, f) = apply(&law, &mut st, Vec2::new(0.01, -0.5));
    assert!(close(f.tangential, -0.1), "{f:?}");
    assert!(matches!(st, PenaltyState::Sticking { f_t } if close(f_t, -0.1)));
}

#[test]
fn penalty_slides_at_exactly_mu_times_the_normal_force() {
    // c_T = 1e5 N/m; p* = (1, −0.5): v_T = 0.5, F_e = −1e5 × 0.5 × 0.01 =
    // −500 N beyond the 25 N limit: F_T = −25 N exactly, sliding towards +t;
    // p_T = 1 − 0.01 × 25 = 0.75.
    let law = PenaltyCoulomb::new(0.5, 1e5).unwrap();
    let mut st = PenaltyState::Separated;
    let (q, f) = apply(&law, &mut st, Vec2::new(1.0, -0.5));
    assert_eq!(f.tangential, -25.0);
    assert!(close(q.x, 0.75));
    assert_eq!(st, PenaltyState::Sliding { direction: 1.0 });
    // Still sliding the same way (v_T^t v_T > 0): F_T = −μ|F_cN| sign(v_T),
    // with the new normal force (p*_N = 0.2 → F_cN = −20 N → F_T = −10 N).
    let (_, f) = apply(&law, &mut st, Vec2::new(0.4, -0.2));
    assert_eq!((f.normal, f.tangential), (-20.0, -10.0));
    assert_eq!(st, PenaltyState::Sliding { direction: 1.0 });
}

#[test]
fn penalty_sliding_node_sticks_again_when_its_slip_reverses() {
    // Sliding towards +t; now p* = (−0.001, −0.5): v_T = −0.0005 reverses,
    // trial F_e = −25 sign(+1) − 1e5 × (−0.0005) × 0.01 = −24.5 N, within
    // 25 N: sticking with F_T = −24.5 N.
    let law = PenaltyCoulomb::new(0.5, 1e5).unwrap();
    let mut st = PenaltyState::Sliding { direction: 1.0 };
    let (_, f) = apply(&law, &mut st, Vec2::new(-0.001, -0.5));
    assert!(close(f.tangential, -24.5), "{f:?}");
    assert!(matches!(st, PenaltyState::Sticking { f_t } if close(f_t, -24.5)));
    // A fast reversal, p* = (−1, −0.5): F_e = −25 + 500 = 475 N: slides the
    // other way at +25 N.
    let mut st = PenaltyState::Sliding { direction: 1.0 };
    let (_, f) = apply(&law, &mut st, Vec2::new(-1.0, -0.5));
    assert_eq!(f.tangential, 25.0);
    assert_eq!(st, PenaltyState::Sliding { direction: -1.0 });
}

#[test]
fn momentum_law_sticks_or_slides_and_never_reverses() {
    // μ = 0.5, p*_N = 0.5: tangential momentum can lose up to 0.25.
    let law = MomentumCoulomb { mu: 0.5 };
    // p*_T = 0.2 ≤ 0.25: stops, F_T = −0.2/0.01 = −20 N (below the 25 N limit).
    let (q, f) = apply(&law, &mut (), Vec2::new(0.2, -0.5));
    assert_eq!(q, Vec2::zeros());
    assert!(close(f.tangential, -20.0));
    // p*_T = −1: slides, p_T = −0.75, F_T = +25 N = μ|F_cN| exactly.
    let (q, f) = apply(&law, &mut (), Vec2::new(-1.0, -0.5));
    assert!(close(q.x, -0.75) && close(f.tangential, 25.0));
    // p*_T = 0.25 exactly at the limit: stops, never reverses.
    let (q, _) = apply(&law, &mut (), Vec2::new(0.25, -0.5));
    assert!(q.x.abs() < 1e-15);
}

#[test]
fn penalty_with_final_slip_velocity_solves_the_spring_implicitly() {
    // c_T = 1000 N/m: r = c_T Δt²/m = 0.05. p* = (0.01, −0.5): v*_T = 0.005,
    // F_e = (0 − 1000 × 0.01 × 0.005)/1.05 = −0.047619 N, and indeed
    // F_e = −c_T Δt v_final with v_final = 0.005 + 0.01 F_e/2 = 0.0047619.
    let law = PenaltyCoulomb::new(0.5, 1e3)
        .unwrap()
        .with_slip_velocity(SlipVelocity::Final);
    let mut st = PenaltyState::Separated;
    let (q, f) = apply(&law, &mut st, Vec2::new(0.01, -0.5));
    assert!(close(f.tangential, -0.05 / 1.05), "{f:?}");
    assert!(close(q.x / M, 0.005 / 1.05));
    assert!(close(f.tangential, -1e3 * DT * q.x / M));
    // A node at rest under a constant tangential load G = 3 N stays at rest:
    // history F^t = −3 N, p* = Δt G t = (0.03, −0.5) → F_e = −3 N, p_T = 0.
    let mut st = PenaltyState::Sticking { f_t: -3.0 };
    let (q, f) = apply(&law, &mut st, Vec2::new(0.03, -0.5));
    assert!(
        close(f.tangential, -3.0) && q.x.abs() < 1e-15,
        "{f:?} {q:?}"
    );
    // The seed's explicit choice (Free) keeps stretching the spring instead:
    // F_e = −3 − 1000 × 0.01 × 0.015 = −3.15 N, and the node moves back.
    let mut st = PenaltyState::Sticking { f_t: -3.0 };
    let (q, f) = apply(
        &PenaltyCoulomb::new(0.5, 1e3).unwrap(),
        &mut st,
        Vec2::new(0.03, -0.5),
    );
    assert!(
        close(f.tangential, -3.15) && close(q.x, -0.0015),
        "{f:?} {q:?}"
    );
}

#[test]
fn penalty_final_sliding_node_sticks_when_friction_can_stop_it() {
    // c_T = 1e5: r = 5; limit 25 N; Δt L/m = 0.125 m/s. Sliding towards +t
    // with v*_T = 0.05 < 0.125: the final velocity would reverse, so the
    // sticking trial from the preload −25 N: F_e = (−25 − 1e5·0.01·0.05)/6
    // = −12.5 N, within the limit.
    let law = PenaltyCoulomb::new(0.5, 1e5)
        .unwrap()
        .with_slip_velocity(SlipVelocity::Final);
    let mut st = PenaltyState::Sliding { direction: 1.0 };
    let (_, f) = apply(&law, &mut st, Vec2::new(0.1, -0.5));
    assert!(close(f.tangential, -12.5), "{f:?}");
    assert!(matches!(st, PenaltyState::Sticking { .. }));
    // v*_T = 0.5 > 0.125: keeps sliding at −25 N.
    let mut st = PenaltyState::Sliding { direction: 1.0 };
    let (_, f) = apply(&law, &mut st, Vec2::new(1.0, -0.5));
    assert_eq!(f.tangential, -25.0);
    assert_eq!(st, PenaltyState::Sliding { direction: 1.0 });
}
