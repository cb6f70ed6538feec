//! The downstream registration works end to end: the shipped scenario runs
//! with `VonMises` through the stock pipeline, and the stock registry
//! refuses it by name.

use std::path::Path;

use custom_material::{registry, run_scenario, SCENARIO};
use mpm_io::output::RunLayout;

#[test]
fn the_von_mises_block_runs_and_yields() {
    let dir = tempfile::tempdir().unwrap();
    let summary = run_scenario(SCENARIO, Path::new("scenario.ron"), &registry(), dir.path())
        .unwrap_or_else(|e| panic!("{e}"));
    println!(
        "{} particles, {} steps, updates {:?}",
        summary.particles, summary.steps, summary.updates
    );
    assert!(summary.completed);
    // The last step ends at or just past t_end = 0.2 s.
    assert!(summary.t_end >= 0.2 - 1e-9 && summary.t_end < 0.2 + summary.dt);
    // 8 × 4 quads, two triangles each, four particles per triangle.
    assert_eq!(summary.particles, 256);
    assert!(summary.updates.plastic > 0, "{:?}", summary.updates);
    assert_eq!(summary.updates.apex, 0);
    let files = RunLayout::new(dir.path());
    for f in [
        files.summary_json(),
        files.scenario_ron(),
        files.particles_pvd(),
    ] {
        assert!(f.exists(), "{}", f.display());
    }
}

#[test]
fn the_stock_registry_does_not_know_von_mises() {
    let e = match mpm_io::load_str(
        SCENARIO,
        Path::new("scenario.ron"),
        &mpm_io::MaterialRegistry::with_builtin(),
    ) {
        Ok(_) => panic!("the stock registry built a VonMises scenario"),
        Err(e) => e,
    };
    println!("{e}");
    assert!(e.message.contains("unknown law `VonMises`"), "{e}");
    let line = SCENARIO
        .lines()
        .position(|l| l.contains("VonMises("))
        .unwrap()
        + 1;
    assert_eq!(e.location.map(|l| l.line), Some(line));
}

#[test]
fn a_bad_yield_stress_is_refused_with_its_sentence() {
    let text = SCENARIO.replace("yield_stress: 2.0e3", "yield_stress: -1.0");
    let e = match mpm_io::load_str(&text, Path::new("scenario.ron"), &registry()) {
        Ok(_) => panic!("accepted a negative yield stress"),
        Err(e) => e,
    };
    assert!(
        e.message
            .contains("`VonMises`: yield stress must be positive"),
        "{e}"
    );
}
