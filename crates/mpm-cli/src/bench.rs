//! `mpm bench`: particle-steps per second (one particle through one whole
//! step) of the elastic column and of the plane Drucker–Prager silo at its
//! shipped and at refined resolutions, each at 1 and 2 threads, with the
//! wall-time share of each phase of the step; and a STREAM-like memory
//! bandwidth in GB/s (docs/performance.md).
//!
//! Every figure is measured in this process in rounds that alternate the
//! rows (and the thread counts), and each row's figure is the median over
//! the rounds, so that the ratios (the speedup over the 1-thread row) are
//! meaningful on a shared, noisy machine; the absolute figures are not.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::ValueEnum;
use mpm_core::{PhaseTimes, Solver};
use mpm_io::MaterialRegistry;
use serde_json::{json, Value};

use crate::stream;

/// 36 × 70 quads → 5 040 triangles × 4 particles = 20 160 particles.
pub const BENCH_SCENARIO: &str = r#"
Scenario(
    name: "bench: elastic column",
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (0.0, 2.2), cells: (36, 77), diagonal: Alternating),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 2.0)), fill: PerElement(2))],
    boundaries: [(at: X(0.0), condition: FixX), (at: X(1.0), condition: FixX), (at: Y(0.0), condition: FixY)],
    solver: (SOLVER, density_floor: 0.0),
    time: (t_end: 1.0, dt: Courant(0.5)),
)
"#;

/// The plane Drucker–Prager silo as shipped (mesh size 0.047 m,
/// Δt = 1.25e-4 s, smooth shape functions, split wall ends).
const SILO: &str = include_str!("../../../scenarios/plane-discharge-dp.ron");
const SILO_SIZE: &str = "size: 0.047,";
const SILO_DT: &str = "dt: Fixed(1.25e-4)";
const SILO_H: f64 = 0.047;
const SILO_STEP: f64 = 1.25e-4;
/// The shipped silo's shape functions and wall ends (docs/accuracy-vs-speed.md
/// §Why the rate drifted), and the linear triangles' the other silo rows
/// keep (the rows of docs/performance.md).
const SILO_SMOOTH: &str = "shape: Smooth(2), wall_ends: Split)";
const SILO_LINEAR: &str = "shape: Linear, wall_ends: Held)";

/// `(label, solver options)` of the column's rows; the first is the
/// baseline of the column's "× the first row".
const COLUMN_ROWS: &[(&str, &str)] = &[
    ("USL", "scheme: Usl, volumetric: Element"),
    ("MUSL", "scheme: Musl, volumetric: Element"),
    (
        "USL, nodal-average volumetric strain",
        "scheme: Usl, volumetric: NodalAverage",
    ),
    (
        "MUSL, APIC",
        "scheme: Musl, transfer: Apic, volumetric: Element",
    ),
];

/// Rounds over all rows; each row's figure is its median over the rounds,
/// so that a burst of load on the shared machine does not skew one row.
const ROUNDS: usize = 3;

/// The thread counts of every row; the first is the baseline of the
/// speedup.
const THREADS: [usize; 2] = [1, 2];

/// The groups of rows `--rows` picks from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RowSet {
    /// The 20 160-particle elastic column: USL, MUSL, nodal average, APIC.
    Column,
    /// The shipped plane DP silo (20 900 particles) on linear triangles
    /// (`shape: Linear, wall_ends: Held`, as shipped before the smooth
    /// functions), flowing after 0.5 s.
    Silo,
    /// The silo refined to ~80 000 and ~330 000 particles.
    Refined,
    /// The silo refined to ~80 000 particles.
    #[value(name = "silo-80k")]
    Silo80k,
    /// The silo refined to ~330 000 particles.
    #[value(name = "silo-330k")]
    Silo330k,
    /// The silo refined to ~1 300 000 particles (long: not in the default).
    #[value(name = "silo-1300k")]
    Silo1300k,
    /// The shipped silo as it is, with smooth shape functions and split
    /// wall ends (`shape: Smooth(2), wall_ends: Split`), flowing after 0.5 s.
    #[value(name = "silo-smooth")]
    SiloSmooth,
    /// Memory bandwidth: copy and triad over 3 × 64 MiB of f64.
    Stream,
    /// Everything, the 1.3 M-particle silo included.
    All,
}

