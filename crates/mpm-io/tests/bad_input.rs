//! Bad input gets a clear error before the run starts: file, line and
//! column for what does not parse, a sentence that says what to change for
//! what is unphysical, and never a panic.

use crate::common;

use std::path::Path;

use common::{
    assert_kind_at, assert_refused_at, error, load, silo_with, with_solver, FED, GOOD, SILO,
    USL_ELEMENT,
};
use mpm_io::output::RunLayout;
use mpm_io::{ErrorKind, Location, Part};

#[test]
fn the_good_scenario_builds() {
    let b = load(GOOD).unwrap();
    assert_eq!(b.info.particles, 16 * 4);
}

#[test]
fn malformed_ron_names_file_line_and_column() {
    let e = error(&GOOD.replace("cells: (4, 4))", "cells: (4, 4)"));
    assert_eq!(e.file, Path::new("test.ron"));
    assert!(e.location.is_some());
    assert!(e.to_string().starts_with("test.ron:"));
}

#[test]
fn unknown_field_is_refused_with_its_position() {
    let e = error(&GOOD.replace(
        "kinematics: PlaneStrain,",
        "kinematics: PlaneStrain,\n    gravty: (0.0, -9.81),",
    ));
    assert_eq!(e.location.map(|l| l.line), Some(3));
    assert_eq!(e.kind, ErrorKind::Syntax, "{e}");
}

#[test]
fn a_typo_inside_a_law_points_into_the_law() {
    let e = error(&GOOD.replace("poisson: 0.3", "poison: 0.3"));
    // `poison` is on line 5; the column is that of the key inside the law.
    let l = e.location.unwrap();
    assert_eq!(l.line, 5);
    let line5 = GOOD.lines().nth(4).unwrap();
    let col = line5.find("poisson").unwrap() + 1;
    assert_eq!(l, Location { line: 5, col });
    assert_eq!(e.kind, ErrorKind::LawParameters, "{e}");
}

#[test]
fn unknown_law_lists_the_known_ones() {
    let e = error(&GOOD.replace("LinearElastic(", "Elastic("));
    assert!(
        e.message.contains("unknown law `Elastic`") && e.message.contains("LinearElastic"),
        "{e}"
    );
    assert_eq!(e.location.map(|l| l.line), Some(5));
}

#[test]
fn incompressible_poisson_ratio_is_refused() {
    let e = error(&GOOD.replace("poisson: 0.3", "poisson: 0.5"));
    assert_eq!(e.kind, ErrorKind::LawParameters, "{e}");
    assert_eq!(e.location.map(|l| l.line), Some(5));
}

#[test]
fn non_positive_density_is_refused() {
    for d in ["0.0", "-1500.0"] {
        let e = error(&GOOD.replace("density: 1500.0", &format!("density: {d}")));
        assert_eq!(e.kind, ErrorKind::Invalid(Part::Materials), "{e}");
    }
}

#[test]
fn non_positive_spacing_is_refused() {
    let e = error(&GOOD.replace("PerElement(2)", "Spacing(-0.01)"));
    assert_eq!(e.kind, ErrorKind::Invalid(Part::Bodies), "{e}");
    let e = error(&GOOD.replace("PerElement(2)", "PerElement(0)"));
    assert_eq!(e.kind, ErrorKind::Invalid(Part::Bodies), "{e}");
}

#[test]
fn a_time_step_above_the_stable_limit_needs_an_override() {
    // h_min = 0.25/√2 m, c = 30 m/s: the limit is about 5.9e-3 s.
    let text = GOOD.replace("dt: Courant(0.5)", "dt: Fixed(0.01)");
    let e = error(&text);
    assert!(
        e.message.contains("stable limit") && e.message.contains("allow_unstable_dt"),
        "{e}"
    );
    let ok = text.replace(
        "dt: Fixed(0.01))",
        "dt: Fixed(0.01), allow_unstable_dt: true)",
    );
    assert!(load(&ok).is_ok());
    assert!(load(&GOOD.replace("dt: Courant(0.5)", "dt: Fixed(0.001)")).is_ok());
    let e = error(&GOOD.replace("Courant(0.5)", "Courant(1.5)"));
    assert_eq!(e.kind, ErrorKind::Invalid(Part::Time), "{e}");
}

