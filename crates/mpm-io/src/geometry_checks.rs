//! Checks of what a scenario draws, before it is meshed or filled: a
//! polygon must not cross itself (a mesh outline or hole, a body's shape,
//! a silo insert), a body must lie in the mesh (except over the holes it
//! may cover on purpose) and two bodies must not overlap. The geometry is
//! `mpm_mesh`'s ([`mpm_mesh::self_crossing`], [`mpm_mesh::reach_outside`],
//! [`mpm_mesh::overlap_area`]); here each refusal gets its key path and a
//! sentence in the scenario's words (docs/architecture.md, "Errors").

use mpm_mesh::{overlap_area, reach_outside, self_crossing, TriMesh, Vec2};

use crate::coords::{points, tolerance};
use crate::error::BuildError;
use crate::locate::KeyPath;
use crate::scenario::Point;

/// `x` with four decimals and no trailing zeros (`0.8` for
/// `0.7999999999999998`), or in scientific notation below `1e-3` and from
/// `1e6`.
pub(crate) fn short(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        return format!("{x:.3e}");
    }
    if x.abs() >= 1e6 || !x.is_finite() {
        return format!("{x:e}");
    }
    let s = format!("{x:.4}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn pair(p: Vec2) -> String {
    format!("({}, {})", short(p.x), short(p.y))
}

/// How a polygon's corners are named in a refusal: by their index in the
/// list the scenario wrote, or by coordinates alone (a polygon a silo
/// makes).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Corners {
    Numbered,
    Unnumbered,
}

/// The closed polygon `name` (written at `at`) must not cross itself.
pub(crate) fn check_simple(
    polygon: &[Point],
    at: &KeyPath,
    name: &str,
    corners: Corners,
) -> Result<(), BuildError> {
    let p = points(polygon);
    let Some(c) = self_crossing(&p) else {
        return Ok(());
    };
    let edge = |(i, j): (usize, usize)| match corners {
        Corners::Numbered => format!("from point {i} {} to point {j} {}", pair(p[i]), pair(p[j])),
        Corners::Unnumbered => format!("{}–{}", pair(p[i]), pair(p[j])),
    };
    Err(BuildError::at(
        at.clone(),
        format!(
            "{name} crosses itself: its edge {} meets its edge {} at {}; order the points along \
             the boundary so that edges meet only at the corners they share",
            edge(c.first),
            edge(c.second),
            pair(c.at)
        ),
    ))
}

/// The body at `at` (its outline `polygon`) must lie in `mesh`; it may
/// cover `voids` (holes and inserts the material flows round).
pub(crate) fn check_inside(
    mesh: &TriMesh,
    polygon: &[Vec2],
    voids: &[Vec<Vec2>],
    at: &KeyPath,
) -> Result<(), BuildError> {
    let Some(r) = reach_outside(mesh, polygon, voids, tolerance(mesh)) else {
        return Ok(());
    };
    let how_far = if r.distance.is_finite() {
        format!("{} m", short(r.distance))
    } else {
        "far".into()
    };
    Err(BuildError::at(
        at.clone(),
        format!(
            "{at}: its shape reaches {how_far} outside the mesh (at {}): only the part inside would \
             be filled, while its initial stress counts the whole shape; make the shape fit the \
             mesh, or the mesh cover the shape",
            pair(r.at)
        ),
    ))
}

/// Bodies (outline and entry) must not overlap: the material they share
/// would be there twice. Refused at the later body of the first pair that
/// shares more than a millionth of the smaller one's area.
pub(crate) fn check_apart(bodies: &[(Vec<Vec2>, KeyPath)]) -> Result<(), BuildError> {
    for (j, (b, at_b)) in bodies.iter().enumerate() {
        let area_b = mpm_mesh::signed_area(b).abs();
        for (a, at_a) in &bodies[..j] {
            let area_a = mpm_mesh::signed_area(a).abs();
            let shared = overlap_area(a, b);
            if shared > 1e-6 * area_a.min(area_b) {
                return Err(BuildError::at(
                    at_b.clone(),
                    format!(
                        "{at_b} overlaps {at_a} over {} m² ({} % of {at_b}): the material there \
                         would be counted twice; move them apart, or make one body of the two",
                        short(shared),
                        short(100.0 * shared / area_b)
                    ),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_drop_trailing_zeros() {
        assert_eq!(short(0.7999999999999998), "0.8");
        assert_eq!(short(3.0), "3");
        assert_eq!(short(-0.0), "0");
        assert_eq!(short(0.125), "0.125");
        assert_eq!(short(1.0e-6), "1.000e-6");
        assert_eq!(short(1.0e300), "1e300");
    }
}
