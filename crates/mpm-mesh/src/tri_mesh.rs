//! `TriMesh`: a conforming mesh of linear (3-node) triangles.
//!
//! # Shape functions
//!
//! For a counter-clockwise cell with nodes `x₀, x₁, x₂` and area
//!
//! ```text
//! A = ½ (x₁ − x₀) × (x₂ − x₀) > 0,        a × b = a_x b_y − a_y b_x,
//! ```
//!
//! the linear shape functions are the barycentric coordinates
//!
//! ```text
//! N_i(x) = (x_{i+2} − x_{i+1}) × (x − x_{i+1}) / (2A)      (indices mod 3)
//! ```
//!
//! so `N_i(x_j) = δ_ij`, `Σ N_i = 1` and `Σ N_i x_i = x`. Their gradients are
//! constant over the cell:
//!
//! ```text
//! ∇N_i = R(x_{i+2} − x_{i+1}) / (2A),    R(a, b) = (−b, a)  (rotation by +90°),
//! ```
//!
//! i.e. the inward normal of the edge opposite node `i`, divided by the
//! altitude onto that edge (`|∇N_i| = 1/h_i`). Hence `Σ ∇N_i = 0` and
//! `Σ x_i ⊗ ∇N_i = I`.
//!
//! # Neighbours
//!
//! `neighbours(c)[i]` is the cell across the edge *opposite local node `i`*,
//! i.e. across the edge `(cells[c][i+1], cells[c][i+2])`, or `None` on the
//! boundary. This matches the barycentric walk: `N_i(x) < 0` means `x` lies
//! beyond that edge.

use std::collections::HashMap;
use std::fmt;

use crate::bucket_grid::BucketGrid;
use crate::{CellId, FixedStencil, InCell, Mesh, MeshError, NodeId, Vec2};

/// Relative area below which a cell counts as degenerate:
/// `A < DEGENERATE_TOL · (longest edge)²`.
pub const DEGENERATE_TOL: f64 = 1e-12;

/// `a × b = a_x b_y − a_y b_x` (the z component of the 3-D cross product).
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Shape functions of one cell at one point: three nodes and `N_I(x)`; the
/// gradients `∇N_I` are the cell's, in the mesh's table
/// ([`Mesh::gradient_table`]), so the stencil keeps the cell: 40 bytes (88
/// with the gradients in it).
pub type TriStencil = FixedStencil<3, InCell<3>>;

/// Quality and size figures of a mesh (see [`TriMesh::stats`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshStats {
    /// Nodes.
    pub nodes: usize,
    /// Cells.
    pub cells: usize,
    /// Smallest interior angle over all cells, degrees.
    pub min_angle_deg: f64,
    /// Smallest altitude `2A / (longest edge)` over all cells.
    pub min_height: f64,
    /// Longest edge over all cells.
    pub max_edge: f64,
    /// Total area `Σ A_c`.
    pub area: f64,
}

impl fmt::Display for MeshStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} nodes, {} triangles, min angle {:.1}°",
            self.nodes, self.cells, self.min_angle_deg
        )
    }
}

/// A mesh of linear triangles with precomputed areas, gradients, neighbours,
/// boundary edges and a bucket grid for point location.
#[derive(Debug, Clone)]
pub struct TriMesh {
    pub(crate) nodes: Vec<Vec2>,
    pub(crate) cells: Vec<[NodeId; 3]>,
    pub(crate) areas: Vec<f64>,
    pub(crate) gradients: Vec<[Vec2; 3]>,
    pub(crate) neighbours: Vec<[Option<CellId>; 3]>,
    pub(crate) boundary_edges: Vec<[NodeId; 2]>,
    pub(crate) grid: BucketGrid,
    min_height: f64,
    /// The nodes [`TriMesh::split_node`] made, each with the node it was
    /// split from.
    split_from: Vec<(NodeId, NodeId)>,
}

