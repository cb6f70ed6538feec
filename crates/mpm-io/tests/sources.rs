//! Sources (docs/equations.md §Sources and sinks): a column filled by
//! periodic releases weighs on the floor what was released, the mass
//! bookkeeping balances at every step, and a release that overlaps a wall
//! or lies outside the mesh is refused before the run, naming the source.

use std::path::{Path, PathBuf};

use mpm_io::{Built, MaterialRegistry};

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/verification")
        .join(name)
}

fn load_text(text: &str) -> Result<Built, mpm_io::ScenarioError> {
    mpm_io::load_str(
        text,
        Path::new("test.ron"),
        &MaterialRegistry::with_builtin(),
    )
}

/// Count and mass balance: every particle supplied (at the start or by a
/// source) is in the domain, discharged or removed. Counts exactly, masses
/// to rounding (1e-12 relative).
fn check_balance(b: &Built) {
    let m = b.solver.mass_balance();
    let in_domain = b.solver.particle_count() as u64;
    assert_eq!(
        m.supplied_count,
        in_domain + m.discharged_count + m.removed_count,
        "{m:?}"
    );
    let mass = b.solver.observe().mass;
    let err = (m.supplied - (mass + m.discharged + m.removed)).abs();
    assert!(
        err <= 1e-12 * m.supplied.max(1.0),
        "{m:?}, in the domain {mass}"
    );
}

/// 20 releases of 27 particles (0.36 × 0.03 m at 1500 kg/m³: 16.2 kg/m
/// each) fall into a box with smooth walls; at rest the floor carries
/// their weight, `20 × 16.2 × 9.81 = 3178.4 N/m`, within 1 % (the floor's
/// reaction averaged over the last 0.25 s).
#[test]
fn a_column_filled_by_twenty_releases_weighs_on_the_floor_what_was_released() {
    let text = std::fs::read_to_string(scenario("fill-column.ron")).unwrap();
    let mut b = load_text(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(b.solver.particle_count(), 0);
    let steps = b.planned_steps.unwrap();
    let (mut reaction, mut samples) = (0.0, 0);
    for k in 0..steps {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        check_balance(&b);
        if k >= steps - 500 {
            let floor = b
                .solver
                .walls()
                .iter()
                .find(|w| w.name() == "floor")
                .unwrap();
            reaction += floor.resultant().y;
            samples += 1;
        }
    }
    let m = b.solver.mass_balance();
    assert_eq!(m.released_count, 20 * 27);
    assert!((m.released - 20.0 * 16.2).abs() < 1e-9, "{m:?}");
    let reaction = reaction / samples as f64;
    let weight = m.released * 9.81;
    let o = b.solver.observe();
    println!(
        "fill column: floor reaction {reaction:.2} N/m against the weight {weight:.2} ({:+.3} %), kinetic energy at the end {:.2e} J/m",
        100.0 * (reaction / weight - 1.0),
        o.kinetic_energy
    );
    assert!((reaction / weight - 1.0).abs() < 0.01);
    assert!(o.kinetic_energy < 1e-4 * weight, "not at rest: {o:?}");
    // Layers: four releases per layer, so five layers 0..=4.
    let layers = &b.solver.groups()[0].particles().layer;
    assert_eq!(layers.iter().max(), Some(&4));
    assert_eq!(layers.iter().filter(|&&l| l == 0).count(), 4 * 27);
}

/// Releases and discharge in one run: a half silo whose outlet is open
/// while a feed drops portions on the fill. The balance holds after every
/// step, and mass has both entered and left.
#[test]
fn mass_bookkeeping_balances_at_every_step_with_releases_and_discharge() {
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fingerprints/tiny-half-silo-gate.ron"),
    )
    .unwrap()
    // A fill 0.3 m high (not 0.5): the feed's portions must land below
    // its block, or the next release would find them there at rest.
    .replace("fill: (material: \"sand\", height: 0.5", "fill: (material: \"sand\", height: 0.3")
    .replace(
        "    solver:",
        r#"    sources: [Inflow(name: "feed", material: "sand", region: ((0.05, 0.54), (0.35, 0.58)),
                      particles: Spacing(0.02), amount: Density(1500.0),
                      first: 0.0, period: 0.05, last: 0.3)],
    solver:"#,
    );
    let mut b = load_text(&text).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..b.planned_steps.unwrap() {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        check_balance(&b);
    }
    let m = b.solver.mass_balance();
    println!("half silo with a feed: {m:?}");
    assert_eq!(m.released_count, 7 * 15 * 2);
    assert!(m.discharged > 0.0 && m.released > 0.0, "{m:?}");
}

