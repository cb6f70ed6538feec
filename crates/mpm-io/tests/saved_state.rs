//! A saved state settled by the quasi-static solve (`mpm init --from`,
//! `mpm_io::build_from`, docs/initial-state.md): a run's particle snapshot
//! carries what the solve needs (positions, masses, volumes, materials),
//! and solving it gives what solving the fill it holds gives.

use std::path::{Path, PathBuf};

use mpm_io::output::{read_particles_vtu, write_particles_vtu, OwnedParticleFrame};
use mpm_io::{Built, MaterialRegistry, SavedState, ScenarioError};

fn silo_text() -> String {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/plane-discharge-dp.ron");
    std::fs::read_to_string(path).unwrap()
}

const FILE: &str = "plane-discharge-dp.ron";

fn build(text: &str) -> Built {
    let file = PathBuf::from(FILE);
    let sc = mpm_io::parse(text, &file).unwrap_or_else(|e| panic!("{e}"));
    mpm_io::build(&sc, text, &file, &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"))
}

fn build_from(text: &str, saved: SavedState) -> Result<Built, ScenarioError> {
    let file = PathBuf::from(FILE);
    let sc = mpm_io::parse(text, &file).unwrap_or_else(|e| panic!("{e}"));
    mpm_io::build_from(&sc, text, &file, &MaterialRegistry::with_builtin(), saved)
}

fn saved<'a>(frame: &'a OwnedParticleFrame, file: &'a Path) -> SavedState<'a> {
    SavedState {
        frame,
        file,
        increments: None,
        tolerance: None,
    }
}

/// The shipped silo as built (Janssen's state), through a snapshot file
/// and back.
fn snapshot(dir: &Path) -> (PathBuf, OwnedParticleFrame) {
    let b = build(&silo_text());
    let path = dir.join("particles_0000.vtu");
    write_particles_vtu(&path, &mpm_io::run::gather(b.solver.as_ref()).frame()).unwrap();
    let frame = read_particles_vtu(&path).unwrap();
    (path, frame)
}

/// Janssen's silo saved at t = 0 and settled (its stresses dropped, the
/// default 5 increments to 1e-8) gives the quasi-static fill of the same
/// silo, particle for particle: the same points, masses and volumes in the
/// same order make the same equations. Measured: bit-identical; the
/// tolerance, 1e-9 of the largest stress, only allows for a change of
/// summation order.
#[test]
fn a_saved_fill_settles_as_the_fill_itself() {
    let dir = tempfile::tempdir().unwrap();
    let (path, frame) = snapshot(dir.path());
    let text = silo_text();
    let from = build_from(&text, saved(&frame, &path)).unwrap_or_else(|e| panic!("{e}"));
    let direct = build(&text.replace(
        "stress: Janssen(friction_angle: 29.38)",
        "stress: QuasiStaticFem(increments: 5, tolerance: 1e-8)",
    ));
    let solve = from
        .info
        .initial_state
        .as_ref()
        .expect("a saved state is settled");
    let used = solve.from.as_ref().expect("names the saved state");
    assert_eq!((used.particles, used.below_mouth), (frame.len(), 0));
    assert_eq!(used.file, path.display().to_string());
    assert_eq!(solve.increments.len(), 5);
    let stresses = |b: &Built| mpm_io::run::gather(b.solver.as_ref()).stress;
    let (a, b) = (stresses(&from), stresses(&direct));
    assert_eq!(a.len(), b.len());
    let scale = b.iter().map(|s| s.yy.abs()).fold(0.0, f64::max);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| {
            [x.xx - y.xx, x.yy - y.yy, x.zz - y.zz, x.xy - y.xy]
                .iter()
                .fold(0.0f64, |m, d| m.max(d.abs()))
        })
        .fold(0.0, f64::max);
    println!("largest stress difference {worst:e} Pa of {scale:e} Pa");
    assert!(worst <= 1e-9 * scale, "{worst:e} Pa");
    // Janssen's stresses were dropped: the solve started from zero.
    assert_ne!(a, frame.stress);
}

/// Particles below the silo's mouth (in the outlet under it, as a saved
/// discharge holds them) are left out, since the solve closes the mouth;
/// the rest settles.
#[test]
fn particles_below_the_mouth_are_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let (path, mut frame) = snapshot(dir.path());
    for i in 0..3 {
        frame.positions[i] = mpm_mesh::Vec2::new(-0.05 + 0.05 * i as f64, -0.05);
    }
    let b = build_from(&silo_text(), saved(&frame, &path)).unwrap_or_else(|e| panic!("{e}"));
    let used = b.info.initial_state.unwrap().from.unwrap();
    assert_eq!((used.particles, used.below_mouth), (frame.len() - 3, 3));
    assert_eq!(b.solver.particle_count(), frame.len() - 3);
}

/// A state the scenario cannot take is refused before any solve, naming
/// the saved file and what is wrong with it.
#[test]
fn saved_states_the_scenario_cannot_take_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let (path, frame) = snapshot(dir.path());
    let text = silo_text();
    let refused = |f: &OwnedParticleFrame, s: SavedState, words: &[&str]| {
        let e = build_from(&text, SavedState { frame: f, ..s })
            .err()
            .expect("refused")
            .to_string();
        println!("{e}");
        assert!(
            e.contains(&path.display().to_string()),
            "names the file: {e}"
        );
        for w in words {
            assert!(e.contains(w), "says {w:?}: {e}");
        }
    };
    let old = OwnedParticleFrame {
        mass: Vec::new(),
        volume: Vec::new(),
        ..frame.clone()
    };
    refused(&old, saved(&frame, &path), &["`mass` and `volume`"]);
    let mut foreign = frame.clone();
    foreign.material_id[7] = 3;
    refused(
        &foreign,
        saved(&frame, &path),
        &["material_id 3", "1 material"],
    );
    refused(
        &frame,
        SavedState {
            tolerance: Some(0.0),
            ..saved(&frame, &path)
        },
        &["tolerance is a relative residual"],
    );
    refused(
        &frame,
        SavedState {
            increments: Some(0),
            ..saved(&frame, &path)
        },
        &["increments must lie in 1 to 1000"],
    );
    refused(
        &OwnedParticleFrame::default(),
        saved(&frame, &path),
        &["no particle"],
    );
    // Issue 34 item 15: a NaN coordinate read as "lies outside the mesh".
    let mut nan = frame.clone();
    nan.positions[5].y = f64::NAN;
    refused(
        &nan,
        saved(&frame, &path),
        &[&format!(
            "the saved state holds a value that is not finite: the y of point 5 (id {}) is NaN",
            frame.id[5]
        )],
    );
}
