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
    assert!(lines.lines().all(|l| l.starts_with("mpm run ")), "{lines}");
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
    assert!(std::fs::read_dir(out.join("runs"))
        .unwrap()
        .next()
        .is_none());
}
