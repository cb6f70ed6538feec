//! `mpm study` through the real binary (docs/study.md), on the vibrating
//! bar shortened to 2 s: a 2 × 2 sweep writes a row per run with the values
//! substituted, resumes without rerunning the finished runs, and
//! `--collect` writes the same table; `--emit` writes a command per run;
//! a key the scenario cannot take and a bad value are refused by name.

use crate::common;

use std::path::Path;
use std::time::SystemTime;

use common::{mpm, out_dir, shipped};

/// The 2 × 2 sweep (and a single end time) on the bar.
const VARY: [&str; 6] = [
    "--vary",
    "time.dt=Courant(0.2),Courant(0.1)",
    "--vary",
    "bodies[0].fill=PerElement(1),PerElement(2)",
    "--vary",
    "time.t_end=2.0",
];

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn study(out: &Path, extra: &[&str]) -> std::process::Output {
    let bar = shipped("verification/vibrating-bar.ron");
    let mut args = vec!["study", s(&bar)];
    args.extend(VARY);
    args.extend(["--out", s(out)]);
    args.extend(extra);
    mpm(&args)
}

/// Each run folder's summary.json and when it was written.
fn summaries(out: &Path) -> Vec<(String, SystemTime)> {
    let mut v: Vec<(String, SystemTime)> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let m = std::fs::metadata(e.path().join("summary.json")).unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                m.modified().unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// The column `name` of a study.csv.
fn column(csv: &str, name: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let k = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {csv}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().to_string())
        .collect()
}

#[test]
fn a_sweep_writes_a_row_per_run_resumes_and_collects_the_same_table() {
    let out = out_dir("study-bar");
    let first = study(&out, &["--jobs", "2"]);
    assert!(first.status.success());
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(
        column(&csv, "status").iter().all(|s| s == "completed"),
        "{csv}"
    );
    // The values reached the runs: two particle counts, two steps.
    let distinct = |name: &str| {
        let mut c = column(&csv, name);
        c.sort();
        c.dedup();
        c.len()
    };
    assert_eq!(distinct("particles"), 2, "{csv}");
    assert_eq!(distinct("dt"), 2, "{csv}");
    assert!(!column(&csv, "particle_steps")[0].is_empty(), "{csv}");
    assert!(!column(&csv, "peak_memory_bytes")[0].is_empty(), "{csv}");
    // The finest run is the reference: its error is zero.
    let reference = "time.dt=Courant_0.1__bodies_0_.fill=PerElement_2__time.t_end=2.0";
    assert!(csv.contains(reference), "{csv}");
    assert!(out.join("study.md").is_file());
    assert!(out.join("error_energy_drift.png").is_file());
    // The energy drift is an error by itself: no error column of its own.
    let header = csv.lines().next().unwrap();
    assert!(header.contains(",energy_drift,") && !header.contains("error_energy_drift"));

    // Again: nothing runs.
    let before = summaries(&out);
    assert_eq!(before.len(), 4);
    let again = study(&out, &["--jobs", "2"]);
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stdout).contains("4 run(s) finished earlier"));
    assert_eq!(summaries(&out), before);

    // A run that did not end (no summary) is run again, the others not.
    let cut = out.join("runs").join(reference);
    std::fs::remove_file(cut.join("summary.json")).unwrap();
    let resumed = study(&out, &["--jobs", "1"]);
    assert!(resumed.status.success());
    let after = summaries(&out);
    let changed: Vec<&str> = after
        .iter()
        .zip(&before)
        .filter(|(a, b)| a != b)
        .map(|(a, _)| a.0.as_str())
        .collect();
    assert_eq!(changed, [reference]);

    // --collect writes the same table.
    let written = std::fs::read_to_string(out.join("study.csv")).unwrap();
    std::fs::remove_file(out.join("study.csv")).unwrap();
    assert!(mpm(&["study", "--collect", s(&out)]).status.success());
    assert_eq!(
        std::fs::read_to_string(out.join("study.csv")).unwrap(),
        written
    );

    // Against a separate run (here one of the sweep's, by its summary).
    let other = out.join("runs").join(&before[0].0);
    let summary = other.join("summary.json");
    let again = mpm(&["study", "--collect", s(&out), "--reference", s(&summary)]);
    assert!(again.status.success());
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(
        md.contains(&format!("reference: the run in {}", other.display())),
        "{md}"
    );
}

