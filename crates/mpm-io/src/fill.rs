//! Filling a body's shape with particles: by sub-dividing the mesh
//! triangles that lie in it, or by a square lattice.

use mpm_mesh::polygon::point_in_loop as contains;
use mpm_mesh::seeding::{bounding_box, lattice_counts, lattice_in, per_triangle};
use mpm_mesh::{signed_area, Mesh, TriMesh, Vec2};

use crate::scenario::{FillSpec, ShapeSpec};

/// The most particles a filling source may release: a thousand times the
/// shipped silos', against a typo in a portion that would exhaust memory
/// over the run (a body's fill is measured against the machine's memory
/// instead, by `cost::fits_in_memory`).
pub const MAX_PARTICLES: f64 = 2.0e7;

/// About how many particles `fill` makes in `poly` on `mesh`
/// (`PerElement`: the cells whose centroid lies in the shape; `Spacing`:
/// the shape's area over the lattice cell), and how many lattice points a
/// `Spacing` fill tries (over the shape's bounding box). A grid of quads
/// is counted by its triangles: twice its particles, on the safe side.
pub fn estimated_count(mesh: &TriMesh, poly: &[Vec2], fill: FillSpec) -> (f64, f64) {
    match fill {
        FillSpec::PerElement(n) => {
            let nodes = mesh.nodes();
            let inside = mesh
                .cells()
                .iter()
                .filter(|t| {
                    let [a, b, c] = t.map(|k| nodes[k as usize]);
                    contains(poly, (a + b + c) / 3.0)
                })
                .count();
            let n = inside as f64 * f64::from(n) * f64::from(n);
            (n, n)
        }
        FillSpec::Spacing(h) => {
            let (lo, hi) = bounding_box(poly);
            let (nx, ny) = lattice_counts(hi - lo, h);
            (signed_area(poly).abs() / (h * h), nx as f64 * ny as f64)
        }
    }
}

pub use mpm_mesh::Seed;

/// The shape as a closed polygon (counter-clockwise or not).
pub fn shape_polygon(shape: &ShapeSpec) -> Vec<Vec2> {
    match shape {
        ShapeSpec::Rectangle { x, y } => vec![
            Vec2::new(x.0, y.0),
            Vec2::new(x.1, y.0),
            Vec2::new(x.1, y.1),
            Vec2::new(x.0, y.1),
        ],
        ShapeSpec::Polygon(pts) => pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
    }
}

/// Particle seeds for `fill` inside `poly` on the scene's triangles `tri`,
/// none inside `voids` (holes the shape covers, which have no cells).
pub fn seeds(tri: &TriMesh, poly: &[Vec2], voids: &[Vec<Vec2>], fill: FillSpec) -> Vec<Seed> {
    seeds_with(|poly, n| per_triangle(tri, poly, n), poly, voids, fill)
}

/// [`seeds`] with `per_element(poly, n)` the seeds of a `PerElement(n)`
/// fill (the cells of the mesh a run is on: `run_mesh::seeds_on`).
pub(crate) fn seeds_with(
    per_element: impl FnOnce(&[Vec2], usize) -> Vec<Seed>,
    poly: &[Vec2],
    voids: &[Vec<Vec2>],
    fill: FillSpec,
) -> Vec<Seed> {
    match fill {
        FillSpec::PerElement(n) => per_element(poly, n as usize),
        FillSpec::Spacing(h) => {
            let mut s = lattice_in(poly, h);
            s.retain(|s| !voids.iter().any(|v| contains(v, s.position)));
            s
        }
    }
}

/// The part of `poly` the mesh covers, cut into pieces: each `(area,
/// centroid)` of `poly` clipped to one triangle of `mesh` (holes are not
/// meshed, so they are left out). What a fill of `poly` would hold if the
/// mesh followed its outline: [`crate::build`] compares a body's seeded
/// volume with it (issue 34 item 9).
pub(crate) fn covered(mesh: &TriMesh, poly: &[Vec2]) -> Vec<(f64, Vec2)> {
    let (lo, hi) = bounding_box(poly);
    let nodes = mesh.nodes();
    let mut out = Vec::new();
    for tri in mesh.cells() {
        let mut t = tri.map(|k| nodes[k as usize]);
        let (tlo, thi) = (t[0].inf(&t[1]).inf(&t[2]), t[0].sup(&t[1]).sup(&t[2]));
        if thi.x < lo.x || thi.y < lo.y || tlo.x > hi.x || tlo.y > hi.y {
            continue;
        }
        if signed_area(&t) < 0.0 {
            t.swap(1, 2);
        }
        let piece = mpm_mesh::overlap::clip_to_convex(poly, &t);
        if piece.len() < 3 {
            continue;
        }
        let a = signed_area(&piece);
        if a.abs() <= 0.0 {
            continue;
        }
        // The centroid of a simple polygon from its signed area.
        let n = piece.len();
        let mut c = Vec2::zeros();
        for i in 0..n {
            let (p, q) = (piece[i], piece[(i + 1) % n]);
            c += (p + q) * (p.x * q.y - q.x * p.y);
        }
        out.push((a.abs(), c / (6.0 * a)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use mpm_mesh::structured::{rectangle, Diagonal};

    #[test]
    fn a_lattice_leaves_the_voids_empty() {
        let mesh = rectangle(0.0, 0.0, 1.0, 1.0, 2, 2, Diagonal::Alternating).unwrap();
        let square = |a: f64, b: f64| {
            vec![
                Vec2::new(a, a),
                Vec2::new(b, a),
                Vec2::new(b, b),
                Vec2::new(a, b),
            ]
        };
        let all = seeds(&mesh, &square(0.0, 1.0), &[], FillSpec::Spacing(0.1));
        let holed = seeds(
            &mesh,
            &square(0.0, 1.0),
            &[square(0.3, 0.7)],
            FillSpec::Spacing(0.1),
        );
        assert_eq!((all.len(), holed.len()), (100, 100 - 16));
    }

    #[test]
    fn the_covered_part_of_a_shape_is_its_area_and_centroid_within_the_mesh() {
        let mesh = rectangle(0.0, 0.0, 1.0, 1.0, 3, 3, Diagonal::Alternating).unwrap();
        // A triangle (clockwise) across many cells, half of it off the mesh.
        let poly = [
            Vec2::new(0.1, 0.1),
            Vec2::new(0.4, 1.5),
            Vec2::new(0.9, 0.1),
        ];
        let pieces = covered(&mesh, &poly);
        let area: f64 = pieces.iter().map(|p| p.0).sum();
        let moment: f64 = pieces.iter().map(|p| p.0 * p.1.x).sum();
        // Cut at y = 1: the part above is similar, scaled by 0.5/1.4.
        let whole = 0.5 * 0.8 * 1.4;
        let top = whole * (0.5f64 / 1.4).powi(2);
        assert!((area - (whole - top)).abs() < 1e-12, "{area}");
        // x̄ by parts: the whole triangle's less the top's, whose corners
        // are the apex and where its sides cross y = 1 (9/14 of the way).
        let f = 0.9 / 1.4;
        let x_apex_top = (0.4 + (0.1 + 0.3 * f) + (0.9 - 0.5 * f)) / 3.0;
        let x_whole = (0.1 + 0.4 + 0.9) / 3.0;
        let expected = (whole * x_whole - top * x_apex_top) / (whole - top);
        assert!(
            (moment / area - expected).abs() < 1e-12,
            "{}",
            moment / area
        );
    }
}
