//! Properties of the structured quadrilateral grid's shape functions
//! (`crates/mpm-mesh/src/quad_shape.rs`): partition of unity, `Σ ∇N = 0`,
//! linear reproduction, values in `[0, 1]`, gradients against finite
//! differences, continuity across faces, and point location.
//!
//! Tolerances: values and coordinates are O(1) here (boxes of a few
//! metres, cells of 0.1–0.5 m), so sums of O(1) terms are held to 1e-12
//! and gradient sums (|∇N| ~ 1/h ≲ 20) to 1e-12 relative to Σ|∇N|.

use mpm_mesh::{Bilinear, Gimp, Mesh, QuadGrid, QuadShape, ShapeStencil, Vec2};
use nalgebra::Matrix2;
use proptest::prelude::*;

/// The box of every grid below: [−0.8, 0.8] × [0, 3].
const BOX: (f64, f64, f64, f64) = (-0.8, 0.0, 0.8, 3.0);

fn grid<S: QuadShape>(nx: usize, ny: usize, s: S) -> QuadGrid<S> {
    QuadGrid::new(BOX.0, BOX.1, BOX.2, BOX.3, nx, ny, s).unwrap()
}

/// A point of the box from `(u, v) ∈ [0, 1]²`.
fn point(u: f64, v: f64) -> Vec2 {
    Vec2::new(BOX.0 + u * (BOX.2 - BOX.0), BOX.1 + v * (BOX.3 - BOX.1))
}

/// The stencil at `x` spread over all nodes (values, gradients): the
/// entries of a repeated node add up (a zero-weight repeat adds zero).
fn dense<S: QuadShape>(g: &QuadGrid<S>, x: Vec2) -> (Vec<f64>, Vec<Vec2>) {
    let c = g.locate(x, None).expect("inside");
    let s = g.stencil(c, x);
    let mut v = vec![0.0; g.node_count()];
    let mut d = vec![Vec2::zeros(); g.node_count()];
    for ((&n, &w), gr) in s
        .nodes()
        .iter()
        .zip(s.values())
        .zip(s.gradients(g.gradient_table()))
    {
        v[n as usize] += w;
        d[n as usize] += gr;
    }
    (v, d)
}

/// Σ N, Σ N x, Σ ∇N, Σ x ⊗ ∇N, the range of N and Σ |∇N| of a stencil.
struct Sums {
    unity: f64,
    position: Vec2,
    gradient: Vec2,
    identity: Matrix2<f64>,
    min: f64,
    max: f64,
    scale: f64,
}

fn sums<S: QuadShape>(g: &QuadGrid<S>, x: Vec2) -> Sums {
    let s = g.stencil(g.locate(x, None).unwrap(), x);
    let n = g.nodes();
    let mut out = Sums {
        unity: 0.0,
        position: Vec2::zeros(),
        gradient: Vec2::zeros(),
        identity: Matrix2::zeros(),
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        scale: 0.0,
    };
    for ((&i, &w), gr) in s
        .nodes()
        .iter()
        .zip(s.values())
        .zip(s.gradients(g.gradient_table()))
    {
        let xi = n[i as usize];
        out.unity += w;
        out.position += xi * w;
        out.gradient += gr;
        out.identity += xi * gr.transpose();
        out.min = out.min.min(w);
        out.max = out.max.max(w);
        out.scale += gr.norm();
    }
    out
}

/// The shared checks: Σ N = 1, Σ ∇N = 0, 0 ≤ N ≤ 1, Σ x ⊗ ∇N = I, and
/// where `positions`, Σ N x = x.
fn check(s: &Sums, x: Vec2, positions: bool) -> Result<(), TestCaseError> {
    prop_assert!((s.unity - 1.0).abs() < 1e-12, "Σ N = {}", s.unity);
    prop_assert!(
        s.gradient.norm() < 1e-12 * s.scale,
        "Σ ∇N = {:?}",
        s.gradient
    );
    prop_assert!(
        s.min >= -1e-15 && s.max <= 1.0 + 1e-15,
        "N in [{}, {}]",
        s.min,
        s.max
    );
    let e = (s.identity - Matrix2::identity()).abs().max();
    prop_assert!(e < 1e-11, "Σ x ⊗ ∇N = {}", s.identity);
    if positions {
        prop_assert!(
            (s.position - x).norm() < 1e-12,
            "Σ N x = {:?}, x = {:?}",
            s.position,
            x
        );
    }
    Ok(())
}

