//! The example builds as a crate of its own outside the workspace: this
//! crate's `src/`, `tests/` and scenarios copied to a temporary folder with
//! the `Cargo.toml` README.md documents (its `/path/to/silo-mpm` replaced
//! by this checkout) and the workspace's `Cargo.lock` pass
//! `cargo check --offline --release --all-targets`.
//!
//! It checks into the workspace's own target folder, whose dependencies a
//! build of the workspace has checked already (`cargo clippy --release`, as
//! `.ci/run` runs before the tests): about 10 s on this machine then, the
//! workspace's crates checked again as path dependencies; 2 min 10 s into
//! an empty target folder (2 cores, measured 2026 with the dependencies of
//! this lock file).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The `Cargo.toml` block of README.md's "Outside this workspace".
fn documented_manifest(readme: &str) -> &str {
    let section = &readme[readme
        .find("## Outside this workspace")
        .expect("README.md has its section \"Outside this workspace\"")..];
    let start = section.find("```toml\n").expect("a toml block") + "```toml\n".len();
    let len = section[start..].find("```").expect("the block's end");
    &section[start..start + len]
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let path = entry.path();
        if path.is_dir() {
            copy_dir(&path, &to.join(entry.file_name()));
        } else {
            std::fs::copy(&path, to.join(entry.file_name())).unwrap();
        }
    }
}

/// The workspace's target folder: the outer build's `CARGO_TARGET_DIR`,
/// or the one this test binary is in (`target/<profile>/deps/…`).
fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let exe = std::env::current_exe().unwrap();
            exe.ancestors().nth(3).unwrap().to_path_buf()
        })
}

#[test]
fn the_example_checks_as_a_crate_outside_the_workspace() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = here.join("../..").canonicalize().unwrap();
    let readme = std::fs::read_to_string(here.join("README.md")).unwrap();
    let manifest = documented_manifest(&readme);
    assert!(manifest.contains("/path/to/silo-mpm"), "{manifest}");
    let manifest = manifest.replace("/path/to/silo-mpm", root.to_str().unwrap());

    let dir = tempfile::tempdir().unwrap();
    let crate_dir = dir.path().join("custom-material");
    copy_dir(&here.join("src"), &crate_dir.join("src"));
    copy_dir(&here.join("tests"), &crate_dir.join("tests"));
    for file in ["scenario.ron", "hardening.ron"] {
        std::fs::copy(here.join(file), crate_dir.join(file)).unwrap();
    }
    std::fs::copy(root.join("Cargo.lock"), crate_dir.join("Cargo.lock")).unwrap();
    std::fs::write(crate_dir.join("Cargo.toml"), &manifest).unwrap();

    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let target = target_dir();
    let started = Instant::now();
    let out = Command::new(cargo)
        .args(["check", "--offline", "--release", "--all-targets"])
        .current_dir(&crate_dir)
        .env("CARGO_TARGET_DIR", &target)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!(
        "cargo check of the copy in {} into {}: {:.1} s",
        crate_dir.display(),
        target.display(),
        started.elapsed().as_secs_f64()
    );
    assert!(
        out.status.success(),
        "the example does not build outside the workspace with\n{manifest}\n{stderr}"
    );
    assert!(stderr.contains("Checking custom-material"), "{stderr}");
}
