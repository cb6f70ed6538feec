//! `split_along`: partitions become two boundary chains; cells across are no
//! longer neighbours; area is unchanged; location and the walk respect it.
//! Expected counts follow from the construction: each partition edge
//! becomes two boundary edges, so the boundary grows by 2 × the partition's
//! edge count.

use mpm_mesh::{
    mesh_polygon, rectangle, split_along, walk, Diagonal, Mesh, MeshOptions, PolygonDomain,
    SplitError, TriMesh, Vec2, WalkOutcome,
};

const TOL: f64 = 1e-9;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (p - (a + d * t)).norm()
}

fn on_polyline(p: Vec2, line: &[Vec2]) -> bool {
    line.windows(2)
        .any(|w| dist_to_segment(p, w[0], w[1]) <= TOL)
}

/// Interior edges of `m` lying on `line` (both ends and midpoint), brute force.
fn interior_edges_on(m: &TriMesh, line: &[Vec2]) -> usize {
    let x = m.nodes();
    let mut n = 0;
    for c in 0..m.cell_count() as u32 {
        let cell = m.cells()[c as usize];
        for (i, nb) in m.neighbours(c).iter().enumerate() {
            if nb.is_some_and(|nb| nb > c) {
                let (a, b) = (x[cell[(i + 1) % 3] as usize], x[cell[(i + 2) % 3] as usize]);
                if on_polyline(a, line) && on_polyline(b, line) && on_polyline((a + b) * 0.5, line)
                {
                    n += 1;
                }
            }
        }
    }
    n
}

fn total_area(m: &TriMesh) -> f64 {
    (0..m.cell_count() as u32).map(|c| m.cell_area(c)).sum()
}

/// The checks common to every split: counts, area, no neighbour across.
fn check_split(name: &str, m: &TriMesh, line: &[Vec2], duplicated: Option<usize>) -> TriMesh {
    let k = interior_edges_on(m, line);
    assert!(k > 0, "{name}: fixture has no partition edges");
    let s = split_along(m, line, TOL).unwrap();
    assert_eq!(
        s.boundary_edges().len(),
        m.boundary_edges().len() + 2 * k,
        "{name}: boundary must grow by 2 × {k} partition edges"
    );
    assert_eq!(s.cell_count(), m.cell_count(), "{name}");
    if let Some(d) = duplicated {
        assert_eq!(
            s.node_count(),
            m.node_count() + d,
            "{name}: duplicated nodes"
        );
    }
    let (a0, a1) = (total_area(m), total_area(&s));
    assert!((a0 - a1).abs() < 1e-12 * a0, "{name}: area {a0} → {a1}");
    assert_eq!(
        interior_edges_on(&s, line),
        0,
        "{name}: a cell still has a neighbour across"
    );
    s
}

#[test]
fn interior_vertical_partition_on_a_structured_mesh() {
    // [0,2]² in 4×4 quads (h = 0.5): the partition x = 1, y ∈ [0.5, 1.5] is
    // 2 edges; its ends are interior (not duplicated), its middle node
    // (1, 1) is: +1 node, boundary 16 → 20.
    for pattern in [
        Diagonal::Right,
        Diagonal::Left,
        Diagonal::Alternating,
        Diagonal::Crossed,
    ] {
        let m = rectangle(0.0, 0.0, 2.0, 2.0, 4, 4, pattern).unwrap();
        let line = [v(1.0, 0.5), v(1.0, 1.5)];
        let s = check_split(&format!("{pattern:?}"), &m, &line, Some(1));
        assert_eq!(s.boundary_edges().len(), 20);
        // Points just left/right of the partition are located on their side,
        // with or without a hint from the other side.
        for y in [0.6, 0.9, 1.1, 1.4] {
            let (l, r) = (v(1.0 - 1e-6, y), v(1.0 + 1e-6, y));
            let cl = s.locate(l, None).unwrap();
            let cr = s.locate(r, None).unwrap();
            assert!(
                s.centroid(cl).x < 1.0 && s.centroid(cr).x > 1.0,
                "{pattern:?} y = {y}"
            );
            assert_eq!(s.locate(r, Some(cl)), Some(cr));
            assert_eq!(s.locate(l, Some(cr)), Some(cl));
        }
    }
}

#[test]
fn partition_from_the_outline_duplicates_its_boundary_end() {
    // x = 1, y ∈ [0, 1.5]: 3 edges; nodes (1,0) (boundary end), (1,0.5),
    // (1,1) duplicated, (1,1.5) interior end kept: +3 nodes, boundary 16 → 22.
    let m = rectangle(0.0, 0.0, 2.0, 2.0, 4, 4, Diagonal::Alternating).unwrap();
    let s = check_split("from outline", &m, &[v(1.0, 0.0), v(1.0, 1.5)], Some(3));
    assert_eq!(s.boundary_edges().len(), 22);
}