#[test]
fn emit_writes_a_command_per_run_and_the_variants() {
    let out = out_dir("study-emit");
    assert!(study(&out, &["--emit", "parallel"]).status.success());
    let lines = std::fs::read_to_string(out.join("study.parallel")).unwrap();
    assert_eq!(lines.lines().count(), 4, "{lines}");
    let exe = std::fs::canonicalize(env!("CARGO_BIN_EXE_mpm")).unwrap();
    let run = format!("'{}' run ", exe.display());
    assert!(lines.lines().all(|l| l.starts_with(&run)), "{lines}");
    let variants = std::fs::read_dir(out.join("variants")).unwrap().count();
    assert_eq!(variants, 4);
    assert_eq!(std::fs::read_dir(out.join("runs")).unwrap().count(), 0);
    assert!(study(&out, &["--emit", "slurm"]).status.success());
    let script = std::fs::read_to_string(out.join("study.slurm")).unwrap();
    assert!(script.contains("#SBATCH --array=0-3"), "{script}");
    // Nothing ran: --collect gathers four missing runs.
    assert!(mpm(&["study", "--collect", s(&out)]).status.success());
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    assert!(
        column(&csv, "status").iter().all(|s| s == "missing"),
        "{csv}"
    );
}

#[test]
fn a_key_the_scenario_cannot_take_is_refused_by_name() {
    let out = out_dir("study-bad-key");
    let bar = shipped("verification/vibrating-bar.ron");
    let e = mpm(&["study", s(&bar), "--vary", "nosuch.x=1,2", "--out", s(&out)]);
    assert!(!e.status.success());
    let err = String::from_utf8_lossy(&e.stderr);
    assert!(err.contains("nosuch.x"), "{err}");
    // A defaulted field that is no field: the parse error names it.
    let e = mpm(&[
        "study",
        s(&bar),
        "--vary",
        "solver.nosuch=1,2",
        "--out",
        s(&out),
    ]);
    assert!(!e.status.success());
    let err = String::from_utf8_lossy(&e.stderr);
    assert!(err.contains("field named `nosuch` in `solver`"), "{err}");
}

#[test]
fn a_bad_value_is_refused_naming_the_variant() {
    let out = out_dir("study-bad-value");
    let bar = shipped("verification/vibrating-bar.ron");
    let e = mpm(&[
        "study",
        s(&bar),
        "--vary",
        "time.dt=Courant(0.2),Courant(-1.0)",
        "--out",
        s(&out),
    ]);
    assert!(!e.status.success());
    let err = String::from_utf8_lossy(&e.stderr);
    assert!(err.contains("variant time.dt=Courant_-1.0"), "{err}");
    // Nothing is written for a sweep that is refused.
    assert!(!out.join("runs").exists() && !out.join("study.json").exists());
}

