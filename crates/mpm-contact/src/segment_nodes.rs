//! Wall nodes along a straight line through the mesh: an interior line
//! (e.g. across an outlet) that is no part of the mesh boundary, so
//! [`crate::wall_nodes()`] cannot find it — a gate.
//!
//! The nodes within `tol` of the segment `a → b`, in order along it, make
//! one chain: each gets half of each adjacent chain segment's length
//! (`ℓ_I = ∫ N_I ds`) and the ring radius `x̄ = ∫ N_I x ds / ℓ_I` of
//! [`mpm_mesh::ring_moment`] (docs/equations.md §Frictional wall contact),
//! so its area is the same [`Kinematics::tributary_area`] as on a boundary
//! wall. Its normal is that of a boundary edge run from `a` to `b`,
//! `(dy, −dx)/ℓ`: the wall holds the material on the left of `a → b` (a
//! gate drawn left to right holds the material above it). No corner rule:
//! the line is straight. The arc length is the distance from `a`.

use mpm_mesh::{ring_moment, Kinematics, Mesh, TriMesh, Vec2};

use crate::{Corner, WallError, WallNode};

/// The wall nodes of the straight segment `a → b` through `mesh` (module
/// docs), with the tributary areas of kinematics `K`.
///
/// Errors: fewer than two mesh nodes within `tol` of the segment.
pub fn segment_nodes<K: Kinematics>(
    mesh: &TriMesh,
    a: Vec2,
    b: Vec2,
    tol: f64,
) -> Result<Vec<WallNode>, WallError> {
    let ids = mesh.nodes_near_segment(a, b, tol);
    if ids.len() < 2 {
        return Err(WallError::SegmentMissesMesh {
            count: ids.len(),
            x0: a.x,
            y0: a.y,
            x1: b.x,
            y1: b.y,
            tol,
        });
    }
    let normal = mpm_mesh::outward_normal(a, b);
    let x: Vec<Vec2> = ids.iter().map(|&i| mesh.nodes()[i as usize]).collect();
    Ok((0..ids.len())
        .map(|k| {
            let (mut length, mut moment) = (0.0, 0.0);
            for j in [k.wrapping_sub(1), k + 1] {
                if let Some(&other) = x.get(j) {
                    length += 0.5 * (other - x[k]).norm();
                    moment += ring_moment(x[k], other);
                }
            }
            let s = (x[k] - a).norm();
            WallNode::new::<K>(
                ids[k],
                x[k],
                normal,
                length,
                moment / length,
                s,
                Corner::None,
            )
        })
        .collect())
}
