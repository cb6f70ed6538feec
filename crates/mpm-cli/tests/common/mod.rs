//! What the binary's tests share: the shipped files, a fresh output
//! folder, and running `mpm`.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `scenarios/<name>` of the workspace (scenarios, `laws/…`).
pub fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

/// A folder `name` under the target's temporary folder, emptied.
pub fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// One `mpm` at a time within a test binary: `mpm check` times steps, and
/// the other tests' processes would load the machine under it.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Run `mpm args…`, echoing its output.
pub fn mpm(args: &[&str]) -> Output {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let out = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args(args)
        .output()
        .expect("mpm runs");
    println!("{}", String::from_utf8_lossy(&out.stdout));
    eprintln!("{}", String::from_utf8_lossy(&out.stderr));
    out
}

/// Send `child` the signal `name` (`INT`, `TERM`) and wait for it to end,
/// a minute at most: its exit status, or `None` after killing it (and
/// the processes `also`, its children the test knows of).
#[cfg(unix)]
pub fn signal_and_wait(
    child: &mut std::process::Child,
    name: &str,
    also: &[u32],
) -> Option<std::process::ExitStatus> {
    use std::time::{Duration, Instant};
    let kill = |sig: &str, pid: u32| {
        let _ = Command::new("kill")
            .args([format!("-{sig}"), pid.to_string()])
            .status();
    };
    kill(name, child.id());
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(60) {
        if let Some(status) = child.try_wait().unwrap() {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    for &pid in also.iter().chain([child.id()].iter()) {
        kill("KILL", pid);
    }
    let _ = child.wait();
    None
}
