//! The solver's settings from a scenario's `solver:`: the four options that
//! decide whether a silo flows (`scheme`, `flip`, `volumetric`,
//! `density_floor`) take the written value, or else the preset's
//! (`preset: Silo`, the default, or `Seed`); the rest are checked and
//! passed on. Why the defaults are the shipped silos' settings:
//! `scenarios/*.ron` and docs/equations.md (PIC/FLIP, MUSL, the nodal
//! average, the density floor).

use mpm_core::gap_closing::GapClosing;
use mpm_core::{
    Damping, LostParticles, MassMatrix, Param, Scheme, SetupError, SolverParams, VolumetricStrain,
};
use mpm_mesh::Vec2;

use crate::error::BuildError;
use crate::key_path;
use crate::scenario::{
    DampingSpec, LostKind, MassSpec, Point, SchemeKind, ShapeKind, SolverPreset, SolverSpec,
    VolumetricKind, WallEndsKind,
};

impl SolverPreset {
    pub fn scheme(self) -> SchemeKind {
        match self {
            SolverPreset::Silo => SchemeKind::Musl,
            SolverPreset::Seed => SchemeKind::Usl,
        }
    }

    /// The PIC/FLIP blend: FLIP, or the seed's PIC.
    pub fn flip(self) -> f64 {
        match self {
            SolverPreset::Silo => 1.0,
            SolverPreset::Seed => 0.0,
        }
    }

    pub fn volumetric(self) -> VolumetricKind {
        match self {
            SolverPreset::Silo => VolumetricKind::NodalAverage,
            SolverPreset::Seed => VolumetricKind::Element,
        }
    }

    /// The density floor, a fraction of the initial density (`0`: none).
    pub fn density_floor(self) -> f64 {
        match self {
            SolverPreset::Silo => 0.5,
            SolverPreset::Seed => 0.0,
        }
    }

    /// The shape functions on triangles.
    pub fn shape(self) -> ShapeKind {
        ShapeKind::Linear
    }

    /// What a wall's end does to the material beyond it.
    pub fn wall_ends(self) -> WallEndsKind {
        WallEndsKind::Held
    }
}

/// A setting's value and whether the scenario wrote it (or the preset
/// gave it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting<T> {
    pub value: T,
    pub written: bool,
}

/// The preset-governed settings of a scenario's solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub preset: SolverPreset,
    pub scheme: Setting<SchemeKind>,
    /// Used with `transfer: PicFlip`.
    pub flip: Setting<f64>,
    pub volumetric: Setting<VolumetricKind>,
    pub density_floor: Setting<f64>,
    pub shape: Setting<ShapeKind>,
    pub wall_ends: Setting<WallEndsKind>,
}

fn setting<T: Copy>(written: Option<T>, default: T) -> Setting<T> {
    Setting {
        value: written.unwrap_or(default),
        written: written.is_some(),
    }
}

/// The settings `s` asks for: what it writes, its preset's otherwise.
pub fn settings(s: &SolverSpec) -> Settings {
    let p = s.preset;
    Settings {
        preset: p,
        scheme: setting(s.scheme, p.scheme()),
        flip: setting(s.flip, p.flip()),
        volumetric: setting(s.volumetric, p.volumetric()),
        density_floor: setting(s.density_floor, p.density_floor()),
        shape: setting(s.shape, p.shape()),
        wall_ends: setting(s.wall_ends, p.wall_ends()),
    }
}

impl Settings {
    /// ` (default)` or ` (preset Seed)` after a value the scenario did not
    /// write, for `mpm check`'s solver line.
    pub fn origin<T>(&self, s: &Setting<T>) -> String {
        match (s.written, self.preset) {
            (true, _) => String::new(),
            (false, SolverPreset::Silo) => " (default)".into(),
            (false, p) => format!(" (preset {p:?})"),
        }
    }
}

