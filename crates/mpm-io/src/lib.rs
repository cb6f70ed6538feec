//! Scenarios and output: the RON scenario schema and its validation,
//! building a simulation from it, the run loop, the VTK/CSV/JSON writers
//! and readers of a run folder ([`output::RunLayout`] names its files), the
//! report, and — with the `figures` feature (off by default, on in
//! `mpm-cli`) — the PNG figures, drawn with plotters. Physics lives below
//! this crate; here we only wire, read and write (docs/architecture.md).

pub mod build;
pub mod builder;
pub mod checkpoint;
pub mod conventions;
pub(crate) mod coords;
pub mod cost;
pub mod design_report;
pub mod design_run;
pub mod design_view;
pub mod downstream;
pub mod element;
pub mod error;
#[cfg(feature = "figures")]
pub mod figures;
pub mod fill;
pub mod flow_mode;
pub mod gate;
pub(crate) mod geometry_checks;
pub mod initial_solve;
pub mod law;
pub(crate) mod law_lookup;
pub mod locate;
pub mod outlet_flow;
pub mod outlets_report;
pub mod output;
pub mod parse;
pub(crate) mod parse_error;
pub(crate) mod plausible;
pub mod prelude;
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
pub mod switch_pressure;
pub(crate) mod value_checks;
pub mod wall_laws;
pub mod wall_loads;
pub(crate) mod walls;

pub use build::{build, build_from, BuildInfo, Built, SavedState};
pub use builder::{run_in_memory, SceneBuilder};
pub use error::{ErrorKind, Location, Part, ScenarioError};
pub use parse::parse;
pub use registry::{LawError, Laws, MaterialRegistry, Registries};
pub use run::{resume_point, run, run_with, Progress, ResumePoint, RunError, RunOptions, Summary};
pub use value_checks::MAX_GRAVITY;
pub use wall_laws::WallLawRegistry;

use std::path::Path;

use error::ErrorKind as Kind;

/// Read, parse and build the scenario in `path` with `registry`'s laws (a
/// [`MaterialRegistry`] brings the shipped wall laws; [`Registries`] holds
/// both kinds). Returns the built scenario and the file's text (as
/// [`read_text`] gives it).
pub fn load(path: &Path, registry: &dyn Laws) -> Result<(Built, String), ScenarioError> {
    let text = read_text(path)?;
    let built = load_str(&text, path, registry)?;
    Ok((built, text))
}

/// The text of the RON file `path` (a scenario, a law file): a leading
/// byte-order mark skipped (a file saved "with BOM" failed at 1:1 with
/// "Expected opening `(`"), and a file that is not UTF-8 refused at the
/// line and column of its first byte that is not, with its byte offset
/// (issue 34 item 18).
pub fn read_text(path: &Path) -> Result<String, ScenarioError> {
    let bytes = std::fs::read(path).map_err(|e| {
        ScenarioError::new(path, None, format!("cannot read the file: {e}"))
            .of_kind(Kind::Read)
            .from_source(e)
    })?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    match std::str::from_utf8(bytes) {
        Ok(text) => Ok(text.to_string()),
        Err(e) => {
            let at = e.valid_up_to();
            let good = std::str::from_utf8(&bytes[..at]).expect("valid up to there");
            let line = good.matches('\n').count() + 1;
            let col = good[good.rfind('\n').map_or(0, |i| i + 1)..]
                .chars()
                .count()
                + 1;
            Err(ScenarioError::new(
                path,
                Some(Location { line, col }),
                format!(
                    "the file is not UTF-8 text: byte {at} (0x{:02X}) is not UTF-8 (saved in \
                     another encoding, such as Latin-1?); save it as UTF-8",
                    bytes[at]
                ),
            )
            .of_kind(Kind::Read))
        }
    }
}

/// Parse and build scenario `text` (named `file` in errors).
pub fn load_str(text: &str, file: &Path, registry: &dyn Laws) -> Result<Built, ScenarioError> {
    let scenario = parse(text, file)?;
    build(&scenario, text, file, registry)
}
