//! Wall nodes on a fixed mesh: which nodes a wall polyline acts on, with
//! their normals, tributary lengths and arc lengths.
//!
//! # Wall edges
//!
//! Walls lie on the mesh boundary (outline, holes, and partitions split with
//! [`mpm_mesh::split_along`]). A boundary edge `a → b` belongs to the wall
//! when `a`, `b` and its midpoint are all within `tol` of the polyline. Its
//! outward normal `(dy, −dx)/ℓ` (the boundary runs counter-clockwise, the
//! domain on its left) points from the granular body into the wall, so a
//! wall needs no side: both faces of a split partition are found, each with
//! its own normal.
//!
//! # Wall nodes and the corner rule
//!
//! Each node of a wall edge gets half of each adjacent wall edge's length
//! (`ℓ_I = ∫ N_I ds`, the tributary length). Where a node has two adjacent
//! wall edges, one ending and one starting there:
//!
//! - if their normals differ by at most [`CORNER_ANGLE_DEG`] (20°) — a
//!   polyline discretising a smooth curve — the node gets **one** entry with
//!   the length-weighted mean normal `(ℓ₁ n₁ + ℓ₂ n₂)/|ℓ₁ n₁ + ℓ₂ n₂|` and
//!   length `(ℓ₁ + ℓ₂)/2` ([`Corner::None`]);
//! - otherwise it is a true corner (a bin's bottom corner, a hopper
//!   transition, the tip of a partition) and the node gets **two** entries,
//!   one per side, each with that side's edge normal and half-length, the
//!   incoming edge's first ([`Corner::Convex`] when the boundary turns left
//!   there, i.e. the material's interior angle is below 180°, else
//!   [`Corner::Reflex`]). The two entries share the node, so
//!   [`crate::SharedNodes`] enforces their normals first, then their
//!   friction, and the node ends with no velocity into either wall. Two sequential
//!   half-plane projections give exactly the corner's feasible cone when
//!   the normals are at most 90° apart (interior angle ≥ 90°); at a sharper
//!   convex corner the second may leave a small velocity into the first
//!   wall. At a reflex corner (the corner of an insert, seen from the
//!   material; a partition's tip, 360°) the pair keeps the node out of both
//!   half-planes, which is stricter than the geometry (the material could
//!   move past the corner) but never lets it into the wall.
//!
//! A node with one wall edge (the end of an open polyline) gets one entry
//! with that edge's normal and half-length; where two walls given as
//! separate polylines meet, each wall enforces its own side, and the node
//! is shared: normals first, as at a corner of one wall. Nodes with
//! more than two wall edges (pinched boundaries) get one entry per edge.
//!
//! Entries are sorted by their arc length `s` along the polyline (the
//! distance from its first point along it to the node's closest point).
//!
//! # Tributary area
//!
//! For tractions `σ_N = F_cN/A`, `τ = F_T/A` (docs/equations.md §Frictional wall
//! contact): `A = ℓ × 1 m` in plane strain; in axisymmetry
//! `A = 2π ℓ x̄` with `x̄ = ∫ N_I x ds / ∫ N_I ds` the entry's ring radius
//! ([`WallNode::ring_radius`]). `x̄ = x_I` on a wall parallel to the axis;
//! on a floor it is the consistent ring area (`2π ℓ x̄ = ∫ N_I 2π x ds`),
//! which stays positive at a node on the axis (`x̄ = h/3` there) where
//! `2π x_I ℓ` would vanish. The area is computed once, by
//! [`Kinematics::tributary_area`] for the kinematics `K` of
//! [`wall_nodes::<K>`](wall_nodes), and kept in [`WallNode::area`]: laws
//! (e.g. an adhesion `c A`) and tractions read it without knowing `K`.

use std::collections::BTreeMap;

use mpm_mesh::{cross, ring_moment, Coverage, Kinematics, Mesh, NodeId, Polyline, TriMesh, Vec2};

use crate::WallError;