/// Central differences of the values at `x` (step `delta` m) against the
/// gradients, node by node, to `tol` (relative to the largest gradient).
fn gradients_match<S: QuadShape>(
    g: &QuadGrid<S>,
    x: Vec2,
    delta: f64,
    tol: f64,
) -> Result<(), TestCaseError> {
    let (_, d) = dense(g, x);
    let ex = Vec2::new(delta, 0.0);
    let ey = Vec2::new(0.0, delta);
    let (xp, xm) = (dense(g, x + ex).0, dense(g, x - ex).0);
    let (yp, ym) = (dense(g, x + ey).0, dense(g, x - ey).0);
    let scale = d.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for k in 0..d.len() {
        let fd = Vec2::new(
            (xp[k] - xm[k]) / (2.0 * delta),
            (yp[k] - ym[k]) / (2.0 * delta),
        );
        prop_assert!(
            (fd - d[k]).norm() < tol * scale,
            "node {}: ∇N = {:?}, FD {:?}",
            k,
            d[k],
            fd
        );
    }
    Ok(())
}

/// The distance, in cell units, from `t` to the nearest of `kinks` (taken
/// modulo 1): where a one-dimensional factor is not smooth.
fn from_kinks(t: f64, kinks: &[f64]) -> f64 {
    let f = t - t.floor();
    kinks
        .iter()
        .flat_map(|&k| [(f - k).abs(), (f - k - 1.0).abs(), (f - k + 1.0).abs()])
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Bilinear anywhere in the box: partition of unity, linear
    /// reproduction (exact for bilinear functions), values in [0, 1].
    #[test]
    fn bilinear_partition_and_reproduction(u in 0.0f64..=1.0, v in 0.0f64..=1.0, nx in 1usize..9, ny in 1usize..9) {
        let g = grid(nx, ny, Bilinear);
        let x = point(u, v);
        check(&sums(&g, x), x, true)?;
    }

    /// uGIMP with any half-width in (0, h/2]: partition of unity, values
    /// in [0, 1] and Σ x ⊗ ∇N = I everywhere; Σ N x = x where the
    /// particle's box lies inside the grid; within the half-width of the
    /// boundary, `Σ N x` is the centre of the clipped box instead
    /// (quad_shape.rs, the documented clipping).
    #[test]
    fn gimp_partition_and_reproduction(
        u in 0.0f64..=1.0, v in 0.0f64..=1.0, nx in 1usize..9, ny in 1usize..9,
        fx in 0.02f64..=1.0, fy in 0.02f64..=1.0,
    ) {
        let h = Vec2::new((BOX.2 - BOX.0) / nx as f64, (BOX.3 - BOX.1) / ny as f64);
        let g = grid(nx, ny, Gimp::HalfWidth(0.5 * fx * h.x, 0.5 * fy * h.y));
        let l = g.half_width();
        let x = point(u, v);
        let inside = x.x - l.x >= BOX.0 && x.x + l.x <= BOX.2 && x.y - l.y >= BOX.1 && x.y + l.y <= BOX.3;
        let s = sums(&g, x);
        check(&s, x, inside)?;
        let centre = Vec2::new(
            0.5 * ((x.x - l.x).max(BOX.0) + (x.x + l.x).min(BOX.2)),
            0.5 * ((x.y - l.y).max(BOX.1) + (x.y + l.y).min(BOX.3)),
        );
        prop_assert!((s.position - centre).norm() < 1e-12, "Σ N x = {:?}, clipped centre {:?}", s.position, centre);
    }

    /// Gradients are the derivatives of the values: central differences
    /// with a step of 1e-6 h, away (by 1e-5 h) from where a factor has a
    /// kink (bilinear: the faces; uGIMP: where the box's edge crosses a
    /// node, S'' jumps there), and for uGIMP where the box lies inside
    /// the grid (in the clipped band the gradient is the mean of ∇N over
    /// the box, not the derivative of the clipped mean: quad_shape.rs).
    /// The difference is O(δ² S''') = 0 on the quadratic pieces, round-off
    /// ~1e-16/1e-6 relative, held to 1e-7 of the largest gradient.
    #[test]
    fn gradients_are_derivatives(u in 0.0f64..=1.0, v in 0.0f64..=1.0, gimp in any::<bool>()) {
        let (nx, ny) = (4, 6);
        let h = Vec2::new(1.6 / nx as f64, 3.0 / ny as f64);
        // Keep x ± δ inside the box.
        let x = point(0.001 + 0.998 * u, 0.001 + 0.998 * v);
        let delta = 1e-6 * h.x.min(h.y);
        let t = ((x.x - BOX.0) / h.x, (x.y - BOX.1) / h.y);
        if gimp {
            let g = grid(nx, ny, Gimp::PerSide(2));
            // ℓ = h/4: kinks at |ξ − I| = ℓ, 1 − ℓ, 1 + ℓ: all at
            // fractional parts ¼ and ¾.
            let kinks = [0.25, 0.75];
            prop_assume!(from_kinks(t.0, &kinks) > 1e-5 && from_kinks(t.1, &kinks) > 1e-5);
            let inside = |t: f64, n: usize| t > 0.25 && t < n as f64 - 0.25;
            prop_assume!(inside(t.0, nx) && inside(t.1, ny));
            gradients_match(&g, x, delta, 1e-7)?;
        } else {
            let g = grid(nx, ny, Bilinear);
            prop_assume!(from_kinks(t.0, &[0.0]) > 1e-5 && from_kinks(t.1, &[0.0]) > 1e-5);
            gradients_match(&g, x, delta, 1e-7)?;
        }
    }

    /// Across an interior face (x = a node line, y anywhere), every node's
    /// value changes by O(ε) between the two sides; uGIMP's gradients do
    /// too, bilinear's jump (by up to 1/h, and it is asserted that they
    /// do somewhere, in `bilinear_gradients_jump_across_a_face`).
    #[test]
    fn values_are_continuous_across_faces(i in 1usize..4, v in 0.0f64..=1.0, vertical in any::<bool>()) {
        let (nx, ny) = (4, 6);
        let h = Vec2::new(1.6 / nx as f64, 3.0 / ny as f64);
        let eps = 1e-9;
        let (a, b) = if vertical {
            let x = Vec2::new(BOX.0 + i as f64 * h.x, BOX.1 + v * (BOX.3 - BOX.1));
            (x - Vec2::new(eps, 0.0), x + Vec2::new(eps, 0.0))
        } else {
            let x = Vec2::new(BOX.0 + v * (BOX.2 - BOX.0), BOX.1 + i as f64 * h.y);
            (x - Vec2::new(0.0, eps), x + Vec2::new(0.0, eps))
        };
        let gb = grid(nx, ny, Bilinear);
        prop_assert_ne!(gb.locate(a, None), gb.locate(b, None));
        let ((va, _), (vb, _)) = (dense(&gb, a), dense(&gb, b));
        for k in 0..va.len() {
            prop_assert!((va[k] - vb[k]).abs() < 1e-8, "bilinear node {}: {} | {}", k, va[k], vb[k]);
        }
        let gg = grid(nx, ny, Gimp::PerSide(2));
        let ((va, da), (vb, db)) = (dense(&gg, a), dense(&gg, b));
        for k in 0..va.len() {
            prop_assert!((va[k] - vb[k]).abs() < 1e-8, "GIMP node {}: {} | {}", k, va[k], vb[k]);
            // |S''| ≤ 1/(ℓh²) = 4/h² ≤ 25 m⁻² (ℓ = h/4, h ≥ 0.4 m): a
            // change of 2ε·25 = 5e-8 at most.
            prop_assert!((da[k] - db[k]).norm() < 1e-6, "GIMP ∇ node {}: {:?} | {:?}", k, da[k], db[k]);
        }
    }

    /// Points are located in the cell that holds them, also within 1e-9 h
    /// of a face on either side; points beyond the box are not.
    #[test]
    fn locate_finds_the_cell(i in 0usize..=4, j in 0usize..=6, du in -1.0f64..1.0, dv in -1.0f64..1.0, near in any::<bool>()) {
        let (nx, ny) = (4, 6);
        let g = grid(nx, ny, Bilinear);
        let h = Vec2::new(1.6 / nx as f64, 3.0 / ny as f64);
        // A point near node (i, j): by up to 1e-9 h, or up to h.
        let s = if near { 1e-9 } else { 1.0 };
        let x = Vec2::new(BOX.0 + (i as f64 + s * du) * h.x, BOX.1 + (j as f64 + s * dv) * h.y);
        let outside = x.x < BOX.0 || x.x > BOX.2 || x.y < BOX.1 || x.y > BOX.3;
        match g.locate(x, None) {
            None => prop_assert!(outside, "{:?} not located", x),
            Some(c) => {
                prop_assert!(!outside || near, "{:?} outside the box located in {}", x, c);
                let (ci, cj) = (c as usize % nx, c as usize / nx);
                let lo = Vec2::new(BOX.0 + ci as f64 * h.x, BOX.1 + cj as f64 * h.y);
                let t = 1e-9 * h.x.max(h.y);
                prop_assert!(x.x >= lo.x - t && x.x <= lo.x + h.x + t && x.y >= lo.y - t && x.y <= lo.y + h.y + t,
                    "{:?} located in cell ({}, {}) from {:?}", x, ci, cj, lo);
            }
        }
    }
}

