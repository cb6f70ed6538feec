//! The checks of the polygons a scenario draws (docs/architecture.md,
//! "Errors"): whether a closed polygon crosses itself
//! ([`mpm_mesh::self_crossing`]: a bow-tie, a touching corner, collinear
//! edges that overlap, a valid concave polygon), the area two polygons
//! share ([`mpm_mesh::overlap_area`]) and how far an outline reaches
//! outside a mesh ([`mpm_mesh::reach_outside`]).

use crate::common;

use common::{l_shape, pts};
use mpm_mesh::overlap::triangulate;
use mpm_mesh::structured::{rectangle, Diagonal};
use mpm_mesh::{overlap_area, reach_outside, self_crossing, signed_area, Vec2};

// Self-crossing.
#[test]
fn a_bow_tie_crosses_at_its_waist() {
    let p = pts(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]);
    let c = self_crossing(&p).expect("a bow-tie crosses itself");
    assert_eq!((c.first, c.second), ((0, 1), (2, 3)));
    assert!((c.at - Vec2::new(0.5, 0.5)).norm() < 1e-12);
    assert_eq!(c.edges(&p)[1], [p[2], p[3]]);
}

#[test]
fn a_corner_touching_another_edge_is_not_simple() {
    // The corner (1, 0) of the notch lies on the bottom edge.
    let p = pts(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (1.0, 0.0), (0.0, 2.0)]);
    let c = self_crossing(&p).expect("the notch touches the bottom");
    assert_eq!(c.at, Vec2::new(1.0, 0.0));
    assert_eq!(c.first, (0, 1));
    // A corner visited twice (two squares meeting at a point).
    let p = pts(&[
        (0.0, 0.0),
        (1.0, 0.0),
        (1.0, 1.0),
        (2.0, 1.0),
        (2.0, 2.0),
        (1.0, 2.0),
        (1.0, 1.0),
        (0.0, 1.0),
    ]);
    assert_eq!(self_crossing(&p).unwrap().at, Vec2::new(1.0, 1.0));
}

#[test]
fn collinear_edges_that_overlap_are_not_simple() {
    // Neighbours folding back: (2, 0) → (1, 0) runs back along the
    // first edge.
    let p = pts(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
    let c = self_crossing(&p).expect("the spike folds back");
    assert_eq!((c.first, c.second), ((0, 1), (1, 2)));
    // Two edges apart that lie on one line and overlap.
    let p = pts(&[
        (0.0, 0.0),
        (3.0, 0.0),
        (3.0, 1.0),
        (2.0, 1.0),
        (2.0, 0.0),
        (1.0, 0.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ]);
    assert!(self_crossing(&p).is_some());
}

#[test]
fn simple_polygons_pass() {
    // A concave L, either orientation, with a repeated closing point.
    let mut l = l_shape().outline;
    l.push(l[0]);
    assert_eq!(self_crossing(&l), None);
    l.reverse();
    assert_eq!(self_crossing(&l), None);
    // Collinear neighbours that continue (a point on a straight side)
    // and collinear edges apart that do not overlap (a notch on x = 0).
    let p = pts(&[
        (0.0, -1.0),
        (1.0, -1.0),
        (1.0, 2.0),
        (0.0, 2.0),
        (0.0, 1.0),
        (0.5, 0.5),
        (0.0, 0.0),
    ]);
    assert_eq!(self_crossing(&p), None);
    let p = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 1.0)]);
    assert_eq!(self_crossing(&p), None);
    // A triangle, and a repeated point inside the list.
    assert_eq!(
        self_crossing(&pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)])),
        None
    );
}

// Shared area.
fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    pts(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
}

#[test]
fn triangles_tile_a_concave_polygon() {
    let t = triangulate(&l_shape().outline);
    assert_eq!(t.len(), 4);
    let area: f64 = t.iter().map(|t| signed_area(t)).sum();
    assert!((area - 3.0).abs() < 1e-12);
    assert!(t.iter().all(|t| signed_area(t) > 0.0));
}

#[test]
fn overlapping_rectangles_share_their_common_part() {
    let a = rect(0.0, 0.0, 2.0, 1.0);
    let b = rect(1.5, 0.5, 3.0, 2.0);
    assert!((overlap_area(&a, &b) - 0.25).abs() < 1e-12);
    assert!((overlap_area(&b, &a) - 0.25).abs() < 1e-12);
    // One inside the other, given clockwise.
    let mut inner = rect(0.5, 0.25, 1.0, 0.75);
    inner.reverse();
    assert!((overlap_area(&a, &inner) - 0.25).abs() < 1e-12);
}

#[test]
fn touching_or_apart_share_nothing() {
    let a = rect(0.0, 0.0, 1.0, 1.0);
    assert_eq!(overlap_area(&a, &rect(1.0, 0.0, 2.0, 1.0)), 0.0);
    assert_eq!(overlap_area(&a, &rect(0.0, 1.0, 1.0, 2.0)), 0.0);
    assert_eq!(overlap_area(&a, &rect(3.0, 3.0, 4.0, 4.0)), 0.0);
    // A concave subject around a square in its notch: touching only.
    let l = l_shape().outline;
    assert!(overlap_area(&l, &rect(1.0, 1.0, 2.0, 2.0)).abs() < 1e-12);
    assert!((overlap_area(&l, &rect(0.5, 0.5, 1.5, 1.5)) - 0.75).abs() < 1e-12);
}

// Outside the mesh.
#[test]
fn an_outline_on_or_inside_the_mesh_reaches_nowhere() {
    let mesh = rectangle(0.0, 0.0, 1.0, 2.0, 4, 8, Diagonal::Alternating).unwrap();
    let whole = pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 2.0), (0.0, 2.0)]);
    assert_eq!(reach_outside(&mesh, &whole, &[], 1e-9), None);
    let inner = pts(&[(0.2, 0.2), (0.8, 0.2), (0.5, 1.5)]);
    assert_eq!(reach_outside(&mesh, &inner, &[], 1e-9), None);
}

#[test]
fn the_farthest_point_outside_is_found() {
    let mesh = rectangle(0.0, 0.0, 1.0, 2.0, 4, 8, Diagonal::Alternating).unwrap();
    let tall = pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 3.0), (0.0, 3.0)]);
    let r = reach_outside(&mesh, &tall, &[], 1e-9).unwrap();
    assert!((r.distance - 1.0).abs() < 1e-12, "{r:?}");
    assert_eq!(r.at.y, 3.0);
    // A void over the part outside excuses it.
    let void = pts(&[(-1.0, 2.0), (2.0, 2.0), (2.0, 4.0), (-1.0, 4.0)]);
    assert_eq!(reach_outside(&mesh, &tall, &[void], 1e-9), None);
}
