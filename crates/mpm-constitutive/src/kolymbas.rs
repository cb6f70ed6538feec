//! Kolymbas hypoplasticity (seed eq. 16, docs/equations.md §Kolymbas).
//!
//! `σ° = C1 ½(σd + dσ) + C2 tr(σd) I + (C3 σ + C4 σσ/tr σ) ‖d‖`, `‖d‖ = sqrt(d:d)`.
//!
//! **Sign convention.** The seed writes the law for tension-positive Cauchy
//! stress and `d = sym ∇v` (extension positive), which is this crate's
//! convention, so the constants are used as given. The law is odd in `σ`
//! (every term is homogeneous of degree one and `σσ/tr σ` changes sign with
//! `σ`), so flipping the *stress* sign alone leaves it unchanged; flipping the
//! sign of `d` would flip the linear (`C1`, `C2`) terms only. For isotropic
//! compression `σ = −pI`, `d = −aI` every component rate is
//! `p a (C1 + 3C2 − √3 C3 − C4/√3) = −201.73 p a` with the seed constants: a
//! stress rate of the same (compressive) sign as the strain rate, growing
//! with `p` — compression gives compression and stiffens. The opposite
//! reading of `d` would give `+170 p a` (tension out of compression), which
//! [`KolymbasParams::build`] refuses.
//!
//! **Integration (choice).** Explicit Euler in sub-steps sized so that
//! `‖Δσ‖ ≤ 0.01 max(‖σ‖, √3 p_floor)` per sub-step; no sub-step is smaller
//! than `1/max_substeps` of the increment, so the count is capped. If
//! `tr σ ≥ 0` the last term is undefined and the point is stress-free (as the
//! Drucker–Prager apex).
//!
//! **Floor (choice).** The law is homogeneous of degree one in `σ`: a
//! stress-free point stays stress-free under any deformation. So a point
//! whose pressure is below `floor_pressure` and that is being compacted
//! (`tr Δε < 0`) has its pressure lifted to the floor before the step. With
//! the default 1 Pa this is negligible against silo stresses (kPa) but lets a
//! particle that has been through the apex pick up stress again.

use crate::params::{default_floor_pressure, default_max_substeps, ParamError};
use crate::{Material, Sym3, Update};

/// `Kolymbas(c1: -208.2, c2: 7.450, c3: 233.1, c4: -671.8)`; the optional
/// `floor_pressure` (Pa, default 1.0) and `max_substeps` (default 1000).
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KolymbasParams {
    /// `C1`.
    pub c1: f64,
    /// `C2`.
    pub c2: f64,
    /// `C3`.
    pub c3: f64,
    /// `C4`.
    pub c4: f64,
    /// Pressure (Pa) a nearly stress-free point is lifted to when compacted.
    #[serde(default = "default_floor_pressure")]
    pub floor_pressure: f64,
    /// Cap on the explicit sub-steps per update.
    #[serde(default = "default_max_substeps")]
    pub max_substeps: usize,
}

impl KolymbasParams {
    /// The seed's constants (seed §4.1).
    pub fn seed() -> Self {
        KolymbasParams {
            c1: -208.2,
            c2: 7.450,
            c3: 233.1,
            c4: -671.8,
            floor_pressure: default_floor_pressure(),
            max_substeps: default_max_substeps(),
        }
    }

    /// The law, or which value is refused.
    pub fn build(&self) -> Result<Kolymbas, ParamError> {
        let c = [self.c1, self.c2, self.c3, self.c4];
        for (name, value) in ["c1", "c2", "c3", "c4"].into_iter().zip(c) {
            if !value.is_finite() {
                return Err(ParamError::KolymbasConstant { name, value });
            }
        }
        let iso = isotropic_compression_coefficient(&c);
        if iso.is_nan() || iso >= 0.0 {
            return Err(ParamError::KolymbasNotCompressive(iso));
        }
        if !(self.floor_pressure.is_finite() && self.floor_pressure >= 0.0) {
            return Err(ParamError::FloorPressure(self.floor_pressure));
        }
        if self.max_substeps == 0 {
            return Err(ParamError::MaxSubsteps(0));
        }
        Ok(Kolymbas {
            c,
            floor_pressure: self.floor_pressure,
            max_substeps: self.max_substeps,
        })
    }
}

