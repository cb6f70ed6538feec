//! [`VonMisesHardening`]: von Mises (J2) plasticity with linear isotropic
//! hardening, a law with history. Its yield stress `σ_y(ε̄ᵖ) = σ_y0 + H ε̄ᵖ`
//! grows with the accumulated equivalent plastic strain `ε̄ᵖ`, which each
//! particle keeps in its state ([`Hardened`]); the state is a
//! [`Record`], so a checkpoint carries it and a restarted run goes on with
//! each particle's own yield stress.
//!
//! The return is backward Euler in closed form (Simo & Hughes, Computational
//! Inelasticity, 1998, §3.3): from the trial `σ_tr = σ + D : Δε` with
//! `f = q_tr − σ_y(ε̄ᵖ) > 0`, the plastic multiplier is
//! `Δγ = f / (3G + H)`, `ε̄ᵖ` grows by `Δγ`, and the deviator is scaled onto
//! the hardened surface `q = σ_y(ε̄ᵖ + Δγ) = q_tr − 3GΔγ` by
//! [`radial_return`] (the perfect law's return, to another radius). A trial
//! within [`ON_SURFACE`] of the surface is kept: a stress returned to the
//! surface stays there under a zero increment, its history too.
//!
//! Its consistent tangent (Simo & Hughes, Box 3.2, written with `q`):
//! `C = K 1⊗1 + 2G (1 − 3GΔγ/q_tr) I_dev + 6G² (Δγ/q_tr − 1/(3G + H)) n⊗n`
//! with `n = s_tr/‖s_tr‖`; `K 1⊗1 + 2G I_dev` where the step is elastic.
//! With `H = 0` the law is [`VonMises`](crate::VonMises) (but for a trial
//! within `ON_SURFACE` of the surface).

use mpm_constitutive::{tangent_of, DecodeError, Material, Reader, Record, Sym3, Update, Writer};

use crate::von_mises::{radial_return, VonMises, VonMisesError, VonMisesParams};

/// `VonMisesHardening(young: 1e6, poisson: 0.3, yield_stress: 2e3,
/// hardening: 1e5)` in a scenario.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VonMisesHardeningParams {
    /// Young's modulus `E` (Pa).
    pub young: f64,
    /// Poisson's ratio `ν`.
    pub poisson: f64,
    /// The initial uniaxial yield stress `σ_y0` (Pa).
    pub yield_stress: f64,
    /// The hardening modulus `H = dσ_y/dε̄ᵖ` (Pa), zero or positive.
    pub hardening: f64,
}

impl VonMisesHardeningParams {
    /// The law, or why the parameters are refused.
    pub fn build(&self) -> Result<VonMisesHardening, VonMisesError> {
        let perfect = VonMisesParams {
            young: self.young,
            poisson: self.poisson,
            yield_stress: self.yield_stress,
        }
        .build()?;
        let h = self.hardening;
        if !(h.is_finite() && h >= 0.0) {
            return Err(VonMisesError::Hardening(h));
        }
        Ok(VonMisesHardening {
            perfect,
            hardening: h,
        })
    }
}

/// A trial stress whose `q` exceeds the yield stress by at most this part
/// of it is taken as on the surface (elastic): the rounding of a stress
/// returned to it.
pub const ON_SURFACE: f64 = 1e-12;

/// Von Mises plasticity with linear isotropic hardening.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VonMisesHardening {
    /// The elasticity and the initial yield stress `σ_y0`.
    pub perfect: VonMises,
    /// `H` (Pa).
    pub hardening: f64,
}

/// A particle's history: the accumulated equivalent plastic strain
/// `ε̄ᵖ = Σ Δγ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hardened {
    /// `ε̄ᵖ`.
    pub plastic_strain: f64,
}

impl Record for Hardened {
    /// One `f64`: a count of states is refused if that many cannot fit.
    const MIN_BYTES: usize = 8;
    fn write(&self, w: &mut Writer) {
        w.f64(self.plastic_strain);
    }
    fn read(r: &mut Reader) -> Result<Hardened, DecodeError> {
        Ok(Hardened {
            plastic_strain: r.f64()?,
        })
    }
}

impl VonMisesHardening {
    /// `σ_y(ε̄ᵖ) = σ_y0 + H ε̄ᵖ` of `state`.
    pub fn yield_stress(&self, state: &Hardened) -> f64 {
        self.perfect.yield_stress + self.hardening * state.plastic_strain
    }

