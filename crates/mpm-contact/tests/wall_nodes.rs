//! `wall_nodes`: normals, tributary lengths, arc lengths and the corner rule
//! (module docs of `mpm_contact::wall_nodes`), on structured rectangles, a
//! polygonal circle, and a split partition. Expected values follow from the
//! geometry (edge lengths of the structured grid, exact outward normals).

use mpm_contact::{wall_nodes, Corner, Vec2, WallError, WallNode};
use mpm_mesh::{
    mesh_polygon, rectangle, split_along, Axisymmetric, Diagonal, Kinematics, MeshOptions,
    PlaneStrain, PolygonDomain, TriMesh,
};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn close(a: Vec2, b: Vec2) -> bool {
    (a - b).norm() < 1e-12
}

/// Box [0,1] × [0,2] in 4 × 8 quads: h = 0.25 on every side.
fn bin() -> TriMesh {
    rectangle(0.0, 0.0, 1.0, 2.0, 4, 8, Diagonal::Alternating).unwrap()
}

#[test]
fn floor_of_a_rectangle() {
    // 4 floor edges of 0.25: 5 nodes, normal (0, −1), lengths 0.125 at the
    // ends and 0.25 inside (sum 1 m), arc lengths 0, 0.25, …, 1.
    let w = wall_nodes::<PlaneStrain>(&bin(), &[v(0.0, 0.0), v(1.0, 0.0)], 1e-9).unwrap();
    assert_eq!(w.len(), 5);
    for (i, e) in w.iter().enumerate() {
        assert!(close(e.normal, v(0.0, -1.0)));
        assert!((e.arc_length - 0.25 * i as f64).abs() < 1e-12);
        assert!(close(e.position, v(0.25 * i as f64, 0.0)));
        let expect = if i == 0 || i == 4 { 0.125 } else { 0.25 };
        assert!((e.length - expect).abs() < 1e-12);
        assert_eq!(e.corner, Corner::None);
    }
    assert!((w.iter().map(|e| e.length).sum::<f64>() - 1.0).abs() < 1e-12);
}

#[test]
fn u_shaped_bin_wall_has_two_entries_at_each_bottom_corner() {
    // Left side down, floor, right side up: 2 + 1 + 2 = 5 m of wall.
    let line = [v(0.0, 2.0), v(0.0, 0.0), v(1.0, 0.0), v(1.0, 2.0)];
    let m = bin();
    let w = wall_nodes::<PlaneStrain>(&m, &line, 1e-9).unwrap();
    // 9 + 5 + 9 nodes, corners shared: 21 nodes, 23 entries.
    assert_eq!(w.len(), 23);
    assert!((w.iter().map(|e| e.length).sum::<f64>() - 5.0).abs() < 1e-12);
    for e in &w {
        let p = e.position;
        let expect = if e.corner != Corner::None {
            None
        } else if p.x == 0.0 {
            Some(v(-1.0, 0.0))
        } else if p.x == 1.0 {
            Some(v(1.0, 0.0))
        } else {
            Some(v(0.0, -1.0))
        };
        if let Some(n) = expect {
            assert!(close(e.normal, n), "{e:?}");
        }
    }
    for (corner, s) in [(v(0.0, 0.0), 2.0), (v(1.0, 0.0), 3.0)] {
        let entries: Vec<&WallNode> = w.iter().filter(|e| e.position == corner).collect();
        assert_eq!(entries.len(), 2, "corner {corner:?}");
        assert!(entries
            .iter()
            .all(|e| e.corner == Corner::Convex && (e.length - 0.125).abs() < 1e-12));
        assert!(entries.iter().all(|e| (e.arc_length - s).abs() < 1e-12));
        let mut normals: Vec<Vec2> = entries.iter().map(|e| e.normal).collect();
        normals.sort_by(|a, b| a.x.total_cmp(&b.x));
        let side = if corner.x == 0.0 {
            v(-1.0, 0.0)
        } else {
            v(1.0, 0.0)
        };
        assert!(normals.iter().any(|&n| close(n, side)));
        assert!(normals.iter().any(|&n| close(n, v(0.0, -1.0))));
    }
    // Sorted by arc length; the top ends get half an edge.
    assert!(w.windows(2).all(|p| p[0].arc_length <= p[1].arc_length));
    assert!((w[0].length - 0.125).abs() < 1e-12 && close(w[0].position, v(0.0, 2.0)));
}

