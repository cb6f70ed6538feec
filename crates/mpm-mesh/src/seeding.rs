//! Particle seeds: the positions a body's particles start at and the area
//! of the section each one stands for (a ring's volume in axisymmetry is
//! the kinematics' business, not the seed's).
//!
//! - [`lattice`]: the one rectangular lattice every fill uses — `n × n`
//!   points in each cell of a box whose centre passes a test (a
//!   `Spacing(h)` fill of a shape, a `PerElement(n)` fill of a grid of
//!   quads, an inflow's block).
//! - [`lattice_in`]: the square lattice of spacing `h` over a polygon's
//!   bounding box, clipped to the polygon.
//! - [`per_triangle`]: `n²` points in each triangle of a mesh whose
//!   centroid lies in a polygon.

use crate::polygon::point_in_loop;
use crate::{Mesh, TriMesh, Vec2};

/// A particle position and the area of the section it represents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seed {
    /// Where the particle starts (m).
    pub position: Vec2,
    /// The area of the section it stands for (m²).
    pub area: f64,
}

/// The cells of a lattice of spacing `h` across a box of size `extent`:
/// `round(extent / h)` along each axis, at least one.
pub fn lattice_counts(extent: Vec2, h: f64) -> (usize, usize) {
    let count = |l: f64| (l / h).round().max(1.0) as usize;
    (count(extent.x), count(extent.y))
}

/// `per_side × per_side` seeds in each of the `nx × ny` cells of size
/// `cell` from `origin` (row by row from the bottom, left to right) whose
/// centre passes `keep`: at the centres of the cell's `per_side²` equal
/// sub-cells, each with the sub-cell's area. Cell `(i, j)`'s sub-cell
/// `(a, b)` lies at `origin + ((i + (a + ½)/n) c_x, (j + (b + ½)/n) c_y)`.
pub fn lattice(
    origin: Vec2,
    cell: Vec2,
    (nx, ny): (usize, usize),
    per_side: usize,
    keep: impl Fn(Vec2) -> bool,
) -> Vec<Seed> {
    let nf = per_side as f64;
    let area = cell.x * cell.y / (nf * nf);
    let at = |u: f64, v: f64| origin + Vec2::new(u * cell.x, v * cell.y);
    let mut out = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (fi, fj) = (i as f64, j as f64);
            if !keep(at(fi + 0.5, fj + 0.5)) {
                continue;
            }
            for b in 0..per_side {
                for a in 0..per_side {
                    out.push(Seed {
                        position: at(fi + (a as f64 + 0.5) / nf, fj + (b as f64 + 0.5) / nf),
                        area,
                    });
                }
            }
        }
    }
    out
}

/// The lower-left and upper-right corners of `poly`'s bounding box.
pub fn bounding_box(poly: &[Vec2]) -> (Vec2, Vec2) {
    let (mut lo, mut hi) = (poly[0], poly[0]);
    for p in poly {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

/// Cell centres of the square lattice of spacing `h` from the lower-left
/// corner of `poly`'s bounding box ([`lattice_counts`] cells across it)
/// that lie in `poly`, each with `h²`.
pub fn lattice_in(poly: &[Vec2], h: f64) -> Vec<Seed> {
    let (lo, hi) = bounding_box(poly);
    lattice(lo, Vec2::new(h, h), lattice_counts(hi - lo, h), 1, |p| {
        point_in_loop(poly, p)
    })
}

/// `n²` seeds in each triangle of `mesh` whose centroid lies in `poly`,
/// at the centroids of its `n²` congruent sub-triangles, each with
/// `A / n²`.
pub fn per_triangle(mesh: &TriMesh, poly: &[Vec2], n: usize) -> Vec<Seed> {
    let nodes = mesh.nodes();
    let nf = n as f64;
    let mut out = Vec::new();
    for (c, tri) in mesh.cells().iter().enumerate() {
        let [a, b, d] = tri.map(|k| nodes[k as usize]);
        if !point_in_loop(poly, (a + b + d) / 3.0) {
            continue;
        }
        let area = mesh.cell_area(c as u32) / (nf * nf);
        let at = |u: f64, v: f64| a + (b - a) * u + (d - a) * v;
        for i in 0..n {
            for j in 0..n - i {
                let (fi, fj) = (i as f64, j as f64);
                out.push(Seed {
                    position: at((3.0 * fi + 1.0) / (3.0 * nf), (3.0 * fj + 1.0) / (3.0 * nf)),
                    area,
                });
                if i + j + 2 <= n {
                    out.push(Seed {
                        position: at((3.0 * fi + 2.0) / (3.0 * nf), (3.0 * fj + 2.0) / (3.0 * nf)),
                        area,
                    });
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structured::{rectangle, Diagonal};

    #[test]
    fn a_lattice_counts_points_in_a_triangle() {
        let poly = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        let s = lattice_in(&poly, 0.1);
        // Centres (i+½)/10 with i + j ≤ 8 (strictly below x + y = 1): 45.
        assert_eq!(s.len(), 45);
        assert!(s.iter().all(|s| s.area == 0.1 * 0.1));
    }

    #[test]
    fn a_lattice_puts_n_by_n_points_at_the_sub_cell_centres() {
        let (origin, cell) = (Vec2::new(1.0, -2.0), Vec2::new(0.5, 0.25));
        let s = lattice(origin, cell, (3, 2), 2, |_| true);
        assert_eq!(s.len(), 3 * 2 * 4);
        // Cell (0, 0): its sub-cells' centres a quarter of a cell in.
        let first: Vec<Vec2> = s[..4].iter().map(|s| s.position).collect();
        let quarter = |u: f64, v: f64| origin + Vec2::new(u * cell.x, v * cell.y);
        assert_eq!(
            first,
            vec![
                quarter(0.25, 0.25),
                quarter(0.75, 0.25),
                quarter(0.25, 0.75),
                quarter(0.75, 0.75)
            ]
        );
        let area: f64 = s.iter().map(|s| s.area).sum();
        assert!((area - 6.0 * cell.x * cell.y).abs() < 1e-15);
        // A cell whose centre fails the test gets no seed.
        let kept = lattice(origin, cell, (3, 2), 2, |c| c.x < origin.x + cell.x);
        assert_eq!(kept.len(), 2 * 4);
    }

    #[test]
    fn lattice_counts_round_and_keep_at_least_one() {
        assert_eq!(lattice_counts(Vec2::new(1.0, 0.26), 0.1), (10, 3));
        assert_eq!(lattice_counts(Vec2::new(0.01, 0.0), 0.1), (1, 1));
    }

    #[test]
    fn per_triangle_covers_the_area_with_n_squared_points() {
        let mesh = rectangle(0.0, 0.0, 1.0, 2.0, 4, 8, Diagonal::Alternating).unwrap();
        let poly = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        for n in 1..4 {
            let s = per_triangle(&mesh, &poly, n);
            assert_eq!(s.len(), 64 * n * n);
            let area: f64 = s.iter().map(|s| s.area).sum();
            assert!((area - 2.0).abs() < 1e-12);
            // The first moment of a uniform fill is the centroid (1/2, 1).
            let c = s
                .iter()
                .fold(Vec2::zeros(), |acc, s| acc + s.position * s.area)
                / area;
            assert!((c - Vec2::new(0.5, 1.0)).norm() < 1e-12);
        }
    }
}