/// The solver parameters of `s` (with `settings`, its preset-governed
/// values) under `gravity`; the time step is set later. The ranges are
/// [`SolverParams::validate`]'s; a refusal is put in the scenario's words
/// at the key it is written under ([`refusal`]).
pub(crate) fn solver_params(
    s: &SolverSpec,
    settings: &Settings,
    gravity: Point,
) -> Result<SolverParams, BuildError> {
    let params = SolverParams {
        dt: 1.0, // set once the wave speed is known
        gravity: Vec2::new(gravity.0, gravity.1),
        scheme: match settings.scheme.value {
            SchemeKind::Usl => Scheme::Usl,
            SchemeKind::Musl => Scheme::Musl,
        },
        relative_mass_cutoff: s.mass_cutoff,
        damping: match s.damping {
            DampingSpec::None => Damping::None,
            DampingSpec::Local(alpha) => Damping::Local { alpha },
            DampingSpec::Viscous(coefficient) => Damping::Viscous { coefficient },
        },
        damping_until: s.damping_until.unwrap_or(f64::INFINITY),
        gravity_ramp: s.gravity_ramp,
        lost_particles: match s.lost_particles {
            LostKind::Error => LostParticles::Error,
            LostKind::Remove => LostParticles::Remove,
        },
        volumetric: match settings.volumetric.value {
            VolumetricKind::Element => VolumetricStrain::Element,
            VolumetricKind::NodalAverage => VolumetricStrain::NodalAverage,
        },
        density_floor: settings.density_floor.value,
        density_relaxation: s.density_relaxation,
        gap_closing: s.gap_closing.map(|g| GapClosing {
            time: g.time,
            tolerance: g.tolerance,
            both_ways: g.both_ways,
        }),
        mass: match s.mass.unwrap_or_default() {
            MassSpec::Lumped => MassMatrix::Lumped,
            MassSpec::NearlyConsistent { alpha, iterations } => {
                MassMatrix::NearlyConsistent { alpha, iterations }
            }
        },
    };
    match params.validate() {
        Ok(()) => Ok(params),
        Err(SetupError::BadParameter { param, value, .. }) => {
            let (key, message) = refusal(param, value);
            let at = match key {
                "" => key_path!["solver"],
                key => key_path!["solver", key],
            };
            Err(BuildError::at(at, message))
        }
        Err(e) => Err(BuildError::at(key_path!["solver"], e.to_string())),
    }
}

/// The key of `solver:` that [`SolverParams::validate`]'s parameter `param`
/// (of `value`) is written under, and the refusal in the
/// scenario's words: what it must be and what to write instead.
fn refusal(param: Param, value: f64) -> (&'static str, String) {
    let v = value;
    match param {
        Param::GravityRamp => ("gravity_ramp", format!("solver.gravity_ramp must be ≥ 0 s (got {v})")),
        Param::DensityFloor => (
            "density_floor",
            format!("solver.density_floor must lie in [0, 1): a fraction of the initial density (got {v})"),
        ),
        Param::DensityRelaxationWithoutNodalAverage => (
            "density_relaxation",
            "solver.density_relaxation relaxes densities towards their nodal average: it needs \
             volumetric: NodalAverage"
                .into(),
        ),
        Param::DensityRelaxation => (
            "density_relaxation",
            format!("solver.density_relaxation must be a time ≥ 0 in s (0: off; got {v})"),
        ),
        Param::GapClosingWithoutNodalAverage => (
            "gap_closing",
            "solver.gap_closing adds to the nodal average of the volumetric strain: it needs \
             volumetric: NodalAverage"
                .into(),
        ),
        Param::GapClosingTime => (
            "gap_closing",
            format!("solver.gap_closing.time must be a time > 0 in s (got {v})"),
        ),
        Param::GapClosingTolerance => (
            "gap_closing",
            format!("solver.gap_closing.tolerance must be ≥ 0, a difference of ln ρ (got {v})"),
        ),
        Param::RelativeMassCutoff => ("mass_cutoff", format!("solver.mass_cutoff must lie in [0, 1) (got {v})")),
        Param::DampingUntil => (
            "damping_until",
            "solver.damping_until must be a time in s (got NaN); leave it out to damp the whole run"
                .into(),
        ),
        Param::LocalDamping => ("damping", format!("solver.damping: Local(α) needs 0 ≤ α < 1 (got {v})")),
        Param::ViscousDamping => (
            "damping",
            format!("solver.damping: Viscous(c) needs c ≥ 0 in 1/s (got {v})"),
        ),
        Param::MassAlpha => (
            "mass",
            format!(
                "solver.mass: NearlyConsistent needs 0 ≤ alpha < 1 (got {v}): alpha = 1, the \
                 consistent mass alone, is singular with particles as its only integration points \
                 (seed §3.1); 0.5 is usual"
            ),
        ),
        Param::MassIterations => (
            "mass",
            "solver.mass: NearlyConsistent needs iterations ≥ 1 (got 0: that is the lumped \
             mass; write mass: Lumped)"
                .into(),
        ),
        other => ("", format!("solver: the {other} must be in range (got {v})")),
    }
}

