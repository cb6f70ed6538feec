//! `mpm bench --json`: the shape of the file (every field present and
//! finite, one row per case and thread count, the counts right). Never the
//! throughput itself: that depends on the machine and its load.

use crate::common;

use serde_json::Value;

use common::{mpm, out_dir};

const ROW_FIELDS: &[&str] = &[
    "particle_steps_per_s",
    "baseline_particle_steps_per_s",
    "speedup",
];

fn number(v: &Value, key: &str) -> f64 {
    let x = v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {v}"));
    assert!(x.is_finite(), "`{key}` = {x} in {v}");
    x
}

/// `cores_busy` (process CPU time over wall time) is known on Linux only.
fn cores_busy(v: &Value) {
    if !v["cores_busy"].is_null() {
        assert!(number(v, "cores_busy") >= 0.0, "{v}");
    }
}

fn text<'a>(v: &'a Value, key: &str) -> &'a str {
    let s = v[key]
        .as_str()
        .unwrap_or_else(|| panic!("`{key}` is not a string in {v}"));
    assert!(!s.is_empty(), "`{key}` is empty in {v}");
    s
}

#[test]
fn bench_json_has_every_field_of_every_row() {
    let dir = out_dir("bench-json");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bench.json");
    let out = mpm(&[
        "bench",
        "--rows",
        "column,silo,silo-smooth,silo-80k,stream",
        "--steps",
        "2",
        "--warmup",
        "1",
        "--json",
        file.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(doc["command"], "mpm bench");
    let rounds = number(&doc, "rounds") as u64;
    assert!(rounds >= 1);

    let rows = doc["rows"].as_array().expect("rows");
    // The column's 4 solver options, the silo, the smooth silo, the silo
    // at h/2; each at 1 and 2 threads.
    assert_eq!(rows.len(), 14, "{rows:#?}");
    for pair in rows.chunks(2) {
        let (one, two) = (&pair[0], &pair[1]);
        assert_eq!(one["threads"], 1);
        assert_eq!(two["threads"], 2);
        assert_eq!(one["label"], two["label"]);
        for row in pair {
            text(row, "row");
            text(row, "label");
            text(row, "scenario");
            cores_busy(row);
            for key in ROW_FIELDS {
                assert!(number(row, key) > 0.0, "{key} in {row}");
            }
            assert_eq!(row["steps"].as_u64(), Some(2 * rounds), "{row}");
            assert_eq!(row["warmup_steps"].as_u64(), Some(1), "{row}");
            // The speedup is over the 1-thread row of the same case.
            let base = number(one, "particle_steps_per_s");
            assert_eq!(number(row, "baseline_particle_steps_per_s"), base);
            let speedup = number(row, "particle_steps_per_s") / base;
            assert!((number(row, "speedup") - speedup).abs() < 1e-12 * speedup);
            let shares = row["phase_shares"].as_array().expect("phase_shares");
            // Every phase of the step, each once (mpm-core names them).
            let mut names: Vec<&str> = shares.iter().map(|s| text(s, "phase")).collect();
            for phase in ["P2G", "G2P", "stress update"] {
                assert!(names.contains(&phase), "no {phase} in {row}");
            }
            names.sort();
            names.dedup();
            assert_eq!(names.len(), shares.len(), "a phase twice in {row}");
            let mut sum = 0.0;
            for s in shares {
                let share = number(s, "share");
                assert!((0.0..=1.0).contains(&share), "{s}");
                sum += share;
            }
            assert!((sum - 1.0).abs() < 1e-9, "shares sum to {sum}");
        }
    }
    let particles = |label: &str| -> Vec<u64> {
        rows.iter()
            .filter(|r| r["label"] == label)
            .map(|r| r["particles"].as_u64().expect("particles"))
            .collect()
    };
    assert_eq!(particles("elastic column, USL"), [20160, 20160]);
    // One step into the discharge nothing has left the silo yet.
    assert_eq!(particles("plane DP silo"), [20900, 20900]);
    // The smooth row is the same silo with smooth functions and split ends.
    assert_eq!(particles("plane DP silo, smooth"), [20900, 20900]);
    let smooth = rows
        .iter()
        .find(|r| r["label"] == "plane DP silo, smooth")
        .unwrap();
    assert!(text(smooth, "scenario").contains("shape: Smooth(2), wall_ends: Split"));
    let refined = particles("plane DP silo, h/2");
    assert_eq!(refined[0], refined[1]);
    let ratio = refined[0] as f64 / 20900.0;
    assert!(
        (3.5..4.5).contains(&ratio),
        "h/2 gives {ratio}× the particles"
    );

    let bandwidth = doc["bandwidth"].as_array().expect("bandwidth");
    let kernels: Vec<(&str, u64)> = bandwidth
        .iter()
        .map(|b| (text(b, "kernel"), b["threads"].as_u64().unwrap()))
        .collect();
    assert_eq!(
        kernels,
        [("copy", 1), ("copy", 2), ("triad", 1), ("triad", 2)]
    );
    for b in bandwidth {
        for key in ["gb_per_s", "baseline_gb_per_s", "speedup"] {
            assert!(number(b, key) > 0.0, "{key} in {b}");
        }
        assert!(number(b, "array_bytes") >= 64e6, "much larger than cache");
        cores_busy(b);
    }
}

#[test]
fn bench_refuses_an_unknown_row() {
    let out = mpm(&["bench", "--rows", "column,nonsense"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("nonsense"), "{err}");
    assert!(
        err.contains("silo-1300k"),
        "the error lists the rows: {err}"
    );
}

/// Issue 34 item 12: `mpm bench --steps 0` printed "0 particle-steps/s,
/// NaN×" and wrote zeros; refused now, saying what to give, and nothing
/// is written.
#[test]
fn a_benchmark_of_no_step_is_refused() {
    let out = out_dir("bench-no-step");
    std::fs::create_dir_all(&out).unwrap();
    let json = out.join("bench.json");
    let run = mpm(&["bench", "--steps", "0", "--json", json.to_str().unwrap()]);
    assert!(!run.status.success());
    let e = String::from_utf8_lossy(&run.stderr);
    assert!(
        e.contains("invalid value '0' for '--steps <N>': give a whole number of at least 1"),
        "{e}"
    );
    assert!(!json.exists());
}
