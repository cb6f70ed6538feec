//! The area two simple polygons share: one is cut into triangles by ear
//! clipping, the other clipped to each triangle (Sutherland–Hodgman, which
//! a convex clip region allows for any simple subject). Two bodies of a
//! scenario that overlap would put material there twice
//! (docs/architecture.md, "Errors").

use crate::polygon::{bounds, signed_area};
use crate::tri_mesh::cross;
use crate::Vec2;

/// `points` counter-clockwise.
fn counter_clockwise(points: &[Vec2]) -> Vec<Vec2> {
    let mut p = points.to_vec();
    if p.len() > 1 && p.first() == p.last() {
        p.pop();
    }
    if signed_area(&p) < 0.0 {
        p.reverse();
    }
    p
}

/// Triangles that tile the simple polygon `points` (either orientation),
/// each counter-clockwise, by ear clipping (`O(n³)` at worst, for the few
/// points a scenario's shape has). Corners on a straight line are dropped
/// as they come; a polygon that is not simple gives what the clipping
/// reaches.
pub fn triangulate(points: &[Vec2]) -> Vec<[Vec2; 3]> {
    let mut p = counter_clockwise(points);
    let mut out = Vec::with_capacity(p.len().saturating_sub(2));
    while p.len() >= 3 {
        let n = p.len();
        let ear = (0..n).find(|&i| {
            let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
            cross(b - a, c - b) > 0.0
                && p.iter()
                    .all(|&x| x == a || x == b || x == c || !in_triangle(x, a, b, c))
        });
        match ear {
            Some(i) => {
                out.push([p[(i + n - 1) % n], p[i], p[(i + 1) % n]]);
                p.remove(i);
            }
            // No convex ear: drop a corner on a straight line, if any.
            None => match (0..n).find(|&i| {
                let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
                cross(b - a, c - b) == 0.0
            }) {
                Some(i) => {
                    p.remove(i);
                }
                None => break,
            },
        }
    }
    out
}

/// `x` in the closed counter-clockwise triangle `a b c`.
fn in_triangle(x: Vec2, a: Vec2, b: Vec2, c: Vec2) -> bool {
    cross(b - a, x - a) >= 0.0 && cross(c - b, x - b) >= 0.0 && cross(a - c, x - c) >= 0.0
}

/// The simple `subject` clipped to the counter-clockwise convex `clip`
/// (Sutherland–Hodgman); its signed area is that of the overlap, of the
/// subject's orientation (positive for a counter-clockwise subject).
pub fn clip_to_convex(subject: &[Vec2], clip: &[Vec2]) -> Vec<Vec2> {
    let mut out = subject.to_vec();
    for k in 0..clip.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[k], clip[(k + 1) % clip.len()]);
        let side = |x: Vec2| cross(b - a, x - a);
        let input = std::mem::take(&mut out);
        for i in 0..input.len() {
            let (p, q) = (input[i], input[(i + 1) % input.len()]);
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                out.push(p + (q - p) * (sp / (sp - sq)));
            }
        }
    }
    out
}

/// The area of the intersection of the simple polygons `a` and `b` (either
/// orientation): `0` for polygons that only touch.
pub fn overlap_area(a: &[Vec2], b: &[Vec2]) -> f64 {
    let ((alo, ahi), (blo, bhi)) = (bounds(a), bounds(b));
    if alo.x >= bhi.x || blo.x >= ahi.x || alo.y >= bhi.y || blo.y >= ahi.y {
        return 0.0;
    }
    let subject = counter_clockwise(a);
    triangulate(b)
        .iter()
        .map(|t| signed_area(&clip_to_convex(&subject, t)).max(0.0))
        .sum()
}
