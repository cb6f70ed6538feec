//! `segment_nodes`: the wall nodes of a straight line through the mesh (a
//! gate), on the structured box [0,1] × [0,2] with h = 0.25. Expected
//! values follow from the grid: tributary lengths h/2 at the ends and h
//! inside, ring radii from `mpm_mesh::ring_moment`, and on the base the same
//! entries as `wall_nodes` finds on the boundary.

use mpm_contact::{segment_nodes, wall_nodes, Corner, Vec2, WallError};
use mpm_mesh::{rectangle, Axisymmetric, Diagonal, PlaneStrain, TriMesh};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn bin() -> TriMesh {
    rectangle(0.0, 0.0, 1.0, 2.0, 4, 8, Diagonal::Alternating).unwrap()
}

#[test]
fn an_interior_line_gets_half_lengths_at_its_ends_and_the_ring_areas() {
    let w = segment_nodes::<Axisymmetric>(&bin(), v(0.0, 1.0), v(1.0, 1.0), 1e-9).unwrap();
    assert_eq!(w.len(), 5);
    for (k, e) in w.iter().enumerate() {
        assert_eq!(e.position, v(0.25 * k as f64, 1.0));
        assert_eq!(e.arc_length, 0.25 * k as f64);
        // Drawn left to right, the line holds the material above it.
        assert_eq!(e.normal, v(0.0, -1.0));
        assert_eq!(e.corner, Corner::None);
        let expected = if k == 0 || k == 4 { 0.125 } else { 0.25 };
        assert_eq!(e.length, expected);
    }
    // On the axis x̄ = h/3; the ring areas sum to the disc π × 1².
    assert!((w[0].ring_radius - 0.25 / 3.0).abs() < 1e-15);
    assert!((w[2].ring_radius - 0.5).abs() < 1e-15);
    let total: f64 = w.iter().map(|e| e.area).sum();
    assert!((total - std::f64::consts::PI).abs() < 1e-12, "{total}");
    let plane = segment_nodes::<PlaneStrain>(&bin(), v(0.0, 1.0), v(1.0, 1.0), 1e-9).unwrap();
    assert!(plane.iter().all(|e| e.area == e.length));
}

#[test]
fn on_the_base_it_finds_what_wall_nodes_finds() {
    let (a, b) = (v(0.0, 0.0), v(1.0, 0.0));
    let s = segment_nodes::<Axisymmetric>(&bin(), a, b, 1e-9).unwrap();
    let w = wall_nodes::<Axisymmetric>(&bin(), &[a, b], 1e-9).unwrap();
    assert_eq!(s.len(), w.len());
    for (s, w) in s.iter().zip(&w) {
        assert_eq!(
            (s.node, s.normal, s.position),
            (w.node, w.normal, w.position)
        );
        assert!((s.length - w.length).abs() < 1e-15);
        assert!((s.ring_radius - w.ring_radius).abs() < 1e-15);
        assert!((s.area - w.area).abs() < 1e-15);
        assert!((s.arc_length - w.arc_length).abs() < 1e-15);
    }
}

#[test]
fn a_line_that_misses_the_mesh_nodes_is_an_error() {
    let e = segment_nodes::<PlaneStrain>(&bin(), v(2.0, 0.0), v(3.0, 0.0), 1e-9).unwrap_err();
    assert!(
        matches!(e, WallError::SegmentMissesMesh { count: 0, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("needs at least 2"), "{e}");
}
