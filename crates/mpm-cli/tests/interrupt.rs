//! `mpm run` under SIGINT and SIGTERM, through the real binary (README
//! §What a run writes): at a few delays after the start, one signal lets
//! the run finish its step and write a last snapshot, a `summary.json` that
//! says where it was interrupted, and the figures, and exit with 128 + the
//! signal; a second signal soon after the first ends it at once; in no case
//! is a hidden `.tmp-*` file left behind. A second run into the folder of a
//! running one is refused, naming the folder and the first run's process;
//! `--overwrite` then replaces the interrupted run's files.
#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use mpm_io::output::{read_summary, RunLayout};

/// The tiny half silo of the fingerprints, made to run on for far longer
/// than any test waits, with a snapshot every 0.02 s.
fn scenario_file() -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../mpm-io/tests/fingerprints/tiny-half-silo-gate.ron");
    let text = std::fs::read_to_string(src)
        .unwrap()
        .replace("t_end: 0.35", "t_end: 1000.0")
        .replace("mean_over: (0.2, 0.35)", "mean_over: (0.2, 1000.0)")
        .replace("every: 0.1,", "every: 0.02,");
    // The tests run in parallel and each writes the file: written beside
    // and renamed into place, so that no run reads it half-written (one
    // did, and stopped on a parse error, before this).
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join("interrupt-silo.ron");
    let part = dir.join(format!(
        "interrupt-silo.ron.{:?}",
        std::thread::current().id()
    ));
    std::fs::write(&part, text).unwrap();
    std::fs::rename(&part, &path).unwrap();
    path
}

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A running `mpm run`, killed if a failed test leaves it running.
struct Running(Option<Child>);

