//! `mpm init`: the initial state only, and `--from` a saved snapshot
//! settled by the quasi-static solve.

use crate::common;

use common::{mpm, out_dir, shipped};

/// The shipped silo's t = 0 snapshot (Janssen's state) settled with
/// `--from`: the summary names the file and the solve's increments, the
/// wall tractions are written at t = 0, and the console gives their peaks
/// (those of the quasi-static fill, docs/initial-state.md: σ 26 856 Pa,
/// τ 3 976 Pa; here within 1 Pa, as printed to the pascal).
#[test]
fn init_settles_a_saved_snapshot() {
    let scenario = shipped("plane-discharge-dp.ron");
    let scenario = scenario.to_str().unwrap();
    let first = out_dir("init-first");
    let o = mpm(&["init", scenario, "--out", first.to_str().unwrap()]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("none at t = 0"), "{text}");

    let snapshot = first.join("particles_0000.vtu");
    let second = out_dir("init-second");
    let o = mpm(&[
        "init",
        scenario,
        "--from",
        snapshot.to_str().unwrap(),
        "--increments",
        "4",
        "--out",
        second.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("sigma 26856 Pa, tau 3976 Pa"),
        "the quasi-static fill's peaks: {text}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(second.join("summary.json")).unwrap())
            .unwrap();
    let solve = &summary["initial_state"];
    assert_eq!(solve["increments"].as_array().unwrap().len(), 4);
    assert_eq!(
        solve["from"]["file"].as_str().unwrap(),
        snapshot.display().to_string()
    );
    assert_eq!(solve["from"]["below_mouth"], 0);
    let tractions = std::fs::read_to_string(second.join("wall_tractions.csv")).unwrap();
    assert!(tractions.lines().count() > 100, "tractions at t = 0");

    // `--tolerance` only with `--from`; a snapshot that is not there is
    // named.
    let o = mpm(&["init", scenario, "--tolerance", "1e-3"]);
    assert!(!o.status.success());
    let missing = first.join("particles_0099.vtu");
    let o = mpm(&["init", scenario, "--from", missing.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("particles_0099.vtu"), "{err}");
    // Issue 34 item 15: the run's folder, or its particles.pvd, is not a
    // snapshot: refused naming one to give.
    for given in [first.clone(), first.join("particles.pvd")] {
        let o = mpm(&["init", scenario, "--from", given.to_str().unwrap()]);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("give one snapshot, a particles_NNNN.vtu file, e.g. its last, ")
                && err.contains("particles_0000.vtu"),
            "{err}"
        );
    }
}
