//! What a scenario draws must be what it means (issue 10): a polygon that
//! crosses itself (a mesh outline or hole, a body, a silo insert) is
//! refused naming its entry and the two edges that cross; a body partly
//! outside the mesh is refused saying by how much; two bodies that
//! overlap are refused with the area they share. Before, each was meshed
//! or filled into something else without a word.

use crate::common;

use std::path::PathBuf;

use common::{assert_kind_at, assert_refused_at, error, load, position_of, silo_with, GOOD};
use mpm_io::{ErrorKind, Part};

const BOW_TIE: &str = "[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]";

/// A square mesh drawn as a polygon, with `holes`.
fn polygon_mesh(outline: &str, holes: &str) -> String {
    GOOD.replace(
        "Structured(x: (0.0, 1.0), y: (0.0, 1.0), cells: (4, 4))",
        &format!("Polygon(outline: {outline}, holes: {holes}, size: 0.1)"),
    )
}

#[test]
fn a_mesh_outline_that_crosses_itself_is_refused_naming_both_edges() {
    let text = polygon_mesh(BOW_TIE, "[]");
    assert_refused_at(
        &text,
        position_of(&text, "outline:"),
        "mesh.outline crosses itself: its edge from point 0 (0, 0) to point 1 (1, 1) \
         meets its edge from point 2 (1, 0) to point 3 (0, 1) at (0.5, 0.5)",
    );
}

#[test]
fn a_mesh_hole_that_crosses_itself_is_refused_at_the_hole() {
    let square = "[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]";
    let hole = "[(0.6, 0.6), (0.8, 0.6), (0.6, 0.8), (0.8, 0.8)]";
    let text = polygon_mesh(square, &format!("[{hole}]"));
    assert_refused_at(
        &text,
        position_of(&text, "[(0.6"),
        "mesh.holes[0] crosses itself: its edge from point 1 (0.8, 0.6) to point 2 (0.6, 0.8) \
         meets its edge from point 3 (0.8, 0.8) to point 0 (0.6, 0.6) at (0.7, 0.7)",
    );
}

#[test]
fn a_body_polygon_that_crosses_itself_is_refused_at_its_shape() {
    let text = GOOD.replace(
        "Rectangle(x: (0.0, 1.0), y: (0.0, 0.5))",
        "Polygon([(0.0, 0.0), (1.0, 0.5), (1.0, 0.0), (0.0, 0.5)])",
    );
    assert_refused_at(
        &text,
        position_of(&text, "shape:"),
        "bodies[0].shape crosses itself: its edge from point 0 (0, 0) to point 1 (1, 0.5)",
    );
    // A concave body is fine.
    let l = GOOD.replace(
        "Rectangle(x: (0.0, 1.0), y: (0.0, 0.5))",
        "Polygon([(0.0, 0.0), (1.0, 0.0), (1.0, 0.25), (0.5, 0.25), (0.5, 0.5), (0.0, 0.5)])",
    );
    load(&l).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_silo_insert_that_crosses_itself_is_refused_at_the_insert() {
    let text = silo_with("inserts: [[(0.1, 0.3), (0.3, 0.4), (0.3, 0.3), (0.1, 0.4)]]");
    assert_refused_at(
        &text,
        position_of(&text, "[(0.1, 0.3)"),
        "silo.inserts[0] crosses itself: its edge from point 0 (0.1, 0.3) to point 1 (0.3, 0.4)",
    );
}

fn column(edit: impl Fn(&str) -> String) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/verification/self-weight-column.ron");
    edit(&std::fs::read_to_string(path).unwrap())
}

