//! `mpm check`'s estimate against a real run, its refusals (a fill that
//! does not fit in memory, a mesh beyond `--max-cells`), `--threads`, and
//! the help texts.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Instant;

use common::{mpm, out_dir, shipped as scenario};

fn tmp(name: &str) -> PathBuf {
    let d = out_dir(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The text after `label` on its line, trimmed.
fn field<'a>(text: &'a str, label: &str) -> &'a str {
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no `{label}` line in\n{text}"));
    line.trim_start()[label.len()..].trim()
}

/// `12.3 MB` → bytes.
fn parse_bytes(s: &str) -> f64 {
    let mut it = s.split_whitespace();
    let v: f64 = it.next().unwrap().parse().unwrap();
    let unit = match it.next().unwrap() {
        "B" => 1.0,
        "kB" => 1e3,
        "MB" => 1e6,
        "GB" => 1e9,
        u => panic!("unit {u}"),
    };
    v * unit
}

/// `2.4 s`, `3.1 min`, `1.2 h` → seconds.
fn parse_duration(s: &str) -> f64 {
    let mut it = s.split_whitespace();
    let v: f64 = it.next().unwrap().parse().unwrap();
    v * match it.next().unwrap() {
        "s" => 1.0,
        "min" => 60.0,
        "h" => 3600.0,
        u => panic!("unit {u}"),
    }
}

fn folder_bytes(dir: &Path) -> f64 {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len() as f64)
        .sum()
}

/// The estimate of the self-weight column (1 280 particles, 5 084 steps,
/// 7 snapshots) against a run of it on the same machine: the snapshot
/// count exactly, the disk within 1.5×, the peak memory within 2×, the
/// wall time within 5× either way (a shared machine: other work may load
/// it during one and not the other).
#[test]
fn the_estimate_of_a_small_scenario_matches_a_real_run() {
    let file = scenario("verification/self-weight-column.ron");
    let check = mpm(&["check", file.to_str().unwrap()]);
    assert!(check.status.success());
    let text = stdout(&check);
    assert!(text.contains("an estimate"), "{text}");
    let snapshots: usize = field(&text, "snapshots")
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let disk = parse_bytes(field(&text, "disk"));
    let memory = parse_bytes(field(&text, "peak memory").split(" (").next().unwrap());
    let wall = parse_duration(field(&text, "wall time").split(" (").next().unwrap());
    let steps: f64 = field(&text, "particle-steps").parse().unwrap();
    assert!((steps / (5084.0 * 1280.0) - 1.0).abs() < 1e-3, "{steps}");

    let out = tmp("check-estimate-run");
    let started = Instant::now();
    let run = mpm(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let real_wall = started.elapsed().as_secs_f64();
    assert!(run.status.success());
    let vtu = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            let n = e.as_ref().unwrap().file_name();
            let n = n.to_string_lossy();
            n.starts_with("particles_") && n.ends_with(".vtu")
        })
        .count();
    let real_disk = folder_bytes(&out);
    println!(
        "estimate: {snapshots} snapshots, {disk:.3e} B, {memory:.3e} B, {wall:.2} s; \
         run: {vtu} snapshots, {real_disk:.3e} B, {real_wall:.2} s"
    );
    assert_eq!(snapshots, vtu);
    assert!(
        (disk / real_disk - 1.0).abs() < 0.5,
        "{disk} vs {real_disk}"
    );
    let ratio = wall / real_wall;
    assert!((0.2..5.0).contains(&ratio), "{wall} s vs {real_wall} s");
    let done = stdout(&run);
    if let Some(peak) = done.split("peak memory ").nth(1) {
        let real_memory = parse_bytes(peak.lines().next().unwrap());
        println!("peak memory: estimate {memory:.3e} B, run {real_memory:.3e} B");
        let ratio = memory / real_memory;
        assert!((0.5..2.0).contains(&ratio), "{memory} vs {real_memory}");
    }
}

const HUGE_FILL: &str = r#"Scenario(
    name: "too many particles",
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 2.0), y: (0.0, 2.0), cells: (40, 40)),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 2.0), y: (0.0, 2.0)), fill: Spacing(2.0e-5))],
    boundaries: [(at: Y(0.0), condition: Fixed)],
    time: (t_end: 0.1, dt: Courant(0.5)),
)"#;