/// The bilinear functions are the Kronecker delta at the nodes.
#[test]
fn bilinear_is_interpolating() {
    let g = grid(4, 6, Bilinear);
    for (k, &x) in g.nodes().iter().enumerate() {
        let (v, _) = dense(&g, x);
        for (m, &w) in v.iter().enumerate() {
            let expect = if m == k { 1.0 } else { 0.0 };
            assert!((w - expect).abs() < 1e-12, "node {k} at {x:?}: N_{m} = {w}");
        }
    }
}

/// The contrast the smooth functions are for: across a face the bilinear
/// gradient of the node on the face's line jumps (by 1/h_x in x for a
/// vertical face), uGIMP's does not (see `values_are_continuous_across_faces`).
#[test]
fn bilinear_gradients_jump_across_a_face() {
    let g = grid(4, 6, Bilinear);
    let x = Vec2::new(BOX.0 + 0.4, 1.25);
    let e = Vec2::new(1e-9, 0.0);
    let ((_, da), (_, db)) = (dense(&g, x - e), dense(&g, x + e));
    let jump = (0..da.len())
        .map(|k| (da[k] - db[k]).norm())
        .fold(0.0, f64::max);
    assert!((jump - 1.0 / 0.4).abs() < 1e-6, "largest jump {jump}");
}

/// Beyond the box by more than the tolerance, or NaN: not located.
#[test]
fn outside_is_none() {
    let g = grid(4, 6, Gimp::PerSide(2));
    for x in [
        Vec2::new(-0.8 - 1e-6, 1.0),
        Vec2::new(0.8 + 1e-6, 1.0),
        Vec2::new(0.0, -1e-6),
        Vec2::new(0.0, 3.0 + 1e-6),
        Vec2::new(f64::NAN, 1.0),
        Vec2::new(0.0, f64::INFINITY),
    ] {
        assert_eq!(g.locate(x, None), None, "{x:?}");
    }
    // On the far corner: the last cell.
    assert_eq!(g.locate(Vec2::new(0.8, 3.0), None), Some(23));
    assert_eq!(g.locate(Vec2::new(-0.8, 0.0), None), Some(0));
}
