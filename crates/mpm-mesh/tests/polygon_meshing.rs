//! Meshes of polygonal domains: area, angles, conformity to outline, holes
//! and constraints, boundary orientation, size.

use crate::common;

use std::collections::HashSet;

use common::*;
use mpm_mesh::{mesh_polygon, Mesh, MeshOptions, NodeId, PolygonDomain, TriMesh, Vec2};

fn edge_set(m: &TriMesh) -> HashSet<(NodeId, NodeId)> {
    let mut s = HashSet::new();
    for c in m.cells() {
        for i in 0..3 {
            let (a, b) = (c[i], c[(i + 1) % 3]);
            s.insert((a.min(b), a.max(b)));
        }
    }
    s
}

fn mean_edge(m: &TriMesh) -> f64 {
    let e = edge_set(m);
    let n = m.nodes();
    e.iter()
        .map(|&(a, b)| (n[a as usize] - n[b as usize]).norm())
        .sum::<f64>()
        / e.len() as f64
}

/// Every segment of every input polyline (outline, holes, constraints):
/// the mesh nodes on it, sorted along it, start at its first point, end at
/// its last, and each consecutive pair is a mesh edge.
fn assert_segments_are_mesh_edges(d: &PolygonDomain, m: &TriMesh, tol: f64) {
    let edges = edge_set(m);
    let mut polylines: Vec<Vec<Vec2>> = Vec::new();
    for l in std::iter::once(&d.outline).chain(d.holes.iter()) {
        let mut closed = l.clone();
        closed.push(l[0]);
        polylines.push(closed);
    }
    polylines.extend(d.constraints.iter().cloned());
    let mut checked = 0;
    for (k, pl) in polylines.iter().enumerate() {
        for w in pl.windows(2) {
            let on = m.nodes_near_segment(w[0], w[1], tol);
            assert!(
                on.len() >= 2,
                "polyline {k}: segment {:?} has {} nodes",
                w,
                on.len()
            );
            let n = m.nodes();
            assert!(
                (n[on[0] as usize] - w[0]).norm() <= tol,
                "polyline {k}: start not a node"
            );
            assert!(
                (n[*on.last().unwrap() as usize] - w[1]).norm() <= tol,
                "polyline {k}: end not a node"
            );
            for p in on.windows(2) {
                let key = (p[0].min(p[1]), p[0].max(p[1]));
                assert!(
                    edges.contains(&key),
                    "polyline {k}: nodes {p:?} on {w:?} are not joined by an edge"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 0);
}

/// Σ over boundary edges of (x_a y_b − x_b y_a)/2: the area enclosed by the
/// boundary loops, positive iff they run with the domain on their left.
fn boundary_loop_area(m: &TriMesh) -> f64 {
    let n = m.nodes();
    m.boundary_edges()
        .iter()
        .map(|&[a, b]| {
            let (p, q) = (n[a as usize], n[b as usize]);
            0.5 * (p.x * q.y - q.x * p.y)
        })
        .sum()
}

fn mesh_area(m: &TriMesh) -> f64 {
    (0..m.cell_count() as u32).map(|c| m.cell_area(c)).sum()
}

fn check_domain(
    name: &str,
    d: &PolygonDomain,
    m: &TriMesh,
    exact_area: f64,
    h: f64,
    min_angle: f64,
) {
    let s = m.stats();
    println!(
        "{name}: {s}; min height {:.4}, max edge {:.4}, mean edge {:.4} (target {h})",
        s.min_height,
        s.max_edge,
        mean_edge(m)
    );
    // Area: the mesh tiles the domain exactly, up to round-off.
    assert!(
        (d.area() - exact_area).abs() < 1e-12 * exact_area,
        "{name}: shoelace {}",
        d.area()
    );
    let a = mesh_area(m);
    assert!(
        (a - exact_area).abs() <= 1e-9 * exact_area,
        "{name}: mesh area {a} vs {exact_area}"
    );
    // Boundary loops enclose the same area with the domain on their left.
    let b = boundary_loop_area(m);
    assert!(
        (b - exact_area).abs() <= 1e-9 * exact_area,
        "{name}: boundary loop area {b}"
    );
    // Quality: 25° requested, ≥ 20° required.
    assert!(
        s.min_angle_deg >= min_angle,
        "{name}: min angle {}",
        s.min_angle_deg
    );
    // Size: mean edge within a factor 2 of the target.
    let me = mean_edge(m);
    assert!(
        me > 0.5 * h && me < 2.0 * h,
        "{name}: mean edge {me} vs target {h}"
    );
    assert!(s.max_edge < 2.0 * h, "{name}: max edge {}", s.max_edge);
    // No grading far below h (it would cut the stable time step): smallest
    // altitude above h/5 (an equilateral triangle of side h has 0.87 h).
    assert!(
        s.min_height > 0.2 * h,
        "{name}: min height {}",
        s.min_height
    );
    // Every boundary node lies on an input polyline (no stray boundary).
    assert_segments_are_mesh_edges(d, m, 1e-9);
}

#[test]
fn l_shape_area_angles_size_and_boundary() {
    let m = l_mesh();
    check_domain("L-shape", &l_shape(), &m, 3.0, L_SIZE, 20.0);
    // The notch (1, 2) × (1, 2) is empty: its centre is in no cell.
    assert_eq!(m.locate(Vec2::new(1.5, 1.5), None), None);
}

#[test]
fn silo_area_angles_size_and_constraints() {
    let m = silo_mesh();
    check_domain("silo", &silo(), &m, 4.83, SILO_SIZE, 20.0);
    // The slot is meshed: its centre is located, and the slot's sides are
    // boundary edges with outward normals ±x.
    assert!(m.locate(Vec2::new(0.0, -0.15), None).is_some());
    let n = m.nodes();
    let mut slot_sides = 0;
    for &[a, b] in m.boundary_edges() {
        let (p, q) = (n[a as usize], n[b as usize]);
        if p.y < 0.0 && q.y < 0.0 && (p.x - q.x).abs() < 1e-12 {
            let d = q - p;
            let normal = Vec2::new(d.y, -d.x) / d.norm();
            assert!(
                (normal.x - p.x.signum()).abs() < 1e-12,
                "slot side normal {normal:?} at {p:?}"
            );
            slot_sides += 1;
        }
    }
    assert!(
        slot_sides >= 2 * 6,
        "slot sides split into {slot_sides} edges (0.3 m at h = 0.05)"
    );
}

#[test]
fn holes_are_excluded_and_bounded_clockwise() {
    let d = square_with_holes();
    let m = mesh_polygon(&d, &MeshOptions::new(0.1)).unwrap();
    check_domain("square with holes", &d, &m, 4.0 - 0.25 - 0.045, 0.1, 20.0);
    assert_eq!(m.locate(Vec2::new(0.75, 0.75), None), None);
    assert_eq!(m.locate(Vec2::new(1.35, 1.35), None), None);
    assert!(m.locate(Vec2::new(1.55, 1.55), None).is_some());
}

#[test]
fn refinement_honours_smaller_target_and_closing_point() {
    // Halving h about quadruples the cell count (area / h²); a repeated
    // closing point changes nothing.
    let coarse = mesh_polygon(&l_shape(), &MeshOptions::new(0.2)).unwrap();
    let mut closed = l_shape();
    closed.outline.push(closed.outline[0]);
    let closed = mesh_polygon(&closed, &MeshOptions::new(0.2)).unwrap();
    assert_eq!(coarse.cell_count(), closed.cell_count());
    let fine = mesh_polygon(&l_shape(), &MeshOptions::new(0.1)).unwrap();
    let ratio = fine.cell_count() as f64 / coarse.cell_count() as f64;
    assert!((3.0..5.5).contains(&ratio), "cell ratio {ratio}");
}

#[test]
fn angle_limit_is_clamped_and_zero_disables_it() {
    // 45° requested → clamped to 30°: must still terminate and reach ≥ 25°.
    let m = mesh_polygon(
        &l_shape(),
        &MeshOptions {
            target_size: 0.2,
            min_angle_deg: 45.0,
            even_boundary: false,
        },
    )
    .unwrap();
    assert!(m.stats().min_angle_deg >= 25.0, "{}", m.stats());
    let m0 = mesh_polygon(
        &l_shape(),
        &MeshOptions {
            target_size: 0.2,
            min_angle_deg: 0.0,
            even_boundary: false,
        },
    )
    .unwrap();
    assert!((mesh_area(&m0) - 3.0).abs() < 3e-9);
}

#[test]
fn overlapping_and_touching_constraints_are_merged_into_shared_edges() {
    // Two collinear walls overlapping on [0.6, 1.0] × {1}, given in opposite
    // directions, plus one ending exactly on the outline's bottom edge.
    let mut d = PolygonDomain::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(2.0, 0.0),
        Vec2::new(2.0, 2.0),
        Vec2::new(0.0, 2.0),
    ]);
    d.constraints = vec![
        vec![Vec2::new(0.3, 1.0), Vec2::new(1.0, 1.0)],
        vec![Vec2::new(1.4, 1.0), Vec2::new(0.6, 1.0)],
        vec![Vec2::new(1.7, 0.0), Vec2::new(1.7, 0.9)],
    ];
    let m = mesh_polygon(&d, &MeshOptions::new(0.1)).unwrap();
    check_domain("overlapping walls", &d, &m, 4.0, 0.1, 20.0);
}

/// The spacing of the mesh nodes on the line `y = 0` of `m`, from `x = 0`.
fn floor_gaps(m: &TriMesh) -> Vec<f64> {
    let mut xs: Vec<f64> = m
        .nodes()
        .iter()
        .filter(|p| p.y.abs() < 1e-12)
        .map(|p| p.x)
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.windows(2).map(|w| w[1] - w[0]).collect()
}

#[test]
fn an_even_boundary_keeps_the_pre_split_division() {
    // The filling silo's half model (1.2 m × 4.0 m at 0.082 m, its walls as
    // constraints on the outline, as a scenario meshes it): refinement
    // splits some of the floor's 15 pieces of 0.08 m in two where interior
    // points encroach on them; with `even_boundary` all 15 stay.
    let mut d = PolygonDomain::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.2, 0.0),
        Vec2::new(1.2, 4.0),
        Vec2::new(0.0, 4.0),
    ]);
    d.constraints = vec![
        vec![Vec2::new(0.0, 4.0), Vec2::new(0.0, 0.0)],
        vec![Vec2::new(0.0, 0.0), Vec2::new(1.2, 0.0)],
        vec![Vec2::new(1.2, 0.0), Vec2::new(1.2, 4.0)],
    ];
    let opts = MeshOptions::new(0.082);
    let split = mesh_polygon(&d, &opts).unwrap();
    let gaps = floor_gaps(&split);
    assert!(
        gaps.iter().any(|g| (g - 0.08).abs() > 1e-9),
        "the default refinement left the floor even: {gaps:?}"
    );
    let even = mesh_polygon(
        &d,
        &MeshOptions {
            even_boundary: true,
            ..opts
        },
    )
    .unwrap();
    let gaps = floor_gaps(&even);
    assert_eq!(gaps.len(), 15, "{gaps:?}");
    assert!(gaps.iter().all(|g| (g - 0.08).abs() < 1e-12), "{gaps:?}");
    let s = even.stats();
    println!("even boundary: {s}; split: {}", split.stats());
    assert!((mesh_area(&even) - 4.8).abs() < 1e-9 * 4.8);
    assert!((boundary_loop_area(&even) - 4.8).abs() < 1e-9 * 4.8);
    // Nothing guarantees the angle limit next to a kept segment; here it
    // holds (measured: 28.2°, the default 26.5°, 25° asked).
    assert!(s.min_angle_deg >= 25.0, "{s}");
}
