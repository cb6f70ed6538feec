//! `mpm`: run, check and benchmark silo MPM scenarios.

mod bench;
mod check;
mod element;
mod interrupt;
mod plot;
mod progress;
mod report;
mod stream;
mod study;
mod threads;
mod values;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use mpm_io::cost::Limits;
use mpm_io::{Built, MaterialRegistry, ScenarioError};

/// The scenario `mpm run` runs when given none.
const DEFAULT_SCENARIO: &str = include_str!("../../../scenarios/plane-discharge-dp.ron");
const DEFAULT_NAME: &str = "built-in:plane-discharge-dp.ron";

#[derive(Parser)]
#[command(
    name = "mpm",
    version,
    about = "Material point simulations of silo discharge and filling"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (the built-in default when none is given).
    Run(RunArgs),
    /// Set up a scenario's initial state only (a quasi-static solve when
    /// its bodies ask for `QuasiStaticFem`) and write what a run writes at
    /// t = 0: the particle snapshot, the wall tractions and their figures,
    /// and summary.json (with the solve's iterations per increment).
    Init(InitArgs),
    /// Validate a scenario, print what would run and estimate what the run
    /// will cost (particle-steps, snapshots and disk, peak memory, wall
    /// time) from a few real steps timed on this machine.
    Check {
        /// A RON scenario file.
        scenario: PathBuf,
        /// Validate and describe only: no timed steps, no estimate.
        #[arg(long)]
        no_estimate: bool,
        #[command(flatten)]
        resources: Resources,
    },
    /// Particle-steps per second (one particle through one whole step) at 1
    /// and 2 threads, with the wall-time share of each phase, and the
    /// memory bandwidth (docs/performance.md). Rows: the 20 160-particle
    /// elastic column (USL, MUSL, nodal-average volumetric strain, APIC);
    /// the plane Drucker–Prager silo on linear triangles, timed in its
    /// flowing state after 0.5 s (4000 untimed steps), and as shipped, with
    /// smooth shape functions and split wall ends (its cost against the
    /// linear one's in the same command); the linear silo refined to ~80 000 and ~330 000
    /// particles (h/2, h/4, Δt with h), timed early in the discharge after
    /// 100 untimed steps; STREAM copy and triad in GB/s. Each figure is the
    /// median of three rounds; the speedup is over the 1-thread row of the
    /// same run. The default rows take about two minutes on 2 cores.
    Bench {
        /// Timed steps per round and thread count, for every row (default:
        /// 200 for the column, 500 for the silo, 200 for the smooth silo, 120, 30
        /// and 8 for the silo at h/2, h/4 and h/8).
        #[arg(long, value_name = "N", allow_negative_numbers = true,
              value_parser = values::at_least_one)]
        steps: Option<u64>,
        /// Untimed steps before the timed ones, for every row (default:
        /// 10 for the column, 4000 (0.5 s) for the silo, 100 for the
        /// refined silos).
        #[arg(long, value_name = "N", allow_negative_numbers = true,
              value_parser = values::at_least_zero)]
        warmup: Option<u64>,
        /// The rows to run, comma-separated (below). The 1.3 M-particle
        /// silo runs only when asked for (silo-1300k or all): it adds
        /// about a minute.
        #[arg(long, value_enum, value_delimiter = ',', value_name = "ROWS",
              default_value = bench::RowSet::DEFAULT)]
        rows: Vec<bench::RowSet>,
        /// Also write the results as JSON to FILE (one object per row and
        /// thread count: particle_steps_per_s, threads, particles,
        /// scenario, steps, baseline_particle_steps_per_s, speedup,
        /// phase_shares; and the bandwidth rows).
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
        /// The size of each of the three STREAM arrays, MiB; make it
        /// several times the last-level cache (`lscpu`) for a figure of
        /// the memory itself.
        #[arg(long, value_name = "MIB", default_value_t = stream::DEFAULT_MIB,
              allow_negative_numbers = true, value_parser = values::at_least_one_usize)]
        stream_mib: usize,
    },
    /// Drive one material point of a law file's law along a laboratory
    /// path; writes element.csv and element.png.
    Element(element::ElementArgs),
    /// Redraw a run folder's figures (flow rate, flow patterns, wall
    /// tractions) from its files.
    Plot {
        /// A run folder, as `mpm run` wrote it (e.g. runs/plane-discharge-dp).
        run_dir: PathBuf,
        /// Another run of the same silo: draw both runs' last wall tractions
        /// over each other into RUN_DIR/compare_tractions.png (e.g. a
        /// filling run against its final state settled by `mpm init --from`).
        #[arg(long, value_name = "OTHER_DIR")]
        compare: Option<PathBuf>,
    },
    /// A sweep over scenario values: runs every combination of the
    /// `--vary` values (each an `mpm run` of the scenario with the values
    /// written in, resumed where an interrupted sweep stopped), and writes
    /// each run's figures, their error against a reference run and the
    /// cost to DIR/study.csv and study.md, with error-against-cost figures
    /// (docs/study.md). `--emit` writes a Slurm or GNU parallel file
    /// instead, `--collect` gathers the runs afterwards.
    Study(study::StudyArgs),
    /// Compare a run with its reference figures; prints Markdown and
    /// writes RUN_DIR/report.md.
    Report {
        /// A run folder, as `mpm run` wrote it (e.g. runs/plane-discharge-dp).
        run_dir: PathBuf,
    },
}

