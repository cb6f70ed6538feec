//! `mpm plot RUN_DIR [--compare OTHER_DIR]`: redraw a run's figures from
//! its files (and its last tractions over another run's).

use std::path::Path;

use anyhow::{Context, Result};

pub fn run(dir: &Path, compare: Option<&Path>) -> Result<()> {
    anyhow::ensure!(dir.is_dir(), "{} is not a folder", dir.display());
    let mut files = mpm_io::figures::draw_all(dir)
        .with_context(|| format!("cannot draw the figures of {}", dir.display()))?;
    if let Some(other) = compare {
        anyhow::ensure!(other.is_dir(), "{} is not a folder", other.display());
        files.push(
            mpm_io::figures::draw_compare_tractions(dir, other).with_context(|| {
                format!(
                    "cannot compare the tractions of {} with those of {}",
                    dir.display(),
                    other.display()
                )
            })?,
        );
    }
    // As `mpm report` on a folder without a run (issue 34 item 20).
    anyhow::ensure!(
        !files.is_empty(),
        "nothing to draw in {}: no series.csv, wall_tractions.csv or particle snapshots there; \
         is it a run folder?",
        dir.display()
    );
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