/// The case: a geostatic column 3 m tall in a mesh 2.2 m tall.
/// Before, it was clipped to the mesh while its stress was computed from
/// a top at 3 m, and the run failed at step 59 ("particle left the mesh").
#[test]
fn a_body_partly_outside_the_mesh_is_refused_by_how_much_it_sticks_out() {
    let text = column(|t| {
        t.replace("y: (0.0, 2.0)), fill", "y: (0.0, 3.0)), fill")
            .replace("layers: 10),", "layers: 10, stress: Geostatic(k0: 0.5)),")
    });
    let e = error(&text);
    let (line, col) = position_of(&text, "(material: \"sand\"");
    assert_eq!(e.location, Some(mpm_io::Location { line, col }), "{e}");
    assert!(
        e.message
            .starts_with("bodies[0]: its shape reaches 0.8 m outside the mesh (at (0.2, 3))"),
        "{e}"
    );
    // Inside, or on the mesh's boundary, is fine.
    load(&column(|t| t.to_string())).unwrap_or_else(|e| panic!("{e}"));
}

/// A silo fill covers its inserts on purpose (the material flows round
/// them), on the axis too: not outside the mesh; a lattice fill leaves
/// them empty (before, its points inside an insert were refused as
/// outside the mesh).
#[test]
fn a_silo_fill_around_inserts_is_not_outside_the_mesh() {
    for insert in [
        "[(0.1, 0.3), (0.3, 0.3), (0.2, 0.4)]",
        "[(0.0, 0.2), (0.15, 0.2), (0.0, 0.35)]",
    ] {
        for fill in ["PerElement(1)", "Spacing(0.02)"] {
            let text = silo_with(&format!("inserts: [{insert}]"))
                .replace("fill: PerElement(1)", &format!("fill: {fill}"));
            load(&text).unwrap_or_else(|e| panic!("{insert}, {fill}: {e}"));
        }
    }
}

#[test]
fn overlapping_bodies_are_refused_with_the_area_they_share() {
    let two = |second: &str| {
        GOOD.replace(
            "fill: PerElement(2))],",
            &format!(
                "fill: PerElement(2)),\n             (material: \"sand\", shape: {second}, fill: PerElement(2))],"
            ),
        )
    };
    let text = two("Rectangle(x: (0.5, 1.0), y: (0.25, 0.75))");
    let e = error(&text);
    let (line, col) = position_of(&text, "(material: \"sand\", shape: Rectangle(x: (0.5");
    assert_eq!(e.location, Some(mpm_io::Location { line, col }), "{e}");
    assert!(
        e.message
            .starts_with("bodies[1] overlaps bodies[0] over 0.125 m² (50 % of bodies[1])"),
        "{e}"
    );
    // Bodies that touch are fine.
    load(&two("Rectangle(x: (0.0, 1.0), y: (0.5, 1.0))")).unwrap_or_else(|e| panic!("{e}"));
}

/// A grid of quads is a box of whole cells: a `Crossed` diagonal (centre
/// nodes), a partition (a split of the mesh) and uGIMP without particles
/// per side are refused at their keys.
#[test]
fn what_a_grid_of_quads_cannot_have_is_refused_at_its_key() {
    let grid = |elements: &str, extra: &str| {
        GOOD.replace(
            "cells: (4, 4))",
            &format!("cells: (4, 4), {extra}elements: {elements})"),
        )
    };
    let text = grid("Bilinear", "diagonal: Crossed, ");
    assert_kind_at(
        &text,
        position_of(&text, "diagonal: Crossed"),
        ErrorKind::Invalid(Part::Mesh),
    );
    let text = grid("Gimp(2)", "").replace(
        "    bodies:",
        "    partitions: [[(0.5, 0.0), (0.5, 1.0)]],\n    bodies:",
    );
    assert_kind_at(
        &text,
        position_of(&text, "[(0.5, 0.0)"),
        ErrorKind::Invalid(Part::Partitions),
    );
    let text = grid("Gimp(0)", "");
    assert_kind_at(
        &text,
        position_of(&text, "elements: Gimp(0)"),
        ErrorKind::Invalid(Part::Mesh),
    );
    // The same grid with a particle per side builds, with 16 quads.
    let b = load(&grid("Gimp(1)", "")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((b.info.cells, b.quads.map(|q| q.len())), (16, Some(16)));
}