fn fill_with(region: &str) -> String {
    std::fs::read_to_string(scenario("fill-column.ron"))
        .unwrap()
        .replace("region: ((0.02, 1.0), (0.38, 1.03))", region)
}

#[test]
fn a_release_overlapping_a_wall_is_refused_naming_the_source_and_the_wall() {
    let e = load_text(&fill_with("region: ((-0.02, 1.0), (0.38, 1.03))"))
        .err()
        .expect("a block across the left wall must be refused");
    let m = e.to_string();
    assert!(m.contains("sources[0]") && m.contains("`feed`"), "{m}");
    assert!(m.contains("overlaps wall `left`"), "{m}");
}

#[test]
fn a_release_outside_the_mesh_is_refused_naming_the_source() {
    let e = load_text(&fill_with("region: ((0.02, 1.25), (0.38, 1.3))"))
        .err()
        .expect("a block above the mesh must be refused");
    let m = e.to_string();
    assert!(m.contains("sources[0]") && m.contains("`feed`"), "{m}");
    assert!(m.contains("outside the mesh"), "{m}");
    let gravel = fill_with("region: ((0.02, 1.0), (0.38, 1.03))").replace(
        "material: \"sand\",\n            region",
        "material: \"gravel\",\n            region",
    );
    let e = load_text(&gravel)
        .err()
        .expect("an unknown material must be refused");
    assert!(e.to_string().contains("no material named `gravel`"), "{e}");
}

/// A release into a block that already holds material (the silo filled up
/// to the release height) stops the run at that release, naming the
/// source; the portion just before, still falling out of the block, does
/// not count (it falls faster than half a period's free fall). Here the block
/// sits 1 cm above the floor: the first portion lands inside it and comes
/// to rest, and the second release (t = 0.05 s) finds it there.
#[test]
fn a_release_into_a_full_block_stops_the_run_naming_the_source() {
    let mut b = load_text(&fill_with("region: ((0.02, 0.01), (0.38, 0.04))"))
        .unwrap_or_else(|e| panic!("{e}"));
    let e = loop {
        if let Err(e) = b.solver.step() {
            break e;
        }
        assert!(b.solver.time() < 0.2, "no release refused");
    };
    let m = e.to_string();
    println!("{m}");
    assert!(
        m.contains("`feed`") && m.contains("already holds material"),
        "{m}"
    );
    let t = b.solver.time();
    assert!(
        (0.05 - 1e-3..0.05 + 1e-3).contains(&t),
        "refused at t = {t}"
    );
    check_balance(&b);
}

/// A source whose first release is after the run's end would release
/// nothing: refused at its `first`. (A `last` after the end is a run cut
/// short, and runs.)
#[test]
fn a_first_release_after_t_end_is_refused_naming_the_source() {
    let text = fill_with("region: ((0.02, 1.0), (0.38, 1.03))")
        .replace("first: 0.0", "first: 3.5")
        .replace("last: 0.95", "last: 3.6");
    let m = load_text(&text).err().expect("refused").to_string();
    println!("{m}");
    assert!(m.contains("sources[0]") && m.contains("`feed`"), "{m}");
    assert!(m.contains("first = 3.5 s is after the run's end"), "{m}");
    let cut_short =
        fill_with("region: ((0.02, 1.0), (0.38, 1.03))").replace("last: 0.95", "last: 3.6");
    assert!(load_text(&cut_short).is_ok());
}