/// What `mpm run` takes.
#[derive(Args)]
struct RunArgs {
    /// A RON scenario file (default: the built-in
    /// scenarios/plane-discharge-dp.ron).
    scenario: Option<PathBuf>,
    /// Continue the run in RUN_DIR from its checkpoint (checkpoint.bin,
    /// which a run rewrites at each snapshot) to the scenario's end
    /// time, bit for bit as if it had not stopped: the scenario must be
    /// the one the run started with (RUN_DIR/scenario.ron); the files
    /// written up to the checkpoint are kept, series.csv and
    /// wall_tractions.csv continued, later snapshots replaced.
    #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["out", "overwrite", "from"])]
    restart: Option<PathBuf>,
    /// Start from the last checkpoint of the run in RUN_DIR, which may
    /// be of another scenario on the same mesh, materials, walls and
    /// sources: the state at the checkpoint goes on under this
    /// scenario, whose changes (a gate's times, t_end, the output) act
    /// from then on — fill a silo once, then discharge it under
    /// several gate schedules. Written to a folder of its own (--out),
    /// with RUN_DIR's snapshots up to the checkpoint copied and its
    /// series.csv and wall_tractions.csv continued.
    #[arg(long, value_name = "RUN_DIR")]
    from: Option<PathBuf>,
    /// Time each phase of the step and print their shares at the end
    /// (also in summary.json's `phases`); costs about 1 µs per step.
    #[arg(long)]
    profile: bool,
    #[command(flatten)]
    folder: Folder,
    #[command(flatten)]
    resources: Resources,
}

/// What `mpm init` takes.
#[derive(Args)]
struct InitArgs {
    /// A RON scenario file.
    scenario: PathBuf,
    /// Settle a saved state instead of the scenario's fills: a run's
    /// particle snapshot (RUN_DIR/particles_NNNN.vtu), its particles
    /// at rest and stress free, loaded with gravity in the scenario's
    /// QuasiStaticFem increments (5 if it names none), on the
    /// scenario's mesh, walls and materials.
    #[arg(long, value_name = "PARTICLES_VTU")]
    from: Option<PathBuf>,
    /// With --from: gravity in this many increments.
    #[arg(long, requires = "from", allow_negative_numbers = true,
          value_parser = values::at_least_one_u32)]
    increments: Option<u32>,
    /// With --from: converged when the out-of-balance force is below
    /// this share of the weight (a saved flowing state's loose surface
    /// particles can hold it near 1e-4; 1e-3 settles those).
    #[arg(long, requires = "from", allow_negative_numbers = true,
          value_parser = values::positive)]
    tolerance: Option<f64>,
    #[command(flatten)]
    folder: Folder,
    #[command(flatten)]
    resources: Resources,
}