/// Normals differing by more than this make a node a corner (module docs).
pub const CORNER_ANGLE_DEG: f64 = 20.0;

/// Whether a [`WallNode`] entry is one side of a corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Corner {
    /// The node's only entry on this wall.
    None,
    /// One of two entries at a corner where the boundary turns left (the
    /// material's interior angle is below `180° − CORNER_ANGLE_DEG`).
    Convex,
    /// One of two entries at a corner where the boundary turns right (the
    /// interior angle is above `180° + CORNER_ANGLE_DEG`: insert corners,
    /// partition tips), or of several at a pinched node.
    Reflex,
}

/// A mesh node on a wall (one entry per side at a corner; module docs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallNode {
    /// The mesh node.
    pub node: NodeId,
    /// Outward unit normal, from the granular body into the wall.
    pub normal: Vec2,
    /// Tributary wall length `∫ N_I ds` (half of each adjacent wall edge).
    pub length: f64,
    /// Arc length `s` along the wall polyline from its first point.
    pub arc_length: f64,
    /// The node's position.
    pub position: Vec2,
    /// Mean radius `∫ N_I x ds / ∫ N_I ds` of the tributary wall, for the
    /// axisymmetric ring area (module docs).
    pub ring_radius: f64,
    /// Tributary wall area `K::tributary_area(length, ring_radius)`:
    /// `length × 1 m` (plane strain) or `2π × length × ring_radius`
    /// (axisymmetric; module docs), fixed when the node is found.
    pub area: f64,
    /// Whether the entry is one side of a corner.
    pub corner: Corner,
}

impl WallNode {
    /// The entry of `node` at `position` with tributary `length` and ring
    /// radius `ring_radius`, its area from the kinematics `K`.
    pub fn new<K: Kinematics>(
        node: NodeId,
        position: Vec2,
        normal: Vec2,
        length: f64,
        ring_radius: f64,
        arc_length: f64,
        corner: Corner,
    ) -> WallNode {
        WallNode {
            node,
            normal,
            length,
            arc_length,
            position,
            ring_radius,
            area: K::tributary_area(length, ring_radius),
            corner,
        }
    }

    /// A lone entry with unit tributary length and area (1 m × 1 m, node 0
    /// at the origin): for driving a [`crate::ContactLaw`] on its own, in
    /// tests and single-node studies.
    pub fn unit(normal: Vec2) -> WallNode {
        WallNode {
            node: 0,
            normal,
            length: 1.0,
            arc_length: 0.0,
            position: Vec2::zeros(),
            ring_radius: 0.0,
            area: 1.0,
            corner: Corner::None,
        }
    }
}

/// A boundary edge on the wall.
struct WallEdge {
    a: NodeId,
    b: NodeId,
    length: f64,
    normal: Vec2,
}

