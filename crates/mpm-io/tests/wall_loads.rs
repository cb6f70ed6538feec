//! Loads on inserts (issue 36, item 4; docs/design-loads.md §Loads on
//! inserts and partitions): in a bin with an insert at rest, the floor,
//! walls and insert carry the fill's weight, and the insert's share is
//! what `series.csv` and the summary report for it.

use crate::common;

use common::load;
use mpm_io::output::{read_csv, RunLayout};

const G: f64 = 9.81;

/// A whole plane bin 1 m wide, filled 0.8 m deep with an elastic fill from
/// zero stress, a hexagonal insert 0.3 m wide on its axis, the outlet closed by
/// its gate throughout; gravity ramped in over 1 s, local damping to
/// 1.5 s, then 0.3 s undamped; a row of the series every step.
const BIN: &str = r#"Scenario(
    kinematics: PlaneStrain,
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    silo: (
        model: Whole, half_width: 0.5, height: 1.0, outlet: 0.1, catch_depth: 0.2, size: 0.05,
        inserts: [[(-0.075, 0.25), (0.075, 0.25), (0.15, 0.4), (0.075, 0.55), (-0.075, 0.55), (-0.15, 0.4)]],
        wall: MomentumCoulomb(friction_angle: 20.0),
        gate_open_at: 100.0,
        fill: (material: "sand", height: 0.8, fill: PerElement(2)),
    ),
    solver: (scheme: Musl, flip: 0.0, damping: Local(0.15), damping_until: 1.5,
             gravity_ramp: 1.0, volumetric: Element, density_floor: 0.0),
    time: (t_end: 1.8, dt: Courant(0.5)),
    output: (every: 0.9, series_every: 0.0, particles: false),
)"#;

/// At rest with the damping stopped, the walls' vertical reactions (floor,
/// side walls, gate, insert) add up to the weight within 0.5 % (the
/// issue's tolerance; measured below), the insert's share is a fair part
/// of it, and the last row of `series.csv` gives the insert's load as the
/// insert wall's resultant (the row's mean is over its one step): the
/// same to rounding, opposite in sign (the material's force on the
/// insert, down). The gate never opens: the summary's filled load is the
/// last row's, and there is none in discharge.
#[test]
fn floor_walls_and_insert_carry_the_weight_and_the_insert_reports_its_share() {
    let mut built = load(BIN).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(built.load_walls.len(), 1);
    let out = tempfile::tempdir().unwrap();
    let (summary, failure) = mpm_io::run(&mut built, BIN, out.path(), &mut |_| {}).unwrap();
    assert!(failure.is_none(), "{failure:?}");
    let weight = built.solver.observe().mass * G;
    let walls = built.solver.walls();
    let total: f64 = walls.iter().map(|w| w.resultant().y).sum();
    let insert = walls
        .iter()
        .find(|w| w.name() == "insert0")
        .expect("the insert's wall");
    let share = insert.resultant().y;
    println!(
        "at rest: Σ R_y / W = {:.5}, insert {:.4} of W ({share:.2} N/m of {weight:.2})",
        total / weight,
        share / weight
    );
    assert!((total / weight - 1.0).abs() < 0.005, "{}", total / weight);
    assert!(share / weight > 0.02, "{}", share / weight);

    let (columns, rows) = read_csv(&RunLayout::new(out.path()).series_csv()).unwrap();
    let at = |name: &str| columns.iter().position(|c| c == name).unwrap();
    let last = rows.last().unwrap();
    let (fx, fy) = (last[at("insert0_fx")], last[at("insert0_fy")]);
    assert!((fy + share).abs() <= 1e-12 * share.abs(), "{fy} {share}");
    assert!(
        (fx + insert.resultant().x).abs() <= 1e-9 * share.abs(),
        "{fx}"
    );
    // A symmetric insert in a symmetric bin: no net horizontal load.
    assert!(fx.abs() < 0.01 * share.abs(), "{fx}");

    let loads = &summary.wall_loads;
    assert_eq!(loads.len(), 1);
    assert_eq!(
        (loads[0].wall.as_str(), loads[0].unit.as_str()),
        ("insert0", "N/m")
    );
    let filling = loads[0].vertical.filling.unwrap();
    assert_eq!((filling.t, filling.force), (last[at("t")], fy));
    assert_eq!(loads[0].vertical.discharge, None);
}

/// An axisymmetric insert has a vertical load column only (the ring's
/// horizontal resultant is zero by symmetry); a silo without inserts or
/// partitions adds no column.
#[test]
fn axisymmetric_inserts_have_a_vertical_column_and_plain_silos_none() {
    let text = std::fs::read_to_string(
        common::root().join("crates/mpm-io/tests/fingerprints/tiny-axisym-silo.ron"),
    )
    .unwrap();
    let mut built = load(&text).unwrap_or_else(|e| panic!("{e}"));
    built.planned_steps = Some(20);
    let out = tempfile::tempdir().unwrap();
    mpm_io::run(&mut built, &text, out.path(), &mut |_| {}).unwrap();
    let (columns, _) = read_csv(&RunLayout::new(out.path()).series_csv()).unwrap();
    let loads: Vec<&String> = columns.iter().filter(|c| c.starts_with("insert")).collect();
    assert_eq!(loads, ["insert0_fy"], "{columns:?}");

    let mut built = load(common::SILO).unwrap();
    assert!(built.load_walls.is_empty());
    built.planned_steps = Some(5);
    let out = tempfile::tempdir().unwrap();
    let (s, _) = mpm_io::run(&mut built, common::SILO, out.path(), &mut |_| {}).unwrap();
    assert!(s.wall_loads.is_empty());
}
