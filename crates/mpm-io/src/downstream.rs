//! What a downstream crate with laws of its own needs to run scenarios as
//! `mpm run` does (see `examples/custom-material` and
//! `examples/custom-wall-law`): [`run_scenario`], which loads a scenario's
//! text with the crate's registries and runs it to its end, and [`main`],
//! the whole of such a crate's binary.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use mpm_core::StepError;

use crate::registry::Laws;
use crate::run::{RunError, Summary};
use crate::ScenarioError;

/// Why [`run_scenario`] could not run a scenario to its end.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("the run stopped early: {0}")]
    Step(#[from] StepError),
}

/// Load scenario `text` (named `file` in errors) with `registry` and run it
/// into the folder `out`, as `mpm run` does.
pub fn run_scenario(
    text: &str,
    file: &Path,
    registry: &dyn Laws,
    out: &Path,
) -> Result<Summary, Error> {
    let mut built = crate::load_str(text, file, registry)?;
    let (summary, failure) = crate::run(&mut built, text, out, &mut |_| {})?;
    match failure {
        Some(e) => Err(e.into()),
        None => Ok(summary),
    }
}

/// `NAME [SCENARIO] [OUT]`: run the scenario file `SCENARIO` (default: the
/// crate's own, `builtin` = `(name, text)`) with `registry` into `OUT`
/// (default: `default_out`), and print one line on how it ended.
pub fn main(registry: &dyn Laws, builtin: (&str, &str), default_out: &str) -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let scenario = args.next().map(PathBuf::from);
    let out = args
        .next()
        .map_or_else(|| PathBuf::from(default_out), PathBuf::from);
    let (text, file) = match &scenario {
        Some(p) => match std::fs::read_to_string(p) {
            Ok(t) => (t, p.clone()),
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", p.display());
                return ExitCode::FAILURE;
            }
        },
        None => (
            builtin.1.to_string(),
            PathBuf::from(format!("built-in:{}", builtin.0)),
        ),
    };
    match run_scenario(&text, &file, registry, &out) {
        Ok(s) => {
            println!(
                "done: {} steps to t = {:.3} s, {} plastic updates, output in {}",
                s.steps,
                s.t_end,
                s.updates.plastic,
                out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
