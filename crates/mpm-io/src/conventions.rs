//! The two conventions of a run's mass figures (README §What a run
//! writes): of the model that ran (`_model`: a half model holds half the
//! silo) and of the whole silo (`_whole`: the model's figures times the
//! outlet's symmetry factor, 2 for a half model cut at a symmetry line, 1
//! otherwise; an axisymmetric model already holds whole rings). In each
//! convention the mass balances: `mass + mass_removed + mass_discharged`
//! is what was supplied. The older columns and fields keep their mixed
//! meaning (`mass`, `mass_removed` of the model; `mass_discharged`,
//! `flow_rate` of the whole silo), so that older readers still read.

use mpm_core::MassBalance;

/// Columns appended to `series.csv` after the older ones, in this order:
/// the model's mass, removed and discharged mass and flow rate, then the
/// same of the whole silo.
pub const SERIES_CONVENTION_COLUMNS: &[&str] = &[
    "mass_model",
    "mass_removed_model",
    "mass_discharged_model",
    "flow_rate_model",
    "mass_whole",
    "mass_removed_whole",
    "mass_discharged_whole",
    "flow_rate_whole",
];

/// The mass figures of a run in one convention (kg, or kg per metre of
/// depth in plane strain; the flow rate in the summary's unit).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MassFigures {
    pub mass_initial: f64,
    pub mass_final: f64,
    pub mass_removed: f64,
    pub mass_discharged: f64,
    pub flow_rate_mean: Option<f64>,
}

impl MassFigures {
    /// These figures times `factor`.
    pub fn scaled(&self, factor: f64) -> MassFigures {
        MassFigures {
            mass_initial: factor * self.mass_initial,
            mass_final: factor * self.mass_final,
            mass_removed: factor * self.mass_removed,
            mass_discharged: factor * self.mass_discharged,
            flow_rate_mean: self.flow_rate_mean.map(|r| factor * r),
        }
    }
}

/// The values of [`SERIES_CONVENTION_COLUMNS`] for a row whose model
/// figures are `mass`, `removed`, `discharged` and `rate`.
pub fn series_values(mass: f64, removed: f64, discharged: f64, rate: f64, factor: f64) -> [f64; 8] {
    [
        mass,
        removed,
        discharged,
        rate,
        factor * mass,
        factor * removed,
        factor * discharged,
        factor * rate,
    ]
}

/// The share of the supplied mass that may leave the mesh elsewhere than
/// through an outlet before a run warns.
pub const REMOVED_WARNING_SHARE: f64 = 1e-3;

/// The warning a run gives when more than [`REMOVED_WARNING_SHARE`] of the
/// mass supplied left the mesh elsewhere than through an outlet, if it
/// did.
pub fn removed_warning(b: &MassBalance) -> Option<String> {
    let share = b.removed / b.supplied;
    (b.supplied > 0.0 && share > REMOVED_WARNING_SHARE).then(|| {
        format!(
            "{:.4e} kg ({:.2} % of the mass supplied, {} particles) left the mesh elsewhere than \
             through the outlet and was removed, not counted as discharge",
            b.removed,
            100.0 * share,
            b.removed_count
        )
    })
}
