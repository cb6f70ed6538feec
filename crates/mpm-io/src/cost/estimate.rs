//! `mpm check`'s estimate of a run: the built scenario runs a few real
//! steps through the real run loop into a temporary folder (with its
//! snapshots and, with the `figures` feature, their figures), and what
//! they took and wrote is extrapolated to the whole run. An estimate: the
//! first steps stand for all of them, and particles that leave through an
//! outlet are counted to the end.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use mpm_core::{BlockAmount, BlockLayout, Inflow, PlaneStrain, ReleaseTimes, StepError};
use mpm_mesh::Vec2;

use super::memory::{peak_memory, run_bytes, PARTICLE_BYTES_OUTPUT, PARTICLE_BYTES_STEPPING};
use crate::build::Built;
use crate::error::ScenarioError;
pub use crate::output::number::duration;
use crate::output::RunLayout;
use crate::run::{RunError, Summary, SERIES_COLUMNS};
use crate::scenario::{BlockParticles, SourceSpec};

/// Above this the estimate warns about disk use.
pub const WARN_DISK_BYTES: f64 = 2.0e9;
/// Above this the estimate warns about the wall time (s).
pub const WARN_WALL_S: f64 = 3600.0;

/// About this many particle-steps are timed (some 0.3 s on one core of
/// the development machine), in 3 to 200 steps.
const TIMED_PARTICLE_STEPS: f64 = 1.0e6;
const TIMED_STEPS: (u64, u64) = (3, 200);

/// Why the estimate could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CostError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[cfg(feature = "figures")]
    #[error(transparent)]
    Figures(#[from] crate::figures::FigureError),
    #[error("cannot use the temporary folder {path}: {source}")]
    Temp {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// What the whole run is estimated to cost, and what it was estimated from.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Estimate {
    /// Steps of the whole run.
    pub steps: u64,
    /// Particles at the start, and at most (with every source's releases).
    pub particles: usize,
    pub particles_max: usize,
    /// Σ over the steps of the particles stepped.
    pub particle_steps: f64,
    /// Particle snapshots (`particles_NNNN.vtu` and its figures).
    pub snapshots: usize,
    /// Bytes of one snapshot's files (VTU and figures), at the mean count.
    pub snapshot_bytes: f64,
    /// Bytes of the whole run folder.
    pub disk_bytes: f64,
    /// Peak resident memory (B), and whether it was measured (`/proc`) or
    /// modelled from the counts.
    pub peak_memory: f64,
    pub memory_measured: bool,
    /// Wall time of the whole run (s), of its steps alone, and of one
    /// snapshot with its figures.
    pub wall_s: f64,
    pub step_wall_s: f64,
    pub snapshot_wall_s: f64,
    /// The least the whole run can take (s): every step at the cost of a
    /// timed one. Below `wall_s` when the run will hold many more particles
    /// than the timed steps did (its sources release them later): a step's
    /// cost is a fixed part (the grid) and a part per particle, and the
    /// timed rate, taken at few particles, counts the fixed part once per
    /// particle, so `wall_s` is then an upper bound.
    pub wall_s_least: f64,
    /// Particle-steps per second measured over the timed steps.
    pub rate: f64,
    /// The steps timed, the particles they held on average, their wall
    /// time (s) and the threads.
    pub timed_steps: u64,
    pub timed_particles: f64,
    pub timed_wall_s: f64,
    pub threads: usize,
    /// Why the timed steps failed, if they did (the run would too).
    pub failure: Option<String>,
}

impl Estimate {
    /// What the run would do that its user should know before it starts.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.disk_bytes > WARN_DISK_BYTES {
            w.push(format!(
                "the run would write about {} (more than {}): write snapshots less often \
                 (output.every) or without particles (output.particles: false)",
                super::bytes(self.disk_bytes),
                super::bytes(WARN_DISK_BYTES)
            ));
        }
        w.extend(long_run_warning(self.wall_s_least, self.threads));
        if let Some(f) = &self.failure {
            w.push(format!(
                "the first {} steps already fail: {f}",
                self.timed_steps
            ));
        }
        w
    }
}

