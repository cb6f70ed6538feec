//! The filling model (seed eqs. 14–15, docs/equations.md §Filling model).
//!
//! Pressure from a Voigt body: the elastic part follows from
//! `e − e0 = −κ ln(p/p0)`, the viscous part acts only in compaction,
//!
//! `p = p0 exp((1+e0)/κ (1 − exp ε_vol)) + ⟨−μ ε̇_vol⟩`   (seed eq. 14),
//!
//! with `ε_vol = ln(V/V0)` measured from the reference state `(e0, p0)` and
//! carried as the particle state. The deviator follows a Jaumann-rate
//! elasticity with the pressure-dependent shear modulus
//!
//! `G = 3/2 (1 − 2ν)/(1 + ν) (1+e0)/κ p exp ε_vol`   (seed eq. 15 and below),
//!
//! plus the Perzyna viscoplastic flow of seed eq. 13 (`g = q`), integrated by
//! the same backward-Euler return as [`crate::perzyna`].

use crate::params::{cone_slope, positive, ParamError};
use crate::perzyna::perzyna_return;
use crate::{Material, Sym3, Update};

/// `Filling(kappa: 0.02, poisson: 0.3, e0: 0.9, p0: 600.0, friction_angle: 30.0,
/// bulk_viscosity: 1e4, fluidity: 1e4, exponent: 1.0, solid_density: 2850.0)`.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillingParams {
    /// Elastic (swelling) coefficient `κ` of `e − e0 = −κ ln(p/p0)`.
    pub kappa: f64,
    /// Poisson's ratio `ν` that ties `G` to the tangent bulk modulus.
    pub poisson: f64,
    /// Reference void ratio `e0`.
    pub e0: f64,
    /// Reference pressure `p0` (Pa) at `e = e0`.
    pub p0: f64,
    /// Angle of internal friction `φ` in degrees.
    pub friction_angle: f64,
    /// Bulk viscosity `μ` (Pa·s), acting only in compaction.
    pub bulk_viscosity: f64,
    /// Perzyna fluidity `γ` (1/s).
    pub fluidity: f64,
    /// Perzyna exponent `N`.
    pub exponent: f64,
    /// Density of the grains `ρ_s` (kg/m³), for `e = ρ_s/ρ − 1`.
    pub solid_density: f64,
}

impl FillingParams {
    /// The seed's data (docs/equations.md §Filling model).
    pub fn seed() -> Self {
        FillingParams {
            kappa: 0.02,
            poisson: 0.3,
            e0: 0.9,
            p0: 600.0,
            friction_angle: 30.0,
            bulk_viscosity: 1e4,
            fluidity: 1e4,
            exponent: 1.0,
            solid_density: 2850.0,
        }
    }

    /// [`FillingParams::build`] for a material of bulk density `density`
    /// (kg/m³): the grains must be denser than the bulk, or the void ratio
    /// `e = ρ_s/ρ − 1` (docs/equations.md §Filling model) is not positive.
    pub fn build_for_density(&self, density: f64) -> Result<Filling, ParamError> {
        let law = self.build()?;
        // NaN densities are refused too.
        if law.solid_density.partial_cmp(&density) != Some(std::cmp::Ordering::Greater) {
            return Err(ParamError::SolidNotDenserThanBulk {
                solid: law.solid_density,
                bulk: density,
            });
        }
        Ok(law)
    }

    pub fn build(&self) -> Result<Filling, ParamError> {
        let nu = self.poisson;
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(ParamError::Poisson(nu));
        }
        let mu = self.bulk_viscosity;
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(ParamError::BulkViscosity(mu));
        }
        Ok(Filling {
            kappa: positive(self.kappa, ParamError::Kappa)?,
            poisson: nu,
            e0: positive(self.e0, ParamError::VoidRatio)?,
            p0: positive(self.p0, ParamError::ReferencePressure)?,
            m: cone_slope(self.friction_angle)?,
            bulk_viscosity: mu,
            fluidity: positive(self.fluidity, ParamError::Fluidity)?,
            exponent: positive(self.exponent, ParamError::Exponent)?,
            solid_density: positive(self.solid_density, ParamError::SolidDensity)?,
        })
    }
}

/// The filling model of seed eqs. 14–15.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filling {
    pub kappa: f64,
    pub poisson: f64,
    pub e0: f64,
    pub p0: f64,
    /// Cone slope `m` of the static Drucker–Prager surface.
    pub m: f64,
    pub bulk_viscosity: f64,
    pub fluidity: f64,
    pub exponent: f64,
    pub solid_density: f64,
}

/// Per-particle history: the logarithmic volume strain from the reference
/// state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FillingState {
    /// `ε_vol = ln(V/V0)`, extension positive.
    pub eps_vol: f64,
}

