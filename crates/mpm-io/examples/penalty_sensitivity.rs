//! How the penalty stiffness `c_T` of the seed's stick/slip law changes the
//! block-on-incline results (the seed leaves `c_T` unspecified).
//!
//! `cargo run --release -p mpm-io --example penalty_sensitivity`
//!
//! For each `c_T`, as a multiple of the stability scale `m/Δt²` of a full
//! wall node: the sliding block's acceleration at 30° (exact 2.3563 m/s²)
//! and the sticking block's slip at 15° as a share of the frictionless slip.

use std::path::Path;

use mpm_io::MaterialRegistry;

fn scenario(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios/verification")
            .join(name),
    )
    .expect("the shipped scenario")
}

/// Centre-of-mass travel along +x and its least-squares acceleration over
/// the second half of the run.
fn run(text: &str) -> (f64, f64, f64) {
    let mut b = mpm_io::load_str(
        text,
        Path::new("sensitivity.ron"),
        &MaterialRegistry::with_builtin(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let x0 = b.solver.observe().centre_of_mass.x;
    let mut samples = Vec::new();
    for _ in 0..b.info.steps {
        if b.solver.step().is_err() {
            return (f64::NAN, f64::NAN, b.solver.time());
        }
        samples.push((b.solver.time(), b.solver.observe().centre_of_mass.x - x0));
    }
    let t_end = samples.last().unwrap().0;
    let (mut m, mut r) = (nalgebra::Matrix3::zeros(), nalgebra::Vector3::zeros());
    for &(t, s) in samples.iter().filter(|s| s.0 > 0.5 * t_end) {
        let basis = nalgebra::Vector3::new(1.0, t, t * t);
        m += basis * basis.transpose();
        r += basis * s;
    }
    let c = m.lu().solve(&r).unwrap();
    (2.0 * c[2], samples.last().unwrap().1, t_end)
}

fn main() {
    let law = "PenaltyCoulomb(friction_angle: 16.69924423)";
    // The stability scale of the incline scenarios: a full wall node holds
    // about 2 ρ A_cell = 2 × 1000 × 0.05²/2 = 2.5 kg; Δt = 0.5 h_min / c.
    let m = 2.0 * 1000.0 * 0.05 * 0.05 / 2.0;
    let c = (1.0e7 * 0.7 / (1.3 * 0.4) / 1000.0f64).sqrt();
    let dt = 0.5 * (0.05 / 2f64.sqrt()) / c;
    let exact = 9.81 * (30f64.to_radians().sin() - 0.3 * 30f64.to_radians().cos());
    println!("slip velocity | c_T Δt²/m | c_T (N/m) | a at 30° (m/s²) | error | slip at 15° / frictionless");
    for slip_velocity in ["Final", "Free"] {
        for ratio in [0.001, 0.01, 0.1, 1.0, 10.0] {
            let c_t = ratio * m / (dt * dt);
            let with = |s: String| {
                s.replace(
                    law,
                    &format!("PenaltyCoulomb(friction_angle: 16.69924423, c_t: {c_t:e}, slip_velocity: {slip_velocity})"),
                )
            };
            let (a, _, _) = run(&with(scenario("block-incline-30.ron")));
            let (_, slip, t) = run(&with(scenario("block-incline-15.ron")));
            let free = 9.81 * 15f64.to_radians().sin() * t * t / 2.0;
            println!(
                "{slip_velocity:>13} | {ratio:>9} | {c_t:>9.3e} | {a:>15.4} | {:>+6.2} % | {:.3e}",
                100.0 * (a / exact - 1.0),
                slip / free
            );
        }
    }
}
