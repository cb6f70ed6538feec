//! Invariants of the step: objectivity under rigid rotation (Jaumann), and
//! conservation of mass and momentum by the particle-to-grid mapping.

use mpm_constitutive::{jaumann_rotate, LinearElastic, Material, Sym3};
use mpm_core::g2p::increments;
use mpm_core::{
    Axisymmetric, Group, Kinematics, NodeConstraints, ParticleInit, PlaneStrain, Simulation,
    SolverParams, Vec2,
};
use mpm_mesh::{rectangle, Diagonal, Mesh};
use proptest::prelude::*;

/// Particles of a pre-stressed elastic disc driven by a rigidly rotating
/// nodal velocity field for a quarter turn: the strain increments vanish to
/// round-off, so the stress only rotates. p, q and the principal values
/// stay as they were (to 1e-9 relative), the principal direction turns with
/// the body, and an unstressed disc stays unstressed (< 1e-9 Pa at E = 1e6).
#[test]
fn rigid_rotation_rotates_stress_and_creates_none() {
    let mesh = rectangle(-1.0, -1.0, 1.0, 1.0, 20, 20, Diagonal::Alternating).unwrap();
    let law = LinearElastic::new(1e6, 0.3).unwrap();
    let omega = 2.0; // rad/s
    let nodal: Vec<Vec2> = mesh
        .nodes()
        .iter()
        .map(|x| Vec2::new(-omega * x.y, omega * x.x))
        .collect();
    let s0 = Sym3::new(-3e4, -1e4, -2e4, 5e3);
    let dt = 1e-3;
    let steps = (std::f64::consts::FRAC_PI_2 / omega / dt).round() as usize;
    let mut particles: Vec<(Vec2, Sym3, Sym3)> = Vec::new();
    for i in 0..12 {
        let a = i as f64 * 0.5;
        let r = 0.2 + 0.05 * i as f64;
        particles.push((Vec2::new(r * a.cos(), r * a.sin()), s0, Sym3::ZERO));
    }
    let mut angle = 0.0;
    let mut cell = None;
    for _ in 0..steps {
        let mut dw_step = 0.0;
        for (x, s, z) in particles.iter_mut() {
            let c = mesh.locate(*x, cell).unwrap();
            cell = Some(c);
            let st = mesh.stencil(c, *x);
            let (de, dw) = increments::<PlaneStrain, _>(&st, mesh.gradient_table(), &nodal, *x, dt);
            assert!(de.norm() < 1e-14, "rigid motion strains: {de:?}");
            for stress in [&mut *s, &mut *z] {
                *stress = jaumann_rotate(stress, dw);
                law.update(&mut (), stress, &de, dt);
            }
            let v = st
                .nodes
                .iter()
                .zip(st.values)
                .fold(Vec2::zeros(), |acc, (&k, n)| acc + nodal[k as usize] * n);
            // Move along the exact circle so the particle stays in the disc.
            let r = x.norm();
            *x += v * dt;
            *x *= r / x.norm();
            dw_step = dw;
        }
        // Hughes–Winget turns by 2 atan(Δω/2) per step (Δω = −ω Δt here,
        // the spin w_xy of a counter-clockwise rotation being −ω).
        angle += 2.0 * (-dw_step / 2.0).atan();
    }
    let (c, s) = (angle.cos(), angle.sin());
    // The body turned counter-clockwise by `angle`: σ = R σ0 Rᵀ.
    let expect = Sym3::new(
        c * c * s0.xx - 2.0 * c * s * s0.xy + s * s * s0.yy,
        s * s * s0.xx + 2.0 * c * s * s0.xy + c * c * s0.yy,
        s0.zz,
        c * s * (s0.xx - s0.yy) + (c * c - s * s) * s0.xy,
    );
    for (_, s, z) in &particles {
        assert!((s.pressure() - s0.pressure()).abs() < 1e-9 * s0.norm());
        assert!((s.q() - s0.q()).abs() < 1e-9 * s0.norm());
        for (a, b) in s.eigenvalues().iter().zip(s0.eigenvalues()) {
            assert!((a - b).abs() < 1e-9 * s0.norm());
        }
        assert!(
            (*s - expect).norm() < 1e-9 * s0.norm(),
            "{s:?} vs {expect:?}"
        );
        assert!(z.norm() < 1e-9, "stress from nothing: {z:?}");
    }
    assert!(
        (angle - std::f64::consts::FRAC_PI_2).abs() < 1e-3,
        "turned {angle}"
    );
}

fn scatter_conserves<K: Kinematics>(points: &[(f64, f64, f64, f64)]) {
    let mesh = rectangle(0.1, 0.0, 1.1, 1.0, 7, 5, Diagonal::Alternating).unwrap();
    let n = mesh.node_count();
    let mut sim = Simulation::<K, _>::new(
        mesh,
        SolverParams {
            dt: 1e-6,
            gravity: Vec2::zeros(),
            ..Default::default()
        },
        NodeConstraints::new(n),
    )
    .unwrap();
    let g = sim.add_group(Box::new(Group::new(
        LinearElastic::new(1e6, 0.3).unwrap(),
        0,
    )));
    let inits: Vec<ParticleInit> = points
        .iter()
        .map(|&(x, y, vx, vy)| ParticleInit {
            position: Vec2::new(x, y),
            velocity: Vec2::new(vx, vy),
            mass: 0.5 + x,
            volume: 1e-3,
            stress: Sym3::ZERO,
            layer: 0,
        })
        .collect();
    sim.add_particles(g, &inits).unwrap();
    let before = sim.observe();
    sim.step().unwrap();
    let grid_mass: f64 = sim.grid().sums.mass.iter().sum();
    let grid_momentum = sim
        .grid()
        .sums
        .momentum
        .iter()
        .fold(Vec2::zeros(), |a, b| a + b);
    assert!((grid_mass - before.mass).abs() < 1e-12 * before.mass);
    assert!(
        (grid_momentum - before.momentum).norm()
            < 1e-12 * (1.0 + before.momentum.norm()) * before.mass
    );
    assert_eq!(
        sim.observe().mass,
        before.mass,
        "particle masses never change"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Σ_I m_I = Σ_P M_P and Σ_I (mv)_I = Σ_P M_P V_P (partition of unity),
    /// in plane strain and axisymmetry.
    #[test]
    fn p2g_conserves_mass_and_momentum(
        points in prop::collection::vec((0.15..1.05f64, 0.05..0.95f64, -1.0..1.0f64, -1.0..1.0f64), 1..40)
    ) {
        scatter_conserves::<PlaneStrain>(&points);
        scatter_conserves::<Axisymmetric>(&points);
    }
}
