//! `custom-material [SCENARIO] [OUT]`: run a scenario (default: the shipped
//! `scenario.ron`) with the stock laws plus `VonMises`, into `OUT` (default:
//! `runs/custom-material`).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let scenario = args.next().map(PathBuf::from);
    let out = args
        .next()
        .map_or_else(|| PathBuf::from("runs/custom-material"), PathBuf::from);
    let (text, file) = match &scenario {
        Some(p) => match std::fs::read_to_string(p) {
            Ok(t) => (t, p.clone()),
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", p.display());
                return ExitCode::FAILURE;
            }
        },
        None => (
            custom_material::SCENARIO.to_string(),
            PathBuf::from("built-in:scenario.ron"),
        ),
    };
    match custom_material::run_scenario(&text, &file, &custom_material::registry(), &out) {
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
