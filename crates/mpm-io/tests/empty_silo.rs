//! A silo that starts empty (`silo.fill` left out) and is filled by its
//! sources (docs/scenarios.md §5): it starts with no particle, every
//! portion released stays in it while the gate is closed, the mass
//! balance is exact, and the design view, which needs a fill height, is
//! refused with its reason while the run goes on.

use std::path::{Path, PathBuf};

use mpm_io::MaterialRegistry;

/// The fingerprints' tiny half silo without its fill, its gate opening
/// only after the end, and portions released over the axis every 0.05 s.
fn empty_silo() -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fingerprints/tiny-half-silo-gate.ron");
    let text = std::fs::read_to_string(path).unwrap();
    let fill = "        fill: (material: \"sand\", height: 0.5, fill: PerElement(2), layers: 5,
               stress: Janssen(friction_angle: 29.38)),
";
    assert!(text.contains(fill));
    let sources = "    sources: [Inflow(name: \"portions\", material: \"sand\",
        region: ((0.0, 0.45), (0.15, 0.5)), particles: Grid(6, 2), amount: Mass(11.25),
        first: 0.0, period: 0.05, last: 0.2)],
    solver: (";
    text.replace(fill, "")
        .replace("gate_open_at: 0.02,", "gate_open_at: 1.0,")
        .replace("mean_over: (0.2, 0.35),", "")
        .replace("t_end: 0.35", "t_end: 0.3")
        .replacen("    solver: (", sources, 1)
}

#[test]
fn an_empty_silo_is_filled_by_its_sources_and_holds_what_they_release() {
    let text = empty_silo();
    let mut b = mpm_io::load_str(
        &text,
        Path::new("test.ron"),
        &MaterialRegistry::with_builtin(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        b.solver.particle_count(),
        0,
        "no fill, no particle at the start"
    );
    let refused = b.design.as_ref().and_then(|d| d.refused.clone());
    assert!(
        refused
            .as_deref()
            .is_some_and(|r| r.contains("needs silo.fill")),
        "{refused:?}"
    );
    while b.solver.time() < b.t_end - 1e-9 {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let balance = b.solver.mass_balance();
        let held = b.solver.observe().mass;
        assert!(
            (held - balance.released).abs() <= 1e-12 * balance.released.max(1.0),
            "t = {}: {held} kg/m held, {} released",
            b.solver.time(),
            balance.released
        );
        assert_eq!(balance.discharged, 0.0, "the gate is closed");
    }
    let balance = b.solver.mass_balance();
    // Five portions (0, 0.05, …, 0.2 s) of 11.25 kg per metre.
    assert_eq!(balance.released_count, 5 * 12, "{balance:?}");
    assert!((balance.released - 5.0 * 11.25).abs() < 1e-9, "{balance:?}");
    // None has passed the closed gate's line (y = 0) or risen above the
    // release region.
    for g in b.solver.groups() {
        for x in &g.particles().position {
            assert!(x.y > -1e-3 && x.y <= 0.5, "{x:?}");
        }
    }
}