/// Where a run writes.
#[derive(Args)]
struct Folder {
    /// Output folder (default: runs/<the scenario file's stem>, e.g.
    /// runs/plane-discharge-dp for plane-discharge-dp.ron;
    /// runs/plane-discharge-dp-init for `mpm init`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace an earlier run's files in the output folder (only the
    /// files a run writes are removed).
    #[arg(long)]
    overwrite: bool,
}

/// What a run may use of the machine.
#[derive(Args)]
struct Resources {
    /// Worker threads; 0 means all cores (the default without the flag).
    /// More than the cores are capped at their number, with a warning.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = values::threads)]
    threads: Option<usize>,
    /// Refuse a mesh estimated at more than this many triangles before
    /// meshing it (polygon meshes: area / (√3/4 size²); structured: the
    /// cells). Raise it for a finer mesh, up to the mesher's own limit of
    /// 2e7.
    #[arg(long, value_name = "CELLS", default_value_t = Limits::DEFAULT_MAX_CELLS,
          allow_negative_numbers = true, value_parser = values::positive)]
    max_cells: f64,
}

impl Resources {
    fn limits(&self) -> Limits {
        Limits {
            max_cells: self.max_cells,
        }
    }
}

fn main() -> ExitCode {
    match real_main() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", chain_text(&e));
            ExitCode::FAILURE
        }
    }
}