/// `solver.mass` in words, for `mpm check`'s solver line.
pub fn describe_mass(m: MassMatrix) -> String {
    match m {
        MassMatrix::Lumped => "lumped mass".into(),
        MassMatrix::NearlyConsistent { alpha, iterations } => format!(
            "nearly consistent mass (α = {alpha}, {iterations} Jacobi sweep{})",
            if iterations == 1 { "" } else { "s" }
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_values_win_over_the_preset() {
        let spec = SolverSpec {
            preset: SolverPreset::Seed,
            flip: Some(1.0),
            ..SolverSpec::default()
        };
        let s = settings(&spec);
        assert_eq!(s.scheme.value, SchemeKind::Usl);
        assert_eq!(
            s.flip,
            Setting {
                value: 1.0,
                written: true
            }
        );
        assert_eq!(s.origin(&s.scheme), " (preset Seed)");
        assert_eq!(s.origin(&s.flip), "");
        let d = settings(&SolverSpec::default());
        assert_eq!(d.volumetric.value, VolumetricKind::NodalAverage);
        assert_eq!(d.density_floor.value, 0.5);
        assert_eq!(d.origin(&d.density_floor), " (default)");
    }

    #[test]
    fn the_mass_matrix_is_checked_by_name() {
        let params = |mass| {
            let spec = SolverSpec {
                mass,
                ..SolverSpec::default()
            };
            solver_params(&spec, &settings(&spec), (0.0, -9.81))
        };
        assert_eq!(params(None).unwrap().mass, MassMatrix::Lumped);
        let nc = |alpha, iterations| Some(MassSpec::NearlyConsistent { alpha, iterations });
        assert_eq!(
            params(nc(0.5, 3)).unwrap().mass,
            MassMatrix::NearlyConsistent {
                alpha: 0.5,
                iterations: 3
            }
        );
        assert!(params(nc(0.0, 1)).is_ok());
        for (alpha, iterations, says) in [
            (1.0, 3, "0 ≤ alpha < 1 (got 1)"),
            (-0.1, 3, "0 ≤ alpha < 1 (got -0.1)"),
            (f64::NAN, 3, "0 ≤ alpha < 1 (got NaN)"),
            (0.5, 0, "iterations ≥ 1"),
        ] {
            let e = params(nc(alpha, iterations)).unwrap_err().to_string();
            assert!(e.contains("solver.mass") && e.contains(says), "{e}");
        }
    }

    #[test]
    fn density_relaxation_is_a_time_and_needs_the_nodal_average() {
        let params = |volumetric, t| {
            let spec = SolverSpec {
                volumetric: Some(volumetric),
                density_relaxation: t,
                ..SolverSpec::default()
            };
            solver_params(&spec, &settings(&spec), (0.0, -9.81))
        };
        let p = params(VolumetricKind::NodalAverage, 0.05).unwrap();
        assert_eq!(p.density_relaxation, 0.05);
        assert_eq!(
            params(VolumetricKind::Element, 0.0)
                .unwrap()
                .density_relaxation,
            0.0
        );
        for (v, t, says) in [
            (VolumetricKind::NodalAverage, -1.0, "a time ≥ 0"),
            (VolumetricKind::NodalAverage, f64::NAN, "a time ≥ 0"),
            (
                VolumetricKind::Element,
                0.05,
                "needs volumetric: NodalAverage",
            ),
        ] {
            let e = params(v, t).unwrap_err().to_string();
            assert!(e.contains("density_relaxation") && e.contains(says), "{e}");
        }
    }

    #[test]
    fn gap_closing_needs_a_time_a_tolerance_and_the_nodal_average() {
        let params = |volumetric, time, tolerance| {
            let spec = SolverSpec {
                volumetric: Some(volumetric),
                gap_closing: Some(crate::scenario::GapClosingSpec {
                    time,
                    tolerance,
                    both_ways: true,
                }),
                ..SolverSpec::default()
            };
            solver_params(&spec, &settings(&spec), (0.0, -9.81))
        };
        let p = params(VolumetricKind::NodalAverage, 0.05, 0.2).unwrap();
        assert_eq!(
            p.gap_closing,
            Some(GapClosing {
                time: 0.05,
                tolerance: 0.2,
                both_ways: true
            })
        );
        let off = SolverSpec::default();
        assert_eq!(
            solver_params(&off, &settings(&off), (0.0, -9.81))
                .unwrap()
                .gap_closing,
            None
        );
        for (v, time, tol, says) in [
            (VolumetricKind::NodalAverage, 0.0, 0.2, "a time > 0"),
            (
                VolumetricKind::NodalAverage,
                f64::INFINITY,
                0.2,
                "a time > 0",
            ),
            (VolumetricKind::NodalAverage, 0.05, -0.1, "must be ≥ 0"),
            (VolumetricKind::NodalAverage, 0.05, f64::NAN, "must be ≥ 0"),
            (
                VolumetricKind::Element,
                0.05,
                0.2,
                "needs volumetric: NodalAverage",
            ),
        ] {
            let e = params(v, time, tol).unwrap_err().to_string();
            assert!(e.contains("gap_closing") && e.contains(says), "{e}");
        }
    }
}
