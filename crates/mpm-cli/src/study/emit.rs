//! `--emit slurm|parallel`: the sweep's runs for a cluster scheduler
//! instead of this machine: a Slurm job-array script (`study.slurm`, one
//! task per variant) or a GNU parallel command file (`study.parallel`, one
//! line per run), each run the `mpm run` of a variant file into its run
//! folder; `mpm study --collect DIR` then gathers them.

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
fn sh(p: &std::path::Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', r"'\''"))
}

/// The command that runs one variant, `threads` per run.
fn command(dir: &StudyDir, slug: &str, threads: &str) -> String {
    format!(
        "mpm run {} --out {} --overwrite --threads {threads}",
        sh(&dir.variant(slug)),
        sh(&dir.run(slug))
    )
}

/// `study.parallel`: one `mpm run` per line (`parallel -j N < study.parallel`).
pub fn parallel(sweep: &Sweep, dir: &StudyDir) -> String {
    sweep
        .variants
        .iter()
        .map(|v| {
            format!(
                "{} > {} 2>&1\n",
                command(dir, &v.slug, "1"),
                sh(&dir.log(&v.slug))
            )
        })
        .collect()
}

/// `study.slurm`: a job array of one task per variant (`sbatch study.slurm`).
pub fn slurm(sweep: &Sweep, dir: &StudyDir) -> String {
    let slugs: Vec<String> = sweep
        .variants
        .iter()
        .map(|v| format!("  '{}'\n", v.slug))
        .collect();
    // Double quotes, for $SLUG to expand.
    let run = format!(
        "mpm run \"{}\" --out \"{}\" --overwrite --threads \"${{SLURM_CPUS_PER_TASK:-1}}\"",
        dir.variant("$SLUG").display(),
        dir.run("$SLUG").display()
    );
    format!(
        "#!/bin/bash\n\
         # mpm study of {scenario}: {n} runs, one array task each.\n\
         # Submit with `sbatch {file}`; when all have ended, `mpm study --collect {dir}`.\n\
         #SBATCH --job-name=mpm-study\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --output={logs}/%a.log\n\
         SLUGS=(\n{slugs})\n\
         SLUG=${{SLUGS[$SLURM_ARRAY_TASK_ID]}}\n\
         {run}\n",
        scenario = sweep.scenario.display(),
        n = sweep.variants.len(),
        file = dir.0.join("study.slurm").display(),
        dir = dir.0.display(),
        last = sweep.variants.len().saturating_sub(1),
        logs = dir.0.join("logs").display(),
        slugs = slugs.concat(),
    )
}

/// Write the file for `emit` into `dir`; returns its path.
pub fn write(emit: Emit, sweep: &Sweep, dir: &StudyDir) -> Result<std::path::PathBuf> {
    let (name, text) = match emit {
        Emit::Slurm => ("study.slurm", slurm(sweep, dir)),
        Emit::Parallel => ("study.parallel", parallel(sweep, dir)),
    };
    let path = dir.0.join(name);
    write_atomic_bytes(&path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}
