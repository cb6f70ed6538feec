//! Block on an incline at the node level (docs/equations.md §Reference formulas:
//! at slope θ a block sticks if tan θ ≤ μ_w, else slides with
//! a = g (sin θ − μ_w cos θ)).
//!
//! One lumped node of mass m = 2 kg under gravity g = 9.81 m/s² rests on a
//! wall inclined at θ, μ = 0.3, Δt = 1 ms, 2000 steps (T = 2 s). Each step:
//! p* = p + Δt m g, the law corrects p*, the node moves Δt p/m. The
//! acceleration is measured over the second second, a = Δv/Δt. Three
//! frames: gravity vertical and the wall tilted (its normal is not
//! axis-aligned), the wall horizontal and gravity tilted (an axis-aligned
//! normal), and everything rotated by 37°.

use mpm_contact::{
    ContactLaw, MomentumCoulomb, PenaltyCoulomb, PenaltyState, SlipVelocity, Vec2, WallNode,
};

const G: f64 = 9.81;
const MU: f64 = 0.3;
const M: f64 = 2.0;
const DT: f64 = 1e-3;
const STEPS: usize = 2000;

fn rot(v: Vec2, a: f64) -> Vec2 {
    Vec2::new(a.cos() * v.x - a.sin() * v.y, a.sin() * v.x + a.cos() * v.y)
}

struct Run {
    /// Down-slope acceleration over the second half.
    accel: f64,
    /// Down-slope displacement at T.
    slip: f64,
    /// Normal force at the last step (N).
    normal_force: f64,
    /// Largest |F_T| over the run (N).
    max_friction: f64,
}

/// `frame`: rotation applied to the natural frame (gravity (0, −g), slope
/// going down to the right at θ).
fn run<L: ContactLaw>(law: &L, theta_deg: f64, frame: f64) -> (Run, L::NodeState) {
    let th = theta_deg.to_radians();
    let down = rot(Vec2::new(th.cos(), -th.sin()), frame);
    let n = rot(Vec2::new(-th.sin(), -th.cos()), frame);
    let node = WallNode::unit(n);
    let g = rot(Vec2::new(0.0, -G), frame);
    let mut st = L::NodeState::default();
    let (mut p, mut x) = (Vec2::zeros(), Vec2::zeros());
    let (mut v_half, mut normal_force, mut max_friction) = (0.0, 0.0, 0.0f64);
    for k in 1..=STEPS {
        p += g * (M * DT);
        let f = law.apply(&node, &mut st, M, &mut p, DT);
        x += p * (DT / M);
        normal_force = f.normal;
        max_friction = max_friction.max(f.tangential.abs());
        if k == STEPS / 2 {
            v_half = p.dot(&down) / M;
        }
    }
    let accel = (p.dot(&down) / M - v_half) / (DT * (STEPS / 2) as f64);
    let run = Run {
        accel,
        slip: x.dot(&down),
        normal_force,
        max_friction,
    };
    (run, st)
}

