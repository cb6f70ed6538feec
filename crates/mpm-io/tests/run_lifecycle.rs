//! A run's life in its folder (docs/architecture.md §Files a run writes):
//! asked to stop after N steps it writes a last snapshot, `series.csv` and
//! a `summary.json` that says where it stopped, and no temporary file; it
//! locks its folder against a second run (a lock left by a dead process is
//! taken over); it refuses a folder with another run's files unless told
//! to overwrite them, and then removes those files only.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use mpm_io::output::{read_pvd, read_summary, FolderError, RunLayout, RunLock};
use mpm_io::{MaterialRegistry, RunError, RunOptions};

/// The tiny half silo with a gate of the fingerprints (it discharges).
fn scenario() -> (PathBuf, String) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fingerprints/tiny-half-silo-gate.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    (path, text)
}

/// Run the tiny silo into `out`, for `steps` steps at most, with `options`.
fn run_tiny(
    out: &Path,
    steps: Option<u64>,
    options: RunOptions,
) -> Result<mpm_io::Summary, RunError> {
    let (path, text) = scenario();
    let mut built = mpm_io::load_str(&text, &path, &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"));
    if let Some(n) = steps {
        built.planned_steps = Some(n);
    }
    let (s, failure) = mpm_io::run_with(&mut built, &text, out, &mut |_| {}, options)?;
    assert!(failure.is_none(), "{failure:?}");
    Ok(s)
}

fn hidden_temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

#[test]
fn a_run_asked_to_stop_after_n_steps_writes_its_last_state_and_says_where() {
    let dir = tempfile::tempdir().unwrap();
    let stop = AtomicBool::new(false);
    let (path, text) = scenario();
    let mut built = mpm_io::load_str(&text, &path, &MaterialRegistry::with_builtin()).unwrap();
    let n = 37;
    let (s, failure) = mpm_io::run_with(
        &mut built,
        &text,
        dir.path(),
        &mut |p| {
            if p.step == n {
                stop.store(true, Ordering::SeqCst);
            }
        },
        RunOptions {
            stop: Some(&stop),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(failure.is_none());
    assert!(!s.completed && s.interrupted);
    assert_eq!(s.steps, n);
    let layout = RunLayout::new(dir.path());
    let file = read_summary(&layout.summary_json()).unwrap();
    assert_eq!(file.completed, Some(false));
    let error = file.error.unwrap();
    assert_eq!(
        error,
        format!("interrupted at step {n}, t = {:.6} s", s.t_end),
        "{error}"
    );
    // The last snapshot and row are at the time reached.
    let frames = read_pvd(&layout.particles_pvd()).unwrap();
    let last = frames.last().unwrap();
    assert_eq!(last.t, s.t_end);
    assert!(dir.path().join(&last.file).is_file());
    assert_eq!(frames.len(), s.snapshots);
    let t = mpm_io::output::read_series_column(&layout.series_csv(), "t")
        .unwrap()
        .unwrap();
    assert_eq!(t.last().unwrap().0, s.t_end);
    assert!(hidden_temporaries(dir.path()).is_empty());
    assert!(!layout.lock_file().exists(), "the lock is released");
    // `mpm report` reads it as a run that stopped early.
    let md = mpm_io::report::report(dir.path()).unwrap();
    assert!(
        md.contains("**Stopped early** at t = ") && md.contains(&error),
        "{md}"
    );
}

#[test]
fn a_stop_asked_before_the_first_step_stops_after_it() {
    let dir = tempfile::tempdir().unwrap();
    let stop = AtomicBool::new(true);
    let s = run_tiny(
        dir.path(),
        None,
        RunOptions {
            stop: Some(&stop),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!((s.steps, s.completed), (1, false));
    // The step-0 snapshot and the last one.
    assert_eq!(s.snapshots, 2);
}

#[test]
fn a_second_run_into_a_locked_folder_is_refused_naming_the_folder_and_process() {
    let dir = tempfile::tempdir().unwrap();
    let lock = RunLock::acquire(dir.path()).unwrap();
    let e = run_tiny(dir.path(), Some(5), RunOptions::default()).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(e, RunError::Folder(FolderError::Busy { pid: Some(p), .. }) if p == std::process::id()),
        "{text}"
    );
    assert!(text.contains(&dir.path().display().to_string()), "{text}");
    assert!(
        text.contains(&format!("process {}", std::process::id())),
        "{text}"
    );
    assert!(
        RunLayout::new(dir.path()).run_files().unwrap().is_empty(),
        "nothing was written"
    );
    drop(lock);
    run_tiny(dir.path(), Some(5), RunOptions::default()).unwrap();
}

#[test]
fn a_lock_left_by_a_dead_process_is_taken_over() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let lock_file = RunLayout::new(dir.path()).lock_file();
    std::fs::write(&lock_file, format!("{dead}\n")).unwrap();
    run_tiny(dir.path(), Some(5), RunOptions::default()).unwrap();
    assert!(!lock_file.exists());
}

#[test]
fn a_folder_with_another_runs_files_is_refused_unless_overwritten_and_then_only_they_go() {
    let dir = tempfile::tempdir().unwrap();
    let layout = RunLayout::new(dir.path());
    // A longer run first: more snapshots, and figures of its own.
    let first = run_tiny(dir.path(), None, RunOptions::default()).unwrap();
    assert!(first.snapshots > 2);
    let old_frame = layout.particles_vtu(first.snapshots - 1);
    let old_png = layout.flow_pattern_png(first.snapshots - 1);
    std::fs::write(&old_png, b"an old figure").unwrap();
    let mine = [
        dir.path().join("notes.txt"),
        dir.path().join("my_scenario.ron"),
        dir.path().join("particles_12.vtu"),
        layout.element_csv(),
    ];
    for f in &mine {
        std::fs::write(f, b"the user's").unwrap();
    }
    std::fs::create_dir(dir.path().join("particles_0099.vtu")).unwrap();

    let before = std::fs::read(layout.summary_json()).unwrap();
    let e = run_tiny(dir.path(), Some(5), RunOptions::default()).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(e, RunError::Folder(FolderError::EarlierRun { .. })),
        "{text}"
    );
    assert!(
        text.contains(&dir.path().display().to_string()) && text.contains("--overwrite"),
        "{text}"
    );
    assert_eq!(std::fs::read(layout.summary_json()).unwrap(), before);

    let second = run_tiny(
        dir.path(),
        Some(5),
        RunOptions {
            overwrite: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(second.snapshots, 2);
    assert!(!old_frame.exists() && !old_png.exists(), "stale files stay");
    let frames = read_pvd(&layout.particles_pvd()).unwrap();
    assert_eq!(frames.len(), 2);
    for f in &mine {
        assert_eq!(std::fs::read(f).unwrap(), b"the user's", "{}", f.display());
    }
    assert!(dir.path().join("particles_0099.vtu").is_dir());
    let summary = read_summary(&layout.summary_json()).unwrap();
    assert_eq!(summary.steps, Some(5));
}

/// `mpm run --profile`: a profiled run's summary holds every phase of the
/// step in order, with wall times whose shares sum to one; an unprofiled
/// one holds none, and the two runs end in the same state.
#[test]
fn a_profiled_run_reports_each_phase_and_ends_as_an_unprofiled_one() {
    let (plain, timed) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let a = run_tiny(plain.path(), Some(60), RunOptions::default()).unwrap();
    let b = run_tiny(
        timed.path(),
        Some(60),
        RunOptions {
            profile: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(a.phases.is_none());
    let phases = b.phases.as_ref().expect("phases in a profiled summary");
    let names: Vec<&str> = phases.iter().map(|p| p.phase).collect();
    let expected: Vec<&str> = mpm_core::Phase::ALL.iter().map(|p| p.name()).collect();
    assert_eq!(names, expected);
    let total: f64 = phases.iter().map(|p| p.share).sum();
    assert!((total - 1.0).abs() < 1e-9, "shares sum to {total}");
    assert!(phases.iter().any(|p| p.seconds > 0.0));
    let series = |d: &Path| std::fs::read_to_string(RunLayout::new(d).series_csv()).unwrap();
    assert_eq!(series(plain.path()), series(timed.path()));
    let json = std::fs::read_to_string(RunLayout::new(timed.path()).summary_json()).unwrap();
    assert!(json.contains("\"phases\""), "{json}");
}