/// A silo filled by its sources (`plane-filling-discharge.ron`: empty at
/// the start, 12 800 particles by 12.25 s) times its first steps with one
/// portion in it: the timed rate, which counts the grid's fixed cost once
/// per particle, would extrapolate to far too long a run (50 min for a run
/// measured at 7.5 min on one thread), so the wall time is a range, from
/// every step at the timed step's cost up to that extrapolation; its lower
/// end is below its upper by more than twice.
#[test]
fn a_run_filled_by_its_sources_gets_a_wall_time_range() {
    let file = scenario("plane-filling-discharge.ron");
    let check = mpm(&["check", file.to_str().unwrap()]);
    assert!(check.status.success());
    let text = stdout(&check);
    let wall = field(&text, "wall time");
    let range = wall
        .strip_prefix("between ")
        .unwrap_or_else(|| panic!("no range: {wall}"));
    let (least, rest) = range.split_once(" and ").unwrap();
    let most = rest.split(';').next().unwrap();
    let (least, most) = (parse_duration(least), parse_duration(most));
    assert!(most > 2.0 * least, "{least} s, {most} s");
    assert!(
        wall.contains("particles on average, the run will hold"),
        "{wall}"
    );
}

/// 1e10 particles (a 20 µm spacing over 4 m²) need some 7.6 TB: refused
/// before seeding, with the count, the need and what to change; no panic,
/// no backtrace.
#[test]
fn a_fill_that_does_not_fit_in_memory_is_refused_before_seeding() {
    let dir = tmp("check-huge-fill");
    let file = dir.join("huge.ron");
    std::fs::write(&file, HUGE_FILL).unwrap();
    let out = dir.join("out");
    let f = file.to_str().unwrap();
    for args in [
        vec!["check", f],
        vec!["run", f, "--out", out.to_str().unwrap()],
    ] {
        let started = Instant::now();
        let o = mpm(&args);
        assert!(!o.status.success());
        let err = stderr(&o);
        assert!(
            err.contains(
                "huge.ron:6:81: bodies[0]: Spacing(0.00002) would make about 1.00e10 particles"
            ),
            "{err}"
        );
        assert!(err.contains("use a coarser fill"), "{err}");
        assert!(
            !err.contains("panicked") && !err.contains("backtrace"),
            "{err}"
        );
        // Refused, not attempted: seeding 1e10 particles takes minutes.
        assert!(started.elapsed().as_secs_f64() < 30.0);
    }
}

const POLYGON: &str = r#"Scenario(
    name: "fine polygon",
    kinematics: PlaneStrain,
    mesh: Polygon(outline: [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)], size: SIZE),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 0.5)), fill: PerElement(1))],
    boundaries: [(at: Y(0.0), condition: Fixed)],
    time: (t_end: 0.01, dt: Courant(0.5)),
)"#;

/// A polygon `size` of 0.6 mm on the unit square is estimated at 6.42e6
/// triangles, over the default limit of 2e6: refused before meshing, with
/// the flag that raises the limit. The flag works both ways: at `size`
/// 0.05 (924 estimated) `--max-cells 900` refuses and `--max-cells 1000`
/// meshes.
#[test]
fn a_tiny_polygon_size_is_refused_before_meshing_unless_the_limit_is_raised() {
    let dir = tmp("check-mesh-limit");
    let fine = dir.join("fine.ron");
    std::fs::write(&fine, POLYGON.replace("SIZE", "0.0006")).unwrap();
    let started = Instant::now();
    let o = mpm(&["check", fine.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("gives about 6.42e6 triangles, more than the limit of 2.00e6"),
        "{err}"
    );
    assert!(err.contains("pass --max-cells 6.42e6"), "{err}");
    // Meshing it would take some 45 s.
    assert!(started.elapsed().as_secs_f64() < 10.0);

    let coarse = dir.join("coarse.ron");
    std::fs::write(&coarse, POLYGON.replace("SIZE", "0.05")).unwrap();
    let c = coarse.to_str().unwrap();
    let o = mpm(&["check", c, "--no-estimate", "--max-cells", "900"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("gives about 9.24e2 triangles"),
        "{}",
        stderr(&o)
    );
    let o = mpm(&["check", c, "--no-estimate", "--max-cells", "1000"]);
    assert!(o.status.success());
}

const TINY: &str = r#"Scenario(
    name: "tiny column",
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 0.2), y: (0.0, 0.4), cells: (2, 4)),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 0.2), y: (0.0, 0.4)), fill: PerElement(1))],
    boundaries: [(at: Y(0.0), condition: Fixed)],
    time: (t_end: 0.01, dt: Fixed(1.0e-3)),
)"#;