/// What `mpm check` says of a run estimated at `wall_s` seconds on
/// `threads` threads, and `mpm run` once its first steps are timed: a
/// warning above [`WARN_WALL_S`].
pub fn long_run_warning(wall_s: f64, threads: usize) -> Option<String> {
    (wall_s > WARN_WALL_S).then(|| {
        format!(
            "the run would take about {} (more than an hour) on {threads} thread(s): \
             coarsen the mesh or the fill, take a larger fixed time.dt, or shorten time.t_end",
            duration(wall_s)
        )
    })
}

/// The particles each source adds, and when: `(time, count)` per release.
fn releases(sources: &[SourceSpec]) -> Vec<(f64, usize)> {
    let mut out = Vec::new();
    for SourceSpec::Inflow {
        region,
        particles,
        first,
        period,
        last,
        ..
    } in sources
    {
        let layout = match *particles {
            BlockParticles::Grid(nx, ny) => BlockLayout::Grid { nx, ny },
            BlockParticles::Spacing(h) => BlockLayout::Spacing(h),
        };
        let times = ReleaseTimes {
            first: *first,
            period: *period,
            last: *last,
        };
        // The block as the build makes it (the build has checked it).
        let Ok(block) = Inflow::block::<PlaneStrain>(
            String::new(),
            0,
            (
                Vec2::new(region.0 .0, region.0 .1),
                Vec2::new(region.1 .0, region.1 .1),
            ),
            layout,
            BlockAmount::Density(1.0),
            Vec2::zeros(),
            times,
            (0, 1),
        ) else {
            continue;
        };
        let n = block.portion().len();
        for k in 0..block.release_count() {
            out.push((first + k as f64 * period, n));
        }
    }
    out
}

/// Snapshots a run of `steps` steps of `dt` to `t_end` writes with
/// snapshots `every` seconds (`0`: the first and the last), as the run
/// loop counts them (docs/architecture.md §Files a run writes).
fn snapshot_count(t_end: f64, dt: f64, steps: u64, every: f64) -> usize {
    if every <= 0.0 {
        return 2;
    }
    if every <= dt {
        return steps as usize + 1;
    }
    let m = ((t_end + 0.5 * dt) / every).floor();
    let last_on_time = m * every >= t_end - 0.5 * dt;
    1 + m as usize + usize::from(!last_on_time)
}

/// Sizes of a run folder's files: the largest snapshot's files (those
/// named `…_NNNN.…`), `series.csv`, `wall_tractions.csv` and the rest.
struct Written {
    snapshot_vtu: f64,
    snapshot_figures: f64,
    series: f64,
    tractions: f64,
    fixed: f64,
}

fn written(dir: &Path) -> Result<Written, std::io::Error> {
    let layout = RunLayout::new(dir);
    let mut frames: BTreeMap<usize, (f64, f64)> = BTreeMap::new();
    let mut w = Written {
        snapshot_vtu: 0.0,
        snapshot_figures: 0.0,
        series: 0.0,
        tractions: 0.0,
        fixed: 0.0,
    };
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let size = entry.metadata()?.len() as f64;
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path == layout.series_csv() {
            w.series = size;
        } else if path == layout.wall_tractions_csv() {
            w.tractions = size;
        } else if let Some(k) = RunLayout::frame_number(&name) {
            let f = frames.entry(k).or_default();
            if name.ends_with(".vtu") {
                f.0 += size;
            } else {
                f.1 += size;
            }
        } else {
            w.fixed += size;
        }
    }
    // The last frame: the state after the timed steps (the first, at rest,
    // compresses better than a moving one).
    if let Some((_, &(vtu, figures))) = frames.iter().next_back() {
        w.snapshot_vtu = vtu;
        w.snapshot_figures = figures;
    }
    Ok(w)
}

/// A fresh temporary folder for the timed steps.
fn temp_dir() -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    std::env::temp_dir().join(format!("mpm-check-{}-{nanos}", std::process::id()))
}

