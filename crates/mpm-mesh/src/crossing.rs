//! Whether a closed polygon is simple: no two of its edges meet except
//! neighbours at their shared corner. A self-intersecting outline, hole or
//! body is meshed or filled by the even–odd rule into something nobody
//! drew (docs/architecture.md, "Errors"), so the scenario builder refuses
//! it with the two edges this finds.

use crate::tri_mesh::cross;
use crate::Vec2;

/// Two edges of a closed polygon that meet where they should not. Each
/// edge is given by the indices of its end points in the polygon as
/// written (edge `(i, j)` runs from point `i` to point `j`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    pub first: (usize, usize),
    pub second: (usize, usize),
    /// A point the two edges share.
    pub at: Vec2,
}

impl Crossing {
    /// The end points of the first and the second edge.
    pub fn edges(&self, polygon: &[Vec2]) -> [[Vec2; 2]; 2] {
        let e = |(i, j): (usize, usize)| [polygon[i], polygon[j]];
        [e(self.first), e(self.second)]
    }
}

/// The distance from `x` to the segment `a–b`.
pub fn distance_to_segment(x: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        ((x - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (x - (a + d * t)).norm()
}

/// A point where the segments `p1–p2` and `q1–q2` meet (an end point of
/// one within `tol` of the other, or a proper crossing), if they do.
fn meeting(p1: Vec2, p2: Vec2, q1: Vec2, q2: Vec2, tol: f64) -> Option<Vec2> {
    for (x, a, b) in [(p1, q1, q2), (p2, q1, q2), (q1, p1, p2), (q2, p1, p2)] {
        if distance_to_segment(x, a, b) <= tol {
            return Some(x);
        }
    }
    let (r, s) = (p2 - p1, q2 - q1);
    let side = |a: Vec2, d: Vec2, x: Vec2| cross(d, x - a);
    let (d1, d2) = (side(q1, s, p1), side(q1, s, p2));
    let (d3, d4) = (side(p1, r, q1), side(p1, r, q2));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        let t = d1 / (d1 - d2);
        return Some(p1 + r * t);
    }
    None
}

/// The first pair of edges of the closed polygon `points` (either
/// orientation; a repeated closing point and repeated consecutive points
/// are ignored) that meet other than at the corner two neighbours share:
/// two edges that cross or touch, a corner that lies on another edge, a
/// corner visited twice, or two neighbours that fold back along each
/// other. `None` if the polygon is simple. Points closer than `1e-10` of
/// the polygon's size count as one. `O(n²)` in the number of points.
pub fn self_crossing(points: &[Vec2]) -> Option<Crossing> {
    let (lo, hi) = crate::polygon::bounds(points);
    let tol = 1e-10 * (hi - lo).norm();
    if !tol.is_finite() {
        return None; // non-finite points are refused on their own
    }
    // The corners as indices into `points`, without repeats.
    let mut corners: Vec<usize> = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        if corners.last().is_none_or(|&k| (points[k] - p).norm() > tol) {
            corners.push(i);
        }
    }
    while corners.len() > 1 && (points[corners[0]] - points[*corners.last()?]).norm() <= tol {
        corners.pop();
    }
    let n = corners.len();
    if n < 3 {
        return None; // too few points is refused on its own
    }
    let edge = |k: usize| (corners[k], corners[(k + 1) % n]);
    let at = |(i, j): (usize, usize)| (points[i], points[j]);
    for a in 0..n {
        for b in a + 1..n {
            let (ea, eb) = (edge(a), edge(b));
            let ((p1, p2), (q1, q2)) = (at(ea), at(eb));
            let hit = if b == a + 1 {
                // Neighbours share p2 = q1: they fold back if one's far
                // end lies on the other.
                fold(p2, p1, q2, tol)
            } else if a == 0 && b == n - 1 {
                // The closing edge and the first share q2 = p1.
                fold(p1, p2, q1, tol)
            } else {
                meeting(p1, p2, q1, q2, tol)
            };
            if let Some(at) = hit {
                return Some(Crossing {
                    first: ea,
                    second: eb,
                    at,
                });
            }
        }
    }
    None
}

/// Two edges from the shared corner `v` to `a` and to `b` overlap if `b`
/// lies on `v–a` or `a` on `v–b` (within `tol`): where the overlap ends.
fn fold(v: Vec2, a: Vec2, b: Vec2, tol: f64) -> Option<Vec2> {
    if distance_to_segment(b, v, a) <= tol {
        Some(b)
    } else if distance_to_segment(a, v, b) <= tol {
        Some(a)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(p: &[(f64, f64)]) -> Vec<Vec2> {
        p.iter().map(|&(x, y)| Vec2::new(x, y)).collect()
    }

    #[test]
    fn a_bow_tie_crosses_at_its_waist() {
        let p = pts(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]);
        let c = self_crossing(&p).expect("a bow-tie crosses itself");
        assert_eq!((c.first, c.second), ((0, 1), (2, 3)));
        assert!((c.at - Vec2::new(0.5, 0.5)).norm() < 1e-12);
        assert_eq!(c.edges(&p)[1], [p[2], p[3]]);
    }

    #[test]
    fn a_corner_touching_another_edge_is_not_simple() {
        // The corner (1, 0) of the notch lies on the bottom edge.
        let p = pts(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (1.0, 0.0), (0.0, 2.0)]);
        let c = self_crossing(&p).expect("the notch touches the bottom");
        assert_eq!(c.at, Vec2::new(1.0, 0.0));
        assert_eq!(c.first, (0, 1));
        // A corner visited twice (two squares meeting at a point).
        let p = pts(&[
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (2.0, 2.0),
            (1.0, 2.0),
            (1.0, 1.0),
            (0.0, 1.0),
        ]);
        assert_eq!(self_crossing(&p).unwrap().at, Vec2::new(1.0, 1.0));
    }

    #[test]
    fn collinear_edges_that_overlap_are_not_simple() {
        // Neighbours folding back: (2, 0) → (1, 0) runs back along the
        // first edge.
        let p = pts(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        let c = self_crossing(&p).expect("the spike folds back");
        assert_eq!((c.first, c.second), ((0, 1), (1, 2)));
        // Two edges apart that lie on one line and overlap.
        let p = pts(&[
            (0.0, 0.0),
            (3.0, 0.0),
            (3.0, 1.0),
            (2.0, 1.0),
            (2.0, 0.0),
            (1.0, 0.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]);
        assert!(self_crossing(&p).is_some());
    }

    #[test]
    fn simple_polygons_pass() {
        // A concave L, either orientation, with a repeated closing point.
        let mut l = pts(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
            (0.0, 0.0),
        ]);
        assert_eq!(self_crossing(&l), None);
        l.reverse();
        assert_eq!(self_crossing(&l), None);
        // Collinear neighbours that continue (a point on a straight side)
        // and collinear edges apart that do not overlap (a notch on x = 0).
        let p = pts(&[
            (0.0, -1.0),
            (1.0, -1.0),
            (1.0, 2.0),
            (0.0, 2.0),
            (0.0, 1.0),
            (0.5, 0.5),
            (0.0, 0.0),
        ]);
        assert_eq!(self_crossing(&p), None);
        let p = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 1.0)]);
        assert_eq!(self_crossing(&p), None);
        // A triangle, and a repeated point inside the list.
        assert_eq!(
            self_crossing(&pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)])),
            None
        );
    }
}
