//! `mpm plot RUN_DIR`: redraw a run's figures from its files.

use std::path::Path;

use anyhow::{Context, Result};

pub fn run(dir: &Path) -> Result<()> {
    anyhow::ensure!(dir.is_dir(), "{} is not a folder", dir.display());
    let files = mpm_io::figures::draw_all(dir)
        .with_context(|| format!("cannot draw the figures of {}", dir.display()))?;
    if files.is_empty() {
        println!("nothing to draw in {}", dir.display());
    }
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