#[test]
fn node_on_a_discretised_circle_gets_the_mean_normal() {
    // Disc of radius 1 as a 64-gon: boundary turns 5.625° per vertex, below
    // the 20° corner angle, so every node has one entry; at a 64-gon vertex
    // between two equal chords the length-weighted mean normal is radial,
    // elsewhere (nodes inside a chord) it is the chord normal, within
    // 2.8125° of radial.
    let n = 64;
    let pts: Vec<Vec2> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            v(a.cos(), a.sin())
        })
        .collect();
    let m = mesh_polygon(&PolygonDomain::new(pts.clone()), &MeshOptions::new(0.2)).unwrap();
    let mut closed = pts.clone();
    closed.push(pts[0]);
    let w = wall_nodes::<PlaneStrain>(&m, &closed, 1e-9).unwrap();
    assert_eq!(w.len(), m.boundary_nodes().len());
    let half_chord = (180.0 / n as f64).to_radians();
    let mut at_vertices = 0;
    for e in &w {
        assert_eq!(e.corner, Corner::None);
        let radial = e.position.normalize();
        let angle = (e.normal.x * radial.y - e.normal.y * radial.x)
            .abs()
            .atan2(e.normal.dot(&radial));
        assert!(angle <= half_chord + 1e-9, "{e:?}: {}°", angle.to_degrees());
        if pts.iter().any(|&p| (p - e.position).norm() < 1e-12) {
            at_vertices += 1;
            // Equal chord pieces either side (the mesher cuts each chord in
            // equal parts): exactly radial.
            assert!(angle < 1e-12, "vertex {e:?}");
        }
    }
    assert_eq!(at_vertices, n);
    // Total length = perimeter of the 64-gon, 2 n sin(π/n) = 6.2807.
    let per = 2.0 * n as f64 * (std::f64::consts::PI / n as f64).sin();
    assert!((w.iter().map(|e| e.length).sum::<f64>() - per).abs() < 1e-12);
}

#[test]
fn mean_normal_is_length_weighted_below_the_corner_angle() {
    // Two boundary edges meeting at (0,0) at a 10° bend with lengths 1 and 2;
    // n₁ = (0, −1), n₂ the second edge's normal; expected (n₁ + 2 n₂)/|…|.
    let a = 10f64.to_radians();
    let nodes = vec![
        v(-1.0, 0.0),
        v(0.0, 0.0),
        v(2.0 * a.cos(), 2.0 * a.sin()),
        v(0.0, 3.0),
    ];
    let m = TriMesh::new(nodes, vec![[0, 1, 3], [1, 2, 3]]).unwrap();
    let line = [v(-1.0, 0.0), v(0.0, 0.0), v(2.0 * a.cos(), 2.0 * a.sin())];
    let w = wall_nodes::<PlaneStrain>(&m, &line, 1e-9).unwrap();
    let mid: Vec<&WallNode> = w.iter().filter(|e| e.node == 1).collect();
    assert_eq!(mid.len(), 1);
    let n2 = v(a.sin(), -a.cos());
    let expect = (v(0.0, -1.0) + n2 * 2.0).normalize();
    assert!(
        close(mid[0].normal, expect),
        "{:?} vs {expect:?}",
        mid[0].normal
    );
    assert!((mid[0].length - 1.5).abs() < 1e-12);
}