#[test]
fn a_body_outside_the_mesh_is_refused() {
    let e = error(
        &GOOD
            .replace("fill: PerElement(2)", "fill: Spacing(0.1)")
            .replace(
                "x: (0.0, 1.0), y: (0.0, 0.5)",
                "x: (0.5, 1.5), y: (0.0, 0.5)",
            ),
    );
    assert_eq!(e.kind, ErrorKind::Invalid(Part::Bodies), "{e}");
}

#[test]
fn a_boundary_that_matches_no_node_is_refused() {
    let e = error(&GOOD.replace("at: Y(0.0)", "at: Y(-1.0)"));
    assert_eq!(e.kind, ErrorKind::Invalid(Part::Boundaries), "{e}");
}

/// Particles that leave the mesh stop the run with the step and the
/// particle, or are removed where the scenario says so.
#[test]
fn particles_leaving_the_mesh_error_or_are_removed() {
    let falling = GOOD
        .replace("    boundaries: [(at: Y(0.0), condition: Fixed)],\n", "")
        .replace("t_end: 0.1", "t_end: 1.0");
    let mut b = load(&with_solver(&falling, USL_ELEMENT)).unwrap();
    let err = (0..b.info.steps)
        .find_map(|_| b.solver.step().err())
        .expect("it falls out");
    let msg = err.to_string();
    println!("{msg}");
    assert!(
        msg.contains("left the mesh") && msg.contains("particle") && msg.contains("step"),
        "{msg}"
    );

    let removing = with_solver(&falling, &format!("{USL_ELEMENT}, lost_particles: Remove"));
    let mut b = load(&removing).unwrap();
    let m0 = b.solver.observe().mass;
    for _ in 0..b.info.steps {
        b.solver.step().unwrap();
    }
    assert_eq!(b.solver.particle_count(), 0);
    assert!((b.solver.mass_removed() - m0).abs() < 1e-9 * m0);
}

/// An unstable run (time step far above the limit, forced) stops with the
/// step, the particle and the reason, and its files are kept.
#[test]
fn an_unstable_run_stops_with_the_reason_and_keeps_its_output() {
    let text = GOOD
        .replace(
            "dt: Courant(0.5))",
            "dt: Fixed(0.05), allow_unstable_dt: true)",
        )
        .replace("t_end: 0.1", "t_end: 20.0");
    let text = with_solver(&text, USL_ELEMENT);
    let mut b = load(&text).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (summary, failure) = mpm_io::run(&mut b, &text, dir.path(), &mut |_| {}).unwrap();
    let e = failure.expect("the run goes unstable");
    let msg = e.to_string();
    println!("{msg}");
    assert!(
        msg.contains("unstable") && msg.contains("particle"),
        "{msg}"
    );
    assert!(!summary.completed);
    let files = RunLayout::new(dir.path());
    for f in [
        files.summary_json(),
        files.series_csv(),
        files.mesh_vtu(),
        files.particles_pvd(),
        files.scenario_ron(),
    ] {
        assert!(f.exists(), "{} missing", f.display());
    }
}

/// Solver fractions outside [0, 1) are refused with the key and the value.
#[test]
fn density_floor_outside_zero_one_is_refused() {
    for bad in ["1.5", "-0.1"] {
        let text = GOOD.replace(
            "time:",
            &format!("solver: (density_floor: {bad}),\n    time:"),
        );
        let e = error(&text).to_string();
        assert!(e.contains("solver.density_floor") && e.contains(bad), "{e}");
    }
    let ok = GOOD.replace(
        "time:",
        "solver: (density_floor: 0.5, volumetric: NodalAverage),\n    time:",
    );
    assert!(load(&ok).is_ok());
}

// Where refusals made while building are reported: each names the line and
// column of the key (or entry) that is wrong, or of its nearest written
// ancestor when the key is defaulted or generated by a silo.