/// A quick sweep on the bar (two steps, 0.2 s): `vary` are `--vary`'s
/// values, `extra` more arguments; the output and whether it succeeded.
fn quick(out: &Path, vary: &str, extra: &[&str]) -> std::process::Output {
    let bar = shipped("verification/vibrating-bar.ron");
    let mut args = vec![
        "study",
        s(&bar),
        "--vary",
        vary,
        "--vary",
        "time.t_end=0.2",
        "--out",
        s(out),
    ];
    args.extend(extra);
    mpm(&args)
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Issue 34 item 3: a sweep into a folder that holds another sweep
/// replaced its study files and orphaned or overwrote its runs; refused
/// now, leaving it whole, and replaced with `--overwrite` (its runs'
/// folders removed); the same sweep again resumes, and a run folder is
/// no study's.
#[test]
fn a_study_into_another_studys_folder_is_refused_unless_overwrite() {
    let out = out_dir("study-other-sweep");
    let first = quick(&out, "time.dt=Courant(0.2),Courant(0.1)", &[]);
    assert!(first.status.success(), "{}", stderr(&first));
    let manifest = std::fs::read_to_string(out.join("study.json")).unwrap();
    let runs = summaries(&out);
    assert_eq!(runs.len(), 2);
    let other = quick(&out, "bodies[0].fill=PerElement(1),PerElement(2)", &[]);
    assert!(!other.status.success());
    let e = stderr(&other);
    assert!(
        e.contains("holds another study (the study of ")
            && e.contains("2 × time.dt")
            && e.contains("--overwrite"),
        "{e}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("study.json")).unwrap(),
        manifest
    );
    assert_eq!(summaries(&out), runs);
    // The same sweep again: resumed, nothing run.
    let again = quick(&out, "time.dt=Courant(0.2),Courant(0.1)", &[]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(summaries(&out), runs);
    let replaced = quick(
        &out,
        "bodies[0].fill=PerElement(1),PerElement(2)",
        &["--overwrite"],
    );
    assert!(replaced.status.success(), "{}", stderr(&replaced));
    let now: Vec<String> = summaries(&out).into_iter().map(|(n, _)| n).collect();
    assert!(
        now.len() == 2 && now.iter().all(|n| n.starts_with("bodies_0_.fill=")),
        "{now:?}"
    );
    let variants = std::fs::read_dir(out.join("variants")).unwrap().count();
    assert_eq!(variants, 2);
    // A run's folder is not a study's.
    let run = out.join("runs").join(&now[0]);
    let into_run = quick(&run, "time.dt=Courant(0.2)", &[]);
    assert!(!into_run.status.success());
    assert!(
        stderr(&into_run).contains("holds a run's files"),
        "{}",
        stderr(&into_run)
    );
}

/// Issue 34 item 13: `--jobs 0`, a `--reference` folder that is not there
/// and a value listed twice are refused before the first run.
#[test]
fn bad_study_options_are_refused_before_any_run() {
    let out = out_dir("study-bad-options");
    let jobs = quick(&out, "time.dt=Courant(0.2),Courant(0.1)", &["--jobs", "0"]);
    assert!(!jobs.status.success());
    assert!(
        stderr(&jobs)
            .contains("invalid value '0' for '--jobs <N>': give a whole number of at least 1"),
        "{}",
        stderr(&jobs)
    );
    let missing = out.join("no-such-run");
    let reference = quick(
        &out,
        "time.dt=Courant(0.2),Courant(0.1)",
        &["--reference", s(&missing)],
    );
    assert!(!reference.status.success());
    assert!(
        stderr(&reference).contains("no summary.json there"),
        "{}",
        stderr(&reference)
    );
    let twice = quick(&out, "time.dt=Courant(0.2),Courant(0.1),Courant(0.2)", &[]);
    assert!(!twice.status.success());
    assert!(
        stderr(&twice).contains("the value Courant(0.2) is listed twice"),
        "{}",
        stderr(&twice)
    );
    assert!(!out.join("runs").exists(), "a run started");
}

/// Issue 34 item 14: `--emit` wrote a bare `mpm` (not found on a node
/// without it on the PATH), dropped `--max-cells`, and left the
/// `--collect` hint and `#SBATCH --output` unquoted. Into a folder with a
/// space: each line of study.parallel and the Slurm script's run line,
/// run by a shell with an empty PATH, run their variant, and the printed
/// `--collect` command gathers them.
#[cfg(unix)]
#[test]
fn emitted_commands_run_from_a_folder_with_a_space_without_mpm_on_the_path() {
    let out = out_dir("study emit spaced");
    let emit = quick(
        &out,
        "time.dt=Courant(0.2),Courant(0.1)",
        &["--emit", "parallel", "--max-cells", "12345"],
    );
    assert!(emit.status.success(), "{}", stderr(&emit));
    let exe = std::fs::canonicalize(env!("CARGO_BIN_EXE_mpm")).unwrap();
    let lines = std::fs::read_to_string(out.join("study.parallel")).unwrap();
    let first = lines.lines().next().unwrap();
    assert!(
        first.starts_with(&format!("'{}' run '", exe.display()))
            && first.contains("--max-cells 12345"),
        "{first}"
    );
    let sh = |script: &str| {
        std::process::Command::new("/bin/sh")
            .args(["-c", script])
            .env("PATH", "")
            .status()
            .unwrap()
    };
    assert!(sh(first).success(), "{first}");
    assert!(quick(
        &out,
        "time.dt=Courant(0.2),Courant(0.1)",
        &["--emit", "slurm"]
    )
    .status
    .success());
    let script = std::fs::read_to_string(out.join("study.slurm")).unwrap();
    let logs = std::fs::canonicalize(&out).unwrap().join("logs");
    assert!(
        script.contains(&format!("#SBATCH --output=\"{}/%a.log\"", logs.display())),
        "{script}"
    );
    let run = script.lines().last().unwrap();
    let slug = "time.dt=Courant_0.1__time.t_end=0.2";
    assert!(sh(&format!("SLUG='{slug}'\n{run}")).success(), "{run}");
    let printed = String::from_utf8_lossy(&emit.stdout).into_owned();
    let collect = printed
        .split('`')
        .find(|p| p.contains("study --collect"))
        .unwrap_or_else(|| panic!("{printed}"));
    assert!(sh(collect).success(), "{collect}");
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    assert_eq!(column(&csv, "status"), ["completed", "completed"], "{csv}");
}

/// Issue 34 item 4: a signal to the study process alone (`kill PID`) let
/// the run in flight go on to its end while the study said it was
/// finishing the step. Now the study passes it on and waits: the run
/// writes its last snapshot and an interrupted summary, its lock is gone,
/// and the study exits with 128 + SIGTERM.
#[cfg(unix)]
#[test]
fn a_signal_to_the_study_alone_is_passed_on_to_its_run_and_waited_for() {
    use std::time::{Duration, Instant};
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../mpm-io/tests/fingerprints/tiny-half-silo-gate.ron");
    let text = std::fs::read_to_string(src)
        .unwrap()
        .replace("t_end: 0.35", "t_end: 1000.0")
        .replace("mean_over: (0.2, 0.35)", "mean_over: (0.2, 1000.0)")
        .replace("every: 0.1,", "every: 0.02,");
    let scenario = Path::new(env!("CARGO_TARGET_TMPDIR")).join("study-signal-silo.ron");
    std::fs::write(&scenario, text).unwrap();
    let out = out_dir("study-signal");
    let mut study = std::process::Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args([
            "study",
            s(&scenario),
            "--vary",
            "solver.flip=1.0",
            "--out",
            s(&out),
        ])
        .args(["--jobs", "1", "--threads-per-run", "1"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let run = out.join("runs").join("solver.flip=1.0");
    let lock = mpm_io::output::RunLayout::new(&run).lock_file();
    let t0 = Instant::now();
    while !run.join("checkpoint.bin").exists() && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(10));
    }
    let run_pid: Option<u32> = std::fs::read_to_string(&lock)
        .ok()
        .and_then(|t| t.trim().parse().ok());
    let also: Vec<u32> = run_pid.into_iter().collect();
    let status = common::signal_and_wait(&mut study, "TERM", &also)
        .expect("the study ends within a minute of SIGTERM");
    assert!(run_pid.is_some(), "no run in flight");
    assert_eq!(status.code(), Some(143));
    let summary =
        mpm_io::output::read_summary(&mpm_io::output::RunLayout::new(&run).summary_json()).unwrap();
    assert_eq!(summary.interrupted, Some(true), "{summary:?}");
    assert!(!lock.exists(), "the run is still going");
}
