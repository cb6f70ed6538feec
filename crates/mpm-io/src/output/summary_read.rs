//! Reading `summary.json` (the serde of [`crate::run::Summary`]) back for
//! the figures and the report. Every field is optional, so that an older or
//! partial summary still reads (a missing field reads as `None`).

use std::path::Path;

use serde::Deserialize;

use super::summary::read_json;
use super::OutputError;

/// What the figures and the report read of `summary.json`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct SummaryFile {
    pub name: Option<String>,
    pub kinematics: Option<String>,
    pub completed: Option<bool>,
    /// Whether the run stopped because it was asked to.
    pub interrupted: Option<bool>,
    pub error: Option<String>,
    pub particles: Option<u64>,
    pub particles_final: Option<u64>,
    pub steps: Option<u64>,
    pub dt: Option<f64>,
    pub t_end: Option<f64>,
    pub wall_s: Option<f64>,
    pub step_wall_s: Option<f64>,
    pub threads: Option<u64>,
    /// The quasi-static solve of the initial state, if the run had one.
    pub initial_state: Option<crate::initial_solve::InitialSolve>,
    pub particle_steps_per_s: Option<f64>,
    /// Particle-steps taken, and the process's peak resident memory
    /// (bytes); absent in older summaries.
    pub particle_steps: Option<f64>,
    pub peak_memory_bytes: Option<u64>,
    pub mass_initial: Option<f64>,
    pub mass_final: Option<f64>,
    pub mass_removed: Option<f64>,
    pub mass_discharged: Option<f64>,
    pub flow_rate_mean: Option<f64>,
    pub flow_rate_unit: Option<String>,
    /// The section's two axis titles.
    pub axis_labels: Option<(String, String)>,
    pub symmetry_factor: Option<f64>,
    pub traction_max: Vec<TractionMaxRow>,
    /// The length of the traction bands (m; absent in older summaries).
    #[serde(default)]
    pub traction_band: Option<f64>,
    /// The loads on inserts and partitions (none in older summaries).
    #[serde(default)]
    pub wall_loads: Vec<crate::wall_loads::WallLoad>,
    /// The flow mode (none in older summaries, or without a silo).
    #[serde(default)]
    pub flow_mode: Option<crate::flow_mode::FlowModeSummary>,
    pub beverloo: Option<f64>,
    /// Each outlet's discharge (none in older summaries).
    #[serde(default)]
    pub outlets: Vec<crate::outlet_flow::OutletFlow>,
    pub reference: Option<ReferenceFile>,
    /// The mass figures of the model and of the whole silo (absent in
    /// older summaries; [`crate::conventions`]).
    pub model: Option<MassFiguresFile>,
    pub whole: Option<MassFiguresFile>,
    /// The solver's mass balance (the model's), for the mass sources
    /// released.
    pub mass_balance: Option<MassBalanceFile>,
    pub warnings: Vec<String>,
}

/// `summary.json`'s `mass_balance`, the part the report reads.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(default)]
pub struct MassBalanceFile {
    /// Mass the sources released (kg, of the model).
    pub released: f64,
}

/// [`crate::conventions::MassFigures`] as read back.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(default)]
pub struct MassFiguresFile {
    pub mass_initial: Option<f64>,
    pub mass_final: Option<f64>,
    pub mass_removed: Option<f64>,
    pub mass_discharged: Option<f64>,
    pub flow_rate_mean: Option<f64>,
}

impl SummaryFile {
    /// Whether the run reached time `t` (to rounding); a summary without
    /// its end time reached every time. `mpm report` and `mpm study`
    /// compare nothing at a time the run did not reach (the nearest output
    /// would be the run's last, at another time).
    pub fn reached(&self, t: f64) -> bool {
        self.t_end
            .is_none_or(|end| t <= end + 1e-9 * end.abs().max(1.0))
    }

    /// The flow-rate unit the run wrote, if it wrote one.
    pub fn unit(&self) -> Option<&str> {
        self.flow_rate_unit.as_deref()
    }

    /// The outlet's factor from the model to the whole silo (1 when the
    /// summary has none).
    pub fn factor(&self) -> f64 {
        self.symmetry_factor.filter(|f| *f > 0.0).unwrap_or(1.0)
    }

    /// The model's mass figures: as written, or from an older summary's
    /// fields (whose `mass_discharged` is of the whole silo).
    pub fn model_figures(&self) -> MassFiguresFile {
        self.model.unwrap_or(MassFiguresFile {
            mass_initial: self.mass_initial,
            mass_final: self.mass_final,
            mass_removed: self.mass_removed,
            mass_discharged: self.mass_discharged.map(|d| d / self.factor()),
            flow_rate_mean: self.flow_rate_mean.map(|r| r / self.factor()),
        })
    }

    /// The whole silo's mass figures: as written, or the model's times the
    /// factor.
    pub fn whole_figures(&self) -> MassFiguresFile {
        let f = self.factor();
        let m = self.model_figures();
        self.whole.unwrap_or(MassFiguresFile {
            mass_initial: m.mass_initial.map(|v| f * v),
            mass_final: m.mass_final.map(|v| f * v),
            mass_removed: m.mass_removed.map(|v| f * v),
            mass_discharged: self.mass_discharged,
            flow_rate_mean: self.flow_rate_mean,
        })
    }
}

/// `σ_max`, `τ_max` (Pa) over all walls at one output time.
#[derive(Debug, Clone, Copy, Deserialize)]
pub struct TractionMaxRow {
    pub t: f64,
    pub sigma_max: f64,
    pub tau_max: f64,
    /// Over the nodes away from corners and wall ends (absent in older
    /// summaries).
    #[serde(default)]
    pub sigma_max_interior: Option<f64>,
    #[serde(default)]
    pub tau_max_interior: Option<f64>,
    /// Of the tractions averaged over bands of the walls (absent in older
    /// summaries).
    #[serde(default)]
    pub sigma_max_band: Option<f64>,
    #[serde(default)]
    pub tau_max_band: Option<f64>,
}

/// The scenario's reference figures, as the summary repeats them.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct ReferenceFile {
    pub source: Option<String>,
    pub flow_rate: Option<f64>,
    /// `(t, σ_max, τ_max)`.
    pub tractions: Vec<(f64, f64, f64)>,
}

pub fn read_summary(path: &Path) -> Result<SummaryFile, OutputError> {
    read_json(path)
}