/// `test.ron:8:19: boundaries[0]: Y(-1.0) matches no mesh node; check it
/// against the mesh`, at the boundary's `at:`.
#[test]
fn a_boundary_that_matches_no_node_is_reported_at_its_region() {
    assert_kind_at(
        &GOOD.replace("at: Y(0.0)", "at: Y(-1.0)"),
        (8, 19),
        ErrorKind::Invalid(Part::Boundaries),
    );
}

/// `test.ron:10:14: solver.density_floor must lie in [0, 1): a fraction of
/// the initial density (got 1.5)`, at the key, not in the comment above
/// that names it.
#[test]
fn a_bad_density_floor_is_reported_at_its_key() {
    let text = GOOD.replace(
        "    time:",
        "    // solver: (density_floor: 0.5) is the usual\n    \
         solver: (density_floor: 1.5),\n    time:",
    );
    assert_kind_at(&text, (10, 14), ErrorKind::Invalid(Part::Solver));
}

/// `test.ron:9:35: solver.damping: Local(α) needs 0 ≤ α < 1 (got 1.5)`, at
/// `damping:`, not at `damping_until:` whose name it begins.
#[test]
fn a_bad_damping_is_reported_at_damping_not_at_damping_until() {
    let text = GOOD.replace(
        "    time:",
        "    solver: (damping_until: 0.05, damping: Local(1.5)),\n    time:",
    );
    assert_kind_at(&text, (9, 35), ErrorKind::Invalid(Part::Solver));
}

/// `test.ron:9:24: time.dt = 1.0000e-2 s is above the stable limit h_min/c
/// = 5.9010e-3 s (…); use a smaller dt or Courant(0.5), …`, at `dt:`.
#[test]
fn a_fixed_step_above_the_stable_limit_is_reported_at_dt() {
    assert_kind_at(
        &GOOD.replace("dt: Courant(0.5)", "dt: Fixed(0.01)"),
        (9, 24),
        ErrorKind::Invalid(Part::Time),
    );
}

/// `test.ron:9:12: time.t_end must be positive (got -1 s)`, at `t_end:`.
#[test]
fn a_negative_end_time_is_reported_at_t_end() {
    assert_kind_at(
        &GOOD.replace("t_end: 0.1", "t_end: -1.0"),
        (9, 12),
        ErrorKind::Invalid(Part::Time),
    );
}

/// `test.ron:7:14: bodies[0]: its shape reaches 0.5 m outside the mesh
/// (at (1.5, 0)): …`, at the body's entry.
#[test]
fn a_body_outside_the_mesh_is_reported_at_the_body() {
    let text = GOOD
        .replace("fill: PerElement(2)", "fill: Spacing(0.1)")
        .replace(
            "x: (0.0, 1.0), y: (0.0, 0.5)",
            "x: (0.5, 1.5), y: (0.0, 0.5)",
        );
    assert_kind_at(&text, (7, 14), ErrorKind::Invalid(Part::Bodies));
}

/// `test.ron:7:15: bodies[0]: no material named `gravel` (known: sand)`, at the
/// body's `material:`.
#[test]
fn an_unknown_material_in_a_body_is_reported_at_its_material() {
    assert_kind_at(
        &GOOD.replace("(material: \"sand\"", "(material: \"gravel\""),
        (7, 15),
        ErrorKind::Invalid(Part::Bodies),
    );
}

/// `test.ron:5:24: material `sand`: density must be positive (got 0 kg/m³);
/// give the bulk density, e.g. 1500.0`, at the material's `density:` (not
/// at its law).
#[test]
fn a_non_positive_density_is_reported_at_density() {
    assert_kind_at(
        &GOOD.replace("density: 1500.0", "density: 0.0"),
        (5, 24),
        ErrorKind::Invalid(Part::Materials),
    );
}