impl RowSet {
    /// What `--rows` means when not given.
    pub const DEFAULT: &'static str = "column,silo,silo-smooth,refined,stream";

    fn includes(self, other: RowSet) -> bool {
        self == other
            || self == RowSet::All
            || (self == RowSet::Refined && matches!(other, RowSet::Silo80k | RowSet::Silo330k))
    }
}

/// What `mpm bench` was asked for.
pub struct Options {
    /// Timed steps per round and thread count, for every row (default: per
    /// row, see [`cases`]).
    pub steps: Option<u64>,
    /// Untimed steps before the timed ones, for every row (default: per
    /// row).
    pub warmup: Option<u64>,
    pub rows: Vec<RowSet>,
    pub json: Option<PathBuf>,
    /// The size of each STREAM array, MiB.
    pub stream_mib: usize,
}

/// One benchmarked configuration, timed at each of [`THREADS`].
struct Case {
    /// The `--rows` group it belongs to.
    set: RowSet,
    label: String,
    /// What is timed, in words (the state, the steps).
    scenario: String,
    text: String,
    warmup: u64,
    steps: u64,
    /// Build a fresh state for every timed chunk (the column: USL with
    /// FLIP goes unstable at its free top after a few hundred steps);
    /// otherwise one state is warmed up once, at the largest thread count,
    /// and timed in chunks that alternate the thread counts.
    fresh: bool,
}

/// The silo's text with the mesh size divided by `refine` and the step
/// with it, on linear triangles unless `smooth`.
fn silo_text(refine: f64, smooth: bool) -> String {
    assert!(SILO.contains(SILO_SIZE) && SILO.contains(SILO_DT) && SILO.contains(SILO_SMOOTH));
    let mut text = SILO.to_string();
    if !smooth {
        text = text.replace(SILO_SMOOTH, SILO_LINEAR);
    }
    if refine == 1.0 {
        return text;
    }
    let h = SILO_H / refine;
    let dt = SILO_STEP / refine;
    text.replace(SILO_SIZE, &format!("size: {h},"))
        .replace(SILO_DT, &format!("dt: Fixed({dt:e})"))
}

/// The rows `options` asks for, in order.
fn cases(options: &Options) -> Vec<Case> {
    let wanted = |s: RowSet| options.rows.iter().any(|r| r.includes(s));
    let mut out = Vec::new();
    if wanted(RowSet::Column) {
        let warmup = options.warmup.unwrap_or(10);
        let steps = options.steps.unwrap_or(200);
        for &(label, solver) in COLUMN_ROWS {
            out.push(Case {
                set: RowSet::Column,
                label: format!("elastic column, {label}"),
                scenario: format!(
                    "elastic column (20 160 particles, Courant 0.5, {solver}): a fresh \
                     column per round, {warmup} untimed steps, then {steps} timed"
                ),
                text: BENCH_SCENARIO.replace("SOLVER", solver),
                warmup,
                steps,
                fresh: true,
            });
        }
    }
    // (set, refinement, default warm-up, default timed steps per round).
    let silos = [
        (RowSet::Silo, 1.0, 4000, 500),
        (RowSet::SiloSmooth, 1.0, 4000, 200),
        (RowSet::Silo80k, 2.0, 100, 120),
        (RowSet::Silo330k, 4.0, 100, 30),
        (RowSet::Silo1300k, 8.0, 100, 8),
    ];
    for (set, refine, warmup, steps) in silos {
        if !wanted(set) {
            continue;
        }
        let warmup = options.warmup.unwrap_or(warmup);
        let steps = options.steps.unwrap_or(steps);
        let (h, dt) = (SILO_H / refine, SILO_STEP / refine);
        let smooth = set == RowSet::SiloSmooth;
        let flowing = matches!(set, RowSet::Silo | RowSet::SiloSmooth);
        let state = if flowing && options.warmup.is_none() {
            "in its flowing state".to_string()
        } else {
            "early in the discharge, not yet the flowing state".to_string()
        };
        out.push(Case {
            set,
            label: if smooth {
                "plane DP silo, smooth".to_string()
            } else if refine == 1.0 {
                "plane DP silo".to_string()
            } else {
                format!("plane DP silo, h/{refine}")
            },
            scenario: format!(
                "scenarios/plane-discharge-dp.ron{} with size {h} m, dt {dt:e} s: {warmup} \
                 untimed steps (t = {:.4} s, {state}), then {steps} timed steps per round \
                 and thread count, the thread counts alternating",
                if smooth {
                    format!(" ({}", SILO_SMOOTH)
                } else {
                    format!(" on linear triangles ({}", SILO_LINEAR)
                },
                warmup as f64 * dt
            ),
            text: silo_text(refine, smooth),
            warmup,
            steps,
            fresh: false,
        });
    }
    out
}

