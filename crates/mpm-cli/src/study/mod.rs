//! `mpm study SCENARIO --vary KEY=V1,V2,… [--vary …] --out DIR`: a sweep
//! over scenario values (the full product), each run an `mpm run` of a
//! variant of the scenario's text with the values written in
//! (docs/study.md). The parts: the `--vary` keys and the substitution
//! ([`keys`]), the variants and the study folder ([`sweep`]), running them
//! ([`execute`]), reading a run ([`measure`]), the table ([`collect`]) and
//! its figures ([`plot`]), and the files for a cluster scheduler
//! ([`emit`]).

mod collect;
mod emit;
mod execute;
mod keys;
mod measure;
mod plot;
mod sweep;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use mpm_io::cost::Limits;
use mpm_io::MaterialRegistry;

use emit::Emit;
use execute::{Plan, State};
use sweep::{StudyDir, Sweep, Variant};

/// `mpm study`'s arguments.
#[derive(Args)]
pub struct StudyArgs {
    /// A RON scenario file.
    #[arg(required_unless_present = "collect")]
    scenario: Option<PathBuf>,
    /// A scenario value by its key path and the values it takes, as RON
    /// text: `time.dt=Courant(0.2),Courant(0.1)`, `silo.size=0.04,0.02`,
    /// `solver.scheme=Usl,Musl`, `bodies[0].fill=PerElement(2),PerElement(3)`,
    /// `solver.flip=1.0,0.95`. Commas inside brackets belong to the value.
    /// A key not written in the scenario (a defaulted field) is added to
    /// its parent, which must be written. Repeat for more keys: the sweep
    /// runs every combination.
    #[arg(
        long = "vary",
        value_name = "KEY=V1,V2,…",
        required_unless_present = "collect"
    )]
    vary: Vec<String>,
    /// The run the errors are measured against: `finest` (the run with
    /// each key at its finest value: the value whose runs took the most
    /// particle-steps, i.e. the smallest mesh size or step, the most
    /// particles per element; the last listed where the values cost within
    /// 10 % of each other, as schemes do), `last` (each key at its last
    /// listed value), or a run folder (or its summary.json) of a separate
    /// run of the same problem. Default: finest.
    #[arg(long, value_name = "finest|last|RUN")]
    reference: Option<String>,
    /// The study folder: `study.json`, `variants/<run>.ron`, `runs/<run>/`,
    /// `logs/<run>.log`, `study.csv`, `study.md` and `error_*.png`.
    #[arg(long, required_unless_present = "collect")]
    out: Option<PathBuf>,
    /// Runs at once (default: as many as cores). On the 2-core machine of
    /// docs/study.md two single-threaded runs at once finished a sweep
    /// sooner than one two-threaded run at a time.
    #[arg(long, value_name = "N", allow_negative_numbers = true,
          value_parser = crate::values::at_least_one_usize)]
    jobs: Option<usize>,
    /// Threads of each run (default: the cores shared out among the runs
    /// at once, at least 1). `--jobs 1` alone runs one at a time on all
    /// cores.
    #[arg(long, value_name = "N", allow_negative_numbers = true,
          value_parser = crate::values::threads)]
    threads_per_run: Option<usize>,
    /// Do not run: write DIR/study.slurm (a Slurm job array, one task per
    /// run) or DIR/study.parallel (a GNU parallel command file, one line
    /// per run) and the variant scenarios; gather the results afterwards
    /// with --collect DIR.
    #[arg(long, value_enum, value_name = "slurm|parallel")]
    emit: Option<Emit>,
    /// Gather the finished runs of the study in DIR into study.csv,
    /// study.md and the figures (after --emit, or to redo them).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["scenario", "vary", "out", "emit"])]
    collect: Option<PathBuf>,
    /// As `mpm run --max-cells`, for every run.
    #[arg(long, value_name = "CELLS", default_value_t = Limits::DEFAULT_MAX_CELLS,
          allow_negative_numbers = true, value_parser = crate::values::positive)]
    max_cells: f64,
    /// Replace another study in DIR (its study files, variants, logs and
    /// its runs' files; nothing else). Without it, a folder holding
    /// another sweep is refused; the same sweep again is resumed.
    #[arg(long, conflicts_with = "collect")]
    overwrite: bool,
}

