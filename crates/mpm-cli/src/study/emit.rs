//! `--emit slurm|parallel`: the sweep's runs for a cluster scheduler
//! instead of this machine: a Slurm job-array script (`study.slurm`, one
//! task per variant) or a GNU parallel command file (`study.parallel`, one
//! line per run), each run the `mpm run` of a variant file into its run
//! folder, by this `mpm`'s absolute path (as the local runner starts it:
//! a node need not have `mpm` on its PATH) and with the study's
//! `--max-cells` (issue 34 item 14); `mpm study --collect DIR` then gathers them. Every path
//! is quoted, so a folder with a space in its name works.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use mpm_io::output::write_atomic_bytes;

use super::sweep::{StudyDir, Sweep};

/// Which scheduler's file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Emit {
    Slurm,
    Parallel,
}

/// A path for a shell line: single-quoted.
fn sh(p: &Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', r"'\''"))
}

/// This `mpm`, by its absolute path.
fn exe() -> Result<PathBuf> {
    std::env::current_exe().context("cannot find the mpm executable")
}

/// `mpm study --collect DIR`, quoted for a shell.
pub fn collect_command(dir: &StudyDir) -> Result<String> {
    Ok(format!("{} study --collect {}", sh(&exe()?), sh(&dir.0)))
}

/// What every run is given besides its files, as the local runner gives
/// it: the threads (a shell word) and the study's `--max-cells`.
fn options(threads: &str, max_cells: f64) -> String {
    format!("--overwrite --threads {threads} --max-cells {max_cells}")
}

/// `study.parallel`: one `mpm run` per line (`parallel -j N < study.parallel`).
pub fn parallel(sweep: &Sweep, dir: &StudyDir, max_cells: f64) -> Result<String> {
    let exe = sh(&exe()?);
    Ok(sweep
        .variants
        .iter()
        .map(|v| {
            format!(
                "{exe} run {} --out {} {} > {} 2>&1\n",
                sh(&dir.variant(&v.slug)),
                sh(&dir.run(&v.slug)),
                options("1", max_cells),
                sh(&dir.log(&v.slug))
            )
        })
        .collect())
}

/// `study.slurm`: a job array of one task per variant (`sbatch study.slurm`).
pub fn slurm(sweep: &Sweep, dir: &StudyDir, max_cells: f64) -> Result<String> {
    let slugs: Vec<String> = sweep
        .variants
        .iter()
        .map(|v| format!("  '{}'\n", v.slug))
        .collect();
    // The folders single-quoted, $SLUG double-quoted (to expand).
    let run = format!(
        "{exe} run {variants}/\"$SLUG\".ron --out {runs}/\"$SLUG\" {options}",
        exe = sh(&exe()?),
        variants = sh(&dir.0.join("variants")),
        runs = sh(&dir.0.join("runs")),
        options = options("\"${SLURM_CPUS_PER_TASK:-1}\"", max_cells),
    );
    Ok(format!(
        "#!/bin/bash\n\
         # mpm study of {scenario}: {n} runs, one array task each.\n\
         # Submit with `sbatch {file}`; when all have ended, `{collect}`.\n\
         #SBATCH --job-name=mpm-study\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --output=\"{logs}/%a.log\"\n\
         SLUGS=(\n{slugs})\n\
         SLUG=${{SLUGS[$SLURM_ARRAY_TASK_ID]}}\n\
         {run}\n",
        scenario = sweep.scenario.display(),
        n = sweep.variants.len(),
        file = sh(&dir.0.join("study.slurm")),
        collect = collect_command(dir)?,
        last = sweep.variants.len().saturating_sub(1),
        logs = dir.0.join("logs").display(),
        slugs = slugs.concat(),
    ))
}

/// Write the file for `emit` into `dir`, each run with `max_cells`;
/// returns its path.
pub fn write(emit: Emit, sweep: &Sweep, dir: &StudyDir, max_cells: f64) -> Result<PathBuf> {
    let (name, text) = match emit {
        Emit::Slurm => ("study.slurm", slurm(sweep, dir, max_cells)?),
        Emit::Parallel => ("study.parallel", parallel(sweep, dir, max_cells)?),
    };
    let path = dir.0.join(name);
    write_atomic_bytes(&path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}