/// What one case measured at one thread count.
#[derive(Default)]
struct Measured {
    /// Particle-steps per second of each round.
    rates: Vec<f64>,
    /// Particles when the timing started (the first round).
    particles: Option<usize>,
    /// Wall time per phase over every timed step.
    phases: PhaseTimes,
    /// Wall and CPU time over every timed step.
    time: Timed,
}

impl Measured {
    fn median(&self) -> f64 {
        median(&self.rates)
    }
}

/// Wall and process CPU seconds summed over timed intervals (the CPU time
/// when the system gives it: [`cpu_seconds`]).
#[derive(Clone, Copy, Default)]
pub(crate) struct Timed {
    wall: f64,
    cpu: Option<f64>,
    intervals: usize,
}

impl Timed {
    pub(crate) fn add(&mut self, (wall, cpu): (f64, Option<f64>)) {
        self.cpu = match (self.cpu, cpu) {
            (Some(a), Some(b)) => Some(a + b),
            (None, c) if self.intervals == 0 => c,
            _ => None,
        };
        self.wall += wall;
        self.intervals += 1;
    }

    /// The cores the process kept busy: about the thread count on an idle
    /// machine, less when other processes took cores.
    pub(crate) fn cores_busy(&self) -> Option<f64> {
        self.cpu.map(|c| c / self.wall.max(1e-12))
    }
}

/// A timed interval: wall and process CPU time.
pub(crate) struct Clock {
    wall: Instant,
    cpu: Option<f64>,
}

impl Clock {
    pub(crate) fn start() -> Clock {
        Clock {
            cpu: cpu_seconds(),
            wall: Instant::now(),
        }
    }

    /// `(wall, cpu)` seconds since the start.
    pub(crate) fn stop(&self) -> (f64, Option<f64>) {
        let wall = self.wall.elapsed().as_secs_f64();
        let cpu = cpu_seconds().zip(self.cpu).map(|(b, a)| b - a);
        (wall, cpu)
    }
}

/// User and system CPU seconds of this process so far, from
/// `/proc/self/stat` (Linux; in USER_HZ = 100 ticks per second, so
/// 10 ms resolution); `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command (which may hold spaces) in brackets.
    let rest = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of the line, 12 and 13 here.
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

pub(crate) fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// A built scenario, owned by whichever pool is stepping it.
struct State {
    solver: Box<dyn Solver>,
}

impl State {
    fn build(text: &str, registry: &MaterialRegistry) -> Result<State> {
        let built = mpm_io::load_str(text, Path::new("bench"), registry)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        Ok(State {
            solver: built.solver,
        })
    }

    fn advance(&mut self, steps: u64) -> Result<()> {
        for _ in 0..steps {
            self.solver.step()?;
        }
        Ok(())
    }