#[test]
fn full_height_partition_disconnects_and_the_walk_does_not_cross() {
    // x = 1 from the floor to the top: 4 edges, 5 nodes duplicated, the
    // mesh falls into two halves; boundary 16 → 24.
    let m = rectangle(0.0, 0.0, 2.0, 2.0, 4, 4, Diagonal::Right).unwrap();
    let s = check_split("full height", &m, &[v(1.0, 0.0), v(1.0, 2.0)], Some(5));
    assert_eq!(s.boundary_edges().len(), 24);
    for y in [0.1, 0.7, 1.3, 1.9] {
        let (l, r) = (v(1.0 - 1e-3, y), v(1.0 + 1e-3, y));
        let cl = s.locate(l, None).unwrap();
        let cr = s.locate(r, None).unwrap();
        // The walk from the left cell towards a point on the right stops at
        // the partition (a boundary now), and vice versa.
        assert_eq!(walk(&s, r, cl), WalkOutcome::Boundary(cl), "y = {y}");
        assert_eq!(walk(&s, l, cr), WalkOutcome::Boundary(cr), "y = {y}");
        // Before the split the same walk crossed.
        let ml = m.locate(l, None).unwrap();
        assert!(matches!(walk(&m, r, ml), WalkOutcome::Found(_)));
    }
}

#[test]
fn bent_partition_splits_on_both_legs() {
    // L-shaped partition (1, 0.5) → (1, 1) → (1.5, 1): 2 edges, the bend
    // node (1, 1) duplicated, both ends interior.
    let m = rectangle(0.0, 0.0, 2.0, 2.0, 4, 4, Diagonal::Alternating).unwrap();
    let s = check_split(
        "bent",
        &m,
        &[v(1.0, 0.5), v(1.0, 1.0), v(1.5, 1.0)],
        Some(1),
    );
    // Just inside the bend and just outside it are on different sides.
    let inside = s.locate(v(1.0 + 1e-6, 1.0 - 1e-6), None).unwrap();
    let outside = s.locate(v(1.0 - 1e-6, 1.0 + 1e-6), None).unwrap();
    let shares_bend = |c: u32| {
        s.cells()[c as usize]
            .iter()
            .any(|&n| s.nodes()[n as usize] == v(1.0, 1.0))
    };
    assert!(shares_bend(inside) && shares_bend(outside));
    let node_at_bend = |c: u32| {
        *s.cells()[c as usize]
            .iter()
            .find(|&&n| s.nodes()[n as usize] == v(1.0, 1.0))
            .unwrap()
    };
    assert_ne!(node_at_bend(inside), node_at_bend(outside));
}

#[test]
fn interior_partition_on_a_polygon_mesh() {
    // Square [0,2]² meshed with the constraint x = 1, y ∈ [0.4, 1.6]
    // (h = 0.15): the mesher makes it a chain of edges.
    let mut d = PolygonDomain::new(vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)]);
    let line = vec![v(1.0, 0.4), v(1.0, 1.6)];
    d.constraints.push(line.clone());
    let m = mesh_polygon(&d, &MeshOptions::new(0.15)).unwrap();
    let k = interior_edges_on(&m, &line);
    // k edges, k − 1 interior nodes duplicated.
    let s = check_split("polygon", &m, &line, Some(k - 1));
    println!(
        "polygon: {} partition edges, boundary {} → {}",
        k,
        m.boundary_edges().len(),
        s.boundary_edges().len()
    );
    for i in 0..20 {
        let y = 0.45 + 1.1 * i as f64 / 19.0;
        let cl = s.locate(v(1.0 - 1e-7, y), None).unwrap();
        let cr = s.locate(v(1.0 + 1e-7, y), None).unwrap();
        assert!(s.centroid(cl).x < 1.0 && s.centroid(cr).x > 1.0, "y = {y}");
    }
}

#[test]
fn bad_partitions_are_errors() {
    let m = rectangle(0.0, 0.0, 2.0, 2.0, 4, 4, Diagonal::Right).unwrap();
    // Between grid lines: no mesh edge there.
    assert!(matches!(
        split_along(&m, &[v(1.25, 0.5), v(1.25, 1.5)], TOL),
        Err(SplitError::NoInteriorEdges { .. })
    ));
    // On the outline: boundary, not interior.
    assert!(matches!(
        split_along(&m, &[v(0.0, 0.0), v(2.0, 0.0)], TOL),
        Err(SplitError::NoInteriorEdges { .. })
    ));
    // Runs off the mesh edges halfway (x = 1 then across a quad diagonal
    // that does not exist in the Right pattern).
    assert!(matches!(
        split_along(&m, &[v(1.0, 0.5), v(1.0, 1.0), v(1.5, 1.5 - 0.25)], TOL),
        Err(SplitError::PartlyOffEdges { segment: 1, .. })
    ));
    // A single interior edge: nothing to duplicate.
    let e = split_along(&m, &[v(1.0, 0.5), v(1.0, 1.0)], TOL).unwrap_err();
    assert!(matches!(e, SplitError::NothingToSplit { .. }));
    assert!(e.to_string().contains("refine the mesh"));
    assert!(matches!(
        split_along(&m, &[v(1.0, 0.5)], TOL),
        Err(SplitError::TooFewPoints { count: 1 })
    ));
    assert!(matches!(
        split_along(&m, &[v(1.0, 0.5), v(f64::NAN, 1.0)], TOL),
        Err(SplitError::NonFinitePoint { index: 1, .. })
    ));
    assert!(matches!(
        split_along(&m, &[v(1.0, 0.5), v(1.0, 1.5)], 0.0),
        Err(SplitError::InvalidTolerance { .. })
    ));
}
