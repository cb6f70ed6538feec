//! Point location: a barycentric walk from a hint cell, with a bucket-grid
//! fallback.
//!
//! # Walk
//!
//! With barycentric coordinates `λ_i(x) = N_i(x)` of `x` in cell `c`
//! ([`TriMesh::barycentric`]), `x ∈ c` iff `min_i λ_i ≥ 0`. Otherwise `x` lies
//! beyond every edge `i` with `λ_i < 0` (edge `i` is opposite node `i`), and
//! the walk steps to the neighbour across the edge with the most negative
//! `λ_i` that has a neighbour. A point is accepted when
//! `min_i λ_i ≥ −LOCATE_TOL`, so points on edges and nodes (and within
//! round-off of them) are found. The walk gives up — and location falls
//! back to the bucket grid — when every offending edge is a boundary edge
//! (`x` is outside the mesh, or beyond a re-entrant corner of a non-convex
//! domain) or after [`MAX_WALK_STEPS`] steps (a far hint, where the grid is
//! cheaper; it also bounds the rare cycles of the walk on non-Delaunay
//! meshes).
//!
//! # Fallback
//!
//! The bucket of `x` lists the cells whose bounding box overlaps it; the one
//! with the largest `min_i λ_i` is taken (lowest id on ties), if that value
//! is `≥ −LOCATE_TOL`; the search stops early at a cell with
//! `min_i λ_i > 10⁻⁶` (clearly inside it, hence in no other cell). Points outside the grid box, NaN or infinite return
//! `None`.

use crate::{CellId, TriMesh, Vec2};

/// Tolerance on barycentric coordinates (dimensionless): a point is in a
/// cell when `min_i λ_i ≥ −LOCATE_TOL`, i.e. within `LOCATE_TOL · h` of it.
pub const LOCATE_TOL: f64 = 1e-10;

/// Barycentric margin beyond which the bucket search stops at a candidate.
const CLEARLY_INSIDE: f64 = 1e-6;

/// Steps the walk may take before the bucket grid takes over.
pub const MAX_WALK_STEPS: usize = 64;

/// How a walk ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WalkOutcome {
    /// `x` lies in this cell (within [`LOCATE_TOL`]).
    Found(CellId),
    /// `x` lies beyond boundary edges of this cell only.
    Boundary(CellId),
    /// [`MAX_WALK_STEPS`] were taken without reaching `x`.
    NotConverged,
}

#[inline]
fn argmin(l: [f64; 3]) -> (usize, f64) {
    let mut k = 0;
    for i in 1..3 {
        if l[i] < l[k] {
            k = i;
        }
    }
    (k, l[k])
}

/// Walks from `start` towards `x` through cell neighbours (see the module
/// docs). `x` must be finite and `start` a valid cell.
pub fn walk(mesh: &TriMesh, x: Vec2, start: CellId) -> WalkOutcome {
    walk_with_values(mesh, x, start).0
}

/// [`walk`], with the barycentric coordinates of `x` in the cell it ended
/// in (for `Found`: the shape functions there).
#[inline]
pub fn walk_with_values(mesh: &TriMesh, x: Vec2, start: CellId) -> (WalkOutcome, [f64; 3]) {
    let mut c = start;
    let mut l = [0.0; 3];
    for _ in 0..MAX_WALK_STEPS {
        l = mesh.barycentric(c, x);
        // `min λ ≥ −tol`, without the branches of an argmin: most walks
        // end in their first cell, and which coordinate is least is a coin
        // toss the branch predictor loses.
        if l.iter()
            .fold(true, |inside, &li| inside & (li >= -LOCATE_TOL))
        {
            return (WalkOutcome::Found(c), l);
        }
        let nb = mesh.neighbours[c as usize];
        // Most negative coordinate whose edge has a neighbour.
        let mut next = None;
        let mut best = -LOCATE_TOL;
        for i in 0..3 {
            if l[i] < best {
                if let Some(n) = nb[i] {
                    best = l[i];
                    next = Some(n);
                }
            }
        }
        match next {
            Some(n) => c = n,
            None => return (WalkOutcome::Boundary(c), l),
        }
    }
    (WalkOutcome::NotConverged, l)
}

/// The cell containing `x` among the bucket grid's candidates (see the
/// module docs), or `None`.
pub fn locate_in_buckets(mesh: &TriMesh, x: Vec2) -> Option<CellId> {
    let candidates = mesh.grid.candidates(x)?;
    let mut best: Option<(CellId, f64)> = None;
    for &c in candidates {
        let (_, lmin) = argmin(mesh.barycentric(c, x));
        // Strict `>` keeps the lowest id on ties (candidates are ascending).
        if lmin >= -LOCATE_TOL && best.is_none_or(|(_, b)| lmin > b) {
            best = Some((c, lmin));
            if lmin > CLEARLY_INSIDE {
                // Deep inside a cell: no other cell of a conforming mesh can
                // come within LOCATE_TOL of x, so stop looking.
                break;
            }
        }
    }
    best.map(|(c, _)| c)
}

/// Locates `x`: walk from `hint` if given (and valid), else or on failure the
/// bucket grid. `None` if `x` is outside the mesh or not finite.
pub fn locate(mesh: &TriMesh, x: Vec2, hint: Option<CellId>) -> Option<CellId> {
    locate_with_values(mesh, x, hint).map(|(c, _)| c)
}

/// [`locate`], with the barycentric coordinates of `x` in the cell found.
#[inline]
pub fn locate_with_values(
    mesh: &TriMesh,
    x: Vec2,
    hint: Option<CellId>,
) -> Option<(CellId, [f64; 3])> {
    if !(x.x.is_finite() && x.y.is_finite()) {
        return None;
    }
    if let Some(h) = hint.filter(|&h| (h as usize) < mesh.cells.len()) {
        if let (WalkOutcome::Found(c), l) = walk_with_values(mesh, x, h) {
            return Some((c, l));
        }
    }
    locate_in_buckets(mesh, x).map(|c| (c, mesh.barycentric(c, x)))
}

/// Brute force over all cells, for tests and checks: every cell with
/// `min_i λ_i ≥ −tol`.
pub fn cells_containing(mesh: &TriMesh, x: Vec2, tol: f64) -> Vec<CellId> {
    (0..mesh.cells.len() as CellId)
        .filter(|&c| argmin(mesh.barycentric(c, x)).1 >= -tol)
        .collect()
}
