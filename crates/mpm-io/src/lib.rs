//! Scenarios and output: the RON scenario schema and its validation,
//! building a simulation from it, the run loop, the VTK/CSV/JSON writers
//! and readers of a run folder ([`output::RunLayout`] names its files), the
//! report, and — with the `figures` feature (off by default, on in
//! `mpm-cli`) — the PNG figures, drawn with plotters. Physics lives below
//! this crate; here we only wire, read and write (docs/architecture.md).

pub mod build;
pub mod checkpoint;
pub mod conventions;
pub mod cost;
pub mod design_report;
pub mod design_view;
pub mod downstream;
pub mod element;
pub mod error;
#[cfg(feature = "figures")]
pub mod figures;
pub mod fill;
pub mod gate;
pub(crate) mod geometry_checks;
pub mod locate;
pub mod output;
pub(crate) mod parse_error;
pub(crate) mod plausible;
pub mod registry;
pub mod report;
pub mod run;
pub(crate) mod run_mesh;
pub(crate) mod same_setup;
pub mod scenario;
pub(crate) mod scene;
pub(crate) mod scene_mesh;
pub mod silo;
pub mod silo_design;
pub mod solver_settings;
pub(crate) mod value_checks;
pub mod wall_laws;
pub(crate) mod walls;

pub use build::{build, build_from, parse, BuildInfo, Built, SavedState};
pub use error::{Location, ScenarioError};
pub use registry::{LawError, Laws, MaterialRegistry, Registries};
pub use run::{resume_point, run, run_with, Progress, ResumePoint, RunError, RunOptions, Summary};
pub use value_checks::MAX_GRAVITY;
pub use wall_laws::WallLawRegistry;

use std::path::Path;

/// Read, parse and build the scenario in `path` with `registry`'s laws (a
/// [`MaterialRegistry`] brings the shipped wall laws; [`Registries`] holds
/// both kinds). Returns the built scenario and the file's text.
pub fn load(path: &Path, registry: &dyn Laws) -> Result<(Built, String), ScenarioError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScenarioError::new(path, None, format!("cannot read the scenario: {e}")))?;
    let built = load_str(&text, path, registry)?;
    Ok((built, text))
}

/// Parse and build scenario `text` (named `file` in errors).
pub fn load_str(text: &str, file: &Path, registry: &dyn Laws) -> Result<Built, ScenarioError> {
    let scenario = parse(text, file)?;
    build(&scenario, text, file, registry)
}
