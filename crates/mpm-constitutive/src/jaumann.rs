//! Objective stress rate (seed eq. 9, docs/equations.md §Objective stress rate).
//!
//! The Jaumann rate `σ° = σ̇ − wσ + σw` is integrated in two parts: the old
//! stress is first rotated with the Hughes–Winget rotation
//! `Q = (I − ½Δω)⁻¹ (I + ½Δω)`, `σ ← Q σ Qᵀ`, then the law applies its rate
//! equation in the rotated frame. In 2D only the in-plane spin is non-zero,
//! and `Q` is an exact rotation by `θ` with `tan(θ/2) = Δω_xy / 2`; the
//! out-of-plane component is not rotated.

use crate::{Material, Sym3, Update, UpdateCounts};

/// The Hughes–Winget rotation for the in-plane spin increment
/// `Δω_xy = Δt · ½(∂v_x/∂y − ∂v_y/∂x)`, as `(cos θ, sin θ)` of
/// `Q = [[c, s], [−s, c]]`.
#[inline]
pub fn hughes_winget(dw_xy: f64) -> (f64, f64) {
    let a = 0.5 * dw_xy;
    let d = 1.0 / (1.0 + a * a);
    ((1.0 - a * a) * d, 2.0 * a * d)
}

/// `Q σ Qᵀ` for the rotation `(c, s)` of [`hughes_winget`].
#[inline]
pub fn rotate(stress: &Sym3, (c, s): (f64, f64)) -> Sym3 {
    let (xx, yy, xy) = (stress.xx, stress.yy, stress.xy);
    // Q = [[c, s], [−s, c]]
    Sym3::new(
        c * c * xx + 2.0 * c * s * xy + s * s * yy,
        s * s * xx - 2.0 * c * s * xy + c * c * yy,
        stress.zz,
        c * s * (yy - xx) + (c * c - s * s) * xy,
    )
}

/// Rotate `stress` objectively over a step with in-plane spin increment
/// `dw_xy` (the Jaumann part of seed eq. 9).
#[inline]
pub fn jaumann_rotate(stress: &Sym3, dw_xy: f64) -> Sym3 {
    rotate(stress, hughes_winget(dw_xy))
}

/// The stress update of a block of particles as the step makes it: each
/// old stress rotated by its in-plane spin increment (`dw[i]`,
/// [`jaumann_rotate`]), then the law's [`Material::update_block`] by the
/// strain increments `de` in the rotated frame; the counts of the
/// outcomes. mpm-core calls this, so the property tests of the objective
/// update (`tests/jaumann.rs`) test what a run does.
#[inline]
pub fn objective_update<M: Material + ?Sized>(
    law: &M,
    state: &mut [M::State],
    stress: &mut [Sym3],
    de: &[Sym3],
    dw: &[f64],
    dt: f64,
) -> UpdateCounts {
    for (s, &w) in stress.iter_mut().zip(dw) {
        *s = jaumann_rotate(s, w);
    }
    law.update_block(state, stress, de, dt)
}

/// [`objective_update`] of one particle (a block of one): the outcome of
/// its update. The element driver's simple shear and the plugin kit's
/// checks (`testing`) step a particle with it, so they step it as a run
/// does.
#[inline]
pub fn objective_update_one<M: Material + ?Sized>(
    law: &M,
    state: &mut M::State,
    stress: &mut Sym3,
    de: &Sym3,
    dw: f64,
    dt: f64,
) -> Update {
    let counts = objective_update(
        law,
        std::slice::from_mut(state),
        std::slice::from_mut(stress),
        std::slice::from_ref(de),
        &[dw],
        dt,
    );
    if counts.apex > 0 {
        Update::Apex
    } else if counts.plastic > 0 {
        Update::Plastic
    } else {
        Update::Elastic
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_keeps_invariants_and_eigenvalues() {
        let s = Sym3::new(-3.0, -1.0, -2.0, 0.7);
        let r = jaumann_rotate(&s, 0.3);
        assert!((r.pressure() - s.pressure()).abs() < 1e-14);
        assert!((r.q() - s.q()).abs() < 1e-13);
        for (a, b) in r.eigenvalues().iter().zip(s.eigenvalues()) {
            assert!((a - b).abs() < 1e-13);
        }
    }

    #[test]
    fn small_spin_matches_jaumann_rate_to_first_order() {
        // σ̇ = Wσ − σW with W = [[0, w], [−w, 0]]: (Wσ − σW)_xx = 2 w σ_xy,
        // _yy = −2 w σ_xy, _xy = w (σ_yy − σ_xx).
        let s = Sym3::new(-3.0, -1.0, -2.0, 0.7);
        let w = 1e-6;
        let r = jaumann_rotate(&s, w);
        assert!(((r.xx - s.xx) / w - 2.0 * s.xy).abs() < 1e-5);
        assert!(((r.yy - s.yy) / w + 2.0 * s.xy).abs() < 1e-5);
        assert!(((r.xy - s.xy) / w - (s.yy - s.xx)).abs() < 1e-5);
        assert_eq!(r.zz, s.zz);
    }
}
