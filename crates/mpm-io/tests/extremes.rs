//! Stability at the extremes, whole scenarios (issue 14, item 4;
//! docs/extremes.md): the adaptive step where the wave speed grows
//! tenfold, the laws at the ends of their ranges, a 50 m/s impact, a body
//! of one particle, a silo that empties, a heap brought to rest under
//! FLIP, and the reactions of a bin at rest against its weight.

mod common;

use common::load;
use mpm_io::Built;

const G: f64 = 9.81;

/// What a run went through: the largest rise of its kinetic plus potential
/// energy over its start's,
/// the largest particle speed, and the last state's observables.
struct Record {
    energy_rise: f64,
    max_speed: f64,
    start: mpm_core::Observables,
}

fn max_speed(b: &Built) -> f64 {
    b.solver
        .groups()
        .iter()
        .flat_map(|g| g.particles().velocity.iter().map(|v| v.norm()))
        .fold(0.0, f64::max)
}

/// Run `text` to its end (panicking with the step error, if any) and
/// record it.
fn run(text: &str) -> Record {
    let mut b = load(text).unwrap_or_else(|e| panic!("{e}"));
    let start = b.solver.observe();
    let (mut energy_rise, mut top) = (f64::NEG_INFINITY, max_speed(&b));
    while b.solver.time() < b.t_end * (1.0 - 1e-12) {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let o = b.solver.observe();
        let mechanical = |o: &mpm_core::Observables| o.kinetic_energy + o.potential_energy;
        energy_rise = energy_rise.max(mechanical(&o) - mechanical(&start));
        top = top.max(max_speed(&b));
    }
    Record {
        energy_rise,
        max_speed: top,
        start,
    }
}

/// A 0.2 m square of `law` dropped from 0.1 m onto a floor 1.4 m wide with
/// Coulomb friction, for 0.25 s with the adaptive step (Courant 0.5); solver
/// settings the default's.
fn drop_block(law: &str, density: f64) -> String {
    drop_block_between(law, density, "")
}

/// [`drop_block`] with `sides` (walls) after the floor.
fn drop_block_between(law: &str, density: f64, sides: &str) -> String {
    format!(
        r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (-0.4, 1.0), y: (0.0, 0.5), cells: (28, 10), diagonal: Alternating),
    materials: [(name: "m", density: {density}, law: {law})],
    bodies: [(material: "m", shape: Rectangle(x: (0.2, 0.4), y: (0.1, 0.3)), fill: PerElement(2))],
    walls: [(name: "floor", path: [(-0.4, 0.0), (1.0, 0.0)], law: PenaltyCoulomb(friction_angle: 20.0))],
    SIDES
    time: (t_end: 0.25, dt: Adaptive(courant: 0.5, min: 1e-8, max: 1e-3)),
)"#
    )
    .replace("    SIDES\n", sides)
}

/// Each law at the end of its range, dropped onto a floor: the run ends
/// without error, its kinetic plus potential energy never rises above its
/// start by more than 3 % of the drop's potential energy `m g × 0.3 m`
/// (all it may gain is the elastic energy a stress-free start takes at the
/// first step: measured 1.4 % for the densest filling model, which springs
/// apart, and nothing for the others; the laws' own
/// recoverable energy is left out: the filling model's reaches 1e139 J in
/// the loose states, docs/extremes.md), and no particle is faster
/// than three times the free fall from the top of the block to the floor,
/// `√(2 g 0.3)` (a splash concentrates the energy on a few particles: 1.48
/// times measured with φ = 1°; an unstable run grows far beyond).
#[test]
fn laws_at_the_ends_of_their_ranges_stay_finite_and_bounded() {
    let dp = |nu: f64, phi: f64| {
        format!("DruckerPrager(young: 1.0e6, poisson: {nu}, friction_angle: {phi})")
    };
    let perzyna = |gamma: f64, n: f64| {
        format!(
            "Perzyna(young: 1.0e6, poisson: 0.3, friction_angle: 30.0, fluidity: {gamma}, exponent: {n})"
        )
    };
    // The filling model's density sets its pressure (e = ρ_s/ρ − 1,
    // p = p0 exp((e0 − e)/κ)), which the stress-free block takes at its
    // first step: densest 0.05 below e0 (p = 7.3 kPa, 2.4 times the block's
    // weight per area: it springs apart as it falls), loosest 0.2 above
    // (p = 27 mPa: it falls as a dust). Denser, an unconfined block blows
    // out of this mesh, as it should: 0.1 below e0 (89 kPa) in 167 steps,
    // 0.2 below (13 MPa) in 27.
    let filling = |rho: f64| {
        (
            "Filling(kappa: 0.02, poisson: 0.3, e0: 0.9, p0: 600.0, friction_angle: 30.0, \
             bulk_viscosity: 1.0e4, fluidity: 1.0e4, exponent: 1.0, solid_density: 2850.0)"
                .to_string(),
            rho,
        )
    };
    let cases = [
        ("ν = 0.499", (dp(0.499, 30.0), 1500.0)),
        ("φ = 1°", (dp(0.3, 1.0), 1500.0)),
        ("φ = 60°", (dp(0.3, 60.0), 1500.0)),
        ("Perzyna γ = 1e8 1/s", (perzyna(1e8, 1.0), 1500.0)),
        ("Perzyna N = 5", (perzyna(50.0, 5.0), 1500.0)),
        ("filling, densest", filling(2850.0 / 1.85)),
        ("filling, loosest", filling(2850.0 / 2.1)),
    ];
    for (name, (law, rho)) in cases {
        let r = run(&drop_block(&law, rho));
        let scale = r.start.mass * G * 0.3;
        let v_fall = (2.0 * G * 0.3).sqrt();
        println!(
            "{name}: energy rise {:+.2e} of m g h, max speed {:.3} m/s ({:.2} of the free fall)",
            r.energy_rise / scale,
            r.max_speed,
            r.max_speed / v_fall
        );
        assert!(r.energy_rise < 0.03 * scale, "{name}: energy grew");
        assert!(r.max_speed < 3.0 * v_fall, "{name}: too fast");
    }
}

