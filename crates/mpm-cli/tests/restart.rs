//! `mpm run SCENARIO --restart RUN_DIR` through the real binary
//! (docs/architecture.md §Checkpoint and restart): a run interrupted with
//! SIGINT after its first checkpoint and restarted ends with the same
//! `series.csv` and `wall_tractions.csv` as a run that was not stopped (the
//! bit-for-bit check of the whole state is `mpm-io`'s `tests/restart.rs`);
//! a restart of a finished run, of a folder without a checkpoint, and with
//! `--out` beside it are refused.
#![cfg(unix)]

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{mpm, out_dir};

/// The tiny half silo of the fingerprints with a snapshot every 0.05 s,
/// written to a file of the calling test's own (`name`): the tests run in
/// parallel, and one writing the file while another parses it fails.
fn scenario_file(name: &str) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../mpm-io/tests/fingerprints/tiny-half-silo-gate.ron");
    let text = std::fs::read_to_string(src)
        .unwrap()
        .replace("every: 0.1,", "every: 0.05,");
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.ron"));
    std::fs::write(&path, text).unwrap();
    path
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn an_interrupted_run_restarted_ends_with_the_files_of_one_that_was_not_stopped() {
    let scenario = scenario_file("restart-whole-silo");
    let whole = out_dir("restart-whole");
    let out = mpm(&["run", s(&scenario), "--out", s(&whole)]);
    assert!(out.status.success());
    // Issue 34: the console's peak memory is summary.json's (it was the
    // process's after the figures, 15.5 MB against 9.8 MB).
    let summary = mpm_io::output::read_summary(&whole.join("summary.json")).unwrap();
    let console = String::from_utf8_lossy(&out.stdout).into_owned();
    if let Some(b) = summary.peak_memory_bytes {
        let peak = mpm_io::cost::bytes(b as f64);
        assert!(
            console.contains(&format!(", peak memory {peak}\n")),
            "{peak}: {console}"
        );
    }

    let parts = out_dir("restart-parts");
    let mut child = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args(["run", s(&scenario), "--out", s(&parts)])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let checkpoint = parts.join("checkpoint.bin");
    let t0 = Instant::now();
    while !checkpoint.exists() && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(checkpoint.exists(), "no checkpoint within a minute");
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let status = child.wait().unwrap();
    let restart = mpm(&["run", s(&scenario), "--restart", s(&parts)]);
    let stderr = String::from_utf8_lossy(&restart.stderr).into_owned();
    if status.success() {
        // The run had finished before the signal: nothing to continue.
        assert!(!restart.status.success());
        assert!(stderr.contains("reached its end time already"), "{stderr}");
        assert!(stderr.contains(s(&checkpoint)), "{stderr}");
        return;
    }
    assert!(restart.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&restart.stdout).into_owned();
    // Issue 34: the console says the run goes back to the last snapshot,
    // not to the interrupt, and how many steps are left.
    assert!(
        stdout.contains("restart     from")
            && stdout.contains("checkpoint.bin: its last snapshot, t = 0.")
            && stdout.contains("the run goes on from there, not from where it stopped: ")
            && stdout.contains(" step(s) to t_end = 0.35 s"),
        "{stdout}"
    );
    for f in ["series.csv", "wall_tractions.csv", "particles.pvd"] {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(parts.join(f)).unwrap();
        assert!(a == b, "{f} differs after the restart");
    }
    // Finished now: a second restart has nothing to do.
    let again = mpm(&["run", s(&scenario), "--restart", s(&parts)]);
    assert!(!again.status.success());
    let stderr = String::from_utf8_lossy(&again.stderr).into_owned();
    assert!(stderr.contains("reached its end time already"), "{stderr}");
}

#[test]
fn a_restart_without_a_checkpoint_or_with_out_is_refused() {
    let scenario = scenario_file("restart-refused-silo");
    let empty = out_dir("restart-empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = mpm(&["run", s(&scenario), "--restart", s(&empty)]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        stderr.contains("no checkpoint to restart from") && stderr.contains("checkpoint.bin"),
        "{stderr}"
    );
    let out = mpm(&[
        "run",
        s(&scenario),
        "--restart",
        s(&empty),
        "--out",
        s(&empty),
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(stderr.contains("cannot be used with"), "{stderr}");
}

/// `mpm run OTHER --from RUN_DIR --out NEW`: a finished run of the tiny
/// silo goes on under the same silo with a later `t_end` into a folder of
/// its own, which then holds the first run's snapshots and its own; naming
/// the first run's folder as `--out` is refused and leaves it whole.
#[test]
fn a_run_goes_on_from_another_runs_checkpoint_into_its_own_folder() {
    let scenario = scenario_file("from-first-silo");
    let first = out_dir("from-first");
    assert!(mpm(&["run", s(&scenario), "--out", s(&first)])
        .status
        .success());
    let longer = Path::new(env!("CARGO_TARGET_TMPDIR")).join("from-silo-longer.ron");
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(&longer, text.replace("t_end: 0.35", "t_end: 0.45")).unwrap();
    let second = out_dir("from-second");
    let out = mpm(&["run", s(&longer), "--from", s(&first), "--out", s(&second)]);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    // The banner's step count is from t = 0 at the new step: the line of
    // the checkpoint says where the run goes on from and what is left.
    assert!(
        stdout.contains("from ")
            && stdout.contains("checkpoint.bin: its last snapshot, t = 0.3500 s (step ")
            && stdout.contains(" step(s) to t_end = 0.45 s"),
        "{stdout}"
    );
    let summary = std::fs::read_to_string(second.join("summary.json")).unwrap();
    assert!(summary.contains("\"continued_from\""), "{summary}");
    // The first run's snapshots (0 … 0.35 s) and the new ones (to 0.45 s).
    let pvd = std::fs::read_to_string(second.join("particles.pvd")).unwrap();
    let frames = pvd.matches("<DataSet").count();
    assert!(frames >= 9, "{frames} frames: {pvd}");
    assert!(second.join("particles_0000.vtu").is_file());
    let out = mpm(&[
        "run",
        s(&longer),
        "--from",
        s(&first),
        "--out",
        s(&first),
        "--overwrite",
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(stderr.contains("folder of its own"), "{stderr}");
    assert!(first.join("checkpoint.bin").is_file() && first.join("series.csv").is_file());
}
