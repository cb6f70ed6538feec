//! Shape functions of a structured quadrilateral grid, one axis at a time:
//! the bilinear (tensor-product linear) functions and uGIMP, the
//! generalised interpolation material point functions with a fixed
//! particle half-width (Bardenhagen & Kober, CMES 5, 2004; the "uGIMP" of
//! Steffen, Kirby & Berzins, IJNME 76, 2008).
//!
//! Along one axis, in cell units `ξ = (x − x₀)/h` (node `I` at `ξ = I`,
//! `0 ≤ I ≤ n`), the linear hat of node `I` is `N_I(ξ) = max(0, 1 − |ξ − I|)`.
//! A 2-D function is the product of one per axis,
//! `S_IJ(x, y) = S_I(ξ) S_J(η)`, `∇S_IJ = (S_I' S_J / h_x, S_I S_J' / h_y)`.
//!
//! # Bilinear
//!
//! In cell `i` (`i ≤ ξ ≤ i + 1`, `t = ξ − i`): `S_i = 1 − t`, `S_{i+1} = t`,
//! `S' = ∓1`. The gradient jumps where a particle crosses a face: the
//! cell-crossing noise of MPM (docs/accuracy-vs-speed.md §Structured
//! quadrilateral grid).
//!
//! # uGIMP
//!
//! A particle is a box of half-width `ℓ` (cell units, `0 < ℓ ≤ ½`) about
//! `ξ`; its weight of node `I` is the mean of the hat over the box,
//!
//! ```text
//! S_I(ξ) = (1/(b − a)) ∫_a^b N_I(s) ds = (G(b − I) − G(a − I)) / (b − a),
//! ```
//!
//! with `G` the antiderivative of the hat, `G(u) = 0` for `u ≤ −1`,
//! `(1 + u)²/2` on `[−1, 0]`, `1 − (1 − u)²/2` on `[0, 1]`, `1` for `u ≥ 1`.
//! Inside the grid `[a, b] = [ξ − ℓ, ξ + ℓ]` and this is the textbook
//! piecewise quadratic: `1 − (r² + ℓ²)/(2ℓ)` for `|r| < ℓ`, `1 − |r|` for
//! `ℓ ≤ |r| ≤ 1 − ℓ`, `(1 + ℓ − |r|)²/(4ℓ)` for `1 − ℓ ≤ |r| ≤ 1 + ℓ`
//! (`r = ξ − I`), continuous with a continuous first derivative.
//!
//! **At the grid's boundary the box is clipped to the grid** (no ghost
//! nodes): `a = max(ξ − ℓ, 0)`, `b = min(ξ + ℓ, n)`. The hats of the nodes
//! that exist sum to 1 over `[0, n]`, so the clipped means still sum to 1
//! (`Σ S_I = 1`, `0 ≤ S_I ≤ 1`); what is lost within `ℓ` of the boundary
//! is the reproduction of positions (`Σ S_I I` is the centre of the
//! clipped box, not `ξ`).
//!
//! The gradient is GIMP's: the mean of the hat's derivative over the
//! (clipped) box, the `(1/V_p) ∫_{Ω_p} ∇N_I` the weak form integrates,
//!
//! ```text
//! S_I' = (N_I(b) − N_I(a)) / (b − a),
//! ```
//!
//! which is `dS_I/dξ` where the box lies inside the grid, and keeps
//! `Σ S_I' = 0` and `Σ I S_I' = 1` (a linear field's gradient exactly)
//! where it is clipped. There it is *not* the derivative of the clipped
//! mean: that derivative, `(N_I(b) b' − N_I(a) a' − S_I (b' − a'))/(b − a)`
//! with `a'`, `b'` 0 or 1 as the box's ends are clipped or not, halves
//! the gradient of a particle whose box touches a fixed boundary (with
//! `ℓ = h/4`: `S_1' = ½` instead of 1 at `ξ = ¼`), and it made the
//! vibrating bar, fixed at `x = 0`, 2.5 % too soft (a period 1.2 % too
//! long, docs/accuracy-vs-speed.md §Structured quadrilateral grid).
//!
//! With `ℓ ≤ ½` the box lies in `[k − 1, k + 1]`, `k` the node nearest `ξ`,
//! so nodes `k − 1, k, k + 1` carry the whole weight: three per axis, nine
//! in 2-D. A node beyond the grid (`k = 0` or `k = n`) gets weight and
//! derivative zero.

