//! The silo built in Rust and the same silo written in RON
//! (`plane-silo.ron`) build the same scene and run bit for bit alike:
//! the same particles, the same discharge step by step, the same files.

use std::ops::ControlFlow;
use std::path::Path;

use mpm_io::prelude::*;
use mpm_io::MaterialRegistry;

const RON: &str = include_str!("../plane-silo.ron");

fn from_ron() -> Built {
    mpm_io::load_str(
        RON,
        Path::new("plane-silo.ron"),
        &MaterialRegistry::with_builtin(),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn from_rust() -> Built {
    rust_only::plane_silo(0.1, 0.3)
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The discharged mass after every step, the steps that are outputs,
/// and the particles' positions at the end, as bits.
fn trace(built: &mut Built) -> (Vec<u64>, Vec<u64>, Vec<[u64; 2]>) {
    let (mut discharged, mut outputs) = (Vec::new(), Vec::new());
    mpm_io::run_in_memory(built, &mut |p, solver| {
        discharged.push(solver.mass_discharged().to_bits());
        if p.output {
            outputs.push(p.step);
        }
        ControlFlow::Continue(())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let positions = mpm_io::run::gather(&*built.solver)
        .positions
        .iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits()])
        .collect();
    (discharged, outputs, positions)
}

#[test]
fn the_rust_silo_runs_as_its_ron_file_bit_for_bit() {
    let (mut a, mut b) = (from_rust(), from_ron());
    assert_eq!(a.info.particles, b.info.particles);
    assert_eq!(a.info.nodes, b.info.nodes);
    assert_eq!(a.info.dt.to_bits(), b.info.dt.to_bits());
    assert_eq!(a.beverloo.map(f64::to_bits), b.beverloo.map(f64::to_bits));
    let (ta, tb) = (trace(&mut a), trace(&mut b));
    assert_eq!(ta.0.len(), 2400, "0.3 s in steps of 1.25e-4 s");
    // Outputs every 0.25 s, and the last step.
    assert_eq!(ta.1, [2000, 2400]);
    let gone = f64::from_bits(*ta.0.last().unwrap());
    println!(
        "{} particles, {gone:.3} kg/m discharged in 0.3 s",
        a.info.particles
    );
    assert!(gone > 10.0, "the silo discharges: {gone} kg/m");
    assert!(ta == tb, "the two runs differ");
}

#[test]
fn the_rust_silo_writes_the_files_and_flow_rate_of_its_ron_file() {
    let dir = tempfile::tempdir().unwrap();
    let (rust, ron) = (dir.path().join("rust"), dir.path().join("ron"));
    let (summary_rust, failed) = mpm_io::run(&mut from_rust(), "", &rust, &mut |_| {}).unwrap();
    assert!(failed.is_none());
    let (summary_ron, failed) = mpm_io::run(&mut from_ron(), RON, &ron, &mut |_| {}).unwrap();
    assert!(failed.is_none());
    let rate = summary_rust.flow_rate_mean.expect("a flow rate");
    println!("mean flow rate over 0.15–0.3 s: {rate:.2} kg/(m s)");
    assert!(rate > 0.0);
    assert_eq!(
        rate.to_bits(),
        summary_ron.flow_rate_mean.unwrap().to_bits()
    );
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    for f in ["series.csv", "wall_tractions.csv", "particles_0001.vtu"] {
        assert!(read(&rust, f) == read(&ron, f), "{f} differs");
    }
    // A scene built in Rust has no scenario text to copy.
    assert!(!rust.join("scenario.ron").exists());
    assert!(ron.join("scenario.ron").exists());
}
