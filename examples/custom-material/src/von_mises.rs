//! [`VonMises`]: elastic–perfectly plastic von Mises (J2) plasticity with
//! the yield surface `q = σ_y`, returned radially (backward Euler, closed
//! form).

use mpm_constitutive::{Elasticity, ElasticityError, Material, Sym3, Update};

/// `VonMises(young: 1e6, poisson: 0.3, yield_stress: 2e3)` in a scenario.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VonMisesParams {
    /// Young's modulus `E` (Pa).
    pub young: f64,
    /// Poisson's ratio `ν`.
    pub poisson: f64,
    /// Uniaxial yield stress `σ_y` (Pa): the surface is `q = σ_y`.
    pub yield_stress: f64,
}

/// Why a set of von Mises parameters is refused; each message says what to
/// change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VonMisesError {
    #[error(transparent)]
    Elasticity(#[from] ElasticityError),
    #[error(
        "yield stress must be positive and finite (got {0} Pa): give `yield_stress` in Pa, e.g. 2.0e3"
    )]
    YieldStress(f64),
    #[error(
        "hardening modulus must be zero or positive and finite (got {0} Pa): give `hardening` in Pa, e.g. 1.0e5"
    )]
    Hardening(f64),
}

impl VonMisesParams {
    pub fn build(&self) -> Result<VonMises, VonMisesError> {
        let y = self.yield_stress;
        if !(y.is_finite() && y > 0.0) {
            return Err(VonMisesError::YieldStress(y));
        }
        Ok(VonMises {
            elasticity: Elasticity::new(self.young, self.poisson)?,
            yield_stress: y,
        })
    }
}

/// Elastic–perfectly plastic von Mises (J2) law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VonMises {
    pub elasticity: Elasticity,
    /// `σ_y` (Pa).
    pub yield_stress: f64,
}

/// Radial return of `trial` to the cylinder `q = σ_y`: the pressure is kept
/// and the deviator scaled by `σ_y/q_tr` (the closed-form backward-Euler
/// return of J2 plasticity with associated flow, `Δλ = (q_tr − σ_y)/(3G)`).
pub fn radial_return(trial: &Sym3, yield_stress: f64) -> (Sym3, Update) {
    let q = trial.q();
    if q <= yield_stress {
        return (*trial, Update::Elastic);
    }
    let p = trial.pressure();
    (
        trial.deviator() * (yield_stress / q) - Sym3::isotropic(p),
        Update::Plastic,
    )
}

impl Material for VonMises {
    type State = ();

    fn name(&self) -> &'static str {
        "von_mises"
    }

    fn init(&self, _stress: &Sym3, _density: f64) -> Self::State {}

    fn update(&self, _state: &mut (), stress: &mut Sym3, de: &Sym3, _dt: f64) -> Update {
        let trial = *stress + self.elasticity.stress_increment(de);
        let (s, u) = radial_return(&trial, self.yield_stress);
        *stress = s;
        u
    }

    fn wave_speed(&self, _state: &(), _stress: &Sym3, density: f64) -> f64 {
        (self.elasticity.constrained() / density).sqrt()
    }

    fn stored_energy_density(&self, _state: &(), stress: &Sym3) -> f64 {
        self.elasticity.energy_density(stress)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> VonMises {
        VonMisesParams {
            young: 1e6,
            poisson: 0.3,
            yield_stress: 2e3,
        }
        .build()
        .unwrap()
    }

    #[test]
    fn return_lands_on_the_cylinder_and_keeps_pressure() {
        let trial = Sym3::new(-30e3, -5e3, -10e3, 4e3);
        let (s, u) = radial_return(&trial, 2e3);
        assert_eq!(u, Update::Plastic);
        assert!((s.q() - 2e3).abs() < 1e-9);
        assert!((s.pressure() - trial.pressure()).abs() < 1e-9);
    }

    #[test]
    fn uniaxial_tension_yields_at_the_yield_stress() {
        // Unlike Drucker–Prager there is no apex: J2 takes tension as well.
        let m = law();
        let mut s = Sym3::ZERO;
        let de = Sym3::new(-0.3e-3, 1e-3, -0.3e-3, 0.0);
        let mut last = Update::Elastic;
        for _ in 0..20 {
            last = m.update(&mut (), &mut s, &de, 1e-3);
        }
        assert_eq!(last, Update::Plastic);
        assert!((s.q() - 2e3).abs() < 1e-6, "{s:?}");
    }

    #[test]
    fn params_refuse_unphysical_values() {
        let p = |young, poisson, yield_stress| {
            VonMisesParams {
                young,
                poisson,
                yield_stress,
            }
            .build()
        };
        assert!(matches!(
            p(1e6, 0.3, 0.0),
            Err(VonMisesError::YieldStress(_))
        ));
        assert!(matches!(
            p(1e6, 0.5, 1e3),
            Err(VonMisesError::Elasticity(_))
        ));
        assert!(p(1e6, 0.3, 1e3).is_ok());
    }
}