impl Running {
    fn id(&self) -> u32 {
        self.0.as_ref().unwrap().id()
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        if let Some(mut c) = self.0.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn start(out: &Path, extra: &[&str]) -> Running {
    Running(Some(
        Command::new(env!("CARGO_BIN_EXE_mpm"))
            .arg("run")
            .arg(scenario_file())
            .arg("--out")
            .arg(out)
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("mpm starts"),
    ))
}

/// `mpm run` into `out`, waited for (a refused one ends at once).
fn run_to_end(out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mpm"))
        .arg("run")
        .arg(scenario_file())
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn signal(child: &Running, name: &str) {
    let ok = Command::new("kill")
        .arg(format!("-{name}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill runs")
        .success();
    assert!(ok, "kill -{name} {}", child.id());
}

/// Wait for the child to end (a minute at most), returning its exit code
/// and its stderr.
fn finish(mut running: Running) -> (Option<i32>, String) {
    let child = running.0.take().unwrap();
    let pid = child.id();
    let waiter = std::thread::spawn(move || child.wait_with_output().unwrap());
    let t0 = Instant::now();
    while !waiter.is_finished() {
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = Command::new("kill")
                .arg("-KILL")
                .arg(pid.to_string())
                .status();
            panic!("mpm run (process {pid}) did not end within a minute of the signal");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = waiter.join().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    (out.status.code(), stderr)
}

fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .filter(|n| n.contains(".tmp-"))
                .collect()
        })
        .unwrap_or_default()
}

/// Wait until the run has written its first snapshot.
fn wait_for_start(out: &Path) {
    let pvd = RunLayout::new(out).particles_pvd();
    let t0 = Instant::now();
    while !pvd.is_file() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the run never started"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The folder of a run that one signal interrupted.
fn check_interrupted(out: &Path, code: Option<i32>, expected: i32, stderr: &str) {
    assert_eq!(code, Some(expected), "{stderr}");
    assert!(temporaries(out).is_empty(), "{:?}", temporaries(out));
    let layout = RunLayout::new(out);
    let s = read_summary(&layout.summary_json()).unwrap();
    assert_eq!(s.completed, Some(false));
    let error = s.error.unwrap();
    let step = s.steps.unwrap();
    assert!(
        error.starts_with(&format!("interrupted at step {step}, t = ")) && error.ends_with(" s"),
        "{error}"
    );
    assert!(stderr.contains(&error), "{stderr}");
    assert!(layout.flow_pattern_png(0).is_file(), "no figures");
    assert!(layout.flow_rate_png().is_file(), "no flow-rate figure");
    assert!(!layout.lock_file().exists());
    let report = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .arg("report")
        .arg(out)
        .output()
        .unwrap();
    let md = String::from_utf8_lossy(&report.stdout);
    assert!(report.status.success(), "{md}");
    assert!(
        md.contains("**Stopped early**") && md.contains(&error),
        "{md}"
    );
}

#[test]
fn sigint_and_sigterm_at_a_few_delays_leave_a_complete_interrupted_run() {
    for (k, (name, code, delay_ms)) in [
        ("INT", 130, 300),
        ("INT", 130, 1500),
        ("TERM", 143, 300),
        ("TERM", 143, 1500),
    ]
    .into_iter()
    .enumerate()
    {
        let out = out_dir(&format!("interrupt-{k}"));
        let child = start(&out, &[]);
        std::thread::sleep(Duration::from_millis(delay_ms));
        signal(&child, name);
        let (status, stderr) = finish(child);
        println!("SIG{name} after {delay_ms} ms: {status:?}");
        check_interrupted(&out, status, code, &stderr);
    }
}

#[test]
fn a_second_sigint_ends_the_run_at_once_and_leaves_no_temporary_file() {
    for (k, gap_ms) in [0, 1, 3, 10, 30, 100, 300].into_iter().enumerate() {
        let out = out_dir(&format!("interrupt-twice-{k}"));
        let child = start(&out, &[]);
        wait_for_start(&out);
        std::thread::sleep(Duration::from_millis(200));
        signal(&child, "INT");
        std::thread::sleep(Duration::from_millis(gap_ms));
        signal(&child, "INT");
        let (status, stderr) = finish(child);
        assert_eq!(status, Some(130), "gap {gap_ms} ms: {stderr}");
        assert!(
            temporaries(&out).is_empty(),
            "gap {gap_ms} ms: {:?}",
            temporaries(&out)
        );
        assert!(
            !RunLayout::new(&out).lock_file().exists(),
            "gap {gap_ms} ms"
        );
        // What is there is whole: a summary, if written, reads.
        let summary = RunLayout::new(&out).summary_json();
        if summary.exists() {
            read_summary(&summary).unwrap();
        }
        println!(
            "second SIGINT {gap_ms} ms after the first: summary written: {}",
            summary.exists()
        );
    }
}

#[test]
fn a_second_run_into_a_running_ones_folder_is_refused_and_overwrite_replaces_it() {
    let out = out_dir("interrupt-busy");
    let first = start(&out, &[]);
    wait_for_start(&out);
    let second = run_to_end(&out);
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(!second.status.success());
    assert!(
        stderr.contains(&out.display().to_string())
            && stderr.contains(&format!("in use by another run (process {})", first.id())),
        "{stderr}"
    );
    signal(&first, "TERM");
    let (status, stderr) = finish(first);
    check_interrupted(&out, status, 143, &stderr);

    // The interrupted run's files are another run's: refused, then
    // replaced with --overwrite.
    let again = run_to_end(&out);
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert!(!again.status.success());
    assert!(stderr.contains("--overwrite"), "{stderr}");
    let old_last = RunLayout::new(&out).flow_pattern_png(1);
    assert!(old_last.is_file());
    let replaced = start(&out, &["--overwrite"]);
    let t0 = Instant::now();
    while old_last.exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the earlier run's figures stay"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    wait_for_start(&out);
    signal(&replaced, "INT");
    let (status, stderr) = finish(replaced);
    check_interrupted(&out, status, 130, &stderr);
}
