//! A silo's gate schedule (docs/scenarios.md §Gate schedule): the gate, closed
//! at first, opens, closes while the silo discharges, and opens again.
//! While it is closed no material crosses the gate line, the flow out of
//! the outlet stops once what had passed the line has fallen out, and it
//! resumes after the gate opens again. A schedule that does not alternate
//! from `Open`, whose times do not increase, or given beside
//! `gate_open_at`, is refused at its key.

use crate::common;

use std::path::{Path, PathBuf};

use common::{assert_kind_at, position_of};
use mpm_io::{ErrorKind, MaterialRegistry, Part};

const SCHEDULE: &str = "gate: Some([Open(0.02), Close(0.2), Open(0.4)]),";

/// The tiny half silo of the fingerprints with `gate` for its
/// `gate_open_at`, run to `t_end`.
fn silo(gate: &str, t_end: f64) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fingerprints/tiny-half-silo-gate.ron");
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .replace("gate_open_at: 0.02,", gate)
        .replace("t_end: 0.35", &format!("t_end: {t_end}"))
        .replace("mean_over: (0.2, 0.35),", "");
    assert!(text.contains(gate));
    text
}

/// One step's record: time, discharged mass, mass above the gate line
/// (`y ≥ 0`) and below it (kg/m).
#[derive(Clone, Copy, Debug)]
struct Row {
    t: f64,
    discharged: f64,
    above: f64,
    below: f64,
}

#[test]
fn the_flow_stops_when_the_gate_closes_and_resumes_when_it_opens_again() {
    let t_end = 0.6;
    let text = silo(SCHEDULE, t_end);
    let mut b = mpm_io::load_str(
        &text,
        Path::new("test.ron"),
        &MaterialRegistry::with_builtin(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut rows = Vec::new();
    while b.solver.time() < t_end - 1e-9 {
        b.solver.step().unwrap_or_else(|e| panic!("{e}"));
        let (mut above, mut below) = (0.0, 0.0);
        for g in b.solver.groups() {
            let p = g.particles();
            for (x, m) in p.position.iter().zip(&p.mass) {
                if x.y < 0.0 {
                    below += m;
                } else {
                    above += m;
                }
            }
        }
        rows.push(Row {
            t: b.solver.time(),
            discharged: b.solver.mass_discharged(),
            above,
            below,
        });
    }
    // The last row at or before `t`.
    let at = |t: f64| *rows.iter().take_while(|r| r.t <= t).last().unwrap();
    for k in 1..=12 {
        let r = at(0.05 * k as f64);
        println!(
            "t = {:.3} s: discharged {:7.3}, above the gate {:8.3}, below {:6.3} kg/m",
            r.t, r.discharged, r.above, r.below
        );
    }
    // The first step that starts with the gate closed ends after 0.2 s (a
    // step is about 1e-4 s).
    let closing = at(0.2 + 1e-3);
    // Closed, the gate holds everything above it: not a particle crosses.
    for r in rows.iter().filter(|r| r.t > closing.t && r.t < 0.4) {
        // (To the rounding of the sum: removals reorder the particles.)
        let moved = (r.above - closing.above).abs();
        assert!(
            moved < 1e-12 * closing.above,
            "material crossed the closed gate at {r:?}"
        );
    }
    // What leaves meanwhile is only what had passed the gate line.
    let reopening = at(0.4);
    let drained = reopening.discharged - closing.discharged;
    assert!(
        drained <= closing.below * (1.0 + 1e-12),
        "{drained} > {closing:?}"
    );
    // The flow stops: within 0.1 s of the closing, 0.03 s with nothing out.
    let stopped = rows
        .iter()
        .filter(|r| r.t > 0.2 && r.t <= 0.3)
        .any(|r| at(r.t + 0.03).discharged == r.discharged);
    assert!(stopped, "the outflow did not stop after the gate closed");
    // Open again, the silo discharges about as it did before the closing.
    let before = at(0.2).discharged - at(0.05).discharged;
    let after = at(0.6).discharged - at(0.45).discharged;
    println!("discharged over 0.15 s: {before:.3} kg/m before the closing, {after:.3} after");
    assert!(before > 5.0 && after > 0.5 * before, "{before} {after}");
}

#[test]
fn a_schedule_that_does_not_alternate_from_open_or_go_forward_is_refused_at_its_switch() {
    let text = silo("gate: Some([Close(0.1)]),", 0.1);
    assert_kind_at(
        &text,
        position_of(&text, "Close(0.1)"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = silo("gate: Some([Open(0.1), Open(0.2)]),", 0.1);
    assert_kind_at(
        &text,
        position_of(&text, "Open(0.2)"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = silo("gate: Some([Open(0.3), Close(0.2)]),", 0.1);
    assert_kind_at(
        &text,
        position_of(&text, "Close(0.2)"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = silo("gate: Some([Open(-1.0)]),", 0.1);
    assert_kind_at(
        &text,
        position_of(&text, "Open(-1.0)"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = silo("gate_open_at: 0.02, gate: Some([Open(0.1)]),", 0.1);
    assert_kind_at(
        &text,
        position_of(&text, "gate: Some"),
        ErrorKind::Invalid(Part::Silo),
    );
    let text = silo("gate: Some([]),", 0.1);
    assert_kind_at(
        &text,
        position_of(&text, "gate: Some"),
        ErrorKind::Invalid(Part::Silo),
    );
}

/// `gate_open_at: Some(t)` and `gate: Some([Open(t)])` build the same run.
#[test]
fn gate_open_at_is_the_schedule_of_one_opening() {
    let digest = |text: &str| {
        let mut b = mpm_io::load_str(
            text,
            Path::new("test.ron"),
            &MaterialRegistry::with_builtin(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        for _ in 0..300 {
            b.solver.step().unwrap();
        }
        let p = b.solver.groups()[0].particles();
        (
            b.solver.mass_discharged(),
            p.position.clone(),
            p.stress.clone(),
        )
    };
    let old = silo("gate_open_at: 0.02,", 0.1);
    let new = silo("gate: Some([Open(0.02)]),", 0.1);
    assert!(digest(&old) == digest(&new));
}