    /// Time `steps` steps with the phases profiled; adds to `into`.
    fn time(&mut self, steps: u64, into: &mut Measured) -> Result<()> {
        into.particles.get_or_insert(self.solver.particle_count());
        self.solver.profile_phases(true);
        let mut particle_steps = 0.0;
        let clock = Clock::start();
        for _ in 0..steps {
            particle_steps += self.solver.particle_count() as f64;
            self.solver.step()?;
        }
        let (wall, cpu) = clock.stop();
        into.time.add((wall, cpu));
        if let Some(t) = self.solver.phase_times() {
            add_phases(&mut into.phases, t);
        }
        self.solver.profile_phases(false);
        into.rates.push(particle_steps / wall.max(1e-12));
        Ok(())
    }
}

fn add_phases(sum: &mut PhaseTimes, t: &PhaseTimes) {
    for (s, d) in sum.time.iter_mut().zip(&t.time) {
        *s += *d;
    }
    sum.steps += t.steps;
}

/// One pool per entry of [`THREADS`].
fn pools() -> Result<Vec<rayon::ThreadPool>> {
    THREADS
        .iter()
        .map(|&n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .context("cannot build a thread pool")
        })
        .collect()
}

/// A row of the report: one case at one thread count.
struct Row<'a> {
    case: &'a Case,
    threads: usize,
    measured: &'a Measured,
    baseline: f64,
}

impl Row<'_> {
    fn rate(&self) -> f64 {
        self.measured.median()
    }

    fn json(&self) -> Value {
        let shares: Vec<Value> = self
            .measured
            .phases
            .shares()
            .into_iter()
            .map(|(p, s)| json!({ "phase": p.name(), "share": s }))
            .collect();
        json!({
            "row": self.case.set.to_possible_value().map(|v| v.get_name().to_string()),
            "label": self.case.label,
            "scenario": self.case.scenario,
            "threads": self.threads,
            "particles": self.measured.particles.unwrap_or(0),
            "warmup_steps": self.case.warmup,
            "steps": self.case.steps * ROUNDS as u64,
            "rounds": ROUNDS,
            "particle_steps_per_s": self.rate(),
            "baseline_particle_steps_per_s": self.baseline,
            "speedup": self.rate() / self.baseline,
            "phase_shares": shares,
            "cores_busy": self.measured.time.cores_busy(),
        })
    }
}

/// `; 1.9 cores busy`, or nothing when the CPU time is not known.
pub(crate) fn busy_text(busy: Option<f64>) -> String {
    busy.map(|b| format!("; {b:.1} cores busy"))
        .unwrap_or_default()
}

pub fn run(options: &Options) -> Result<()> {
    let started = Instant::now();
    let registry = MaterialRegistry::with_builtin();
    let pools = pools()?;
    let cases = cases(options);
    let states = warm_up(&cases, &pools, &registry)?;
    let measured = measure(&cases, &pools, &registry, states)?;
    let json_rows = print_rows(&cases, &measured);
    let bandwidth = if options.rows.iter().any(|r| r.includes(RowSet::Stream)) {
        stream::run(&pools, ROUNDS, options.stream_mib)?
    } else {
        Vec::new()
    };
    for b in &bandwidth {
        println!(
            "STREAM {}, {} thread(s): {:.2} GB/s  ({:.2}× 1 thread; median of {ROUNDS}{})",
            b.kernel,
            b.threads,
            b.gb_per_s,
            b.gb_per_s / b.baseline_gb_per_s,
            busy_text(b.cores_busy),
        );
    }
    let wall = started.elapsed();
    println!("bench took {:.1} s", wall.as_secs_f64());
    if let Some(path) = &options.json {
        write_json(path, wall.as_secs_f64(), json_rows, &bandwidth)?;
    }
    Ok(())
}

/// One state per non-fresh case, warmed up once on the largest pool.
fn warm_up(
    cases: &[Case],
    pools: &[rayon::ThreadPool],
    registry: &MaterialRegistry,
) -> Result<Vec<Option<State>>> {
    let last = pools.len() - 1;
    let mut states: Vec<Option<State>> = Vec::with_capacity(cases.len());
    for case in cases {
        states.push(if case.fresh {
            None
        } else {
            eprintln!("warming up {} ({} steps)…", case.label, case.warmup);
            let state = pools[last].install(|| -> Result<State> {
                let mut s = State::build(&case.text, registry)?;
                s.advance(case.warmup)?;
                Ok(s)
            })?;
            Some(state)
        });
    }
    Ok(states)
}

