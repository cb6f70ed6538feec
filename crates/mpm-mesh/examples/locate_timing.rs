//! Rough timing of point location (a measurement, not a test):
//! `cargo run -p mpm-mesh --release --example locate_timing`.
//!
//! Particles on the silo mesh move by a small random step; each is located
//! from its previous cell (the MPM use), then from no hint (bucket grid
//! only), then from a random far hint.

use std::time::Instant;

use mpm_mesh::{mesh_polygon, Mesh, MeshOptions, PolygonDomain, Vec2};

fn main() {
    let p = |v: &[(f64, f64)]| v.iter().map(|&(x, y)| Vec2::new(x, y)).collect::<Vec<_>>();
    let domain = PolygonDomain {
        outline: p(&[
            (-0.8, 0.0),
            (-0.05, 0.0),
            (-0.05, -0.3),
            (0.05, -0.3),
            (0.05, 0.0),
            (0.8, 0.0),
            (0.8, 3.0),
            (-0.8, 3.0),
        ]),
        holes: vec![],
        constraints: vec![p(&[(-0.05, 0.0), (0.05, 0.0)])],
    };
    for h in [0.05, 0.02] {
        let t = Instant::now();
        let mesh = mesh_polygon(&domain, &MeshOptions::new(h)).expect("silo meshes");
        println!(
            "h = {h}: {} (meshed in {:.1} ms)",
            mesh.stats(),
            t.elapsed().as_secs_f64() * 1e3
        );
        let mut seed = 1u64;
        let mut unit = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 200_000;
        let pts: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(-0.75 + 1.5 * unit(), 0.05 + 2.9 * unit()))
            .collect();
        let cells: Vec<u32> = pts.iter().map(|&x| mesh.locate(x, None).unwrap()).collect();
        let moved: Vec<Vec2> = pts
            .iter()
            .map(|&x| x + Vec2::new(unit() - 0.5, unit() - 0.5) * (0.5 * h))
            .collect();
        let far: Vec<u32> = (0..n)
            .map(|_| (unit() * mesh.cell_count() as f64) as u32)
            .collect();
        let mut found = 0usize;
        let t = Instant::now();
        for (x, &c) in moved.iter().zip(&cells) {
            found += mesh.locate(*x, Some(c)).is_some() as usize;
        }
        let near = t.elapsed().as_secs_f64() * 1e9 / n as f64;
        let t = Instant::now();
        for x in &moved {
            found += mesh.locate(*x, None).is_some() as usize;
        }
        let none = t.elapsed().as_secs_f64() * 1e9 / n as f64;
        let t = Instant::now();
        for (x, &c) in moved.iter().zip(&far) {
            found += mesh.locate(*x, Some(c)).is_some() as usize;
        }
        let far_t = t.elapsed().as_secs_f64() * 1e9 / n as f64;
        println!(
            "  locate per point: previous-cell hint {near:.0} ns, no hint {none:.0} ns, far hint {far_t:.0} ns ({found} found)"
        );
    }
}