/// `test.ron:3:5: mesh: …`: a mesh that cannot be read points at `mesh:`;
/// a structured mesh without cells at its `cells:`.
#[test]
fn a_mesh_error_is_reported_at_the_mesh() {
    assert_kind_at(
        &GOOD.replace(
            "Structured(x: (0.0, 1.0), y: (0.0, 1.0), cells: (4, 4))",
            "Gmsh(\"missing.msh\")",
        ),
        (3, 5),
        ErrorKind::Invalid(Part::Mesh),
    );
    assert_kind_at(
        &GOOD.replace("cells: (4, 4)", "cells: (0, 4)"),
        (3, 52),
        ErrorKind::Invalid(Part::Mesh),
    );
}

/// `test.ron:1:1: the scenario has no particles: add a body (or a source
/// that releases them)`: with no `bodies:` written, the nearest written
/// ancestor is the scenario itself.
#[test]
fn a_missing_key_is_reported_at_its_nearest_written_ancestor() {
    let text = GOOD.replace(
        "    bodies: [(material: \"sand\", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 0.5)), fill: PerElement(2))],\n",
        "",
    );
    assert_refused_at(&text, (1, 1), "the scenario has no particles");
}

/// `test.ron:7:102: bodies[0]: Janssen needs wall_friction_angle (°) and
/// hydraulic_radius (m) outside a silo`, at the body's `stress:`.
#[test]
fn an_incomplete_janssen_state_is_reported_at_the_stress() {
    let text = GOOD.replace(
        "fill: PerElement(2))",
        "fill: PerElement(2), stress: Janssen(k0: 0.5))",
    );
    assert_kind_at(&text, (7, 102), ErrorKind::Invalid(Part::Bodies));
}

#[test]
fn the_small_silo_builds() {
    load(SILO).unwrap_or_else(|e| panic!("{e}"));
}

/// `test.ron:7:52: silo.outlet (0.5 m) must be smaller than half_width
/// (0.4 m)`, at the silo's `outlet:`.
#[test]
fn a_silo_outlet_wider_than_the_bin_is_reported_at_the_outlet() {
    assert_kind_at(
        &SILO.replace("outlet: 0.1", "outlet: 0.5"),
        (7, 52),
        ErrorKind::Invalid(Part::Silo),
    );
}

/// `test.ron:9:34: silo.fill.height (0.7 m) is above the walls' top (0.6
/// m)`, at the fill's `height:`, not the silo's.
#[test]
fn a_silo_overfilled_is_reported_at_the_fill_height() {
    assert_kind_at(
        &SILO.replace("height: 0.5", "height: 0.7"),
        (9, 34),
        ErrorKind::Invalid(Part::Silo),
    );
}

/// `test.ron:9:48: silo.partitions[1]: a partition needs at least two points`:
/// a silo's partition is reported at that partition in `silo.partitions`
/// (the second entry of the list), not at the mesh it would constrain.
#[test]
fn a_silo_partition_that_is_refused_is_reported_at_the_partition() {
    let text = silo_with("partitions: [[(0.2, 0.1), (0.2, 0.3)], [(0.3, 0.1)]]");
    assert_kind_at(&text, (9, 48), ErrorKind::Invalid(Part::Silo));
}

#[test]
fn the_fed_box_builds() {
    load(FED).unwrap_or_else(|e| panic!("{e}"));
}

/// `test.ron:7:48: sources[0]: source `feed`: its block (-0.0200, 1.0000)–…
/// overlaps wall `left` …`, at the source's `region:`.
#[test]
fn a_source_overlapping_a_wall_is_reported_at_its_region() {
    let text = FED.replace("((0.02, 1.0)", "((-0.02, 1.0)");
    assert_refused_at(&text, (7, 48), "sources[0]: source `feed`: its block");
    assert!(error(&text).message.contains("overlaps wall `left`"));
}

/// `test.ron:7:30: sources[0]: source `feed`: no material named `gravel`
/// (known: sand)`, at the source's `material:`.
#[test]
fn an_unknown_material_in_a_source_is_reported_at_its_material() {
    let text = FED.replace("material: \"sand\", region", "material: \"gravel\", region");
    assert_kind_at(&text, (7, 30), ErrorKind::Invalid(Part::Sources));
}