/// The linear hat `max(0, 1 − |u|)`.
#[inline(always)]
fn hat(u: f64) -> f64 {
    (1.0 - u.abs()).max(0.0)
}

/// The antiderivative `G(u) = ∫_{−∞}^u hat` (see the module docs).
#[inline(always)]
fn hat_integral(u: f64) -> f64 {
    if u <= -1.0 {
        0.0
    } else if u <= 0.0 {
        0.5 * (1.0 + u) * (1.0 + u)
    } else if u <= 1.0 {
        1.0 - 0.5 * (1.0 - u) * (1.0 - u)
    } else {
        1.0
    }
}

/// Linear weights along one axis at `xi` (cell units) in cell `i`:
/// `([S_i, S_{i+1}], [S_i', S_{i+1}'])`, the derivatives per cell unit.
/// `xi` is clamped to the cell.
#[inline]
pub(crate) fn linear_1d(xi: f64, i: usize) -> ([f64; 2], [f64; 2]) {
    let t = (xi - i as f64).clamp(0.0, 1.0);
    ([1.0 - t, t], [-1.0, 1.0])
}

/// uGIMP weights along one axis of `n` cells at `xi` (cell units, clamped
/// to `[0, n]`), half-width `lp` (cell units, `0 < lp ≤ ½`): the node `k`
/// nearest `xi` and the weights and derivatives (per cell unit) of nodes
/// `k − 1, k, k + 1`; those outside `0..=n` get zeros.
#[inline]
pub(crate) fn gimp_1d(xi: f64, n: usize, lp: f64) -> (usize, [f64; 3], [f64; 3]) {
    let nf = n as f64;
    let xi = xi.clamp(0.0, nf);
    let k = (xi.round() as usize).min(n);
    let (lo, hi) = (xi - lp, xi + lp);
    let (a, b) = (lo.max(0.0), hi.min(nf));
    let len = b - a;
    let mut w = [0.0; 3];
    let mut d = [0.0; 3];
    for m in 0..3 {
        let node = k as isize - 1 + m as isize;
        if node < 0 || node > n as isize {
            continue;
        }
        let node = node as f64;
        let s = (hat_integral(b - node) - hat_integral(a - node)) / len;
        w[m] = s;
        d[m] = (hat(b - node) - hat(a - node)) / len;
    }
    (k, w, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clipped mean away from the boundary is the textbook piecewise
    /// quadratic (module docs), to round-off.
    #[test]
    fn interior_gimp_matches_the_closed_form() {
        let lp = 0.3;
        let closed = |r: f64| {
            let r = r.abs();
            if r < lp {
                1.0 - (r * r + lp * lp) / (2.0 * lp)
            } else if r <= 1.0 - lp {
                1.0 - r
            } else if r <= 1.0 + lp {
                (1.0 + lp - r).powi(2) / (4.0 * lp)
            } else {
                0.0
            }
        };
        for k in 0..=400 {
            let xi = 1.0 + 3.0 * k as f64 / 400.0;
            let (c, w, _) = gimp_1d(xi, 5, lp);
            for (m, &wm) in w.iter().enumerate() {
                let r = xi - (c as f64 - 1.0 + m as f64);
                assert!(
                    (wm - closed(r)).abs() < 1e-14,
                    "ξ = {xi}, r = {r}: {wm} vs {}",
                    closed(r)
                );
            }
        }
    }

    /// Near a boundary the clipped weights still sum to 1, their
    /// derivatives to 0 and their first moments' derivatives to 1, and
    /// the node beyond the grid gets nothing.
    #[test]
    fn clipped_gimp_is_a_partition_of_unity() {
        for &lp in &[0.05, 0.25, 0.5] {
            for k in 0..=100 {
                let xi = 0.6 * k as f64 / 100.0;
                for (xi, n) in [(xi, 4), (4.0 - xi, 4)] {
                    let (c, w, d) = gimp_1d(xi, n, lp);
                    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-13, "{xi}: {w:?}");
                    assert!(d.iter().sum::<f64>().abs() < 1e-12, "{xi}: {d:?}");
                    let moment: f64 = (0..3).map(|m| (c as f64 - 1.0 + m as f64) * d[m]).sum();
                    assert!((moment - 1.0).abs() < 1e-12, "{xi}: Σ I S' = {moment}");
                    if c == 0 {
                        assert_eq!((w[0], d[0]), (0.0, 0.0));
                    }
                    if c == n {
                        assert_eq!((w[2], d[2]), (0.0, 0.0));
                    }
                }
            }
        }
    }
}
