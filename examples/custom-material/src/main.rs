//! `custom-material [SCENARIO] [OUT]`: run a scenario (default: the shipped
//! `scenario.ron`) with the stock laws plus `VonMises`, into `OUT` (default:
//! `runs/custom-material`).

use std::process::ExitCode;

fn main() -> ExitCode {
    mpm_io::downstream::main(
        &custom_material::registry(),
        ("scenario.ron", custom_material::SCENARIO),
        "runs/custom-material",
    )
}
