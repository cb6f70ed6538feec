//! Scenario errors carry a kind a caller can match on (issue 35 item 3):
//! one refusal of each kind, and a law's refusal kept as the error's
//! source.

use std::error::Error as _;
use std::path::Path;

use crate::common::{error, load};
use mpm_io::{ErrorKind, LawError, Part};

const BLOCK: &str = r#"Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (0.0, 0.5), cells: (10, 5)),
    materials: [(name: "block", density: 1000.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "block", shape: Rectangle(x: (0.3, 0.7), y: (0.0, 0.2)), fill: PerElement(2))],
    walls: [(name: "floor", path: [(0.0, 0.0), (1.0, 0.0)], law: Smooth)],
    solver: (density_floor: 0.5),
    time: (t_end: 0.1, dt: Courant(0.5)),
)"#;

fn kind_of(change: (&str, &str)) -> ErrorKind {
    let text = BLOCK.replacen(change.0, change.1, 1);
    assert_ne!(text, BLOCK, "{change:?} changes nothing");
    error(&text).kind
}

#[test]
fn each_refusal_is_of_its_kind() {
    assert!(load(BLOCK).is_ok());
    assert_eq!(kind_of(("kinematics:", "kinematic:")), ErrorKind::Syntax);
    assert_eq!(
        kind_of(("law: Smooth", "law: Slippery")),
        ErrorKind::UnknownLaw
    );
    assert_eq!(
        kind_of(("LinearElastic", "LinearElastik")),
        ErrorKind::UnknownLaw
    );
    assert_eq!(
        kind_of(("poisson: 0.3", "poisson: 0.6")),
        ErrorKind::LawParameters
    );
    assert_eq!(
        kind_of(("poisson: 0.3", "poisson: \"a\"")),
        ErrorKind::LawParameters
    );
    let invalid = |from: &str, to: &str| kind_of((from, to));
    assert_eq!(
        invalid("t_end: 0.1", "t_end: -0.1"),
        ErrorKind::Invalid(Part::Time)
    );
    assert_eq!(
        invalid("density_floor: 0.5", "density_floor: 1.5"),
        ErrorKind::Invalid(Part::Solver)
    );
    assert_eq!(
        invalid("density: 1000.0", "density: -1.0"),
        ErrorKind::Invalid(Part::Materials)
    );
    assert_eq!(
        invalid("material: \"block\"", "material: \"stone\""),
        ErrorKind::Invalid(Part::Bodies)
    );
    assert_eq!(
        invalid("(1.0, 0.0)], law: Smooth", "(1.0, 0.1)], law: Smooth"),
        ErrorKind::Invalid(Part::Walls)
    );
    assert_eq!(
        invalid("cells: (10, 5)", "cells: (0, 5)"),
        ErrorKind::Invalid(Part::Mesh)
    );
    let missing = mpm_io::load(
        Path::new("no/such/file.ron"),
        &mpm_io::MaterialRegistry::with_builtin(),
    );
    let e = missing.err().expect("no such file");
    assert_eq!(e.kind, ErrorKind::Read);
    assert!(e.source().is_some_and(|s| s.is::<std::io::Error>()));
}

#[test]
fn a_laws_refusal_is_the_errors_source() {
    let e = error(&BLOCK.replacen("poisson: 0.3", "poisson: 0.6", 1));
    let law = e
        .source()
        .and_then(|s| s.downcast_ref::<LawError>())
        .expect("the law's error as the source");
    assert!(
        matches!(law, LawError::Invalid(m) if m.contains("Poisson")),
        "{law:?}"
    );
    assert!(e.message.contains(&law.to_string()), "{}", e.message);
}

#[test]
fn a_mesh_over_the_limit_is_too_large() {
    let text = BLOCK.replacen("cells: (10, 5)", "cells: (4000, 2000)", 1);
    let scenario = mpm_io::parse(&text, Path::new("test.ron")).unwrap();
    let limits = mpm_io::cost::Limits::default();
    let e = mpm_io::cost::preflight(&scenario, Path::new("test.ron"), &limits).unwrap_err();
    assert_eq!(e.kind, ErrorKind::TooLarge, "{e}");
}
