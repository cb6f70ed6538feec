//! `custom-wall-law [SCENARIO] [OUT]`: run a scenario (default: the shipped
//! `scenario.ron`) with the stock laws plus `AdhesiveCoulomb`, into `OUT`
//! (default: `runs/custom-wall-law`).

use std::process::ExitCode;

fn main() -> ExitCode {
    mpm_io::downstream::main(
        &custom_wall_law::registries(),
        ("scenario.ron", custom_wall_law::SCENARIO),
        "runs/custom-wall-law",
    )
}
