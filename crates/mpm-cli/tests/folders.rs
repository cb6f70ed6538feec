//! What `mpm` says of folders it cannot use (issue 34 items 16, 20, 21): a
//! missing `--restart` folder, an `--out` that is a file or cannot be
//! written to, each in the folder's words with what to do (was: "cannot
//! prepare the run folder …/.mpm-run.lock" with the OS error twice);
//! `mpm plot` on a folder without a run fails as `mpm report` does; Ctrl-C
//! during `mpm check` leaves no scratch folder behind.

use crate::common;

use std::path::Path;
use std::process::Output;

use common::{mpm, out_dir, shipped};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The one `error:` line of a failed `mpm`, and that it names no OS error
/// twice.
fn error_line(o: &Output) -> String {
    assert!(!o.status.success());
    let e = stderr(o);
    let line = e
        .lines()
        .find(|l| l.starts_with("error: "))
        .unwrap_or_else(|| panic!("{e}"))
        .to_string();
    if let Some(at) = line.find("(os error") {
        assert_eq!(line.matches(&line[at..at + 12]).count(), 1, "{line}");
    }
    line
}

#[test]
fn folders_a_run_cannot_use_are_refused_in_their_own_words() {
    let scenario = shipped("verification/vibrating-bar.ron");
    let dir = out_dir("folders-refused");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let e = error_line(&mpm(&["run", s(&scenario), "--out", s(&file)]));
    assert_eq!(
        e,
        format!(
            "error: {} is a file, not a folder: give the run a folder of its own (--out; it is \
             created if missing)",
            file.display()
        )
    );
    let missing = dir.join("no-such-run");
    let e = error_line(&mpm(&["run", s(&scenario), "--restart", s(&missing)]));
    assert_eq!(
        e,
        format!(
            "error: {}: no such run folder: give the folder of the run to go on from (the one \
             that holds its checkpoint.bin)",
            missing.display()
        )
    );
    let e = error_line(&mpm(&[
        "run",
        s(&scenario),
        "--from",
        s(&missing),
        "--out",
        s(&dir.join("x")),
    ]));
    assert!(e.contains("no such run folder"), "{e}");
    // A folder without write permission (not for root, whom none stops).
    let read_only = dir.join("read-only");
    std::fs::create_dir_all(&read_only).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&read_only, std::fs::Permissions::from_mode(0o555)).unwrap();
        if std::fs::write(read_only.join("probe"), "").is_ok() {
            println!("permissions do not stop this user: the read-only case is not checked");
        } else {
            let e = error_line(&mpm(&["run", s(&scenario), "--out", s(&read_only)]));
            assert!(
                e.starts_with(&format!(
                    "error: the run folder {} cannot be written to (",
                    read_only.display()
                )) && e.ends_with("): choose a folder you can write to (--out)"),
                "{e}"
            );
        }
        std::fs::set_permissions(&read_only, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
}

/// `mpm plot` on a folder that holds no run exited 0 with "nothing to
/// draw"; now it fails as `mpm report` does.
#[test]
fn plot_on_a_folder_without_a_run_fails_as_report_does() {
    let dir = out_dir("folders-plot-empty");
    std::fs::create_dir_all(&dir).unwrap();
    let e = error_line(&mpm(&["plot", s(&dir)]));
    assert!(e.starts_with("error: nothing to draw in "), "{e}");
    let e = error_line(&mpm(&["report", s(&dir)]));
    assert!(e.contains("no summary.json"), "{e}");
}

/// Ctrl-C during `mpm check` left its 32–60 MB scratch folder in the
/// temporary folder; now it is removed, and the exit status is 130.
#[cfg(unix)]
#[test]
fn ctrl_c_during_check_removes_its_scratch_folder() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let tmp = out_dir("folders-check-tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let scratch = || -> Vec<String> {
        std::fs::read_dir(&tmp)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("mpm-check-"))
            .collect()
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args(["check", "--threads", "1"])
        .arg(shipped("plane-discharge-dp.ron"))
        .env("TMPDIR", &tmp)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while scratch().is_empty() && t0.elapsed() < Duration::from_secs(60) {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(!scratch().is_empty(), "no scratch folder appeared");
    std::thread::sleep(Duration::from_millis(300));
    let status = common::signal_and_wait(&mut child, "INT", &[])
        .expect("mpm check ends within a minute of SIGINT");
    // The check may have ended by itself just before the signal.
    if status.success() {
        println!("the check ended before the signal");
    } else {
        assert_eq!(status.code(), Some(130));
    }
    assert!(scratch().is_empty(), "{:?}", scratch());
}