fn threads_of(summary: &Path) -> usize {
    let text = std::fs::read_to_string(summary).unwrap();
    let at = text.find("\"threads\":").unwrap() + "\"threads\":".len();
    text[at..]
        .trim_start()
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// `--threads 1000` warns and runs on the machine's cores; `--threads 0`
/// runs on all of them without a warning; `--help` says so.
#[test]
fn threads_zero_is_all_cores_and_too_many_are_capped_with_a_warning() {
    let cores = std::thread::available_parallelism().unwrap().get();
    let dir = tmp("check-threads");
    let file = dir.join("tiny.ron");
    std::fs::write(&file, TINY).unwrap();
    let f = file.to_str().unwrap();
    let out = dir.join("many");
    let o = mpm(&[
        "run",
        f,
        "--threads",
        "1000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains(&format!(
            "warning: --threads 1000 is more than the {cores} cores of this machine: using {cores}"
        )),
        "{err}"
    );
    assert_eq!(threads_of(&out.join("summary.json")), cores);

    let out = dir.join("all");
    let o = mpm(&["run", f, "--threads", "0", "--out", out.to_str().unwrap()]);
    assert!(o.status.success());
    assert!(!stderr(&o).contains("warning: --threads"), "{}", stderr(&o));
    assert_eq!(threads_of(&out.join("summary.json")), cores);

    let help = stdout(&mpm(&["run", "--help"]));
    assert!(help.contains("0 means all cores"), "{help}");
    assert!(help.contains("capped"), "{help}");
}

/// Every positional argument says what it is, and `run --help` names the
/// default output folder as it is made (the file stem).
#[test]
fn the_help_texts_describe_every_argument() {
    let check = stdout(&mpm(&["check", "--help"]));
    assert!(check.contains("<SCENARIO>  A RON scenario file"), "{check}");
    assert!(
        check.contains("an estimate") || check.contains("estimate"),
        "{check}"
    );
    for command in ["plot", "report"] {
        let help = stdout(&mpm(&[command, "--help"]));
        assert!(
            help.contains("<RUN_DIR>  A run folder, as `mpm run` wrote it"),
            "{help}"
        );
    }
    let element = stdout(&mpm(&["element", "--help"]));
    assert!(element.contains("Default by path and law"), "{element}");
    assert!(element.contains("the law's own pressure"), "{element}");
    let run = stdout(&mpm(&["run", "--help"]));
    assert!(run.contains("runs/<the scenario file's stem>"), "{run}");
    assert!(!run.contains("<scenario name>"), "{run}");
}

/// Issue 34 item 11: `dt: Fixed(1e-12)` made `mpm run` start a run of
/// 1e11 steps without a word (`mpm check` said it would take thousands of
/// hours). Now, after its first seconds of steps, the run warns as `check`
/// does; stopped with SIGTERM once the warning is out.
#[cfg(unix)]
#[test]
fn a_run_of_a_tiny_fixed_step_warns_after_its_first_steps() {
    use std::io::BufRead;
    use std::process::{Command, Stdio};
    use std::time::Duration;
    let text = std::fs::read_to_string(scenario("verification/vibrating-bar.ron"))
        .unwrap()
        .replace("dt: Courant(0.2)", "dt: Fixed(1e-12)")
        .replace("t_end: 50.0", "t_end: 0.1");
    assert!(text.contains("Fixed(1e-12)") && text.contains("t_end: 0.1"));
    let dir = tmp("check-tiny-step");
    let file = dir.join("tiny-step.ron");
    std::fs::write(&file, text).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .arg("run")
        .arg(&file)
        .args(["--out", dir.join("run").to_str().unwrap(), "--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            let _ = tx.send(line);
        }
    });
    let t0 = Instant::now();
    let mut warning = None;
    while warning.is_none() && t0.elapsed() < Duration::from_secs(60) {
        if let Ok(line) = rx.recv_timeout(Duration::from_millis(100)) {
            if line.starts_with("warning: the run would take about ") {
                warning = Some(line);
            }
        }
    }
    common::signal_and_wait(&mut child, "TERM", &[]);
    let warning = warning.expect("no warning within a minute");
    assert!(
        warning.contains(" h (more than an hour) on 1 thread(s)")
            && warning.contains("a larger fixed time.dt"),
        "{warning}"
    );
}

/// Issue 34 items 6 and 8: the build's warnings (here a gate that opens
/// after the end, and the design view off) are printed by `mpm check`.
#[test]
fn check_prints_the_builds_warnings() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../mpm-io/tests/fingerprints/tiny-half-silo-gate.ron"),
    )
    .unwrap()
    .replace("gate_open_at: 0.02,", "gate_open_at: 0.5,")
    .replace("wall: PenaltyCoulomb(friction_angle: 20.0)", "wall: Smooth");
    let dir = tmp("check-warnings");
    let file = dir.join("late-gate.ron");
    std::fs::write(&file, text).unwrap();
    let out = mpm(&["check", "--no-estimate", file.to_str().unwrap()]);
    assert!(out.status.success());
    let e = stderr(&out);
    assert!(
        e.contains("warning: the outlet's gate opens at 0.5 s")
            && e.contains("warning: the design view (design_loads.json, its figures) is not given: silo.wall `Smooth` has no wall friction"),
        "{e}"
    );
}
