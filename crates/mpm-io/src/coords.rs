//! Scenario coordinates as the mesh's vectors, and the tolerance that
//! matches nodes to them: taken by the checks (geometry_checks), the
//! builders (scene, scene_mesh, walls) and the wiring (build) alike, so
//! below all of them.

use mpm_mesh::{TriMesh, Vec2};

/// The points `p` of a scenario (`(x, y)` pairs, its `Point`s) as vectors.
pub(crate) fn points(p: &[(f64, f64)]) -> Vec<Vec2> {
    p.iter().map(|&(x, y)| Vec2::new(x, y)).collect()
}

/// A tolerance for matching nodes to regions: a millionth of the mesh size.
pub(crate) fn tolerance(mesh: &TriMesh) -> f64 {
    let (lo, hi) = mesh.bounding_box();
    1e-6 * (hi - lo).norm()
}