/// An error and its causes, `: `-separated, each cause left out whose text
/// the message before it holds already (an error that names its source
/// in its own sentence printed the OS error twice; issue 34 item 16).
fn chain_text(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

fn real_main() -> Result<ExitCode> {
    let cli = Cli::parse();
    // The pool's other workers poll for the step's work for the length of
    // each step (crates/mpm-core/src/awake.rs, docs/performance.md item 7);
    // MPM_KEEP_AWAKE=0 lets them sleep, as rayon does by default.
    if std::env::var_os("MPM_KEEP_AWAKE").is_none_or(|v| v != "0") {
        mpm_core::keep_awake();
    }
    let registry = MaterialRegistry::with_builtin();
    match cli.command {
        Command::Run(args) => run(args, &registry),
        Command::Init(args) => init(args, &registry),
        Command::Check {
            scenario,
            no_estimate,
            resources,
        } => {
            threads::setup(resources.threads)?;
            let interrupt = interrupt::Interrupt::install(interrupt::Role::Check)?;
            let (text, file) = read_scenario(Some(&scenario))?;
            let built = load(&text, &file, &registry, &resources.limits())?;
            let result = check::run(built, &text, &file, !no_estimate);
            if interrupt.flag().load(std::sync::atomic::Ordering::SeqCst) {
                // Interrupted: the estimate's writes failed, its folder is
                // gone (removed by the estimate or the signal's thread).
                return Ok(interrupt.exit_code());
            }
            result
        }
        Command::Bench {
            steps,
            warmup,
            rows,
            json,
            stream_mib,
        } => {
            bench::run(&bench::Options {
                steps,
                warmup,
                rows,
                json,
                stream_mib,
            })?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Element(args) => {
            element::run(&args, &registry)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Plot { run_dir, compare } => {
            plot::run(&run_dir, compare.as_deref())?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Study(args) => study::run(args, &registry),
        Command::Report { run_dir } => {
            report::run(&run_dir)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// `mpm run`: build the scenario, run it into its folder, draw its
/// figures, and say how it ended.
fn run(args: RunArgs, registry: &MaterialRegistry) -> Result<ExitCode> {
    let RunArgs {
        scenario,
        restart,
        from,
        profile,
        folder: Folder { out, overwrite },
        resources,
    } = args;
    threads::setup(resources.threads)?;
    let interrupt = interrupt::Interrupt::install(interrupt::Role::Run)?;
    let (text, file) = read_scenario(scenario.as_deref())?;
    let mut built = load(&text, &file, registry, &resources.limits())?;
    let out = restart
        .clone()
        .or(out)
        .unwrap_or_else(|| default_out(&file));
    let options = mpm_io::RunOptions {
        stop: Some(interrupt.flag()),
        overwrite,
        initial_only: false,
        restart: restart.is_some(),
        from: from.as_deref(),
        profile,
    };
    let resume = mpm_io::resume_point(&built, &text, &out, &options)?;
    println!("{}", mpm_io::run::describe(&built.info));
    println!("  output      {}", out.display());
    if let Some(p) = &resume {
        let (word, dir) = match &from {
            Some(dir) => ("from       ", dir),
            None => ("restart     from", &out),
        };
        println!(
            "  {word} {}",
            resume_text(&dir.join("checkpoint.bin"), p, built.t_end)
        );
    }
    print_warnings(&built.info.warnings);
    let steps = resume.map_or(built.info.steps, |p| p.step + p.steps_left);
    let mut bar = progress::Bar::new(steps);
    let (summary, failure) =
        mpm_io::run_with(&mut built, &text, &out, &mut |p| bar.update(p), options)?;
    bar.finish();
    // The build's warnings were printed before the run.
    print_warnings(&summary.warnings[built.info.warnings.len()..]);
    match mpm_io::figures::draw_all(&out) {
        Ok(files) => println!(
            "  figures     {} PNG files (redraw with `mpm plot {}`)",
            files.len(),
            out.display()
        ),
        Err(e) => eprintln!("warning: the figures could not be drawn: {e}"),
    }
    if let Some(e) = failure {
        eprintln!("error: {e}");
        eprintln!("what was written so far is kept in {}", out.display());
        return Ok(ExitCode::FAILURE);
    }
    if summary.interrupted {
        eprintln!(
            "{}; what was written is kept in {}",
            summary.error.as_deref().unwrap_or("interrupted"),
            out.display()
        );
        return Ok(interrupt.exit_code());
    }
    // The run's peak, as summary.json has it (the process's peak
    // after the figures were drawn was printed before: 15.5 MB
    // against the summary's 9.8 MB for one run).
    let memory = summary
        .peak_memory_bytes
        .map(|b| format!(", peak memory {}", mpm_io::cost::bytes(b as f64)))
        .unwrap_or_default();
    println!(
        "done: {} steps, t = {:.4} s, {:.1} s wall, {:.3e} particle-steps/s on {} thread(s){memory}",
        summary.steps, summary.t_end, summary.wall_s, summary.particle_steps_per_s, summary.threads
    );
    if let Some(phases) = &summary.phases {
        println!("  phases      {}", mpm_io::run::phases_text(phases));
    }
    Ok(ExitCode::SUCCESS)
}

/// `mpm init`: build the scenario (or settle a saved state) and write
/// what a run writes at `t = 0`.
fn init(args: InitArgs, registry: &MaterialRegistry) -> Result<ExitCode> {
    let InitArgs {
        scenario,
        from,
        increments,
        tolerance,
        folder: Folder { out, overwrite },
        resources,
    } = args;
    threads::setup(resources.threads)?;
    let (text, file) = read_scenario(Some(&scenario))?;
    let mut built = match &from {
        None => load(&text, &file, registry, &resources.limits())?,
        Some(path) => {
            check_snapshot(path)?;
            let frame = mpm_io::output::read_particles_vtu(path)
                .with_context(|| format!("reading the saved state {}", path.display()))?;
            let saved = mpm_io::SavedState {
                frame: &frame,
                file: path,
                increments,
                tolerance,
            };
            load_saved(&text, &file, registry, &resources.limits(), saved)?
        }
    };
    let out = out.unwrap_or_else(|| {
        let run = default_out(&file);
        run.with_file_name(format!(
            "{}-init",
            run.file_name().unwrap_or_default().to_string_lossy()
        ))
    });
    println!("{}", mpm_io::run::describe(&built.info));
    print_warnings(&built.info.warnings);
    let options = mpm_io::RunOptions {
        overwrite,
        initial_only: true,
        ..Default::default()
    };
    let (summary, _) = mpm_io::run_with(&mut built, &text, &out, &mut |_| {}, options)?;
    let files = mpm_io::figures::draw_all(&out)?;
    println!(
        "initial state written to {} ({} figures); largest wall tractions {}",
        out.display(),
        files.len(),
        summary
            .traction_max
            .first()
            .map(|m| format!(
                "sigma {:.0} Pa, tau {:.0} Pa (interior nodes: {:.0}, {:.0}; over bands of \
                 {} m: {:.0}, {:.0})",
                m.sigma_max,
                m.tau_max,
                m.sigma_max_interior,
                m.tau_max_interior,
                summary.traction_band,
                m.sigma_max_band,
                m.tau_max_band
            ))
            .unwrap_or_else(|| {
                "none at t = 0 (only a quasi-static solve gives them there; a run \
                 averages them over its first traction window)"
                    .into()
            })
    );
    Ok(ExitCode::SUCCESS)
}

/// The scenario's text and the name errors use for it.
fn read_scenario(path: Option<&Path>) -> Result<(String, PathBuf)> {
    match path {
        None => Ok((DEFAULT_SCENARIO.to_string(), PathBuf::from(DEFAULT_NAME))),
        Some(p) => Ok((scenario_or_exit(mpm_io::read_text(p))?, p.to_path_buf())),
    }
}

/// A scenario error is the user's to fix: print it plainly.
fn scenario_or_exit<T>(r: Result<T, ScenarioError>) -> Result<T> {
    r.map_err(|e| anyhow::anyhow!("{e}"))
}

/// Parse scenario `text` (named `file`), refuse a mesh beyond `limits`
/// before meshing it, and build it.
fn load(text: &str, file: &Path, registry: &MaterialRegistry, limits: &Limits) -> Result<Built> {
    let scenario = scenario_or_exit(mpm_io::parse(text, file))?;
    scenario_or_exit(mpm_io::cost::preflight(&scenario, file, limits))?;
    scenario_or_exit(mpm_io::build(&scenario, text, file, registry))
}

/// [`load`] with a saved state's particles in place of the fills.
fn load_saved(
    text: &str,
    file: &Path,
    registry: &MaterialRegistry,
    limits: &Limits,
    saved: mpm_io::SavedState,
) -> Result<Built> {
    let scenario = scenario_or_exit(mpm_io::parse(text, file))?;
    scenario_or_exit(mpm_io::cost::preflight(&scenario, file, limits))?;
    scenario_or_exit(mpm_io::build_from(&scenario, text, file, registry, saved))
}

/// `mpm init --from` takes one snapshot, `particles_NNNN.vtu`: a run
/// folder or its `particles.pvd` is refused naming the one to give (its
/// last), not read as a broken VTU (issue 34 item 15).
fn check_snapshot(path: &Path) -> Result<()> {
    let (pvd, what) = if path.is_dir() {
        (path.join("particles.pvd"), "is a folder")
    } else if path.extension().is_some_and(|e| e == "pvd") {
        (path.to_path_buf(), "lists a run's snapshots")
    } else {
        return Ok(());
    };
    let last = mpm_io::output::read_pvd(&pvd)
        .ok()
        .and_then(|entries| entries.last().map(|e| e.file.clone()))
        .map(|file| {
            let dir = pvd.parent().unwrap_or(Path::new("."));
            format!(", e.g. its last, {}", dir.join(file).display())
        })
        .unwrap_or_default();
    anyhow::bail!(
        "--from {}: it {what}; give one snapshot, a particles_NNNN.vtu file{last}",
        path.display()
    )
}

/// `warning: …` on stderr, one a line.
fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Where a run goes on from its checkpoint at `path`, and what is left.
fn resume_text(path: &Path, p: &mpm_io::ResumePoint, t_end: f64) -> String {
    let mass = p
        .mass
        .map(|m| format!(", mass {m:.6e}"))
        .unwrap_or_default();
    format!(
        "{}: its last snapshot, t = {:.4} s (step {}{mass}); the run goes on from there, not \
         from where it stopped: {} step(s) to t_end = {} s",
        path.display(),
        p.time,
        p.step,
        p.steps_left,
        t_end
    )
}

/// `runs/<file stem>`: a folder name without the spaces and brackets that
/// a scenario's `name` often has.
fn default_out(file: &Path) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into());
    let stem = stem.trim_start_matches("built-in:").to_string();
    PathBuf::from("runs").join(stem)
}
