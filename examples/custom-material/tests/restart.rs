//! The hardening law's history is checkpointed: its state (the accumulated
//! plastic strain) writes and reads back bit for bit through the codec a
//! checkpoint uses, a short one is refused, and a run of
//! `hardening.ron` stopped after a snapshot and restarted from its
//! checkpoint ends bit for bit where the run not stopped ends (as
//! crates/mpm-io/tests/restart.rs shows for the shipped laws).

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use custom_material::{registry, Hardened, HARDENING_SCENARIO};
use mpm_constitutive::{DecodeError, Reader, Writer};
use mpm_io::{RunOptions, Summary};

#[test]
fn the_plastic_strain_reads_back_bit_for_bit_and_a_short_one_is_refused() {
    let states: Vec<Hardened> = [0.0, -0.0, 0.0123, 1e-300, f64::MAX]
        .into_iter()
        .map(|plastic_strain| Hardened { plastic_strain })
        .collect();
    let mut w = Writer::new();
    w.put(&states);
    let bytes = w.into_bytes();
    assert_eq!(bytes.len(), 8 + 8 * states.len());
    let mut r = Reader::new(&bytes);
    let back: Vec<Hardened> = r.get().unwrap();
    r.finish().unwrap();
    let bits =
        |s: &[Hardened]| -> Vec<u64> { s.iter().map(|h| h.plastic_strain.to_bits()).collect() };
    assert_eq!(bits(&back), bits(&states));
    // One byte short: the count of states cannot fit (`MIN_BYTES = 8`).
    let e = Reader::new(&bytes[..bytes.len() - 1])
        .get::<Vec<Hardened>>()
        .unwrap_err();
    assert!(matches!(e, DecodeError::Truncated { .. }), "{e}");
}

/// Run `hardening.ron` into `out`, stopping after the first step that
/// reaches `stop_at` (s) if given, going on from the folder's checkpoint
/// if `restart`.
fn run(out: &Path, stop_at: Option<f64>, restart: bool) -> Summary {
    let file = Path::new("hardening.ron");
    let mut built =
        mpm_io::load_str(HARDENING_SCENARIO, file, &registry()).unwrap_or_else(|e| panic!("{e}"));
    let stop = AtomicBool::new(false);
    let (summary, failure) = mpm_io::run_with(
        &mut built,
        HARDENING_SCENARIO,
        out,
        &mut |p| {
            if stop_at.is_some_and(|t| p.time >= t) {
                stop.store(true, Ordering::SeqCst);
            }
        },
        RunOptions {
            stop: Some(&stop),
            restart,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(failure.is_none(), "{failure:?}");
    summary
}

/// The snapshots (with every particle's stress), the series and the
/// collection file of a run folder, sorted.
fn compared_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".vtu") || n.ends_with(".csv") || n == "particles.pvd")
        .collect();
    names.sort();
    names
}

/// Particles yield before the stop (so they carry plastic strain into the
/// checkpoint) and after the restart (so their yield stresses, which a
/// lost plastic strain would put back to `σ_y0`, decide their stresses):
/// the restarted run ends with the same files, byte for byte.
#[test]
fn a_hardening_run_stopped_and_restarted_ends_bit_identical() {
    let whole = tempfile::tempdir().unwrap();
    let full = run(whole.path(), None, false);
    assert!(full.completed);
    let parts = tempfile::tempdir().unwrap();
    let first = run(parts.path(), Some(0.12), false);
    assert!(first.interrupted && first.t_end < full.t_end, "{first:?}");
    assert!(first.updates.plastic > 0, "{:?}", first.updates);
    let second = run(parts.path(), None, true);
    assert!(second.completed);
    let from = second.restarted_from.expect("restarted");
    assert!(from > 0.0 && from <= 0.12, "restarted from {from} s");
    assert!(
        second.updates.plastic > first.updates.plastic,
        "{:?} then {:?}",
        first.updates,
        second.updates
    );
    assert_eq!(second.steps, full.steps);
    assert_eq!(second.updates, full.updates);
    let names = compared_files(whole.path());
    assert_eq!(names, compared_files(parts.path()));
    assert!(
        names.iter().filter(|n| n.ends_with(".vtu")).count() >= 4,
        "{names:?}"
    );
    for n in &names {
        let a = std::fs::read(whole.path().join(n)).unwrap();
        let b = std::fs::read(parts.path().join(n)).unwrap();
        assert!(a == b, "{n} differs after the restart");
    }
    println!(
        "restarted from t = {from} s: {} steps, {:?}, checkpoint {} bytes",
        second.steps, second.updates, second.checkpoint_bytes
    );
}
