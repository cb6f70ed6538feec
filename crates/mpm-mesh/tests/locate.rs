//! Point location against brute force, on structured and polygon meshes,
//! with far, near and absent hints; points on nodes and edges; outside,
//! NaN and infinite points.

use crate::common;

use common::*;
use mpm_mesh::{
    cells_containing, rectangle, walk, Diagonal, Mesh, TriMesh, Vec2, WalkOutcome, LOCATE_TOL,
};

/// `locate(x, hint)` must return a cell that contains `x` (brute force with
/// the same tolerance), and `None` iff no cell does.
fn check_against_brute_force(name: &str, m: &TriMesh, n_points: usize, seed: u64) {
    let mut rng = Rng(seed);
    let (lo, hi) = m.bounding_box();
    let pad = 0.05 * (hi - lo);
    let (mut inside, mut outside) = (0, 0);
    let n_cells = m.cell_count();
    for _ in 0..n_points {
        let x = Vec2::new(
            rng.range(lo.x - pad.x, hi.x + pad.x),
            rng.range(lo.y - pad.y, hi.y + pad.y),
        );
        let brute = cells_containing(m, x, LOCATE_TOL);
        let far_hint = rng.below(n_cells) as u32;
        // No hint; a random (far) hint; an invalid hint; a neighbour of the
        // answer (the usual case of a particle that moved a little).
        let first = m.locate(x, None);
        let near = first.and_then(|c| m.neighbours(c).iter().flatten().next().copied());
        for hint in [None, Some(far_hint), Some(u32::MAX), near] {
            match m.locate(x, hint) {
                None => assert!(
                    brute.is_empty(),
                    "{name}: {x:?} hint {hint:?}: None but brute force has {brute:?}"
                ),
                Some(c) => assert!(
                    brute.contains(&c),
                    "{name}: {x:?} hint {hint:?}: {c} not in {brute:?}"
                ),
            }
        }
        if brute.is_empty() {
            outside += 1;
        } else {
            inside += 1;
            // Strictly inside one cell (random points: always in practice):
            // that cell, whatever the hint.
            if brute.len() == 1 {
                assert_eq!(m.locate(x, Some(far_hint)), Some(brute[0]));
            }
        }
    }
    println!("{name}: {inside} points inside, {outside} outside");
    assert!(
        inside > n_points / 2 && outside > 0,
        "{name}: sample must cover both cases"
    );
}

#[test]
fn structured_mesh_locate_agrees_with_brute_force() {
    for (k, p) in [Diagonal::Right, Diagonal::Alternating, Diagonal::Crossed]
        .into_iter()
        .enumerate()
    {
        let m = rectangle(-0.8, 0.0, 0.8, 3.0, 16, 30, p).unwrap();
        check_against_brute_force(&format!("rectangle {p:?}"), &m, 3000, 11 + k as u64);
    }
}

#[test]
fn polygon_meshes_locate_agrees_with_brute_force() {
    check_against_brute_force("L-shape", &l_mesh(), 3000, 5);
    check_against_brute_force("silo", &silo_mesh(), 3000, 7);
}

#[test]
fn nodes_and_edge_points_are_found_in_exactly_one_containing_cell() {
    for (name, m) in [
        (
            "rectangle",
            rectangle(0.0, 0.0, 1.0, 2.0, 7, 9, Diagonal::Left).unwrap(),
        ),
        ("silo", silo_mesh()),
    ] {
        let mut rng = Rng(3);
        let n = m.nodes();
        let mut points: Vec<Vec2> = n.to_vec();
        for c in m.cells() {
            for i in 0..3 {
                let t = rng.unit();
                points.push(n[c[i] as usize] * (1.0 - t) + n[c[(i + 1) % 3] as usize] * t);
            }
        }
        for x in points {
            for hint in [None, Some(rng.below(m.cell_count()) as u32)] {
                let c = m.locate(x, hint).unwrap_or_else(|| {
                    panic!("{name}: {x:?} (node or edge point) not found, hint {hint:?}")
                });
                let l = m.barycentric(c, x);
                assert!(
                    l.iter().all(|&li| li >= -LOCATE_TOL),
                    "{name}: {x:?} in {c}: {l:?}"
                );
            }
        }
    }
}

#[test]
fn outside_and_non_finite_points_give_none() {
    let l = l_mesh();
    let r = rectangle(0.0, 0.0, 1.0, 1.0, 4, 4, Diagonal::Right).unwrap();
    let bad = [
        Vec2::new(f64::NAN, 0.5),
        Vec2::new(0.5, f64::NAN),
        Vec2::new(f64::INFINITY, 0.5),
        Vec2::new(0.5, f64::NEG_INFINITY),
        Vec2::new(-1e300, 1e300),
        Vec2::new(-0.01, 0.5),
        Vec2::new(0.5, 1.0 + 1e-6),
        Vec2::new(2.5, 0.5),
    ];
    for x in bad {
        for hint in [None, Some(0), Some(7), Some(u32::MAX)] {
            assert_eq!(r.locate(x, hint), None, "rectangle {x:?} {hint:?}");
            assert_eq!(l.locate(x * 2.0, hint), None, "L {x:?} {hint:?}");
        }
    }
    // In the notch of the L (inside the bounding box, outside the domain).
    for x in [
        Vec2::new(1.5, 1.5),
        Vec2::new(1.0 + 1e-6, 1.0 + 1e-6),
        Vec2::new(1.99, 1.99),
    ] {
        for hint in [None, Some(0), l.locate(Vec2::new(0.9, 1.5), None)] {
            assert_eq!(l.locate(x, hint), None, "L notch {x:?} {hint:?}");
        }
    }
}

#[test]
fn walk_from_a_neighbour_finds_the_cell_and_stops_at_the_boundary() {
    let m = rectangle(0.0, 0.0, 1.0, 1.0, 10, 10, Diagonal::Alternating).unwrap();
    let x = Vec2::new(0.537, 0.471); // strictly inside one cell
    let c = m.locate(x, None).unwrap();
    for &nb in m.neighbours(c).iter().flatten() {
        assert_eq!(walk(&m, x, nb), WalkOutcome::Found(c));
    }
    // A point right of the box: the walk ends on a boundary cell touching x = 1.
    match walk(&m, Vec2::new(1.5, 0.5), c) {
        WalkOutcome::Boundary(b) => {
            assert!(
                m.cell_nodes(b).iter().any(|p| p.x == 1.0),
                "stopped in cell {b} away from the boundary"
            );
        }
        other => panic!("expected Boundary, got {other:?}"),
    }
}