fn frames(theta_deg: f64) -> [(&'static str, f64); 3] {
    [
        ("tilted wall", 0.0),
        ("tilted gravity", theta_deg.to_radians()),
        ("rotated 37°", 37f64.to_radians()),
    ]
}

/// The seed's law with the proposed penalty `c_T Δt²/m = 0.1`.
fn penalty() -> PenaltyCoulomb {
    PenaltyCoulomb::new(MU, PenaltyCoulomb::default_c_t(M, DT)).unwrap()
}

fn penalty_final() -> PenaltyCoulomb {
    penalty().with_slip_velocity(SlipVelocity::Final)
}

#[test]
fn block_slides_at_30_degrees_with_coulomb_acceleration() {
    // a = 9.81 (sin 30° − 0.3 cos 30°) = 2.3563 m/s².
    let th: f64 = 30.0;
    let expect = G * (th.to_radians().sin() - MU * th.to_radians().cos());
    assert!((expect - 2.356).abs() < 1e-3);
    for (frame, rotation) in frames(th) {
        let (r, st) = run(&penalty(), th, rotation);
        println!(
            "penalty  30° {frame}: a = {:.5} m/s² (exact {expect:.5}), F_cN = {:.4} N",
            r.accel, r.normal_force
        );
        assert!(
            (r.accel - expect).abs() < 0.01 * expect,
            "penalty {frame}: a = {}",
            r.accel
        );
        assert!(matches!(st, PenaltyState::Sliding { direction } if direction == 1.0));
        // F_cN = −m g cos θ = −16.991 N.
        assert!((r.normal_force + M * G * th.to_radians().cos()).abs() < 1e-9);
        let (r, _) = run(&penalty_final(), th, rotation);
        println!("penalty (final v_T) 30° {frame}: a = {:.5} m/s²", r.accel);
        assert!(
            (r.accel - expect).abs() < 0.01 * expect,
            "penalty final {frame}: a = {}",
            r.accel
        );
        let (r, _) = run(&MomentumCoulomb { mu: MU }, th, rotation);
        println!("momentum 30° {frame}: a = {:.5} m/s²", r.accel);
        assert!(
            (r.accel - expect).abs() < 0.01 * expect,
            "momentum {frame}: a = {}",
            r.accel
        );
    }
}

#[test]
fn block_sticks_at_15_degrees() {
    // tan 15° = 0.268 ≤ 0.3: sticks. Frictionless slip over T = 2 s:
    // ½ g sin θ T² = 5.078 m; the penalty law's elastic slip is O(Δt²).
    let th: f64 = 15.0;
    let free = 0.5 * G * th.to_radians().sin() * (DT * STEPS as f64).powi(2);
    for (frame, rotation) in frames(th) {
        let (r, _) = run(&penalty(), th, rotation);
        println!(
            "penalty  15° {frame}: slip {:.3e} m = {:.2e} of frictionless {free:.3} m, peak |F_T| = {:.3} m g sin θ",
            r.slip,
            r.slip / free,
            r.max_friction / (M * G * th.to_radians().sin())
        );
        assert!(
            r.slip.abs() < 0.01 * free,
            "penalty {frame}: slip {}",
            r.slip
        );
        // The explicit (Free) spring creeps up the slope at Δt g sin θ
        // (module docs of penalty_coulomb): −Δt g sin θ T = −5.08 mm.
        let creep = -DT * G * th.to_radians().sin() * DT * STEPS as f64;
        assert!(
            (r.slip - creep).abs() < 0.05 * creep.abs(),
            "creep {} vs {creep}",
            r.slip
        );
        let (r, _) = run(&penalty_final(), th, rotation);
        println!(
            "penalty (final v_T) 15° {frame}: slip {:.3e} m = {:.2e} of frictionless, peak |F_T| = {:.3} m g sin θ",
            r.slip,
            r.slip / free,
            r.max_friction / (M * G * th.to_radians().sin())
        );
        assert!(
            r.slip.abs() < 1e-4 * free,
            "penalty final {frame}: slip {}",
            r.slip
        );
        let (r, _) = run(&MomentumCoulomb { mu: MU }, th, rotation);
        println!("momentum 15° {frame}: slip {:.3e} m", r.slip);
        assert!(
            r.slip.abs() < 1e-12 * free,
            "momentum {frame}: slip {}",
            r.slip
        );
    }
}

#[test]
fn penalty_spring_overshoots_to_twice_the_static_friction_under_a_sudden_load() {
    // The penalty spring is undamped: a load applied at once drives |F_T|
    // to ≈ 2 m g sin θ. At 8° (2 tan 8° = 0.281 < μ = 0.3) the node sticks
    // throughout, and the peak is 2 × 2 × 9.81 × sin 8° = 5.461 N within 2 %.
    let th: f64 = 8.0;
    let (r, st) = run(&penalty(), th, 0.0);
    let ratio = r.max_friction / (M * G * th.to_radians().sin());
    println!(
        "penalty 8°: peak |F_T| / (m g sin θ) = {ratio:.4}, slip {:.3e} m",
        r.slip
    );
    assert!((ratio - 2.0).abs() < 0.04, "peak ratio {ratio}");
    assert!(matches!(st, PenaltyState::Sticking { .. }));
}
