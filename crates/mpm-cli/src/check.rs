//! `mpm check SCENARIO`: validate a scenario, say what would run, and
//! estimate what the run will cost from a few of its steps timed here
//! ([`mpm_io::cost::estimate()`]).

use std::path::Path;
use std::process::ExitCode;

use anyhow::Result;
use mpm_io::cost::{bytes, estimate::duration, Estimate};
use mpm_io::Built;

/// Describe `built` (from scenario `text` of `file`) and, if `timed`,
/// estimate its run; warnings go to stderr.
pub fn run(built: Built, text: &str, file: &Path, timed: bool) -> Result<ExitCode> {
    println!("{}", mpm_io::run::describe(&built.info));
    crate::print_warnings(&built.info.warnings);
    if timed {
        let e = mpm_io::cost::estimate(built, text, file)?;
        print!("{}", describe(&e));
        for w in e.warnings() {
            eprintln!("warning: {w}");
        }
    }
    println!("ok");
    Ok(ExitCode::SUCCESS)
}

/// The estimate as `mpm check` prints it.
pub fn describe(e: &Estimate) -> String {
    let memory = if e.memory_measured {
        "measured over the timed steps, plus the particles and rows still to come"
    } else {
        "from the counts"
    };
    let rate = if e.rate > 0.0 {
        format!("{:.3e} particle-steps/s", e.rate)
    } else {
        "no particles in the timed steps".into()
    };
    // The run will hold many more particles than the timed steps: the
    // timed rate gives an upper bound (Estimate::wall_s_least).
    let wall = if e.wall_s > 2.0 * e.wall_s_least {
        format!(
            "between {} and {}; the timed steps held {:.0} particles on average, the run will \
             hold {:.0}",
            duration(e.wall_s_least),
            duration(e.wall_s),
            e.timed_particles,
            e.particle_steps / e.steps.max(1) as f64
        )
    } else {
        duration(e.wall_s)
    };
    format!(
        "  estimate    from {timed} steps timed on {threads} thread(s) ({timed_s}), extrapolated: an estimate\n\
         \x20   particles       {p} at the start, at most {pmax}\n\
         \x20   particle-steps  {ps:.3e}\n\
         \x20   snapshots       {n} × {snap} (particles and figures)\n\
         \x20   disk            {disk}\n\
         \x20   peak memory     {mem} ({memory})\n\
         \x20   wall time       {wall} ({steps} stepping at {rate}, {per_snap} per snapshot)\n",
        timed = e.timed_steps,
        threads = e.threads,
        timed_s = duration(e.timed_wall_s),
        p = e.particles,
        pmax = e.particles_max,
        ps = e.particle_steps,
        n = e.snapshots,
        snap = bytes(e.snapshot_bytes),
        disk = bytes(e.disk_bytes),
        mem = bytes(e.peak_memory),
        wall = wall,
        steps = duration(e.step_wall_s),
        per_snap = duration(e.snapshot_wall_s),
    )
}
