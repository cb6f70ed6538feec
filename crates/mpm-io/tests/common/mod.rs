//! What the refusal tests share: small scenarios and the helpers that
//! load them and check where a refusal is placed.

#![allow(dead_code)] // each test file uses some of these

use std::path::{Path, PathBuf};

use mpm_io::{ErrorKind, Location, MaterialRegistry, ScenarioError};

/// The workspace's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every shipped scenario: the verification problems, the paper's silos,
/// the small runs of `tests/fingerprints/` and the studies' own scenarios
/// in `docs/figures/accuracy/`, each folder sorted by name.
pub fn shipped_scenarios() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in [
        "scenarios/verification",
        "scenarios",
        "crates/mpm-io/tests/fingerprints",
        "docs/figures/accuracy",
    ] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .collect();
        files.sort();
        out.extend(files);
    }
    out
}

/// A block of elastic sand on a fixed floor.
pub const GOOD: &str = r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (0.0, 1.0), cells: (4, 4)),
    materials: [
        (name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3)),
    ],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 0.5)), fill: PerElement(2))],
    boundaries: [(at: Y(0.0), condition: Fixed)],
    time: (t_end: 0.1, dt: Courant(0.5)),
)"#;

/// A small silo: a half model 0.4 m wide and 0.6 m high.
pub const SILO: &str = r#"Scenario(
    kinematics: PlaneStrain,
    materials: [
        (name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3)),
    ],
    silo: (
        model: Half, half_width: 0.4, height: 0.6, outlet: 0.1, catch_depth: 0.3, size: 0.1,
        wall: PenaltyCoulomb(friction_angle: 20.0),
        fill: (material: "sand", height: 0.5, fill: PerElement(1)),
    ),
    time: (t_end: 0.1, dt: Courant(0.5)),
)"#;

/// A box with smooth walls fed by a source.
pub const FED: &str = r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 0.4), y: (0.0, 1.2), cells: (4, 12)),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    walls: [(name: "left", path: [(0.0, 1.2), (0.0, 0.0)], law: Smooth)],
    sources: [
        Inflow(name: "feed", material: "sand", region: ((0.02, 1.0), (0.38, 1.03)),
               particles: Grid(9, 3), amount: Density(1500.0), first: 0.0, last: 0.0),
    ],
    time: (t_end: 0.01, dt: Fixed(1e-4)),
)"#;

/// The solver settings the texts here ran with before the shipped silos'
/// became the defaults (issue 10): USL, FLIP, each element's volumetric
/// strain, no density floor. Tests that step a text give it these.
pub const USL_ELEMENT: &str = "scheme: Usl, volumetric: Element, density_floor: 0.0";

/// `text` with `solver: (options)` before its `time:`.
pub fn with_solver(text: &str, options: &str) -> String {
    text.replacen(
        "    time:",
        &format!("    solver: ({options}),\n    time:"),
        1,
    )
}

/// [`SILO`] with `entry` (`inserts: […]`, `mean_over: (…)`) before its
/// `fill:`.
pub fn silo_with(entry: &str) -> String {
    SILO.replacen(
        "        fill:",
        &format!("        {entry},\n        fill:"),
        1,
    )
}

/// Parse and build `text` as `test.ron` with the shipped laws.
pub fn load(text: &str) -> Result<mpm_io::Built, ScenarioError> {
    mpm_io::load_str(
        text,
        Path::new("test.ron"),
        &MaterialRegistry::with_builtin(),
    )
}

pub fn error(text: &str) -> ScenarioError {
    match load(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => {
            println!("{e}");
            e
        }
    }
}

/// The line and column of the first `needle` in `text`.
pub fn position_of(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).expect("the needle is in the text");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    (line, col)
}

/// Assert that `text` is refused at `line:col` (in the message as
/// `test.ron:line:col: `) with a message that starts with `message`.
pub fn assert_refused_at(text: &str, (line, col): (usize, usize), message: &str) {
    let e = error(text);
    assert_eq!(e.location, Some(Location { line, col }), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("test.ron:{line}:{col}: {message}")),
        "{e}"
    );
}

/// Assert that `text` is refused at `line:col` with an error of kind
/// `kind` (where the test is about the place and the kind, not the words).
pub fn assert_kind_at(text: &str, (line, col): (usize, usize), kind: ErrorKind) {
    let e = error(text);
    assert_eq!(
        (e.location, e.kind),
        (Some(Location { line, col }), kind),
        "{e}"
    );
}
