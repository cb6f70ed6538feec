//! Bad input gets a clear error before the run starts: file, line and
//! column for what does not parse, a sentence that says what to change for
//! what is unphysical, and never a panic.

use std::path::Path;

use mpm_io::output::RunLayout;
use mpm_io::{Location, MaterialRegistry, ScenarioError};

const GOOD: &str = r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (0.0, 1.0), cells: (4, 4)),
    materials: [
        (name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3)),
    ],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 0.5)), fill: PerElement(2))],
    boundaries: [(at: Y(0.0), condition: Fixed)],
    time: (t_end: 0.1, dt: Courant(0.5)),
)"#;

fn load(text: &str) -> Result<mpm_io::Built, ScenarioError> {
    mpm_io::load_str(
        text,
        Path::new("test.ron"),
        &MaterialRegistry::with_builtin(),
    )
}

fn error(text: &str) -> ScenarioError {
    match load(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => {
            println!("{e}");
            e
        }
    }
}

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
    assert!(e.message.contains("gravty"), "{e}");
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
    assert!(e.message.contains("poison"), "{e}");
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
    assert!(e.message.contains("0.499"), "{e}");
    assert_eq!(e.location.map(|l| l.line), Some(5));
}

#[test]
fn non_positive_density_is_refused() {
    for d in ["0.0", "-1500.0"] {
        let e = error(&GOOD.replace("density: 1500.0", &format!("density: {d}")));
        assert!(e.message.contains("density must be positive"), "{e}");
    }
}

#[test]
fn non_positive_spacing_is_refused() {
    let e = error(&GOOD.replace("PerElement(2)", "Spacing(-0.01)"));
    assert!(e.message.contains("spacing must be positive"), "{e}");
    let e = error(&GOOD.replace("PerElement(2)", "PerElement(0)"));
    assert!(e.message.contains("PerElement(0)"), "{e}");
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
    assert!(e.message.contains("Courant"), "{e}");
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
    assert!(e.message.contains("outside the mesh"), "{e}");
}

#[test]
fn a_boundary_that_matches_no_node_is_refused() {
    let e = error(&GOOD.replace("at: Y(0.0)", "at: Y(-1.0)"));
    assert!(e.message.contains("matches no mesh node"), "{e}");
}

/// Particles that leave the mesh stop the run with the step and the
/// particle, or are removed where the scenario says so.
#[test]
fn particles_leaving_the_mesh_error_or_are_removed() {
    let falling = GOOD
        .replace("    boundaries: [(at: Y(0.0), condition: Fixed)],\n", "")
        .replace("t_end: 0.1", "t_end: 1.0");
    let mut b = load(&falling).unwrap();
    let err = (0..b.info.steps)
        .find_map(|_| b.solver.step().err())
        .expect("it falls out");
    let msg = err.to_string();
    println!("{msg}");
    assert!(
        msg.contains("left the mesh") && msg.contains("particle") && msg.contains("step"),
        "{msg}"
    );

    let removing = falling.replace("time:", "solver: (lost_particles: Remove),\n    time:");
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
