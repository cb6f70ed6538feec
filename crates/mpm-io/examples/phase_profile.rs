//! Wall time per phase of a scenario's steps: `cargo run --release
//! --example phase_profile -- SCENARIO [WARMUP_STEPS] [STEPS] [THREADS]`.

use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = PathBuf::from(&args[1]);
    let warm: u64 = args.get(2).map_or(4000, |s| s.parse().unwrap());
    let steps: u64 = args.get(3).map_or(2000, |s| s.parse().unwrap());
    let threads: usize = args.get(4).map_or(1, |s| s.parse().unwrap());
    let text = std::fs::read_to_string(&file).unwrap();
    let registry = mpm_io::MaterialRegistry::with_builtin();
    let mut built = mpm_io::load_str(&text, &file, &registry).unwrap_or_else(|e| panic!("{e}"));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let s = built.solver.as_mut();
        for _ in 0..warm {
            s.step().unwrap();
        }
        s.profile_phases(true);
        let t0 = Instant::now();
        let mut ps = 0u64;
        for _ in 0..steps {
            ps += s.particle_count() as u64;
            s.step().unwrap();
        }
        let wall = t0.elapsed().as_secs_f64();
        let times = s.phase_times().unwrap();
        println!(
            "{threads} thread(s): {:.3e} particle-steps/s, {} particles at the end, {:.1} µs/step",
            ps as f64 / wall,
            s.particle_count(),
            wall / steps as f64 * 1e6
        );
        for (p, share) in times.shares() {
            println!(
                "  {:20} {:5.1} %  {:7.1} µs/step",
                p.name(),
                share * 100.0,
                times.of(p).as_secs_f64() / steps as f64 * 1e6
            );
        }
    });
}