/// **(choice)** The exponent of the elastic pressure is capped so that `p`
/// stays below `p0·e^300` and `s : s` cannot overflow; with the seed data the
/// exponent never exceeds `(1+e0)/κ = 95`, so the cap only matters for
/// `κ ≲ 0.006` at extreme compaction.
const MAX_LN_PRESSURE_RATIO: f64 = 300.0;
/// `ε_vol` beyond ±700 cannot be represented through `exp`; a volume ratio
/// of `e^±700` is far past anything physical, so the formulas see it clamped.
const MAX_ABS_EPS_VOL: f64 = 700.0;

impl Filling {
    /// `(p_el, K)`: the elastic pressure `p0 exp((1+e0)/κ (1 − exp ε_vol))`
    /// (seed eq. 14, exponent capped) and the tangent bulk modulus
    /// `K = −dp/dε_vol = p_el (1+e0)/κ exp ε_vol`. Two `exp` calls; `K`
    /// cannot be `0 · ∞` because `exp ε_vol ≤ e^700` is finite.
    pub fn pressure_and_bulk(&self, eps_vol: f64) -> (f64, f64) {
        let c = (1.0 + self.e0) / self.kappa;
        let x = eps_vol.clamp(-MAX_ABS_EPS_VOL, MAX_ABS_EPS_VOL).exp();
        let p_el = self.p0 * (c * (1.0 - x)).min(MAX_LN_PRESSURE_RATIO).exp();
        (p_el, (p_el * c * x).min(f64::MAX))
    }

    /// Elastic part of the pressure (seed eq. 14).
    pub fn elastic_pressure(&self, eps_vol: f64) -> f64 {
        self.pressure_and_bulk(eps_vol).0
    }

    /// Tangent bulk modulus `K = −dp/dε_vol`.
    pub fn tangent_bulk(&self, eps_vol: f64) -> f64 {
        self.pressure_and_bulk(eps_vol).1
    }

    /// `G = 3/2 (1 − 2ν)/(1 + ν) K` for the tangent bulk modulus `K`.
    fn shear_of_bulk(&self, k: f64) -> f64 {
        1.5 * (1.0 - 2.0 * self.poisson) / (1.0 + self.poisson) * k
    }

    /// `G = 3/2 (1 − 2ν)/(1 + ν) K` (docs/equations.md §Filling model).
    pub fn shear_modulus(&self, eps_vol: f64) -> f64 {
        self.shear_of_bulk(self.tangent_bulk(eps_vol))
    }

    /// `ε_vol = ln((1+e)/(1+e0))` with `e = ρ_s/ρ − 1`, i.e.
    /// `ln(ρ_s / (ρ (1+e0)))` (docs/equations.md §Filling model).
    pub fn eps_vol_of_density(&self, density: f64) -> f64 {
        (self.solid_density / (density * (1.0 + self.e0))).ln()
    }
}

impl Material for Filling {
    type State = FillingState;

    fn name(&self) -> &'static str {
        "filling"
    }

    /// `p0 exp((1+e0)/κ (1 − exp ε_vol))` at the `ε_vol` of the density:
    /// `init` ignores the stress it is given, so this is where a particle
    /// starts.
    fn reference_pressure(&self, density: f64) -> Option<f64> {
        (density.is_finite() && density > 0.0)
            .then(|| self.elastic_pressure(self.eps_vol_of_density(density)))
    }

    fn init(&self, _stress: &Sym3, density: f64) -> FillingState {
        debug_assert!(density.is_finite() && density > 0.0, "density {density}");
        let eps_vol = if density.is_finite() && density > 0.0 {
            self.eps_vol_of_density(density)
        } else {
            0.0
        };
        FillingState { eps_vol }
    }

    #[inline]
    fn update(&self, state: &mut FillingState, stress: &mut Sym3, de: &Sym3, dt: f64) -> Update {
        // tr Δε is the increment of ln V (the core updates V ← V exp(tr Δε)).
        let d_vol = de.trace();
        if d_vol.is_finite() {
            state.eps_vol += d_vol;
        }
        let eps = state.eps_vol;
        // Seed eq. 14: total (not incremental) elastic pressure plus the
        // bulk viscosity, the latter only in compaction (⟨−μ ε̇_vol⟩).
        let p_visc = if dt > 0.0 {
            (-self.bulk_viscosity * d_vol / dt).max(0.0)
        } else {
            0.0
        };
        let (p_el, k) = self.pressure_and_bulk(eps);
        let p = p_el + p_visc;
        // Seed eq. 15: s° = 2G (e − eᵛᵖ); G **(choice)** at the end-of-step
        // ε_vol, from the elastic pressure only (the tangent of eq. 14).
        let g = self.shear_of_bulk(k);
        let s_tr = stress.deviator() + de.deviator() * (2.0 * g);
        let trial = s_tr - Sym3::isotropic(p);
        // **(choice)** The static cone uses the total pressure p of the
        // stress (the yield function is a function of σ).
        let a = 3.0 * g * dt.max(0.0) * self.fluidity;
        let (s, u) = perzyna_return(&trial, self.m, a, self.exponent);
        *stress = if s.is_finite() { s } else { Sym3::ZERO };
        u
    }

    /// `sqrt((K + 4G/3)/ρ)` with the tangent moduli; the bulk viscosity
    /// does not enter (it limits the step through `Δt < ρ h²/μ`-type bounds,
    /// which the core has to check separately).
    fn wave_speed(&self, state: &FillingState, _stress: &Sym3, density: f64) -> f64 {
        let k = self.tangent_bulk(state.eps_vol);
        let g = self.shear_of_bulk(k);
        ((k + 4.0 / 3.0 * g) / density).sqrt()
    }

    /// `p²/(2K) + s:s/(4G)` with the current tangent moduli (the complementary
    /// energy of the linearised elastic part).
    fn stored_energy_density(&self, state: &FillingState, stress: &Sym3) -> f64 {
        let k = self.tangent_bulk(state.eps_vol);
        let g = self.shear_of_bulk(k);
        let p = stress.pressure();
        let dev = stress.deviator();
        let vol = if k > 0.0 { 0.5 * p * p / k } else { 0.0 };
        let sh = if g > 0.0 {
            dev.ddot(&dev) / (4.0 * g)
        } else {
            0.0
        };
        let w = vol + sh;
        if w.is_finite() {
            w
        } else {
            f64::MAX
        }
    }
}