/// [`ROUNDS`] rounds of every case at every thread count, each round
/// stepping the warmed-up `states` on (or a fresh state per chunk).
fn measure(
    cases: &[Case],
    pools: &[rayon::ThreadPool],
    registry: &MaterialRegistry,
    mut states: Vec<Option<State>>,
) -> Result<Vec<Vec<Measured>>> {
    let mut measured: Vec<Vec<Measured>> = cases
        .iter()
        .map(|_| THREADS.iter().map(|_| Measured::default()).collect())
        .collect();
    for round in 0..ROUNDS {
        if !cases.is_empty() {
            eprintln!("round {}/{ROUNDS}…", round + 1);
        }
        for (k, case) in cases.iter().enumerate() {
            for (t, pool) in pools.iter().enumerate() {
                let m = &mut measured[k][t];
                pool.install(|| -> Result<()> {
                    match &mut states[k] {
                        Some(state) => state.time(case.steps, m),
                        None => {
                            let mut s = State::build(&case.text, registry)?;
                            s.advance(case.warmup)?;
                            s.time(case.steps, m)
                        }
                    }
                })
                .with_context(|| format!("{} on {} thread(s)", case.label, THREADS[t]))?;
            }
        }
    }
    Ok(measured)
}

/// Print a row per case and thread count (its rate, speedup and phase
/// shares) and return them as JSON.
fn print_rows(cases: &[Case], measured: &[Vec<Measured>]) -> Vec<Value> {
    let mut json_rows = Vec::new();
    let first = measured.first().map(|m| m[0].median());
    // The linear silo's rate at each thread count, for the smooth row's ratio.
    let linear: Option<Vec<f64>> = cases
        .iter()
        .zip(measured)
        .find(|(c, _)| c.set == RowSet::Silo)
        .map(|(_, m)| m.iter().map(Measured::median).collect());
    for (case, m) in cases.iter().zip(measured) {
        let baseline = m[0].median();
        for (t, &threads) in THREADS.iter().enumerate() {
            let row = Row {
                case,
                threads,
                measured: &m[t],
                baseline,
            };
            let vs_first = match (case.set, first) {
                (RowSet::Column, Some(f)) => format!(", {:.2}× the first row", row.rate() / f),
                (RowSet::SiloSmooth, _) => match &linear {
                    Some(s) => format!(", {:.2}× the linear silo's", row.rate() / s[t]),
                    None => String::new(),
                },
                _ => String::new(),
            };
            println!(
                "{}, {threads} thread(s): {:.4e} particle-steps/s  ({} particles; {:.2}× 1 thread{vs_first}; median of {ROUNDS}{})",
                case.label,
                row.rate(),
                row.measured.particles.unwrap_or(0),
                row.rate() / baseline,
                busy_text(row.measured.time.cores_busy()),
            );
            println!(
                "    phases: {}",
                mpm_io::run::phases_text(&mpm_io::run::phase_shares(&row.measured.phases))
            );
            json_rows.push(row.json());
        }
    }
    json_rows
}

/// Write the bench's rows and bandwidths as JSON to `path`.
fn write_json(
    path: &Path,
    wall_s: f64,
    rows: Vec<Value>,
    bandwidth: &[stream::Bandwidth],
) -> Result<()> {
    let doc = json!({
        "command": "mpm bench",
        "version": env!("CARGO_PKG_VERSION"),
        "cores": crate::threads::cores(),
        "rounds": ROUNDS,
        "wall_s": wall_s,
        "rows": rows,
        "bandwidth": bandwidth.iter().map(stream::Bandwidth::json).collect::<Vec<_>>(),
    });
    let text = serde_json::to_string_pretty(&doc)? + "\n";
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}