/// `C1 + 3C2 − √3 C3 − C4/√3`: the rate of each component per `p a` under
/// isotropic compression `σ = −pI`, `d = −aI`. Negative = compression.
fn isotropic_compression_coefficient(c: &[f64; 4]) -> f64 {
    let r3 = 3f64.sqrt();
    c[0] + 3.0 * c[1] - r3 * c[2] - c[3] / r3
}

/// Kolymbas's hypoplastic law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kolymbas {
    /// `[C1, C2, C3, C4]`.
    pub c: [f64; 4],
    /// Pressure (Pa) a nearly stress-free point is lifted to when compacted.
    pub floor_pressure: f64,
    /// Cap on the explicit sub-steps per update.
    pub max_substeps: usize,
}

/// Relative stress change allowed per explicit sub-step (docs/equations.md
/// §Kolymbas, **choice**).
pub const SUBSTEP_TOLERANCE: f64 = 0.01;

/// `σ° Δt` of seed eq. 16 for the strain increment `d` (the law is
/// rate-independent: homogeneous of degree one in `d`). Requires `tr σ < 0`.
pub fn kolymbas_rate(c: &[f64; 4], s: &Sym3, d: &Sym3) -> Sym3 {
    let lin = s.sym_product(d) * c[0] + Sym3::isotropic(c[1] * s.ddot(d));
    let nonlin = (*s * c[2] + s.square() * (c[3] / s.trace())) * d.norm();
    lin + nonlin
}

impl Kolymbas {
    /// Upper bound `M` of `‖Δσ‖/‖Δε‖` over all strain directions:
    /// `|C1| max|σ_i| + √3|C2| ‖σ‖ + ‖C3 σ + C4 σσ/tr σ‖`. The P-wave modulus
    /// (`Δσ_xx/Δε_xx` in uniaxial strain) cannot exceed it, so
    /// `sqrt(M/ρ)` is a safe (over-)estimate of the wave speed. For an
    /// isotropic state `M = 246.5 p` against the actual oedometric loading
    /// stiffness `209.9 p` with the seed constants.
    pub fn stiffness_bound(&self, stress: &Sym3) -> f64 {
        let c = &self.c;
        let floor = self.floor_pressure;
        let s = if stress.trace() < -3.0 * floor {
            *stress
        } else {
            Sym3::isotropic(-floor)
        };
        if s.trace() >= 0.0 {
            return 0.0;
        }
        let spec = s.eigenvalues().iter().fold(0.0_f64, |a, e| a.max(e.abs()));
        let nonlin = (s * c[2] + s.square() * (c[3] / s.trace())).norm();
        c[0].abs() * spec + 3f64.sqrt() * c[1].abs() * s.norm() + nonlin
    }
}

impl Material for Kolymbas {
    type State = ();

