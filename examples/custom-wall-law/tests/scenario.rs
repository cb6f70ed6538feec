//! The downstream wall law works end to end: the shipped scenario — a
//! block on a 45° incline — runs with `AdhesiveCoulomb` through the stock
//! pipeline (`mpm_io::load_str`, `mpm_io::run`, its `series.csv`), the
//! adhesion holds the block exactly when the analysis says it should, and
//! the stock registries refuse the law by name.
//!
//! Block: 0.4 m × 0.2 m, ρ = 1000 kg/m³, so m = 80 kg per metre; θ = 45°,
//! μ_w = 0.3, gravity ramped up over 0.2 s (no dynamic overshoot). Its
//! edges lie on mesh lines, so the wall nodes that carry it are the 9 at
//! x = 0.20, 0.25, …, 0.60 with tributary length h = 0.05 m: A = 0.45 m²
//! per metre (the end nodes stand for half a cell beyond the block). On
//! the incline `m g sin θ` pulls it down, friction gives `μ m g cos θ` and
//! adhesion `c A`: it stays put iff `c A + μ m g cos θ ≥ m g sin θ`,
//!
//! ```text
//! c ≥ c* = m g (sin θ − μ cos θ) / A = 863.2 Pa.
//! ```

use std::path::Path;

use custom_wall_law::{registries, run_scenario, SCENARIO};

const G: f64 = 9.81;
const MU: f64 = 0.3;
const THETA: f64 = std::f64::consts::FRAC_PI_4;
const MASS: f64 = 1000.0 * 0.4 * 0.2;
/// The tributary area of the 9 wall nodes under the block (module docs).
const AREA: f64 = 9.0 * 0.05;

/// `g (sin θ − μ cos θ)`, the sliding acceleration without adhesion.
fn a0() -> f64 {
    G * (THETA.sin() - MU * THETA.cos())
}

/// The adhesion that just holds the block (module docs).
fn threshold() -> f64 {
    MASS * a0() / AREA
}

struct Run {
    /// Acceleration down the incline over the second half of the run
    /// (after the ramp), from the centre of mass's velocity.
    accel: f64,
    /// Displacement down the incline at the end (m).
    moved: f64,
    /// Velocity down the incline at the end (m/s).
    speed: f64,
}

/// Run the shipped scenario with adhesion `c` (Pa) and read its series.
fn run(c: f64) -> Run {
    let text = SCENARIO.replace("adhesion: 1500.0", &format!("adhesion: {c:?}"));
    let dir = tempfile::tempdir().unwrap();
    let s = run_scenario(&text, Path::new("scenario.ron"), &registries(), dir.path())
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(s.completed);
    let (header, rows) = mpm_io::output::read_csv(&dir.path().join("series.csv")).unwrap();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (t, x, v) = (col("t"), col("com_x"), col("vcom_x"));
    let (first, last) = (&rows[0], rows.last().unwrap());
    let mid = rows.iter().find(|r| r[t] >= 0.5 * last[t]).unwrap();
    // Down the incline is +x here (gravity is turned).
    let r = Run {
        accel: (last[v] - mid[v]) / (last[t] - mid[t]),
        moved: last[x] - first[x],
        speed: last[v],
    };
    println!(
        "c = {c:7.2} Pa = {:.2} c*: a = {:.4} m/s², moved {:.3e} m, v = {:.3e} m/s",
        c / threshold(),
        r.accel,
        r.moved,
        r.speed
    );
    r
}

#[test]
fn the_area_under_the_block_is_that_of_nine_wall_nodes() {
    let b = mpm_io::load_str(SCENARIO, Path::new("scenario.ron"), &registries())
        .unwrap_or_else(|e| panic!("{e}"));
    let under: f64 = b.solver.walls()[0]
        .nodes()
        .iter()
        .filter(|n| (0.2 - 1e-9..=0.6 + 1e-9).contains(&n.position.x))
        .map(|n| n.area)
        .sum();
    assert!((under - AREA).abs() < 1e-12, "{under}");
    assert!((threshold() - 863.24).abs() < 0.01, "{}", threshold());
}

#[test]
fn the_block_slides_below_the_adhesion_threshold_and_stays_put_above_it() {
    // c = 0: Coulomb friction alone, a = 4.856 m/s² within 2 %.
    let free = run(0.0);
    assert!((free.accel / a0() - 1.0).abs() < 0.02, "a = {}", free.accel);
    // 3 % below c*: it slides (here some 5 cm in the 0.3 s after the ramp).
    let below = run(0.97 * threshold());
    assert!(
        below.moved > 0.01 && below.speed > 0.1,
        "moved {}",
        below.moved
    );
    // 3 % above c*: it stays put, moving less than 1 mm (the elastic
    // settling; 0.25 % of the slide without adhesion) and at rest.
    let above = run(1.03 * threshold());
    assert!(above.moved.abs() < 1e-3, "moved {} m", above.moved);
    assert!(above.speed.abs() < 0.01, "v = {}", above.speed);
    assert!(above.moved.abs() < 0.0025 * free.moved);
}

#[test]
fn the_stock_registries_do_not_know_adhesive_coulomb() {
    let stock = mpm_io::Registries::with_builtin();
    let Err(e) = mpm_io::load_str(SCENARIO, Path::new("scenario.ron"), &stock) else {
        panic!("the stock registries built an AdhesiveCoulomb scenario");
    };
    println!("{e}");
    // At the law's name: line 24, column 15 of the shipped scenario.
    let at = mpm_io::error::location_of(SCENARIO, SCENARIO.find("AdhesiveCoulomb(").unwrap());
    assert_eq!(e.location, Some(at));
    assert_eq!((at.line, at.col), (24, 15));
    assert!(
        e.message.ends_with(
            "unknown wall law `AdhesiveCoulomb`; known wall laws: \
         MomentumCoulomb, PenaltyCoulomb, Rough, Smooth, Symmetry"
        ),
        "{e}"
    );
}

#[test]
fn a_negative_adhesion_is_refused_with_its_sentence() {
    let text = SCENARIO.replace("adhesion: 1500.0", "adhesion: -1.0");
    let Err(e) = mpm_io::load_str(&text, Path::new("scenario.ron"), &registries()) else {
        panic!("accepted a negative adhesion");
    };
    assert!(
        e.message
            .contains("`AdhesiveCoulomb`: adhesion must be non-negative"),
        "{e}"
    );
}
