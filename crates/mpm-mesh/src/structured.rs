//! Structured triangle meshes of a rectangle.
//!
//! The box `[x0, x1] × [y0, y1]` is cut into `nx × ny` quads of size
//! `Δx = (x1 − x0)/nx`, `Δy = (y1 − y0)/ny`. Grid node `(i, j)`,
//! `0 ≤ i ≤ nx`, `0 ≤ j ≤ ny`, sits at `(x0 + iΔx, y0 + jΔy)` and has id
//! `j (nx + 1) + i`. For [`Diagonal::Crossed`] the centre of quad `(i, j)`
//! is appended with id `(nx + 1)(ny + 1) + j nx + i`.
//!
//! Each quad gives 2 triangles (4 for `Crossed`), so the mesh has `2 nx ny`
//! (`4 nx ny`) cells, all counter-clockwise, of total area
//! `(x1 − x0)(y1 − y0)`.

use crate::{MeshError, NodeId, TriMesh, Vec2};

/// How each quad of a structured grid is split into triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Diagonal {
    /// Diagonal from lower-left to upper-right ("/").
    Right,
    /// Diagonal from lower-right to upper-left ("\").
    Left,
    /// Chequerboard: `Right` where `i + j` is even, `Left` where odd (a
    /// "union jack" pattern; no preferred direction over pairs of quads).
    Alternating,
    /// Both diagonals: a centre node and 4 triangles per quad.
    Crossed,
}

/// The `(nx + 1) × (ny + 1)` nodes of the box `[x0, x1] × [y0, y1]` cut
/// into `nx × ny` cells, row by row from `(x0, y0)`, the last row and
/// column exactly on `x1`, `y1` (no accumulated round-off): the nodes of
/// [`rectangle`] and of [`crate::QuadGrid`]. Errors if `nx` or `ny` is 0,
/// the box is not finite with `x1 > x0`, `y1 > y0`, or `cells_per_quad`
/// cells a quad would exceed the meshing limit (`too_many` says so).
pub(crate) fn box_nodes(
    [x0, y0, x1, y1]: [f64; 4],
    (nx, ny): (usize, usize),
    cells_per_quad: f64,
    too_many: &'static str,
) -> Result<Vec<Vec2>, MeshError> {
    if nx == 0 || ny == 0 {
        return Err(MeshError::ZeroDivisions { nx, ny });
    }
    if nx as f64 * ny as f64 * cells_per_quad > crate::polygon::MAX_ESTIMATED_CELLS {
        return Err(MeshError::InvalidParameter {
            name: "nx × ny",
            value: nx as f64 * ny as f64,
            expected: too_many,
        });
    }
    let (width, height) = (x1 - x0, y1 - y0);
    for (name, value) in [("box width x1 - x0", width), ("box height y1 - y0", height)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(MeshError::InvalidParameter {
                name,
                value,
                expected: "must be finite and positive (give x1 > x0 and y1 > y0)",
            });
        }
    }
    let (dx, dy) = (width / nx as f64, height / ny as f64);
    let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            let x = if i == nx { x1 } else { x0 + i as f64 * dx };
            let y = if j == ny { y1 } else { y0 + j as f64 * dy };
            nodes.push(Vec2::new(x, y));
        }
    }
    Ok(nodes)
}