impl mpm_checkpoint::Record for FillingState {
    fn write(&self, w: &mut mpm_checkpoint::Writer) {
        w.f64(self.eps_vol);
    }
    fn read(r: &mut mpm_checkpoint::Reader) -> Result<FillingState, mpm_checkpoint::DecodeError> {
        Ok(FillingState { eps_vol: r.f64()? })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed() -> Filling {
        FillingParams::seed().build().unwrap()
    }

    #[test]
    fn pressure_at_one_percent_compaction_is_1544_1() {
        // docs/scenarios.md, filling-model pressure: p(ε_vol = −0.01) = 1544.1 Pa.
        let p = seed().elastic_pressure(-0.01);
        assert!((p / 1544.1 - 1.0).abs() < 1e-3, "p = {p}");
    }

    #[test]
    fn moduli_at_reference_state() {
        // docs/scenarios.md: at ε_vol = 0, K = 57 000 Pa and G = 26 308 Pa.
        let f = seed();
        assert!((f.tangent_bulk(0.0) / 57_000.0 - 1.0).abs() < 1e-12);
        assert!((f.shear_modulus(0.0) / 26_308.0 - 1.0).abs() < 1e-4);
        // K agrees with −dp/dε_vol by central differences (rel 1e-6).
        let h = 1e-6;
        let k_fd = -(f.elastic_pressure(h) - f.elastic_pressure(-h)) / (2.0 * h);
        assert!((k_fd / f.tangent_bulk(0.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn init_from_released_portion_density() {
        // docs/scenarios.md §4: ρ = 1000 kg/m³ → e = 1.85, ε_vol = ln(2.85/1.9).
        let f = seed();
        let st = f.init(&Sym3::ZERO, 1000.0);
        assert!((st.eps_vol - (2.85f64 / 1.9).ln()).abs() < 1e-14);
        assert!(f.elastic_pressure(st.eps_vol) < 1e-15);
    }

    #[test]
    fn params_refuse_unphysical_values() {
        let ok = FillingParams::seed();
        assert!(matches!(
            FillingParams {
                kappa: 0.0,
                ..ok.clone()
            }
            .build(),
            Err(ParamError::Kappa(_))
        ));
        assert!(matches!(
            FillingParams {
                poisson: 0.5,
                ..ok.clone()
            }
            .build(),
            Err(ParamError::Poisson(_))
        ));
        assert!(matches!(
            FillingParams {
                e0: -1.0,
                ..ok.clone()
            }
            .build(),
            Err(ParamError::VoidRatio(_))
        ));
        assert!(matches!(
            FillingParams {
                p0: 0.0,
                ..ok.clone()
            }
            .build(),
            Err(ParamError::ReferencePressure(_))
        ));
        assert!(matches!(
            FillingParams {
                bulk_viscosity: -1.0,
                ..ok.clone()
            }
            .build(),
            Err(ParamError::BulkViscosity(_))
        ));
        assert!(matches!(
            FillingParams {
                solid_density: 0.0,
                ..ok.clone()
            }
            .build(),
            Err(ParamError::SolidDensity(_))
        ));
        assert!(matches!(
            FillingParams {
                friction_angle: 95.0,
                ..ok
            }
            .build(),
            Err(ParamError::FrictionAngle(_))
        ));
    }

    #[test]
    fn grains_no_denser_than_the_bulk_are_refused() {
        let p = FillingParams::seed();
        assert!(p.build_for_density(1500.0).is_ok());
        for bulk in [2850.0, 3000.0, f64::NAN] {
            let e = p.build_for_density(bulk).unwrap_err();
            assert!(
                matches!(e, ParamError::SolidNotDenserThanBulk { solid, .. } if solid == 2850.0),
                "{e}"
            );
        }
        let e = p.build_for_density(3000.0).unwrap_err().to_string();
        assert!(e.contains("e = ρ_s/ρ − 1 = -0.0500"), "{e}");
    }
}