/// Open (docs/extremes.md): the ν = 0.499 block of the test above between
/// smooth side walls 0.2 m from it. It lands and spreads at about 2 m/s (as
/// without the walls), and when the splash reaches the corners of the box
/// (t ≈ 0.23 s) the pressure there jumps to several MPa and the speeds grow
/// to 19 m/s, eight times the free fall, by 0.25 s; the same with the
/// element's own volumetric strain, with APIC, and with frictionless
/// penalty or momentum side walls; `Rough` sides reach 5.9 m/s. The
/// assertion is the test above's.
#[test]
#[ignore = "open: a nearly incompressible splash into a corner of walls goes unstable"]
fn a_nearly_incompressible_splash_into_a_corner_stays_bounded() {
    let sides = "    walls: [
        (name: \"floor\", path: [(0.0, 0.0), (0.6, 0.0)], law: PenaltyCoulomb(friction_angle: 20.0)),
        (name: \"left\", path: [(0.0, 0.5), (0.0, 0.0)], law: Smooth),
        (name: \"right\", path: [(0.6, 0.0), (0.6, 0.5)], law: Smooth),
    ],
";
    let text = drop_block_between(
        "DruckerPrager(young: 1.0e6, poisson: 0.499, friction_angle: 30.0)",
        1500.0,
        sides,
    )
    .replace(
        "    walls: [(name: \"floor\", path: [(-0.4, 0.0), (1.0, 0.0)], law: PenaltyCoulomb(friction_angle: 20.0))],\n",
        "",
    )
    .replace("x: (-0.4, 1.0), y: (0.0, 0.5), cells: (28, 10)", "x: (0.0, 0.6), y: (0.0, 0.5), cells: (12, 10)");
    let r = run(&text);
    assert!(
        r.max_speed < 3.0 * (2.0 * G * 0.3).sqrt(),
        "{}",
        r.max_speed
    );
}

/// The fingerprint's filling-model drop (`tests/fingerprints/`), thrown
/// down at 2 m/s and run to 0.5 s: its block compacts on the floor, and
/// the largest wave speed grows 11.1-fold from the start's (`h_min/c_max`
/// at the start over its smallest value in the run; the test asks for
/// tenfold). With the step fixed from the start (`Courant(0.3)`) it goes
/// unstable (at step 900, stopped by the stability check); with the
/// adaptive step (`Adaptive(courant: 0.3, …)`) it ends at t_end, no
/// particle faster than the fall's `√(v0² + 2 g h)` from its top (0.5 m)
/// by more than a factor 2 (a splash concentrates the energy on a few
/// particles: 1.37 measured; an unstable run grows without bound).
#[test]
fn the_adaptive_step_follows_a_wave_speed_that_grows_tenfold() {
    let text = std::fs::read_to_string(
        common::root().join("crates/mpm-io/tests/fingerprints/tiny-filling-drop.ron"),
    )
    .unwrap();
    let fixed = text
        .replace("t_end: 0.25", "t_end: 0.5")
        .replace("translation: (0.0, -0.5)", "translation: (0.0, -2.0)");
    let mut b = load(&fixed).unwrap();
    let err = (0..b.info.steps)
        .find_map(|_| b.solver.step().err())
        .expect("a step fixed from the loose start goes unstable");
    println!("fixed: {err}");
    assert!(err.to_string().contains("unstable"), "{err}");

    let adaptive = fixed.replace(
        "dt: Courant(0.3)",
        "dt: Adaptive(courant: 0.3, min: 1e-8, max: 1e-2)",
    );
    assert_ne!(adaptive, fixed);
    let mut b = load(&adaptive).unwrap();
    let limit0 = b.solver.stable_dt(1.0);
    let (mut smallest, mut fastest) = (limit0, 0.0f64);
    while b.solver.time() < b.t_end {
        b.solver.step().unwrap_or_else(|e| panic!("adaptive: {e}"));
        smallest = smallest.min(b.solver.stable_dt(1.0));
        fastest = fastest.max(max_speed(&b));
    }
    let growth = limit0 / smallest;
    let fall = (2.0f64.powi(2) + 2.0 * G * 0.5).sqrt();
    println!(
        "adaptive: the wave speed grew {growth:.1}-fold; fastest particle {fastest:.2} m/s \
         ({:.2} of the fall); {} steps, Δt {:.2e}–{:.2e} s",
        fastest / fall,
        b.solver.steps(),
        b.solver.clock().dt_min,
        b.solver.clock().dt_max
    );
    assert!(growth > 10.0, "{growth}");
    assert!(fastest < 2.0 * fall, "{fastest}");
}