    fn name(&self) -> &'static str {
        "kolymbas"
    }

    fn init(&self, _stress: &Sym3, _density: f64) -> Self::State {}

    #[inline]
    fn update(&self, _state: &mut (), stress: &mut Sym3, de: &Sym3, _dt: f64) -> Update {
        if de.norm() == 0.0 {
            // ‖d‖ = 0 makes every term of seed eq. 16 vanish.
            if stress.trace() < 0.0 {
                return Update::Elastic;
            }
            *stress = Sym3::ZERO;
            return Update::Apex;
        }
        let mut s = if stress.trace() < 0.0 {
            *stress
        } else {
            Sym3::ZERO
        };
        let p = s.pressure();
        if de.trace() < 0.0 && p < self.floor_pressure {
            s -= Sym3::isotropic(self.floor_pressure - p);
        }
        if !s.is_finite() || !de.is_finite() || s.trace() >= 0.0 {
            *stress = Sym3::ZERO;
            return Update::Apex;
        }
        let min_fraction = 1.0 / self.max_substeps as f64;
        let norm_floor = 3f64.sqrt() * self.floor_pressure;
        let mut remaining = 1.0_f64;
        let mut count = 0usize;
        while remaining > 0.0 {
            // Δσ for the whole increment; a fraction f of it is f times this.
            let full = kolymbas_rate(&self.c, &s, de);
            let rn = full.norm();
            let allowed = SUBSTEP_TOLERANCE * s.norm().max(norm_floor);
            let mut f = if rn > 0.0 { allowed / rn } else { remaining };
            f = f.max(min_fraction);
            count += 1;
            if f >= remaining || count >= self.max_substeps {
                f = remaining;
            }
            s += full * f;
            remaining -= f;
            if !s.is_finite() || s.trace() >= 0.0 {
                // The step opened the material: stress-free (choice).
                *stress = Sym3::ZERO;
                return Update::Apex;
            }
        }
        *stress = s;
        Update::Plastic
    }

    /// No: its stiffness vanishes with the stress (measured on the plane
    /// silo from a stress-free fill: the solve stalled near `5e-3`).
    fn supports_quasi_static(&self) -> bool {
        false
    }

    /// 2 %: the stiffness grows with the pressure, so the driver's 5 %
    /// would take an element test from 100 kPa to 2.9 MPa.
    fn compression_strain(&self) -> Option<(f64, &'static str)> {
        Some((
            0.02,
            "the hypoplastic stiffness grows with the pressure: 2 % takes 100 kPa to about \
             0.4 MPa, 5 % to 2.9 MPa",
        ))
    }

    fn wave_speed(&self, _state: &(), stress: &Sym3, density: f64) -> f64 {
        (self.stiffness_bound(stress) / density).sqrt()
    }

    /// No elastic part: the complementary energy `p²/(2K) + s:s/(4G)` with
    /// the law's isotropic-state tangent moduli `K = |C1 + 3C2 − √3C3 − C4/√3| p/3`
    /// and `G = |C1| p / 2` (an estimate, for the energy observers only).
    fn stored_energy_density(&self, _state: &(), stress: &Sym3) -> f64 {
        let p = stress.pressure();
        if p.is_nan() || p <= 0.0 {
            return 0.0;
        }
        let k = isotropic_compression_coefficient(&self.c).abs() * p / 3.0;
        let g = self.c[0].abs() * p / 2.0;
        let dev = stress.deviator();
        let mut w = 0.5 * p * p / k;
        if g > 0.0 {
            w += dev.ddot(&dev) / (4.0 * g);
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_constants_compress_under_isotropic_compression() {
        // Hand value: C1 + 3C2 − √3C3 − C4/√3 = −201.727 (module docs).
        let c = KolymbasParams::seed().build().unwrap().c;
        assert!((isotropic_compression_coefficient(&c) + 201.727).abs() < 1e-3);
        let r = kolymbas_rate(&c, &Sym3::isotropic(-1e3), &Sym3::isotropic(-1e-6));
        assert!((r.xx - (-201.727 * 1e3 * 1e-6)).abs() < 1e-6, "{r:?}");
        assert!(r.xy == 0.0 && r.xx == r.zz);
    }

    #[test]
    fn reversed_linear_terms_are_refused() {
        let mut p = KolymbasParams::seed();
        p.c1 = -p.c1;
        p.c2 = -p.c2;
        assert!(matches!(
            p.build(),
            Err(ParamError::KolymbasNotCompressive(_))
        ));
    }

    #[test]
    fn stiffness_bound_is_246_p_for_isotropic_state() {
        let k = KolymbasParams::seed().build().unwrap();
        let m = k.stiffness_bound(&Sym3::isotropic(-1e4));
        assert!((m / 1e4 - 246.5).abs() < 0.1, "{m}");
    }

    #[test]
    fn opening_makes_the_point_stress_free() {
        let k = KolymbasParams::seed().build().unwrap();
        let mut s = Sym3::new(1.0, -0.5, -0.4, 0.0);
        let u = k.update(&mut (), &mut s, &Sym3::isotropic(1e-3), 1e-3);
        assert_eq!((s, u), (Sym3::ZERO, Update::Apex));
    }
}