/// A structured triangle mesh of the box `[x0, x1] × [y0, y1]` (see the
/// module docs for the numbering). Errors if `nx` or `ny` is 0, or the box
/// is not finite with `x1 > x0`, `y1 > y0`.
pub fn rectangle(
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    nx: usize,
    ny: usize,
    pattern: Diagonal,
) -> Result<TriMesh, MeshError> {
    let per_quad = if pattern == Diagonal::Crossed {
        4.0
    } else {
        2.0
    };
    let mut nodes = box_nodes(
        [x0, y0, x1, y1],
        (nx, ny),
        per_quad,
        "gives more than 2e7 triangles; use fewer cells",
    )?;
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as NodeId;
    let per_quad = if pattern == Diagonal::Crossed { 4 } else { 2 };
    let mut cells = Vec::with_capacity(per_quad * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            let right = match pattern {
                Diagonal::Right => true,
                Diagonal::Left => false,
                Diagonal::Alternating => (i + j) % 2 == 0,
                Diagonal::Crossed => {
                    let m = nodes.len() as NodeId;
                    nodes.push(Vec2::new(
                        0.5 * (nodes[a as usize].x + nodes[b as usize].x),
                        0.5 * (nodes[a as usize].y + nodes[d as usize].y),
                    ));
                    cells.extend([[a, b, m], [b, c, m], [c, d, m], [d, a, m]]);
                    continue;
                }
            };
            if right {
                cells.extend([[a, b, c], [a, c, d]]);
            } else {
                cells.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    TriMesh::new(nodes, cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Mesh;

    const PATTERNS: [Diagonal; 4] = [
        Diagonal::Right,
        Diagonal::Left,
        Diagonal::Alternating,
        Diagonal::Crossed,
    ];

    #[test]
    fn counts_and_area_match_the_box() {
        // Box 1.6 × 3 = 4.8 m²; counts 2·nx·ny (4·nx·ny crossed).
        for p in PATTERNS {
            let m = rectangle(-0.8, 0.0, 0.8, 3.0, 7, 13, p).unwrap();
            let per = if p == Diagonal::Crossed { 4 } else { 2 };
            assert_eq!(m.cell_count(), per * 7 * 13, "{p:?}");
            let extra = if p == Diagonal::Crossed { 7 * 13 } else { 0 };
            assert_eq!(m.node_count(), 8 * 14 + extra, "{p:?}");
            let area: f64 = (0..m.cell_count() as u32).map(|c| m.cell_area(c)).sum();
            assert!((area - 4.8).abs() < 1e-12 * 4.8, "{p:?}: area {area}");
            // Boundary: 2(nx + ny) edges, all on the box.
            assert_eq!(m.boundary_edges().len(), 2 * (7 + 13), "{p:?}");
            assert_eq!(m.boundary_nodes().len(), 2 * (7 + 13), "{p:?}");
            // Min height: right triangles with legs dx = 1.6/7, dy = 3/13,
            // altitude dx·dy/√(dx²+dy²); crossed: isosceles halves, altitude
            // onto the quad side = half the other side, or the diagonal one.
            let (dx, dy): (f64, f64) = (1.6 / 7.0, 3.0 / 13.0);
            let expect = if p == Diagonal::Crossed {
                // Triangle (a, b, m): area dx·dy/4, longest edge max(dx, diagonal/2).
                let l = dx.max(0.5 * (dx * dx + dy * dy).sqrt());
                let l2 = dy.max(0.5 * (dx * dx + dy * dy).sqrt());
                (0.5 * dx * dy / l).min(0.5 * dx * dy / l2)
            } else {
                dx * dy / (dx * dx + dy * dy).sqrt()
            };
            assert!((m.min_height() - expect).abs() < 1e-12, "{p:?}");
        }
    }

    #[test]
    fn bad_arguments_are_errors() {
        assert!(matches!(
            rectangle(0.0, 0.0, 1.0, 1.0, 0, 3, Diagonal::Right),
            Err(MeshError::ZeroDivisions { nx: 0, ny: 3 })
        ));
        assert!(matches!(
            rectangle(0.0, 0.0, 0.0, 1.0, 2, 3, Diagonal::Right),
            Err(MeshError::InvalidParameter { .. })
        ));
        assert!(rectangle(0.0, 1.0, 1.0, 0.0, 2, 3, Diagonal::Left).is_err());
        assert!(rectangle(0.0, 0.0, f64::NAN, 1.0, 2, 3, Diagonal::Left).is_err());
    }

    #[test]
    fn patterns_place_diagonals_as_documented() {
        // 1×1: Right contains edge (0,0)-(1,1) = nodes 0–3; Left (1,0)-(0,1) = 1–2.
        let has_edge = |m: &TriMesh, a: NodeId, b: NodeId| {
            m.cells().iter().any(|c| c.contains(&a) && c.contains(&b))
        };
        let r = rectangle(0.0, 0.0, 1.0, 1.0, 1, 1, Diagonal::Right).unwrap();
        assert!(has_edge(&r, 0, 3) && !has_edge(&r, 1, 2));
        let l = rectangle(0.0, 0.0, 1.0, 1.0, 1, 1, Diagonal::Left).unwrap();
        assert!(has_edge(&l, 1, 2) && !has_edge(&l, 0, 3));
        let a = rectangle(0.0, 0.0, 2.0, 1.0, 2, 1, Diagonal::Alternating).unwrap();
        // Quad 0 "/" (0–4), quad 1 "\" (2–4).
        assert!(
            has_edge(&a, 0, 4) && has_edge(&a, 2, 4) && !has_edge(&a, 1, 3) && !has_edge(&a, 1, 5)
        );
        let c = rectangle(0.0, 0.0, 1.0, 1.0, 1, 1, Diagonal::Crossed).unwrap();
        assert_eq!(c.nodes()[4], Vec2::new(0.5, 0.5));
    }
}