/// The scratch folders of the estimates in flight (see
/// [`abandon_scratch`]).
static SCRATCH: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

fn scratch() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    SCRATCH.lock().unwrap_or_else(|e| e.into_inner())
}

/// Remove the scratch folders of the estimates in flight, for a process
/// about to exit at once (Ctrl-C during `mpm check`: its timed steps
/// write 30–60 MB there; issue 34 item 21). Call
/// [`crate::output::atomic::abandon_temporaries`] first, so that the
/// estimate writes no file into a folder being removed; a file it was
/// writing then is waited for (up to a second).
pub fn abandon_scratch() {
    for dir in scratch().drain(..) {
        for _ in 0..100 {
            if std::fs::remove_dir_all(&dir).is_ok() || !dir.exists() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
    }
}

/// Estimate what running `built` (scenario `text` of `file`) costs, by
/// running a few of its steps in a scratch folder of the system's
/// temporary folder, removed at the end (and by [`abandon_scratch`]);
/// `built` is used up (it has stepped).
pub fn estimate(mut built: Built, text: &str, file: &Path) -> Result<Estimate, CostError> {
    let dir = temp_dir();
    scratch().push(dir.clone());
    let result = timed(&mut built, text, file, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    scratch().retain(|d| d != &dir);
    result
}

fn timed(built: &mut Built, text: &str, file: &Path, dir: &Path) -> Result<Estimate, CostError> {
    let sc = crate::parse::parse(text, file)?;
    let info = built.info.clone();
    let output = built.output;
    let whole = Counts::of(built, &sc.sources);
    let steps = whole.steps;
    let (summary, failure, timed_wall_s) = run_a_few_steps(built, text, dir)?;
    let files = written(dir).map_err(|source| CostError::Temp {
        path: dir.to_path_buf(),
        source,
    })?;

    // Stepping: at the measured rate, or per step if nothing was stepped.
    let stepped = summary.particle_steps_per_s * summary.step_wall_s;
    let per_step = summary.step_wall_s / summary.steps.max(1) as f64;
    let (rate, step_wall_s) = if stepped > 0.0 {
        (
            summary.particle_steps_per_s,
            whole.particle_steps / summary.particle_steps_per_s,
        )
    } else {
        (0.0, per_step * steps as f64)
    };
    // Output: what the timed run spent beside its steps, per snapshot.
    let snapshots = whole.snapshots as f64;
    let timed_snapshots = summary.snapshots.max(1) as f64;
    let snapshot_wall_s = (timed_wall_s - summary.step_wall_s).max(0.0) / timed_snapshots;
    let wall_s = step_wall_s + snapshot_wall_s * snapshots;
    let wall_s_least = (per_step * steps as f64).min(step_wall_s) + snapshot_wall_s * snapshots;

    // Disk: the VTU scales with the particles, the figures do not.
    let timed_particles = (stepped / summary.steps.max(1) as f64).max(1.0);
    let snapshot_bytes =
        files.snapshot_vtu * whole.mean_particles / timed_particles + files.snapshot_figures;
    let timed_rows = (summary.steps + 1) as f64;
    let tractions_bytes = files.tractions / timed_snapshots * snapshots;
    let disk_bytes = files.fixed
        + snapshot_bytes * snapshots
        + files.series / timed_rows * whole.series_rows
        + tractions_bytes;

    // Memory: measured so far, plus the particles still to come and what
    // the run keeps for its files (series rows, traction text).
    let particles_max = info.particles + whole.released;
    let kept = whole.series_rows * (SERIES_COLUMNS.len() * 8) as f64 + tractions_bytes;
    let measured = peak_memory().map(|b| b as f64);
    let peak_memory = match measured {
        Some(b) => {
            let per_particle = PARTICLE_BYTES_STEPPING
                + if output.particles {
                    PARTICLE_BYTES_OUTPUT
                } else {
                    0.0
                };
            let growth = particles_max as f64 - timed_particles;
            b + growth.max(0.0) * per_particle + kept
        }
        None => run_bytes(particles_max as f64, info.cells as f64, output.particles) + kept,
    };

    Ok(Estimate {
        steps,
        particles: info.particles,
        particles_max,
        particle_steps: whole.particle_steps,
        snapshots: whole.snapshots,
        snapshot_bytes,
        disk_bytes,
        peak_memory,
        memory_measured: measured.is_some(),
        wall_s,
        step_wall_s,
        snapshot_wall_s,
        wall_s_least,
        rate,
        timed_steps: summary.steps,
        timed_particles,
        timed_wall_s,
        threads: summary.threads,
        failure: failure.map(|e| e.to_string()),
    })
}

/// What the whole run of a build holds, from its counts: steps, particle
/// steps (the sources' particles from their release on), snapshots and
/// series rows.
struct Counts {
    steps: u64,
    particle_steps: f64,
    mean_particles: f64,
    snapshots: usize,
    series_rows: f64,
    /// The particles the sources release.
    released: usize,
}

impl Counts {
    fn of(built: &Built, sources: &[SourceSpec]) -> Counts {
        let info = &built.info;
        let (t_end, dt) = (built.t_end, info.dt);
        let steps = built.planned_steps.unwrap_or(info.steps).max(1);
        let schedule = releases(sources);
        let particle_steps = info.particles as f64 * steps as f64
            + schedule
                .iter()
                .map(|&(t, n)| n as f64 * ((t_end - t) / dt).clamp(0.0, steps as f64))
                .sum::<f64>();
        let output = built.output;
        Counts {
            steps,
            particle_steps,
            mean_particles: particle_steps / steps as f64,
            snapshots: snapshot_count(t_end, dt, steps, output.every),
            series_rows: if output.series_every > 0.0 {
                (t_end / output.series_every).floor() + 2.0
            } else {
                steps as f64 + 1.0
            },
            released: schedule.iter().map(|r| r.1).sum(),
        }
    }
}

/// A few real steps of `built` into `dir`, through the run loop, with a
/// first and a last snapshot and their figures: the run's summary and
/// failure, and the wall time of it all (s).
fn run_a_few_steps(
    built: &mut Built,
    text: &str,
    dir: &Path,
) -> Result<(Summary, Option<StepError>, f64), CostError> {
    let steps = built.planned_steps.unwrap_or(built.info.steps).max(1);
    let timed_steps = (TIMED_PARTICLE_STEPS / built.info.particles.max(1) as f64)
        .ceil()
        .clamp(TIMED_STEPS.0 as f64, TIMED_STEPS.1 as f64) as u64;
    let timed_steps = timed_steps.min(steps);
    if built.planned_steps.is_some() {
        built.planned_steps = Some(timed_steps);
    }
    built.t_end = timed_steps as f64 * built.info.dt;
    built.output.every = 0.0;
    let started = Instant::now();
    let (summary, failure) = crate::run(built, text, dir, &mut |_| {})?;
    #[cfg(feature = "figures")]
    crate::figures::draw_all(dir)?;
    Ok((summary, failure, started.elapsed().as_secs_f64()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshots_are_counted_as_the_run_loop_writes_them() {
        // self-weight column: t_end 3 s, every 0.5 s: 0, 0.5, …, 3.0.
        assert_eq!(snapshot_count(3.0, 5.9e-4, 5084, 0.5), 7);
        // t_end 3.2 s: 0 … 3.0 and the last.
        assert_eq!(snapshot_count(3.2, 1e-3, 3200, 0.5), 8);
        assert_eq!(snapshot_count(3.0, 1e-3, 3000, 0.0), 2);
        assert_eq!(snapshot_count(0.01, 1e-3, 10, 1e-4), 11);
    }

    #[test]
    fn durations_read_in_the_unit_that_fits() {
        assert_eq!(duration(2.44), "2.4 s");
        assert_eq!(duration(600.0), "10.0 min");
        assert_eq!(duration(5400.0), "90.0 min");
        assert_eq!(duration(3.0 * 3600.0), "3.0 h");
    }
}