#[test]
fn split_partition_faces_have_opposite_normals_and_tip_corners() {
    // Partition x = 0.5, y ∈ [0.5, 1.5] in the bin: after the split, the
    // wall along it finds both faces: left face normal (+1, 0) (from the
    // material on the left into the partition), right face (−1, 0); the two
    // interior tips (not duplicated) get two Reflex entries each.
    let m = split_along(&bin(), &[v(0.5, 0.5), v(0.5, 1.5)], 1e-9).unwrap();
    let w = wall_nodes::<PlaneStrain>(&m, &[v(0.5, 0.5), v(0.5, 1.5)], 1e-9).unwrap();
    // 4 edges per face, 8 edges: 3 + 3 duplicated inner nodes, 2 tips × 2.
    assert_eq!(w.len(), 10);
    assert!((w.iter().map(|e| e.length).sum::<f64>() - 2.0).abs() < 1e-12);
    let tips: Vec<&WallNode> = w.iter().filter(|e| e.corner == Corner::Reflex).collect();
    assert_eq!(tips.len(), 4);
    let plus = w.iter().filter(|e| close(e.normal, v(1.0, 0.0))).count();
    let minus = w.iter().filter(|e| close(e.normal, v(-1.0, 0.0))).count();
    assert_eq!((plus, minus), (5, 5));
    // Every +x face node lies on cells left of the partition.
    for e in w
        .iter()
        .filter(|e| e.normal.x > 0.0 && e.corner == Corner::None)
    {
        let on_left = m
            .cells()
            .iter()
            .enumerate()
            .filter(|(_, c)| c.contains(&e.node))
            .all(|(c, _)| m.centroid(c as u32).x < 0.5);
        assert!(on_left, "{e:?}");
    }
}

#[test]
fn axisymmetric_area_uses_the_ring_radius() {
    // Floor of [0,1] × [0,2] with h = 0.25, as an axisymmetric base: the
    // node on the axis has x̄ = h/3, area 2π × 0.125 × 0.25/3 = 0.06545 m²,
    // and the areas sum to the disc area π × 1² exactly.
    let floor = [v(0.0, 0.0), v(1.0, 0.0)];
    let w = wall_nodes::<Axisymmetric>(&bin(), &floor, 1e-9).unwrap();
    assert!((w[0].ring_radius - 0.25 / 3.0).abs() < 1e-12);
    assert!((w[0].area - 2.0 * std::f64::consts::PI * 0.125 * 0.25 / 3.0).abs() < 1e-12);
    let total: f64 = w.iter().map(|e| e.area).sum();
    assert!((total - std::f64::consts::PI).abs() < 1e-12, "{total}");
    let p = wall_nodes::<PlaneStrain>(&bin(), &floor, 1e-9).unwrap();
    assert!((p[2].area - 0.25).abs() < 1e-12);
    // The same entries otherwise, and the area is exactly the kinematics'.
    for (a, b) in w.iter().zip(&p) {
        assert_eq!(
            (a.node, a.length, a.ring_radius),
            (b.node, b.length, b.ring_radius)
        );
        assert_eq!(
            a.area,
            Axisymmetric::tributary_area(a.length, a.ring_radius)
        );
        assert_eq!(b.area, b.length);
    }
    // A vertical wall at x = 1: x̄ = x_I.
    let s = wall_nodes::<PlaneStrain>(&bin(), &[v(1.0, 0.0), v(1.0, 2.0)], 1e-9).unwrap();
    assert!(s.iter().all(|e| (e.ring_radius - 1.0).abs() < 1e-12));
}

#[test]
fn polylines_off_the_boundary_are_errors() {
    let m = bin();
    // Through the interior: matches no boundary edge.
    let e = wall_nodes::<PlaneStrain>(&m, &[v(0.5, 0.0), v(0.5, 2.0)], 1e-9).unwrap_err();
    assert!(matches!(e, WallError::NoBoundaryEdges { .. }));
    assert!(e.to_string().contains("no boundary edge"));
    // Floor extended past the mesh: partly covered.
    assert!(matches!(
        wall_nodes::<PlaneStrain>(&m, &[v(0.0, 0.0), v(1.5, 0.0)], 1e-9),
        Err(WallError::PartlyOffBoundary { segment: 0, .. })
    ));
    assert!(matches!(
        wall_nodes::<PlaneStrain>(&m, &[v(0.0, 0.0)], 1e-9),
        Err(WallError::TooFewPoints { count: 1 })
    ));
    assert!(matches!(
        wall_nodes::<PlaneStrain>(&m, &[v(0.0, 0.0), v(f64::INFINITY, 0.0)], 1e-9),
        Err(WallError::NonFinitePoint { index: 1, .. })
    ));
    assert!(matches!(
        wall_nodes::<PlaneStrain>(&m, &[v(0.0, 0.0), v(1.0, 0.0)], -1.0),
        Err(WallError::InvalidTolerance { .. })
    ));
}