/// Finds the wall nodes of `polyline` (open; repeat the first point to
/// close it) on `mesh`, with the corner rule of the module docs and the
/// tributary areas of kinematics `K`.
///
/// Errors: fewer than 2 points, non-finite points or `tol`, no boundary
/// edge on the polyline, or a polyline segment only partly covered by
/// boundary edges (part of the wall is not on the mesh boundary).
pub fn wall_nodes<K: Kinematics>(
    mesh: &TriMesh,
    polyline: &[Vec2],
    tol: f64,
) -> Result<Vec<WallNode>, WallError> {
    if polyline.len() < 2 {
        return Err(WallError::TooFewPoints {
            count: polyline.len(),
        });
    }
    if let Some((index, p)) = polyline
        .iter()
        .enumerate()
        .find(|(_, p)| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(WallError::NonFinitePoint {
            index,
            x: p.x,
            y: p.y,
        });
    }
    if !(tol.is_finite() && tol > 0.0) {
        return Err(WallError::InvalidTolerance { tol });
    }
    let line = Polyline::new(polyline);
    let xs = mesh.nodes();

    let mut edges = Vec::new();
    let mut covered = Coverage::new(&line);
    for &[a, b] in mesh.boundary_edges() {
        let (pa, pb) = (xs[a as usize], xs[b as usize]);
        let Some(seg) = line.edge_segment(pa, pb, tol) else {
            continue;
        };
        covered.add(&line, seg, pa, pb);
        edges.push(WallEdge {
            a,
            b,
            length: (pb - pa).norm(),
            normal: mpm_mesh::outward_normal(pa, pb),
        });
    }
    if edges.is_empty() {
        let (p0, p1) = (polyline[0], polyline[polyline.len() - 1]);
        return Err(WallError::NoBoundaryEdges {
            x0: p0.x,
            y0: p0.y,
            x1: p1.x,
            y1: p1.y,
            tol,
        });
    }
    if let Some(g) = covered.first_gap(&line, tol) {
        return Err(WallError::PartlyOffBoundary {
            segment: g.segment,
            x0: g.a.x,
            y0: g.a.y,
            x1: g.b.x,
            y1: g.b.y,
            length: g.length,
            covered: g.covered,
        });
    }

    // Edges at each node: (edge, the node is the edge's end `b`).
    let mut at_node: BTreeMap<NodeId, Vec<(usize, bool)>> = BTreeMap::new();
    for (i, e) in edges.iter().enumerate() {
        at_node.entry(e.a).or_default().push((i, false));
        at_node.entry(e.b).or_default().push((i, true));
    }
    let cos_corner = CORNER_ANGLE_DEG.to_radians().cos();
    let mut out: Vec<(WallNode, usize)> = Vec::new();
    for (&node, list) in &at_node {
        let x = xs[node as usize];
        let s = line.project(x).1;
        let other = |e: &WallEdge| xs[if e.a == node { e.b } else { e.a } as usize];
        // ∫ N_I x ds over one edge.
        let moment = |e: &WallEdge| ring_moment(x, other(e));
        let entry = |normal: Vec2, length: f64, moment: f64, corner: Corner| {
            WallNode::new::<K>(node, x, normal, length, moment / length, s, corner)
        };
        let single =
            |e: &WallEdge, corner: Corner| entry(e.normal, 0.5 * e.length, moment(e), corner);
        match list.as_slice() {
            [(i, _)] => out.push((single(&edges[*i], Corner::None), 0)),
            [(i, ei), (j, ej)] if ei != ej => {
                // Incoming edge (node is its end) first.
                let (e_in, e_out) = if *ei {
                    (&edges[*i], &edges[*j])
                } else {
                    (&edges[*j], &edges[*i])
                };
                if e_in.normal.dot(&e_out.normal) >= cos_corner {
                    let sum = e_in.normal * e_in.length + e_out.normal * e_out.length;
                    out.push((
                        entry(
                            sum.normalize(),
                            0.5 * (e_in.length + e_out.length),
                            moment(e_in) + moment(e_out),
                            Corner::None,
                        ),
                        0,
                    ));
                } else {
                    // Outward normals n = R(d) with R a rotation by −90°, so
                    // n_in × n_out = d_in × d_out: > 0 for a left turn (a
                    // convex corner); exactly 0 at a partition tip, where
                    // the edges run back over the same nodes.
                    let corner = if cross(e_in.normal, e_out.normal) > 0.0 {
                        Corner::Convex
                    } else {
                        Corner::Reflex
                    };
                    out.push((single(e_in, corner), 0));
                    out.push((single(e_out, corner), 1));
                }
            }
            many => {
                for (k, (i, _)) in many.iter().enumerate() {
                    out.push((single(&edges[*i], Corner::Reflex), k));
                }
            }
        }
    }
    out.sort_by(|(p, k), (q, l)| {
        p.arc_length
            .total_cmp(&q.arc_length)
            .then(p.node.cmp(&q.node))
            .then(k.cmp(l))
    });
    Ok(out.into_iter().map(|(w, _)| w).collect())
}