/// `test.ron:9:28: walls[0] `side`: no boundary edge of the mesh lies on
/// the wall polyline …`: a wall inside the mesh, on no
/// boundary edge, is reported at its `path:`.
#[test]
fn a_wall_off_the_mesh_boundary_is_reported_at_its_path() {
    let text = GOOD.replace(
        "    time:",
        "    walls: [(name: \"side\", path: [(0.5, 1.0), (0.5, 0.0)], law: Smooth)],\n    time:",
    );
    assert_kind_at(&text, (9, 28), ErrorKind::Invalid(Part::Walls));
}

/// Issue 34 item 2: two walls of one name would write their rows under
/// that name in `wall_tractions.csv` and `geometry.json`; refused at the
/// second's name, as is a wall named as one the silo makes or its gate.
#[test]
fn a_wall_name_used_twice_is_refused_at_the_second() {
    let two = FED.replace(
        r#"walls: [(name: "left", path: [(0.0, 1.2), (0.0, 0.0)], law: Smooth)],"#,
        r#"walls: [(name: "left", path: [(0.0, 1.2), (0.0, 0.0)], law: Smooth),
            (name: "left", path: [(0.4, 0.0), (0.4, 1.2)], law: Smooth)],"#,
    );
    assert_ne!(two, FED);
    let at = common::position_of(&two, r#"name: "left", path: [(0.4"#);
    assert_refused_at(
        &two,
        at,
        "walls[1] `left`: walls[0] `left` has that name already; give each wall a name of its own",
    );
    let silo = SILO.replace(
        "    time:",
        "    walls: [(name: \"bin\", path: [(0.4, 0.2), (0.4, 0.6)], law: Smooth)],\n    time:",
    );
    let at = common::position_of(&silo, "name: \"bin\"");
    assert_refused_at(
        &silo,
        at,
        "walls[0] `bin`: the silo's wall `bin` has that name already",
    );
    let gated = silo_with("gate_open_at: 0.01").replace(
        "    time:",
        "    walls: [(name: \"gate\", path: [(0.4, 0.2), (0.4, 0.6)], law: Smooth)],\n    time:",
    );
    let at = common::position_of(&gated, "name: \"gate\"");
    assert_refused_at(
        &gated,
        at,
        "walls[0] `gate`: the silo's outlet gate has that name already",
    );
}

/// Issue 34 item 18: a file saved with a byte-order mark failed at 1:1
/// "Expected opening `(`"; invalid UTF-8 gave no position. The mark is
/// skipped; a byte that is not UTF-8 is refused at its line and column,
/// with its offset; a text handed over with the mark is refused naming it.
#[test]
fn a_byte_order_mark_is_skipped_and_bad_utf8_is_placed() {
    let dir = tempfile::tempdir().unwrap();
    let registry = mpm_io::MaterialRegistry::with_builtin();
    let bom = dir.path().join("bom.ron");
    std::fs::write(&bom, [b"\xEF\xBB\xBF".as_slice(), GOOD.as_bytes()].concat()).unwrap();
    let (_, text) = mpm_io::load(&bom, &registry).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(text, GOOD);
    let latin1 = dir.path().join("latin1.ron");
    let mut bytes = GOOD.replacen("\"sand\"", "\"sand#\"", 1).into_bytes();
    let at = bytes.iter().position(|&b| b == b'#').unwrap();
    bytes[at] = 0xE9; // é in Latin-1
    std::fs::write(&latin1, &bytes).unwrap();
    let e = mpm_io::load(&latin1, &registry).err().expect("refused");
    let (line, col) = common::position_of(GOOD, "\", density");
    assert_eq!(e.location, Some(Location { line, col }), "{e}");
    assert!(
        e.message.starts_with(&format!(
            "the file is not UTF-8 text: byte {at} (0xE9) is not UTF-8"
        )),
        "{e}"
    );
    let e = error(&format!("\u{feff}{GOOD}"));
    assert_eq!(e.location, Some(Location { line: 1, col: 1 }));
    assert!(
        e.message
            .starts_with("the text begins with a byte-order mark"),
        "{e}"
    );
}