impl TriMesh {
    /// Builds a mesh from node coordinates and node triples.
    ///
    /// Cells given clockwise are reordered to counter-clockwise (the first
    /// node stays first; the other two swap). Fails on non-finite nodes,
    /// out-of-range node ids, degenerate cells
    /// (`A < DEGENERATE_TOL · ℓ_max²`), and edges shared by more than two
    /// cells. Nodes not used by any cell are allowed (they get no stencil).
    pub fn new(nodes: Vec<Vec2>, mut cells: Vec<[NodeId; 3]>) -> Result<TriMesh, MeshError> {
        if cells.is_empty() {
            return Err(MeshError::NoCells);
        }
        for (i, p) in nodes.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(MeshError::NonFiniteNode {
                    node: i as NodeId,
                    x: p.x,
                    y: p.y,
                });
            }
        }
        let mut areas = Vec::with_capacity(cells.len());
        let mut gradients = Vec::with_capacity(cells.len());
        let mut min_height = f64::INFINITY;
        for (c, cell) in cells.iter_mut().enumerate() {
            for &n in cell.iter() {
                if n as usize >= nodes.len() {
                    return Err(MeshError::NodeOutOfRange {
                        cell: c as CellId,
                        node: n,
                        node_count: nodes.len(),
                    });
                }
            }
            let p = cell.map(|n| nodes[n as usize]);
            let twice_signed = cross(p[1] - p[0], p[2] - p[0]);
            let l2max = (0..3)
                .map(|i| (p[(i + 1) % 3] - p[i]).norm_squared())
                .fold(0.0, f64::max);
            let area = 0.5 * twice_signed.abs();
            if area < DEGENERATE_TOL * l2max || l2max == 0.0 || !l2max.is_finite() {
                return Err(MeshError::DegenerateCell {
                    cell: c as CellId,
                    nodes: *cell,
                    area,
                    tolerance: DEGENERATE_TOL,
                });
            }
            if twice_signed < 0.0 {
                cell.swap(1, 2);
            }
            let p = cell.map(|n| nodes[n as usize]);
            let two_a = 2.0 * area;
            let g = [0, 1, 2].map(|i| {
                let e = p[(i + 2) % 3] - p[(i + 1) % 3];
                Vec2::new(-e.y, e.x) / two_a
            });
            areas.push(area);
            gradients.push(g);
            min_height = min_height.min(two_a / l2max.sqrt());
        }

        // Neighbours: match each edge (sorted node pair) with the other cell
        // that has it. Local edge i is opposite local node i.
        let mut edge_owner: HashMap<(NodeId, NodeId), (CellId, u8)> =
            HashMap::with_capacity(cells.len() * 2);
        let mut neighbours = vec![[None; 3]; cells.len()];
        for (c, cell) in cells.iter().enumerate() {
            for i in 0..3 {
                let a = cell[(i + 1) % 3];
                let b = cell[(i + 2) % 3];
                let key = (a.min(b), a.max(b));
                match edge_owner.get(&key) {
                    None => {
                        edge_owner.insert(key, (c as CellId, i as u8));
                    }
                    Some(&(other, j)) => {
                        if neighbours[other as usize][j as usize].is_some() {
                            let count = 3;
                            return Err(MeshError::NonManifoldEdge {
                                a: key.0,
                                b: key.1,
                                count,
                            });
                        }
                        neighbours[other as usize][j as usize] = Some(c as CellId);
                        neighbours[c][i] = Some(other);
                    }
                }
            }
        }
        // Boundary edges: the unmatched edges, oriented as in their CCW cell,
        // so the domain lies on their left. Sorted for determinism.
        let mut boundary_edges = Vec::new();
        for (c, cell) in cells.iter().enumerate() {
            for i in 0..3 {
                if neighbours[c][i].is_none() {
                    boundary_edges.push([cell[(i + 1) % 3], cell[(i + 2) % 3]]);
                }
            }
        }
        boundary_edges.sort_unstable();

        let grid = BucketGrid::new(&nodes, &cells);
        Ok(TriMesh {
            nodes,
            cells,
            areas,
            gradients,
            neighbours,
            boundary_edges,
            grid,
            min_height,
            split_from: Vec::new(),
        })
    }

    /// Give `cells` (which hold `node`) a new node at `node`'s position in
    /// its place, appended after the others; returns its id. Neighbours
    /// and boundary edges stay those of the mesh before: the cells on the
    /// two sides are still neighbours for point location (a particle walks
    /// across), while their shape functions no longer share the node
    /// ([`crate::split_wall_end`]).
    pub fn split_node(&mut self, node: NodeId, cells: &[CellId]) -> NodeId {
        let copy = self.nodes.len() as NodeId;
        self.nodes.push(self.nodes[node as usize]);
        self.split_from.push((copy, self.unsplit(node)));
        for &c in cells {
            for n in self.cells[c as usize].iter_mut() {
                if *n == node {
                    *n = copy;
                }
            }
        }
        copy
    }

    /// The node `node` was split from ([`TriMesh::split_node`]), or `node`.
    pub fn unsplit(&self, node: NodeId) -> NodeId {
        self.split_from
            .iter()
            .find(|&&(copy, _)| copy == node)
            .map_or(node, |&(_, from)| from)
    }

    /// Node triples of all cells, counter-clockwise.
    pub fn cells(&self) -> &[[NodeId; 3]] {
        &self.cells
    }

    /// Neighbour `i` of `cell` is across the edge opposite its local node `i`
    /// (the edge `(cells[c][i+1], cells[c][i+2])`); `None` on the boundary.
    pub fn neighbours(&self, cell: CellId) -> [Option<CellId>; 3] {
        self.neighbours[cell as usize]
    }

    /// The constant gradients `∇N_i` of the cell's three shape functions.
    pub fn gradients(&self, cell: CellId) -> [Vec2; 3] {
        self.gradients[cell as usize]
    }

    /// Coordinates of the three nodes of `cell`.
    pub fn cell_nodes(&self, cell: CellId) -> [Vec2; 3] {
        self.cells[cell as usize].map(|n| self.nodes[n as usize])
    }

    /// Barycentric coordinates `N_i(x)` of `x` with respect to `cell`
    /// (negative outside the cell): `N_i(x) = ∇N_i · (x − x_{i+1})`.
    #[inline(always)]
    pub fn barycentric(&self, cell: CellId, x: Vec2) -> [f64; 3] {
        let [a, b, c] = self.cells[cell as usize];
        let g = &self.gradients[cell as usize];
        let n = &self.nodes;
        // λ_i = ∇N_i · (x − x_{i+1}): node i+1 lies on the edge opposite i.
        [
            g[0].dot(&(x - n[b as usize])),
            g[1].dot(&(x - n[c as usize])),
            g[2].dot(&(x - n[a as usize])),
        ]
    }

    /// Centroid `(x₀ + x₁ + x₂)/3` of `cell`.
    pub fn centroid(&self, cell: CellId) -> Vec2 {
        let p = self.cell_nodes(cell);
        (p[0] + p[1] + p[2]) / 3.0
    }

    /// All nodes on a boundary edge, sorted and unique.
    pub fn boundary_nodes(&self) -> Vec<NodeId> {
        let mut v: Vec<NodeId> = self.boundary_edges.iter().flatten().copied().collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// Nodes whose distance to the segment `a b` is at most `tol`, sorted by
    /// their arc length `t |b − a|` from `a`, where `t ∈ [0, 1]` is the
    /// parameter of the closest point on the segment.
    pub fn nodes_near_segment(&self, a: Vec2, b: Vec2, tol: f64) -> Vec<NodeId> {
        let d = b - a;
        let len2 = d.norm_squared();
        let mut hits: Vec<(f64, NodeId)> = self
            .nodes
            .iter()
            .enumerate()
            .filter_map(|(i, &p)| {
                let t = if len2 > 0.0 {
                    ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let dist = (p - (a + d * t)).norm();
                (dist <= tol).then_some((t, i as NodeId))
            })
            .collect();
        hits.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        hits.into_iter().map(|(_, n)| n).collect()
    }

    /// Axis-aligned bounding box `(min, max)` of the nodes.
    pub fn bounding_box(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::repeat(f64::INFINITY);
        let mut hi = Vec2::repeat(f64::NEG_INFINITY);
        for p in &self.nodes {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        (lo, hi)
    }

    /// Size and quality figures. Angles by `cos θ = (u·v)/(|u||v|)` at each
    /// corner.
    pub fn stats(&self) -> MeshStats {
        let mut min_angle = f64::INFINITY;
        let mut max_edge: f64 = 0.0;
        for c in 0..self.cells.len() {
            let p = self.cell_nodes(c as CellId);
            for i in 0..3 {
                let u = p[(i + 1) % 3] - p[i];
                let v = p[(i + 2) % 3] - p[i];
                let ang = cross(u, v).abs().atan2(u.dot(&v));
                min_angle = min_angle.min(ang);
                max_edge = max_edge.max(u.norm());
            }
        }
        MeshStats {
            nodes: self.nodes.len(),
            cells: self.cells.len(),
            min_angle_deg: min_angle.to_degrees(),
            min_height: self.min_height,
            max_edge,
            area: self.areas.iter().sum(),
        }
    }

    /// Stencil from known barycentric values (no re-evaluation).
    #[inline]
    pub(crate) fn stencil_from(&self, cell: CellId, values: [f64; 3]) -> TriStencil {
        TriStencil {
            nodes: self.cells[cell as usize],
            values,
            gradients: InCell(cell),
        }
    }
}

impl Mesh for TriMesh {
    type Stencil = TriStencil;

    fn node_count(&self) -> usize {
        self.nodes.len()
    }

    fn cell_count(&self) -> usize {
        self.cells.len()
    }

    fn nodes(&self) -> &[Vec2] {
        &self.nodes
    }

    fn locate(&self, x: Vec2, hint: Option<CellId>) -> Option<CellId> {
        crate::locate::locate(self, x, hint)
    }

    /// The walk's last barycentric coordinates are the shape functions.
    /// Most particles stay in their cell from one step to the next: then
    /// only the values change (24 of the stencil's 40 bytes written).
    #[inline]
    fn relocate(&self, x: Vec2, cell: &mut CellId, stencil: &mut TriStencil) -> bool {
        match crate::locate::locate_with_values(self, x, Some(*cell)) {
            Some((c, l)) if c == *cell && c == stencil.gradients.0 => {
                stencil.values = l;
                true
            }
            Some((c, l)) => {
                *cell = c;
                *stencil = self.stencil_from(c, l);
                true
            }
            None => false,
        }
    }

    /// `N_i(x)` are the barycentric coordinates of `x` in `cell`; `∇N_i` the
    /// cell's constant gradients (see the module docs).
    #[inline]
    fn stencil(&self, cell: CellId, x: Vec2) -> TriStencil {
        self.stencil_from(cell, self.barycentric(cell, x))
    }

    fn gradient_table(&self) -> &[[Vec2; 3]] {
        &self.gradients
    }

    fn boundary_edges(&self) -> &[[NodeId; 2]] {
        &self.boundary_edges
    }

    fn min_height(&self) -> f64 {
        self.min_height
    }

    fn cell_area(&self, cell: CellId) -> f64 {
        self.areas[cell as usize]
    }

    fn centroid(&self, cell: CellId) -> Vec2 {
        TriMesh::centroid(self, cell)
    }

    fn linear(&self, cell: CellId, x: Vec2) -> Option<crate::Linear> {
        Some(crate::Linear {
            nodes: self.cells[cell as usize],
            values: self.barycentric(cell, x),
            gradients: self.gradients[cell as usize],
        })
    }

    fn unsplit(&self, node: NodeId) -> NodeId {
        TriMesh::unsplit(self, node)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_triangles() -> TriMesh {
        // Unit square split along (0,0)-(1,1); second cell given clockwise.
        let nodes = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        TriMesh::new(nodes, vec![[0, 1, 2], [0, 3, 2]]).unwrap()
    }

    /// Five passes a step read every particle's stencil: its size is
    /// memory traffic (docs/performance.md, item 9).
    #[test]
    fn a_stencil_is_forty_bytes() {
        assert_eq!(std::mem::size_of::<TriStencil>(), 40);
    }

    #[test]
    fn clockwise_cells_are_reoriented_ccw() {
        let m = two_triangles();
        for c in 0..2 {
            let p = m.cell_nodes(c);
            assert!(cross(p[1] - p[0], p[2] - p[0]) > 0.0, "cell {c} not CCW");
            assert!((m.cell_area(c) - 0.5).abs() < 1e-15);
        }
    }

    #[test]
    fn neighbour_i_is_across_edge_opposite_node_i() {
        let m = two_triangles();
        for c in 0..2u32 {
            let nb = m.neighbours(c);
            let shared: Vec<usize> = (0..3).filter(|&i| nb[i].is_some()).collect();
            assert_eq!(shared.len(), 1);
            let i = shared[0];
            let other = nb[i].unwrap();
            assert_eq!(other, 1 - c);
            // The node opposite the shared edge must not be in the other cell.
            let opp = m.cells()[c as usize][i];
            assert!(!m.cells()[other as usize].contains(&opp));
        }
    }

    #[test]
    fn boundary_edges_run_ccw_with_outward_normal() {
        let m = two_triangles();
        assert_eq!(m.boundary_edges().len(), 4);
        for &[a, b] in m.boundary_edges() {
            let (pa, pb) = (m.nodes()[a as usize], m.nodes()[b as usize]);
            let n = crate::outward_normal(pa, pb);
            // outward: the midpoint moved along n leaves the unit square centre further away
            let mid = (pa + pb) * 0.5;
            let c = Vec2::new(0.5, 0.5);
            assert!((mid + n * 0.1 - c).norm() > (mid - c).norm());
        }
        assert_eq!(m.boundary_nodes(), vec![0, 1, 2, 3]);
    }

    #[test]
    fn rejects_bad_input() {
        let nodes = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 0.0),
        ];
        assert!(matches!(
            TriMesh::new(nodes.clone(), vec![[0, 1, 2]]),
            Err(MeshError::DegenerateCell { cell: 0, .. })
        ));
        assert!(matches!(
            TriMesh::new(nodes.clone(), vec![[0, 1, 3]]),
            Err(MeshError::NodeOutOfRange {
                node: 3,
                node_count: 3,
                ..
            })
        ));
        assert!(matches!(
            TriMesh::new(nodes.clone(), vec![[0, 0, 1]]),
            Err(MeshError::DegenerateCell { .. })
        ));
        assert!(matches!(
            TriMesh::new(nodes, vec![]),
            Err(MeshError::NoCells)
        ));
        let bad = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(f64::NAN, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(matches!(
            TriMesh::new(bad, vec![[0, 1, 2]]),
            Err(MeshError::NonFiniteNode { node: 1, .. })
        ));
        // Three cells on one edge.
        let fan = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.5, 1.0),
            Vec2::new(0.5, -1.0),
            Vec2::new(0.5, 2.0),
        ];
        assert!(matches!(
            TriMesh::new(fan, vec![[0, 1, 2], [0, 3, 1], [0, 1, 4]]),
            Err(MeshError::NonManifoldEdge { a: 0, b: 1, .. })
        ));
    }

    #[test]
    fn min_height_and_stats_of_right_triangle() {
        // Legs 3 and 4, hypotenuse 5: altitude onto hypotenuse 12/5 = 2.4,
        // smallest angle atan(3/4) = 36.8699°.
        let nodes = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(0.0, 3.0),
        ];
        let m = TriMesh::new(nodes, vec![[0, 1, 2]]).unwrap();
        assert!((m.min_height() - 2.4).abs() < 1e-14);
        let s = m.stats();
        assert!((s.min_angle_deg - 36.869_897_645_844_02).abs() < 1e-10);
        assert!((s.max_edge - 5.0).abs() < 1e-14);
        assert!((s.area - 6.0).abs() < 1e-14);
        assert_eq!(s.to_string(), "3 nodes, 1 triangles, min angle 36.9°");
    }

    #[test]
    fn nodes_near_segment_sorted_by_arc_length() {
        let m = two_triangles();
        // Diagonal from (1,1) to (0,0): nodes 2 then 0; nodes 1, 3 are 0.707 away.
        assert_eq!(
            m.nodes_near_segment(Vec2::new(1.0, 1.0), Vec2::new(0.0, 0.0), 1e-9),
            vec![2, 0]
        );
        // Nodes 1 and 3 both project to t = 1/2 at distance √2/2: tie broken by id.
        assert_eq!(
            m.nodes_near_segment(Vec2::new(1.0, 1.0), Vec2::new(0.0, 0.0), 0.71),
            vec![2, 1, 3, 0]
        );
        assert!(m
            .nodes_near_segment(Vec2::new(1.0, 1.0), Vec2::new(0.0, 0.0), 0.70)
            .eq(&[2, 0]));
        let (lo, hi) = m.bounding_box();
        assert_eq!((lo, hi), (Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0)));
    }
}
