//! Stability at the extremes, whole scenarios (issue 14, item 4;
//! docs/extremes.md): the adaptive step where the wave speed grows
//! tenfold, the laws at the ends of their ranges, a 50 m/s impact, a body
//! of one particle, a silo that empties, a heap brought to rest under
//! FLIP, and the reactions of a bin at rest against its weight.

use crate::common;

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

/// The ν = 0.499 block of the test above between smooth side walls 0.2 m
/// from it, with a PIC share of 1 % (`flip: 0.99`). It lands and spreads
/// at about 2 m/s; under pure FLIP (the default), when the splash reaches
/// the corners of the box (t ≈ 0.23 s) the kinetic energy jumps from
/// about 22 J to 210 J and speeds grow to 19 m/s, eight times the free
/// fall, by 0.25 s (the same with the element's own volumetric strain,
/// with APIC, with Courant 0.25 or 0.1; passing under USL). The energy is
/// the FLIP velocities the grid does not see (docs/extremes.md §Bodies at
/// rest): with the PIC share the block's kinetic energy after landing is
/// 1–2 J instead of 20–25, and the splash stays bounded (measured: fastest
/// 1.76 m/s, 0.72 of the free fall; bound 3 ×).
#[test]
fn a_nearly_incompressible_splash_into_a_corner_stays_bounded() {
    let sides = "    walls: [
        (name: \"floor\", path: [(0.0, 0.0), (0.6, 0.0)], law: PenaltyCoulomb(friction_angle: 20.0)),
        (name: \"left\", path: [(0.0, 0.5), (0.0, 0.0)], law: Smooth),
        (name: \"right\", path: [(0.6, 0.0), (0.6, 0.5)], law: Smooth),
    ],
    solver: (flip: 0.99),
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
    println!(
        "splash into a corner, flip 0.99: fastest {:.3} m/s, energy rise {:+.2e} of m g h",
        r.max_speed,
        r.energy_rise / (r.start.mass * G * 0.3)
    );
    assert!(
        r.max_speed < 3.0 * (2.0 * G * 0.3).sqrt(),
        "{}",
        r.max_speed
    );
}

/// The fingerprint's filling-model drop (`tests/fingerprints/`), thrown
/// down at 3 m/s and run to 0.5 s: its block compacts on the floor, and
/// the largest wave speed grows 11.5-fold from the start's (`h_min/c_max`
/// at the start over its smallest value in the run; the test asks for
/// tenfold; at 2 m/s it was 11.1-fold until the filling model's shear
/// modulus took the viscous pressure, 9.7-fold since). With the step fixed
/// from the start (`Courant(0.3)`) it goes unstable (at step 339, stopped
/// by the stability check); with the adaptive step
/// (`Adaptive(courant: 0.3, …)`) it ends at t_end, no particle faster than
/// the fall's `√(v0² + 2 g h)` from its top (0.5 m) by more than a factor
/// 2 (a splash concentrates the energy on a few particles: 1.14 measured;
/// an unstable run grows without bound).
#[test]
fn the_adaptive_step_follows_a_wave_speed_that_grows_tenfold() {
    let text = std::fs::read_to_string(
        common::root().join("crates/mpm-io/tests/fingerprints/tiny-filling-drop.ron"),
    )
    .unwrap();
    // The fingerprint file's own step is Courant(0.2); this test sets its
    // own, so that the fingerprint can change its step without it.
    let fixed = text
        .replace("t_end: 0.25", "t_end: 0.5")
        .replace("translation: (0.0, -0.5)", "translation: (0.0, -3.0)")
        .replace("dt: Courant(0.2)", "dt: Courant(0.3)");
    assert!(fixed.contains("dt: Courant(0.3)"), "the step was not set");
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
    let fall = (3.0f64.powi(2) + 2.0 * G * 0.5).sqrt();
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

/// A 0.2 m Drucker–Prager square thrown at 50 m/s onto a floor with
/// Coulomb friction, for 10 ms with the adaptive step (it reaches the
/// floor after 1 ms; 50 m/s is 1.7 times the material's wave speed): the
/// run ends without error, and the kinetic plus potential energy never
/// rises above its start by more than 1 % of the kinetic energy (it is
/// dissipated, or stored elastically; measured −1.9e-9). Single particles
/// do get faster than the impact: the corners of the block squirt out
/// sideways along the floor at up to 89 m/s (1.78 times; 59 m/s with APIC)
/// while the energy stays bounded, so the speed bound is twice the impact
/// speed (a run that goes unstable passes it by orders of magnitude).
#[test]
fn a_50_m_s_impact_on_a_wall_stays_bounded() {
    let text = drop_block(
        "DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 30.0)",
        1500.0,
    )
    .replace(
        "fill: PerElement(2))",
        "fill: PerElement(2), velocity: Rigid(translation: (0.0, -50.0)))",
    )
    .replace("y: (0.1, 0.3)", "y: (0.05, 0.25)")
    .replace("t_end: 0.25", "t_end: 0.01");
    let r = run(&text);
    let kinetic = r.start.kinetic_energy;
    println!(
        "50 m/s impact: fastest particle {:.2} m/s, energy rise {:+.2e} of the kinetic energy",
        r.max_speed,
        r.energy_rise / kinetic
    );
    assert!(r.max_speed < 100.0, "{}", r.max_speed);
    assert!(r.energy_rise < 0.01 * kinetic, "{}", r.energy_rise);
}

/// A body of one particle (its mass lands on the three nodes of one cell)
/// dropped from 0.3 m onto a floor with `solver` settings, for 0.6 s: where
/// it ends, its speed there, and the fastest it went.
fn one_particle(solver: &str) -> (mpm_core::Vec2, f64, f64) {
    one_particle_in(
        "DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 30.0)",
        solver,
        "Rectangle(x: (0.3, 0.31), y: (0.3, 0.31))",
        0.01,
    )
}

/// [`one_particle`] of the material `law` with the particle at the centre
/// of `shape`, a square of side `side` filled at that spacing.
fn one_particle_in(law: &str, solver: &str, shape: &str, side: f64) -> (mpm_core::Vec2, f64, f64) {
    let text = drop_block(law, 1500.0)
        .replace(
            "shape: Rectangle(x: (0.2, 0.4), y: (0.1, 0.3)), fill: PerElement(2)",
            &format!("shape: {shape}, fill: Spacing({side})"),
        )
        .replace("t_end: 0.25", "t_end: 0.6");
    let mut b = load(&common::with_solver(&text, solver)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(b.info.particles, 1);
    let mut fastest = 0.0f64;
    while b.solver.time() < b.t_end {
        b.solver.step().unwrap_or_else(|e| panic!("{solver}: {e}"));
        fastest = fastest.max(max_speed(&b));
    }
    let p = b.solver.groups()[0].particles();
    (p.position[0], p.velocity[0].norm(), fastest)
}

/// One particle, USL: it falls as a point should and comes to rest on the
/// floor. After 0.6 s it has not passed through it (it rests within one
/// cell height, the reach of the grid's contact: measured y = 0.045 m), is
/// slower than 0.1 m/s (measured 6.9 mm/s) and was never faster than the
/// free fall from 0.3 m by more than 5 % (measured 2.238 against 2.426).
#[test]
fn a_body_of_one_particle_falls_and_rests_on_a_floor() {
    let (x, v, fastest) = one_particle("scheme: Usl");
    println!(
        "one particle, USL: at ({:.4}, {:.4}) m, {v:.2e} m/s; fastest {fastest:.3} m/s",
        x.x, x.y
    );
    assert!(x.y > -0.05 && x.y < 0.3, "{x:?}");
    assert!(v < 0.1, "{v}");
    assert!(fastest < 1.05 * (2.0 * G * 0.3).sqrt(), "{fastest}");
}

/// The same particle with MUSL, the default. MUSL's strain field is the
/// particle momentum re-mapped, which for a particle alone on its nodes is
/// uniform: it compressed where the wall removed the velocity into it but
/// could never expand again, and the locked-in −91 kPa pushed it off the
/// floor: it landed at 2.23 m/s, left at 3.08 m/s and flew out of the
/// mesh's top at 0.45 s (the same with PIC). A particle alone on its nodes
/// now takes its strain from `v*`, as under USL (`g2p::is_alone`).
#[test]
fn a_body_of_one_particle_rests_on_a_floor_with_musl() {
    let (x, v, fastest) = one_particle("scheme: Musl");
    println!(
        "one particle, MUSL: at ({:.4}, {:.4}) m, {v:.2e} m/s; fastest {fastest:.3} m/s",
        x.x, x.y
    );
    assert!(x.y > -0.05 && x.y < 0.3, "{x:?}");
    assert!(v < 0.1, "{v}");
    assert!(fastest < 1.05 * (2.0 * G * 0.3).sqrt(), "{fastest}");
}

/// One elastic particle (a square of 0.2 mm) released at rest 0.1 mm above
/// the floor, in the cell above it: the node of that cell off the floor
/// gets 0.2 % of its mass (`N = 0.002`). Alone on its nodes, its strain
/// from `v*` fed its stress back through that node with a stiffness that
/// grows as `1/N` (`mpm_core::g2p::LONE_MIN_SHARE`): with every node's
/// `v*` in its strain it was thrown off at 2.53 m/s and ended 0.41 m from
/// where it started. Now it stays where it was put (measured: at rest to
/// 1e-20 m/s), and no faster than 1 m/s at any time.
#[test]
fn one_particle_near_the_edge_of_its_cell_rests_on_the_floor() {
    let (x, v, fastest) = one_particle_in(
        "LinearElastic(young: 1.0e6, poisson: 0.3)",
        "scheme: Musl",
        "Rectangle(x: (0.3159, 0.3161), y: (0.0, 0.0002))",
        0.0002,
    );
    println!(
        "one particle at N = 0.002: at ({:.4}, {:.4}) m, {v:.2e} m/s; fastest {fastest:.3} m/s",
        x.x, x.y
    );
    assert!(x.y > -0.05 && x.y < 0.05, "{x:?}");
    assert!(v < 0.1, "{v}");
    assert!(fastest < 1.0, "{fastest}");
}

/// Every particle discharged: a block falls through an outlet that spans
/// the whole floor; after the last has gone the run goes on with no
/// particles, to its end, with a fixed and with an adaptive step (which
/// then takes its largest), the mass balance exact.
#[test]
fn a_run_goes_on_after_every_particle_is_discharged() {
    let base = r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (-0.5, 1.0), cells: (10, 15)),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.3, 0.7), y: (0.5, 0.7)), fill: PerElement(2))],
    outlet: (min: (0.0, -0.5), max: (1.0, 0.0)),
    time: (t_end: 1.0, dt: DT),
)"#;
    for dt in [
        "Courant(0.5)",
        "Adaptive(courant: 0.5, min: 1e-6, max: 2e-3)",
    ] {
        let mut b = load(&base.replace("DT", dt)).unwrap_or_else(|e| panic!("{e}"));
        let m0 = b.solver.observe().mass;
        let mut empty_steps = 0;
        while b.solver.time() < b.t_end * (1.0 - 1e-12) {
            let r = b.solver.step().unwrap_or_else(|e| panic!("{dt}: {e}"));
            assert!(r.dt.is_finite() && r.dt > 0.0, "{dt}: Δt = {}", r.dt);
            if b.solver.particle_count() == 0 {
                empty_steps += 1;
            }
        }
        println!("{dt}: {empty_steps} steps with no particle");
        assert!(empty_steps > 10, "{dt}: not emptied");
        assert!((b.solver.mass_discharged() - m0).abs() <= 1e-12 * m0);
        let o = b.solver.observe();
        assert!(o.mass == 0.0 && o.kinetic_energy == 0.0, "{o:?}");
    }
}
