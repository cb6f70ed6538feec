//! Running the sweep's variants, each as a child `mpm run` (the same run
//! as by hand, in a process of its own: its own peak memory, and a crash
//! of one run does not end the others), `jobs` at a time. A variant whose
//! folder holds a finished run of the same scenario text is not run again;
//! one with a checkpoint of it is continued from there (`mpm run
//! --restart`); any other is run from the start (`--overwrite`).

use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, Result};
use mpm_io::output::{read_summary, RunLayout};

use super::sweep::{StudyDir, Variant};

/// What is in a variant's run folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// A run of this text that ended: completed, or stopped by a failed
    /// step (which would fail again).
    Finished,
    /// A checkpoint of a run of this text, and no end.
    Checkpointed,
    /// Nothing of this text: run it from the start.
    Fresh,
}

/// The state of the run folder `dir` for the scenario `text`.
pub fn state(dir: &Path, text: &str) -> State {
    let files = RunLayout::new(dir);
    let same = std::fs::read_to_string(files.scenario_ron()).is_ok_and(|t| t == text);
    if !same {
        return State::Fresh;
    }
    if let Ok(s) = read_summary(&files.summary_json()) {
        let failed = s.completed == Some(false) && s.error.is_some() && s.interrupted != Some(true);
        if s.completed == Some(true) || failed {
            return State::Finished;
        }
    }
    if files.checkpoint_bin().is_file() {
        State::Checkpointed
    } else {
        State::Fresh
    }
}

/// How the sweep uses the machine.
#[derive(Debug, Clone, Copy)]
pub struct Plan {
    /// Runs at once.
    pub jobs: usize,
    /// Threads of each run.
    pub threads: usize,
    /// `mpm run --max-cells`.
    pub max_cells: f64,
}

/// What running one variant came to.
#[derive(Debug)]
pub struct Outcome {
    pub slug: String,
    pub ok: bool,
}

/// `mpm run` of one variant into its folder; its output to its log.
fn run_one(dir: &StudyDir, v: &Variant, text: &str, plan: Plan) -> Result<bool> {
    let exe = std::env::current_exe().context("cannot find the mpm executable")?;
    let run_dir = dir.run(&v.slug);
    let log_path = dir.log(&v.slug);
    let attempt = |restart: bool| -> Result<bool> {
        let log = std::fs::File::create(&log_path)
            .with_context(|| format!("cannot write {}", log_path.display()))?;
        let mut cmd = Command::new(&exe);
        cmd.arg("run").arg(dir.variant(&v.slug));
        if restart {
            cmd.arg("--restart").arg(&run_dir);
        } else {
            cmd.arg("--out").arg(&run_dir).arg("--overwrite");
        }
        cmd.args(["--threads", &plan.threads.to_string()])
            .args(["--max-cells", &plan.max_cells.to_string()])
            .stdin(Stdio::null())
            .stdout(log.try_clone()?)
            .stderr(log);
        // A group of its own: a Ctrl-C at the terminal reaches the run
        // once, passed on by the study (crate::interrupt).
        #[cfg(unix)]
        std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
        let mut child = cmd
            .spawn()
            .with_context(|| format!("cannot start {}", exe.display()))?;
        let _passed_on = crate::interrupt::forward_to(child.id());
        let status = child
            .wait()
            .with_context(|| format!("waiting for {}", exe.display()))?;
        Ok(status.success())
    };
    if state(&run_dir, text) == State::Checkpointed && attempt(true)? {
        return Ok(true);
    }
    attempt(false)
}

/// Run `todo` (variant and its text), `plan.jobs` at a time, until all have
/// run or `stop` is set (no run is started after that; the running ones
/// are passed the signal that set it and waited for). Prints a line per
/// run.
pub fn run_all(
    dir: &StudyDir,
    todo: &[(&Variant, String)],
    plan: Plan,
    stop: &AtomicBool,
) -> Result<Vec<Outcome>> {
    let next = AtomicUsize::new(0);
    let outcomes = Mutex::new(Vec::new());
    let errors = Mutex::new(Vec::new());
    let started = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..plan.jobs.min(todo.len()) {
            scope.spawn(|| loop {
                if stop.load(Ordering::SeqCst) {
                    return;
                }
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some((v, text)) = todo.get(k) else {
                    return;
                };
                let t0 = Instant::now();
                match run_one(dir, v, text, plan) {
                    Ok(ok) => {
                        let word = match (ok, stop.load(Ordering::SeqCst)) {
                            (true, _) => "done   ",
                            (false, true) => "stopped",
                            (false, false) => "FAILED ",
                        };
                        println!(
                            "  {word} {} ({:.1} s{})",
                            v.slug,
                            t0.elapsed().as_secs_f64(),
                            if ok {
                                String::new()
                            } else {
                                format!("; see {}", dir.log(&v.slug).display())
                            }
                        );
                        outcomes.lock().unwrap().push(Outcome {
                            slug: v.slug.clone(),
                            ok,
                        });
                    }
                    Err(e) => errors.lock().unwrap().push(e),
                }
            });
        }
    });
    if let Some(e) = errors.into_inner().unwrap().into_iter().next() {
        return Err(e);
    }
    let outcomes = outcomes.into_inner().unwrap();
    println!(
        "  {} run(s) in {:.1} s wall ({} at a time, {} thread(s) each)",
        outcomes.len(),
        started.elapsed().as_secs_f64(),
        plan.jobs,
        plan.threads
    );
    Ok(outcomes)
}
