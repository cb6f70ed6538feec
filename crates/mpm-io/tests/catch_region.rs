//! Discharge through a silo's catch region (docs/equations.md §Sources
//! and sinks): particles that fall out of the mesh below the outlet, out
//! of the catch region's sides or bottom before they reach the outlet box,
//! are discharge, not removed mass; the count balance stays exact at every
//! step. Mass that leaves the mesh elsewhere is removed, and a run warns
//! (in `summary.json`) when that is more than 0.1 % of the mass.

use std::path::{Path, PathBuf};

use mpm_io::{Built, MaterialRegistry};

fn load(text: &str, file: &Path) -> Built {
    mpm_io::load_str(text, file, &MaterialRegistry::with_builtin())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Counts balance exactly: supplied = in the domain + discharged + removed.
fn check_counts(b: &Built) {
    let m = b.solver.mass_balance();
    assert_eq!(
        m.supplied_count,
        b.solver.particle_count() as u64 + m.discharged_count + m.removed_count,
        "{m:?}"
    );
}

/// The paper's plane Drucker–Prager silo for its first second, which
/// discharges from about 0.3 s on: the jet below the slot spreads, and
/// some of it leaves the catch region through its sides.
#[test]
fn what_falls_out_of_the_catch_region_is_discharge_and_nothing_is_removed() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/plane-discharge-dp.ron");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("t_end: 2.5,", "t_end: 1.0,")
        .replace("mean_over: (0.5, 2.5),", "mean_over: (0.5, 1.0),");
    let mut b = load(&text, &path);
    let t_end = b.t_end;
    while b.solver.time() < t_end - 1e-9 {
        b.solver.step().unwrap();
        check_counts(&b);
    }
    let m = b.solver.mass_balance();
    println!(
        "plane DP silo to 1 s: discharged {:.3} kg/m ({} particles), removed {:.3} kg/m ({} particles)",
        m.discharged, m.discharged_count, m.removed, m.removed_count
    );
    assert!(m.discharged > 100.0, "{m:?}");
    assert_eq!((m.removed_count, m.removed), (0, 0.0), "{m:?}");
}

/// A block thrown up out of an open column leaves the mesh away from any
/// outlet: removed, and the summary warns.
#[test]
fn mass_that_leaves_elsewhere_is_removed_and_warned_about() {
    let text = r#"Scenario(
    name: "thrown out",
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 0.4), y: (-0.2, 0.4), cells: (8, 12)),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.1, 0.3), y: (0.3, 0.38)), fill: PerElement(2),
              velocity: Rigid(translation: (0.0, 3.0)))],
    outlet: (min: (0.0, -0.2), max: (0.4, -0.1)),
    solver: (scheme: Musl, lost_particles: Remove),
    time: (t_end: 0.05, dt: Fixed(2.0e-4)),
    output: (every: 0.05),
)"#;
    let mut b = load(text, Path::new("thrown.ron"));
    let out = tempfile::tempdir().unwrap();
    let (s, failure) = mpm_io::run(&mut b, text, out.path(), &mut |_| {}).unwrap();
    assert!(failure.is_none(), "{failure:?}");
    check_counts(&b);
    assert!(s.mass_balance.removed_count > 0 && s.mass_discharged == 0.0);
    // The build's warning first: the block, 0.08 m high on cells of 0.05
    // m, is filled with 22.5 kg/m of its 24 (issue 34 item 9); then the
    // run's.
    assert_eq!(s.warnings.len(), 2, "{:?}", s.warnings);
    assert!(s.warnings[0].contains("-6.2 % off its shape's ρ V = 2.4000e1 kg"));
    assert!(s.warnings[1].contains("left the mesh elsewhere than through the outlet"));
    let file =
        mpm_io::output::read_summary(&mpm_io::output::RunLayout::new(out.path()).summary_json())
            .unwrap();
    assert_eq!(file.warnings, s.warnings);
}
