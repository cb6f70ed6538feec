//! `mpm report RUN_DIR`: the run against its reference figures, as
//! Markdown (also written to `RUN_DIR/report.md`).

use std::path::Path;

use anyhow::{Context, Result};

pub fn run(dir: &Path) -> Result<()> {
    let md = mpm_io::report::report(dir)
        .with_context(|| format!("cannot report on {}", dir.display()))?;
    print!("{md}");
    Ok(())
}
