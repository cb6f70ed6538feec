//! Refusals speak the scenario's words, not the code's (issue 10): no
//! setting that does not exist ("raise tol"), no Rust function, no
//! mesher's numbering ("constraint 1", "hole 0"), no "body 0" for a fill
//! the user wrote as `silo.fill`.

use crate::common;

use common::{assert_refused_at, error, position_of, silo_with, GOOD, SILO};

/// What no refusal may say.
fn assert_no_internals(message: &str) {
    for word in ["tol", "mpm_", "split_along", "constraint", "hole ", "body "] {
        assert!(!message.contains(word), "`{word}` in: {message}");
    }
}

#[test]
fn a_wall_off_the_mesh_boundary_names_no_tolerance_and_no_function() {
    let text = GOOD.replace(
        "    time:",
        "    walls: [(name: \"side\", path: [(0.5, 1.0), (0.5, 0.0)], law: Smooth)],\n    time:",
    );
    let e = error(&text);
    assert!(
        e.message.starts_with(
            "walls[0] `side`: no boundary edge of the mesh lies on its path from (0.5, 1) to (0.5, 0)"
        ),
        "{e}"
    );
    assert_no_internals(&e.message);
    // Partly off: the segment and how much of it lies on the boundary.
    let text = GOOD.replace(
        "    time:",
        "    walls: [(name: \"floor\", path: [(0.0, 0.0), (1.5, 0.0)], law: Smooth)],\n    time:",
    );
    let e = error(&text);
    assert!(
        e.message
            .contains("lies on the mesh's boundary over 1 m of its 1.5 m"),
        "{e}"
    );
    assert_no_internals(&e.message);
}

/// A polygon mesh, whose walls become edges the mesher must keep.
fn polygon(walls: &str) -> String {
    GOOD.replace(
        "Structured(x: (0.0, 1.0), y: (0.0, 1.0), cells: (4, 4))",
        "Polygon(outline: [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)], size: 0.2)",
    )
    .replace("    time:", &format!("    walls: [{walls}],\n    time:"))
}

#[test]
fn a_one_point_wall_is_refused_as_a_wall_not_as_a_constraint() {
    let text = polygon(
        "(name: \"left\", path: [(0.0, 0.0), (0.0, 1.0)], law: Smooth), \
         (name: \"floor\", path: [(0.0, 0.0)], law: Smooth)",
    );
    assert_refused_at(
        &text,
        position_of(&text, "path: [(0.0, 0.0)]"),
        "walls[1] `floor`: a wall needs at least two points",
    );
    assert_no_internals(&error(&text).message);
}

#[test]
fn a_bad_mesh_size_names_the_scenario_s_key() {
    let text = polygon("").replace("size: 0.2", "size: 0.0");
    assert_refused_at(&text, position_of(&text, "size:"), "mesh.size = 0 must be");
    let text = polygon("").replace("size: 0.2", "size: 0.2, min_angle: 70.0");
    assert_refused_at(
        &text,
        position_of(&text, "min_angle:"),
        "mesh.min_angle = 70:",
    );
}

#[test]
fn silo_fill_errors_name_silo_fill() {
    let text = SILO.replace(
        "(material: \"sand\", height: 0.5",
        "(material: \"gravel\", height: 0.5",
    );
    assert_refused_at(
        &text,
        position_of(&text, "material: \"gravel\""),
        "silo.fill: no material named `gravel` (known: sand)",
    );
    let text = SILO.replace("fill: PerElement(1))", "fill: PerElement(1), layers: 0)");
    assert_refused_at(
        &text,
        position_of(&text, "layers:"),
        "silo.fill: `layers` must be at least 1",
    );
    // A body the user adds to a silo is their bodies[0], not "body 1".
    let text = SILO.replace(
        "    time:",
        "    bodies: [(material: \"clay\", shape: Rectangle(x: (0.1, 0.2), y: (0.55, 0.6)), \
         fill: PerElement(1))],\n    time:",
    );
    assert_refused_at(
        &text,
        position_of(&text, "material: \"clay\""),
        "bodies[0]: no material named `clay`",
    );
}

#[test]
fn a_silo_insert_outside_the_bin_is_named_as_the_insert() {
    let text = silo_with("inserts: [[(0.2, 0.3), (0.5, 0.3), (0.3, 0.4)]]");
    let e = error(&text);
    assert_refused_at(
        &text,
        position_of(&text, "[(0.2, 0.3)"),
        "silo.inserts[0]: point 1 (0.5, 0.3) lies outside the silo's outline",
    );
    assert_no_internals(&e.message);
}

/// What the fuzz test turned up: RON's messages named the schema's Rust
/// types (`MaterialSpec`, `SiloFill`, `LinearElasticParams`), a wall law's
/// a Rust function (`PenaltyCoulomb::default_c_t`), and `1e300` was
/// printed with 300 digits.
#[test]
fn messages_name_no_rust_types_or_functions_and_keep_numbers_short() {
    let e = error(&GOOD.replace("poisson: 0.3", "poison: 0.3"));
    assert!(e.message.contains("in `LinearElastic`,"), "{e}");
    assert!(!e.message.contains("Params"), "{e}");
    let e = error(&SILO.replace("fill: PerElement(1))", "fill: PerElement(1), hight: 0.1)"));
    assert!(e.message.contains("in `silo.fill`"), "{e}");
    let e = error(&GOOD.replace("materials: [", "materials: [4, "));
    assert!(!e.message.contains("Spec"), "{e}");
    let e = error(&SILO.replace("friction_angle: 20.0", "friction_angle: 20.0, c_t: inf"));
    assert!(!e.message.contains("::"), "{e}");
    let e = error(&SILO.replace("outlet: 0.1", "outlet: 1e300"));
    assert!(
        e.message
            .starts_with("silo.outlet (1e300 m) must be smaller"),
        "{e}"
    );
}
