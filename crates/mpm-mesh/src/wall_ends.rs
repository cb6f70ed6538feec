//! A wall's end where the material goes on past it: the outlet's edge
//! (the floor or hopper ends and the slot begins), a partition's tip
//! (docs/equations.md §Wall ends).
//!
//! Wall contact acts on nodes. The node at a wall's end carries material
//! on both sides of the end: over the wall, which holds it, and beyond,
//! where nothing does. Held by the wall, it holds back the material beyond
//! too, over the cells around it: the outlet's edge then narrows the
//! opening by about an element on either side, and the discharge rate
//! rises by 10–18 % each time the mesh is refined by √2
//! (docs/accuracy-vs-speed.md §Silos). Let go, the material over the wall
//! next to the end sinks through it.
//!
//! [`split_wall_end`] gives the cells beyond the end a node of their own
//! at the same place: the cells whose centroid lies beyond the line
//! through the end perpendicular to the wall (`(c − e)·t < 0`, `t` the
//! wall's direction from its end). The wall keeps the original node and
//! holds the material on its side; the copy is free. The cells stay
//! neighbours for point location ([`TriMesh::split_node`]), so particles
//! cross between them: the velocity field may jump along the edges that
//! separate them at the end, where the flowing material meets the
//! material at rest on the wall.

use crate::{CellId, Mesh, NodeId, TriMesh, Vec2};

/// Split the node at `end`, the end of a wall whose direction from its end
/// is `along` (module docs): returns the new node, or `None` if no node
/// lies within `tol` of `end` or no cell (or every cell) at it lies beyond.
pub fn split_wall_end(mesh: &mut TriMesh, end: Vec2, along: Vec2, tol: f64) -> Option<NodeId> {
    let node = mesh.nodes().iter().position(|&p| (p - end).norm() <= tol)? as NodeId;
    let p = mesh.nodes()[node as usize];
    let around: Vec<CellId> = (0..mesh.cell_count() as CellId)
        .filter(|&c| mesh.cells()[c as usize].contains(&node))
        .collect();
    let beyond: Vec<CellId> = around
        .iter()
        .copied()
        .filter(|&c| (TriMesh::centroid(mesh, c) - p).dot(&along) < 0.0)
        .collect();
    if beyond.is_empty() || beyond.len() == around.len() {
        return None;
    }
    Some(mesh.split_node(node, &beyond))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{rectangle, Diagonal};

    /// The middle node of a 2 × 1 strip's bottom edge, a floor running
    /// from it to the right: the cells left of `x = 1` get the copy, the
    /// others keep the node, and the copy sits where the node does.
    #[test]
    fn cells_beyond_the_end_get_their_own_node() {
        let mut m = rectangle(0.0, 0.0, 2.0, 1.0, 2, 1, Diagonal::Alternating).unwrap();
        let before = m.node_count();
        let end = Vec2::new(1.0, 0.0);
        let copy = split_wall_end(&mut m, end, Vec2::new(1.0, 0.0), 1e-9).unwrap();
        assert_eq!(copy as usize, before);
        assert_eq!(m.nodes()[copy as usize], end);
        let node = (0..before).find(|&k| m.nodes()[k] == end).unwrap() as NodeId;
        for c in 0..m.cell_count() as CellId {
            let x = TriMesh::centroid(&m, c).x;
            let cell = m.cells()[c as usize];
            if x < 1.0 {
                assert!(
                    !cell.contains(&node),
                    "cell {c} left of the end kept the node"
                );
            } else {
                assert!(!cell.contains(&copy), "cell {c} on the wall took the copy");
            }
        }
        // Point location still walks across: a point left of the end is
        // found from a cell right of it.
        let right = (0..m.cell_count() as CellId)
            .find(|&c| TriMesh::centroid(&m, c).x > 1.5)
            .unwrap();
        let found = m.locate(Vec2::new(0.2, 0.5), Some(right)).unwrap();
        assert!(TriMesh::centroid(&m, found).x < 1.0);
    }

    /// An end with nothing beyond it (a wall's top corner, the material
    /// all on the wall's side) is left alone, as is a point off the mesh.
    #[test]
    fn an_end_with_nothing_beyond_is_not_split() {
        let mut m = rectangle(0.0, 0.0, 2.0, 1.0, 2, 1, Diagonal::Alternating).unwrap();
        let n = m.node_count();
        // The left wall from (0, 1) down: every cell lies below its top.
        assert_eq!(
            split_wall_end(&mut m, Vec2::new(0.0, 1.0), Vec2::new(0.0, -1.0), 1e-9),
            None
        );
        assert_eq!(
            split_wall_end(&mut m, Vec2::new(5.0, 5.0), Vec2::new(1.0, 0.0), 1e-9),
            None
        );
        assert_eq!(m.node_count(), n);
    }
}