pub fn run(args: StudyArgs, registry: &MaterialRegistry) -> Result<ExitCode> {
    if let Some(dir) = &args.collect {
        collect_only(&StudyDir(dir.clone()), args.reference.as_deref())?;
        return Ok(ExitCode::SUCCESS);
    }
    let (Some(scenario), Some(out)) = (&args.scenario, &args.out) else {
        unreachable!("clap requires them without --collect");
    };
    let vary = args
        .vary
        .iter()
        .map(|v| keys::parse_vary(v))
        .collect::<Result<Vec<_>>>()?;
    let reference = args.reference.clone().unwrap_or_else(|| "finest".into());
    if !matches!(reference.as_str(), "finest" | "last") {
        // A separate run must be there before the sweep runs, not after.
        measure::reference_dir(Path::new(&reference))?;
    }
    let sweep = Sweep::new(scenario, vary, reference)?;
    let (text, _) = crate::read_scenario(Some(scenario))?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let dir = StudyDir(std::fs::canonicalize(out)?);
    // Held to the end: a second study into the folder is refused.
    let _lock = mpm_io::output::RunLock::acquire(&dir.0)?;
    dir.claim(&sweep, args.overwrite)?;
    let variants = checked_variants(&args, &sweep, &text, &dir, registry)?;
    let (todo, finished) = write_variants(&sweep, &dir, variants)?;
    println!(
        "study {}: {} run(s), into {}",
        sweep.describe(),
        sweep.variants.len(),
        dir.0.display()
    );
    if let Some(emit) = args.emit {
        let file = emit::write(emit, &sweep, &dir, args.max_cells)?;
        println!(
            "  wrote {} and {} variant scenario(s); gather the runs with `{}`",
            file.display(),
            sweep.variants.len(),
            emit::collect_command(&dir)?
        );
        return Ok(ExitCode::SUCCESS);
    }
    if finished > 0 {
        println!("  {finished} run(s) finished earlier: not run again");
    }
    run_sweep(&args, &dir, &todo)
}

/// `--collect DIR`: the study's table and figures anew (against
/// `reference` if given, which the study keeps).
fn collect_only(dir: &StudyDir, reference: Option<&str>) -> Result<()> {
    if let Some(r) = reference {
        let mut sweep = Sweep::load(dir)?;
        sweep.reference = r.to_string();
        sweep.save(dir)?;
    }
    report(&collect::write_all(dir)?, dir);
    Ok(())
}

/// Every variant's text, checked (parsed and built as `mpm run` would)
/// before anything is written: a bad value stops the study at once and
/// leaves the folder as it was; and whether its run finished earlier.
fn checked_variants<'s>(
    args: &StudyArgs,
    sweep: &'s Sweep,
    text: &str,
    dir: &StudyDir,
    registry: &MaterialRegistry,
) -> Result<Vec<(&'s Variant, String, bool)>> {
    let limits = Limits {
        max_cells: args.max_cells,
    };
    let mut variants = Vec::new();
    for v in &sweep.variants {
        let named = || format!("variant {} of the study", v.slug);
        let variant = sweep.text(text, v).with_context(named)?;
        let finished =
            args.emit.is_none() && execute::state(&dir.run(&v.slug), &variant) == State::Finished;
        if !finished {
            crate::load(&variant, &dir.variant(&v.slug), registry, &limits).with_context(named)?;
        }
        variants.push((v, variant, finished));
    }
    Ok(variants)
}

/// The study folder's parts, the sweep and each variant's scenario
/// written; the variants still to run, and how many finished earlier.
fn write_variants<'s>(
    sweep: &Sweep,
    dir: &StudyDir,
    variants: Vec<(&'s Variant, String, bool)>,
) -> Result<(Vec<(&'s Variant, String)>, usize)> {
    for sub in ["variants", "runs", "logs"] {
        let d = dir.0.join(sub);
        std::fs::create_dir_all(&d).with_context(|| format!("cannot create {}", d.display()))?;
    }
    sweep.save(dir)?;
    let mut todo = Vec::new();
    let mut finished = 0;
    for (v, variant, done) in variants {
        let path = dir.variant(&v.slug);
        mpm_io::output::write_atomic_bytes(&path, variant.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        if done {
            finished += 1;
        } else {
            todo.push((v, variant));
        }
    }
    Ok((todo, finished))
}

/// Run the variants in `todo`, gather the table, and say what failed or
/// was interrupted.
fn run_sweep(args: &StudyArgs, dir: &StudyDir, todo: &[(&Variant, String)]) -> Result<ExitCode> {
    let cores = crate::threads::cores();
    let jobs = args.jobs.unwrap_or(cores).max(1);
    let plan = Plan {
        jobs,
        threads: args.threads_per_run.unwrap_or((cores / jobs).max(1)),
        max_cells: args.max_cells,
    };
    let interrupt = crate::interrupt::Interrupt::install(crate::interrupt::Role::Study)?;
    let outcomes = execute::run_all(dir, todo, plan, interrupt.flag())?;
    let table = collect::write_all(dir)?;
    report(&table, dir);
    if interrupt.flag().load(std::sync::atomic::Ordering::SeqCst) {
        eprintln!("interrupted: run the same command again to go on where it stopped");
        return Ok(interrupt.exit_code());
    }
    let failed: Vec<&str> = outcomes
        .iter()
        .filter(|o| !o.ok)
        .map(|o| o.slug.as_str())
        .collect();
    if !failed.is_empty() {
        eprintln!(
            "error: {} run(s) failed: {} (their logs are in {})",
            failed.len(),
            failed.join(", "),
            dir.0.join("logs").display()
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

/// What the study wrote.
fn report(table: &collect::Table, dir: &StudyDir) {
    let done = table
        .rows
        .iter()
        .filter(|(_, m)| m.status == "completed")
        .count();
    println!(
        "  {done} of {} run(s) completed; reference: {}\n  wrote {} and {}",
        table.rows.len(),
        table.reference_text(),
        dir.0.join("study.csv").display(),
        dir.0.join("study.md").display()
    );
}
