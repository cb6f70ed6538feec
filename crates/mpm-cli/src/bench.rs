//! `mpm bench`: particle-steps per second of a ~20 000-particle elastic
//! column on triangles, at 1 and 2 threads and with the options that trade
//! speed for accuracy, all in the same process and as ratios to the first
//! row, so that they are meaningful on a shared, noisy machine.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use mpm_io::MaterialRegistry;

/// 36 × 70 quads → 5 040 triangles × 4 particles = 20 160 particles.
pub const BENCH_SCENARIO: &str = r#"
Scenario(
    name: "bench: elastic column",
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (0.0, 2.2), cells: (36, 77), diagonal: Alternating),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 2.0)), fill: PerElement(2))],
    boundaries: [(at: X(0.0), condition: FixX), (at: X(1.0), condition: FixX), (at: Y(0.0), condition: FixY)],
    solver: (SOLVER, density_floor: 0.0),
    time: (t_end: 1.0, dt: Courant(0.5)),
)
"#;

/// `(label, threads, solver options)` of each row; the first is the
/// baseline.
const ROWS: &[(&str, usize, &str)] = &[
    ("USL", 1, "scheme: Usl, volumetric: Element"),
    ("USL", 2, "scheme: Usl, volumetric: Element"),
    ("MUSL", 1, "scheme: Musl, volumetric: Element"),
    (
        "USL, nodal-average volumetric strain",
        1,
        "scheme: Usl, volumetric: NodalAverage",
    ),
    (
        "USL, nodal-average volumetric strain",
        2,
        "scheme: Usl, volumetric: NodalAverage",
    ),
    (
        "MUSL, APIC",
        1,
        "scheme: Musl, transfer: Apic, volumetric: Element",
    ),
];

/// Rounds over all rows; each row's figure is its median over the rounds,
/// so that a burst of load on the shared machine does not skew one row.
const ROUNDS: usize = 3;

pub fn run(steps: u64) -> Result<()> {
    let registry = MaterialRegistry::with_builtin();
    let mut rates = vec![Vec::with_capacity(ROUNDS); ROWS.len()];
    for _ in 0..ROUNDS {
        for (k, &(_, threads, options)) in ROWS.iter().enumerate() {
            rates[k].push(measure(&registry, threads, options, steps)?);
        }
    }
    let medians: Vec<f64> = rates
        .iter_mut()
        .map(|r| {
            r.sort_by(f64::total_cmp);
            r[r.len() / 2]
        })
        .collect();
    for (&(label, threads, _), &rate) in ROWS.iter().zip(&medians) {
        println!(
            "{label}, {threads} thread(s): {rate:.4e} particle-steps/s  ({:.2}× the first row; median of {ROUNDS})",
            rate / medians[0]
        );
    }
    Ok(())
}

/// Particle-steps per second of `steps` steps of the column with the solver
/// `options`, on `threads` threads.
fn measure(registry: &MaterialRegistry, threads: usize, options: &str, steps: u64) -> Result<f64> {
    let text = BENCH_SCENARIO.replace("SOLVER", options);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot build a thread pool")?;
    pool.install(|| -> Result<f64> {
        let mut built = mpm_io::load_str(&text, Path::new("bench"), registry)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let solver = built.solver.as_mut();
        let n = solver.particle_count() as f64;
        for _ in 0..10 {
            solver.step()?; // warm-up
        }
        let t0 = Instant::now();
        for _ in 0..steps {
            solver.step()?;
        }
        Ok(n * steps as f64 / t0.elapsed().as_secs_f64())
    })
}