    /// The trial stress from `stress` by `de`, and the plastic multiplier
    /// `Δγ` of its return (zero where the step is elastic).
    fn trial(&self, state: &Hardened, stress: &Sym3, de: &Sym3) -> (Sym3, f64) {
        let trial = *stress + self.perfect.elasticity.stress_increment(de);
        let y = self.yield_stress(state);
        let f = trial.q() - y;
        let g = self.perfect.elasticity.shear();
        let dg = if f > ON_SURFACE * y {
            f / (3.0 * g + self.hardening)
        } else {
            0.0
        };
        (trial, dg)
    }
}

impl Material for VonMisesHardening {
    type State = Hardened;

    fn name(&self) -> &'static str {
        "von_mises_hardening"
    }

    fn init(&self, _stress: &Sym3, _density: f64) -> Hardened {
        Hardened {
            plastic_strain: 0.0,
        }
    }

    fn update(&self, state: &mut Hardened, stress: &mut Sym3, de: &Sym3, _dt: f64) -> Update {
        let (trial, dg) = self.trial(state, stress, de);
        if dg == 0.0 {
            *stress = trial;
            return Update::Elastic;
        }
        state.plastic_strain += dg;
        let (s, u) = radial_return(&trial, self.yield_stress(state));
        *stress = s;
        u
    }

    fn wave_speed(&self, _state: &Hardened, stress: &Sym3, density: f64) -> f64 {
        self.perfect.wave_speed(&(), stress, density)
    }

    fn stored_energy_density(&self, _state: &Hardened, stress: &Sym3) -> f64 {
        self.perfect.stored_energy_density(&(), stress)
    }

    fn elastic_moduli(&self, _state: &Hardened, _stress: &Sym3, _density: f64) -> (f64, f64) {
        let e = &self.perfect.elasticity;
        (e.bulk(), e.shear())
    }

    /// The consistent tangent in closed form (module docs).
    fn tangent(&self, state: &Hardened, stress: &Sym3, de: &Sym3, _dt: f64) -> [[f64; 4]; 4] {
        let (k, g) = self.elastic_moduli(state, stress, 0.0);
        let (trial, dg) = self.trial(state, stress, de);
        let (a, b, n) = if dg == 0.0 {
            (1.0, 0.0, Sym3::ZERO)
        } else {
            let (q, s) = (trial.q(), trial.deviator());
            let n = s * (1.0 / s.norm());
            let b = 6.0 * g * g * (dg / q - 1.0 / (3.0 * g + self.hardening));
            (1.0 - 3.0 * g * dg / q, b, n)
        };
        tangent_of(|d| {
            Sym3::isotropic(k * d.trace()) + d.deviator() * (2.0 * g * a) + n * (b * n.ddot(d))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block's parameters (hardening.ron) with `hardening`.
    fn params(hardening: f64) -> Result<VonMisesHardening, VonMisesError> {
        VonMisesHardeningParams {
            young: 1e6,
            poisson: 0.3,
            yield_stress: 2e3,
            hardening,
        }
        .build()
    }

    fn law(hardening: f64) -> VonMisesHardening {
        params(hardening).unwrap()
    }

    #[test]
    fn uniaxial_tension_hardens_by_h_times_the_plastic_strain() {
        // Simple tension past yield: q = σ_y0 + H ε̄ᵖ at every plastic
        // step, and ε̄ᵖ grows.
        let m = law(1e5);
        let (mut state, mut s) = (m.init(&Sym3::ZERO, 1500.0), Sym3::ZERO);
        let de = Sym3::new(-0.3e-3, 1e-3, -0.3e-3, 0.0);
        let mut last = Update::Elastic;
        for _ in 0..40 {
            last = m.update(&mut state, &mut s, &de, 1e-3);
        }
        assert_eq!(last, Update::Plastic);
        assert!(state.plastic_strain > 0.0);
        let want = 2e3 + 1e5 * state.plastic_strain;
        assert!((s.q() / want - 1.0).abs() < 1e-12, "{} vs {want}", s.q());
    }

    #[test]
    fn without_hardening_it_is_the_perfect_law() {
        let (m, perfect) = (law(0.0), law(0.0).perfect);
        let (mut state, mut a, mut b) = (m.init(&Sym3::ZERO, 1500.0), Sym3::ZERO, Sym3::ZERO);
        let de = Sym3::new(-0.3e-3, 1e-3, -0.1e-3, 0.2e-3);
        for _ in 0..20 {
            let ua = m.update(&mut state, &mut a, &de, 1e-3);
            let ub = perfect.update(&mut (), &mut b, &de, 1e-3);
            assert_eq!(ua, ub);
            assert!((a - b).norm() <= 1e-12 * b.norm(), "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn params_refuse_a_negative_hardening_modulus() {
        assert!(matches!(params(-1.0), Err(VonMisesError::Hardening(_))));
        assert!(matches!(params(f64::NAN), Err(VonMisesError::Hardening(_))));
        assert!(params(0.0).is_ok());
    }
}
