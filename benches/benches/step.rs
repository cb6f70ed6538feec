//! Throughput of the whole explicit step, in particle-steps per second
//! (criterion's "elements"), for the 20 160-particle elastic column of
//! `mpm bench`, at 1 and 2 threads, USL and MUSL, with each element's own
//! volumetric strain (the seed's) and with its nodal average.

use std::path::Path;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};

const STEPS: u64 = 50;
use mpm_io::MaterialRegistry;

const COLUMN: &str = r#"
Scenario(
    kinematics: PlaneStrain,
    mesh: Structured(x: (0.0, 1.0), y: (0.0, 2.2), cells: (36, 77), diagonal: Alternating),
    materials: [(name: "sand", density: 1500.0, law: LinearElastic(young: 1.0e6, poisson: 0.3))],
    bodies: [(material: "sand", shape: Rectangle(x: (0.0, 1.0), y: (0.0, 2.0)), fill: PerElement(2))],
    boundaries: [(at: X(0.0), condition: FixX), (at: X(1.0), condition: FixX), (at: Y(0.0), condition: FixY)],
    solver: (scheme: SCHEME, density_floor: 0.0),
    time: (t_end: 1.0, dt: Courant(0.5)),
)
"#;

fn step(c: &mut Criterion) {
    let registry = MaterialRegistry::with_builtin();
    let mut group = c.benchmark_group("step");
    group.sample_size(20);
    for (name, scheme) in [
        ("Usl", "Usl, volumetric: Element"),
        ("Musl", "Musl, volumetric: Element"),
        ("Usl+nodal", "Usl, volumetric: NodalAverage"),
        ("Musl+nodal", "Musl, volumetric: NodalAverage"),
        ("Musl+apic", "Musl, transfer: Apic, volumetric: Element"),
    ] {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let text = COLUMN.replace("SCHEME", scheme);
            let load =
                || pool.install(|| mpm_io::load_str(&text, Path::new("bench"), &registry).unwrap());
            let particles = load().solver.particle_count() as u64;
            // Each sample steps a fresh column STEPS times (USL with FLIP goes
            // unstable at the free top after a few hundred steps).
            group.throughput(Throughput::Elements(particles * STEPS));
            group.bench_function(format!("column_20k/{name}/{threads}t"), |b| {
                b.iter_batched(
                    load,
                    |mut built| {
                        pool.install(|| {
                            for _ in 0..STEPS {
                                built.solver.step().unwrap();
                            }
                        })
                    },
                    BatchSize::LargeInput,
                )
            });
        }
    }
    group.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
