//! Nodal averaging of the volumetric strain increment (`smoothing.rs`):
//! what it must keep and what it must not touch.

use mpm_constitutive::Sym3;
use mpm_core::g2p::increments;
use mpm_core::smoothing::{density_relaxation, Smoother};
use mpm_core::{Axisymmetric, Kinematics, ParticleInit, Particles, PlaneStrain, Vec2};
use mpm_mesh::{rectangle, Diagonal, Mesh, ShapeStencil, TriMesh};
use proptest::prelude::*;

/// Particles at pseudo-random points of a 6×6 mesh on `[0.1, 1.1]²`, with
/// masses from `masses`, their strain increments from the nodal field
/// `nodal`; returns the particles and their stencils.
fn particles<K: Kinematics>(
    mesh: &TriMesh,
    points: &[(f64, f64, f64)],
    nodal: &[Vec2],
) -> (Particles, Vec<<TriMesh as Mesh>::Stencil>) {
    let mut p = Particles::default();
    let mut stencils = Vec::new();
    for (i, &(u, v, m)) in points.iter().enumerate() {
        let x = Vec2::new(0.1 + u, 0.1 + v);
        let cell = mesh.locate(x, None).unwrap();
        let init = ParticleInit {
            position: x,
            velocity: Vec2::zeros(),
            mass: m,
            volume: K::volume_of_area(1e-3, x),
            stress: Sym3::ZERO,
            layer: 0,
        };
        p.push(i as u32, &init, cell);
        let st = mesh.stencil(cell, x);
        p.strain_increment[i] = increments::<K, _>(&st, mesh.gradient_table(), nodal, x, 1e-3).0;
        stencils.push(st);
    }
    (p, stencils)
}

/// 150 points spread over the mesh (golden-ratio steps), masses 0–2.
fn spread_points() -> Vec<(f64, f64, f64)> {
    (0..150)
        .map(|k| {
            let t = k as f64;
            (
                (t * 0.618_034).fract(),
                (t * 0.414_214).fract(),
                1.0 + (t * 0.3).sin(),
            )
        })
        .collect()
}

fn mesh() -> TriMesh {
    rectangle(0.1, 0.1, 1.1, 1.1, 6, 6, Diagonal::Alternating).unwrap()
}

fn smooth<K: Kinematics>(
    mesh: &TriMesh,
    p: &mut Particles,
    stencils: Vec<<TriMesh as Mesh>::Stencil>,
    chunks: usize,
) {
    smooth_relaxing::<K>(mesh, p, stencils, chunks, 0.0);
}

/// [`smooth`] with the density relaxation's share `relax`.
fn smooth_relaxing<K: Kinematics>(
    mesh: &TriMesh,
    p: &mut Particles,
    stencils: Vec<<TriMesh as Mesh>::Stencil>,
    chunks: usize,
    relax: f64,
) {
    // The lumped nodal masses Σ m N, as the step's P2G leaves them.
    let mut mass = vec![0.0; mesh.nodes().len()];
    for (st, &m) in stencils.iter().zip(&p.mass) {
        for (&k, &n) in st.nodes().iter().zip(st.values()) {
            mass[k as usize] += m * n;
        }
    }
    let mut smoother = Smoother::default();
    smoother.apply::<K, _>(&mut [p], &[stencils], &mass, chunks, relax, None);
}

fn point() -> impl Strategy<Value = (f64, f64, f64)> {
    (0.0..1.0f64, 0.0..1.0f64, 0.1..2.0f64)
}

/// A velocity field with a uniform gradient (and, in axisymmetry, a uniform
/// hoop rate: `v_x ∝ x`) strains every particle alike, and the average
/// leaves it as it was (to 1e-15 of the increment).
#[test]
fn uniform_increments_are_left_alone() {
    let mesh = mesh();
    let pts = spread_points();
    fn check<K: Kinematics>(mesh: &TriMesh, pts: &[(f64, f64, f64)], nodal: &[Vec2]) {
        let (mut p, st) = particles::<K>(mesh, pts, nodal);
        let before = p.strain_increment.clone();
        smooth::<K>(mesh, &mut p, st, 3);
        for (a, b) in p.strain_increment.iter().zip(&before) {
            assert!(
                (*a - *b).norm() < 1e-15 * b.norm().max(1e-3),
                "{a:?} vs {b:?}"
            );
        }
    }
    let plane: Vec<Vec2> = mesh
        .nodes()
        .iter()
        .map(|x| Vec2::new(0.3 * x.x - 0.2 * x.y, 0.5 * x.x - 0.4 * x.y))
        .collect();
    check::<PlaneStrain>(&mesh, &pts, &plane);
    let axi: Vec<Vec2> = mesh
        .nodes()
        .iter()
        .map(|x| Vec2::new(0.3 * x.x, 0.5 * x.x - 0.4 * x.y))
        .collect();
    check::<Axisymmetric>(&mesh, &pts, &axi);
}

fn check_random<K: Kinematics>(pts: &[(f64, f64, f64)], vel: &[(f64, f64)], chunks: usize) {
    let mesh = mesh();
    let nodal: Vec<Vec2> = vel.iter().map(|&(a, b)| Vec2::new(a, b)).collect();
    let (mut p, st) = particles::<K>(&mesh, pts, &nodal);
    let before = p.strain_increment.clone();
    smooth::<K>(&mesh, &mut p, st, chunks);
    let (lo, hi) = before
        .iter()
        .map(|d| d.trace())
        .fold((f64::MAX, f64::MIN), |(l, h), t| (l.min(t), h.max(t)));
    let scale = before.iter().map(|d| d.norm()).fold(0.0, f64::max);
    let dims = K::VOLUMETRIC_DIMS as f64;
    let (mut m_before, mut m_after) = (0.0, 0.0);
    for ((&a, &b), &m) in p.strain_increment.iter().zip(&before).zip(&p.mass) {
        // Only the volumetric part moved, spread over the normal
        // components that carry volume.
        let d = (a.trace() - b.trace()) / dims;
        let zz = if K::VOLUMETRIC_DIMS == 3 { d } else { 0.0 };
        let moved = a - b - Sym3::new(d, d, zz, 0.0);
        assert!(
            moved.norm() < 1e-14 * scale,
            "deviatoric part changed: {moved:?}"
        );
        // The average lies within the particles' range.
        let t = a.trace();
        assert!(t >= lo - 1e-14 * scale && t <= hi + 1e-14 * scale);
        m_before += m * b.trace();
        m_after += m * t;
    }
    // Σ m Δθ is kept: Σ_P m_P Σ_I N_I Δθ_I = Σ_I Δθ_I m_I.
    assert!((m_after - m_before).abs() < 1e-12 * scale * p.mass.iter().sum::<f64>());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// For any nodal velocities: the deviatoric increments are untouched,
    /// the averaged volumetric increment stays within the range of the
    /// particles' own, and the mass-weighted total `Σ m Δθ` is kept.
    #[test]
    fn averaging_keeps_deviator_range_and_total(
        pts in prop::collection::vec(point(), 1..120),
        vel in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 49),
        chunks in 1usize..4,
    ) {
        check_random::<PlaneStrain>(&pts, &vel, chunks);
        check_random::<Axisymmetric>(&pts, &vel, chunks);
    }
}

/// The density relaxation on a body at rest (no strain increments) whose
/// particles hold densities `rho(i)`: returns each particle's `ln ρ`
/// before and after the step's volumetric increment, and the masses.
fn relaxed<K: Kinematics>(
    pts: &[(f64, f64, f64)],
    rho: impl Fn(usize) -> f64,
    relax: f64,
    chunks: usize,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mesh = mesh();
    let still = vec![Vec2::zeros(); mesh.nodes().len()];
    let (mut p, st) = particles::<K>(&mesh, pts, &still);
    for i in 0..p.len() {
        p.volume[i] = p.mass[i] / rho(i);
        p.initial_density[i] = RHO0;
    }
    let before: Vec<f64> = (0..p.len()).map(|i| rho(i).ln()).collect();
    smooth_relaxing::<K>(&mesh, &mut p, st, chunks, relax);
    // The volume grows by exp(Δθ), so ln ρ falls by Δθ.
    let after = before
        .iter()
        .zip(&p.strain_increment)
        .map(|(l, de)| l - de.trace())
        .collect();
    (before, after, p.mass.clone())
}

/// The initial density of the particles of [`relaxed`]: those below it
/// (dilated) take no part in the relaxation.
const RHO0: f64 = 1000.0;

/// Mass-weighted mean and variance of `v`.
fn mean_var(v: &[f64], m: &[f64]) -> (f64, f64) {
    let total: f64 = m.iter().sum();
    let mean = v.iter().zip(m).map(|(x, w)| x * w).sum::<f64>() / total;
    let var = v
        .iter()
        .zip(m)
        .map(|(x, w)| w * (x - mean).powi(2))
        .sum::<f64>()
        / total;
    (mean, var)
}

/// A uniform density is left alone: the relaxation adds nothing (to 1e-15
/// in ln ρ) at any share, in both kinematics.
#[test]
fn relaxation_leaves_a_uniform_density_alone() {
    let pts = spread_points();
    for relax in [0.1, 1.0] {
        let (b, a, _) = relaxed::<PlaneStrain>(&pts, |_| 1500.0, relax, 2);
        let (b2, a2, _) = relaxed::<Axisymmetric>(&pts, |_| 1500.0, relax, 2);
        for (x, y) in b.iter().zip(&a).chain(b2.iter().zip(&a2)) {
            assert!((x - y).abs() < 1e-15 * x.abs(), "{x} -> {y}");
        }
    }
}

/// A particle dilated below its initial density (grains apart at a free
/// surface) is left out: it gets no relaxation increment, and the others
/// relax as if it were not there.
#[test]
fn dilated_particles_take_no_part() {
    let pts = spread_points();
    let dense = |i: usize| 1000.0 + 500.0 * (i as f64 * 0.37).sin().abs();
    // Every seventh particle dilated to a quarter of its initial density.
    let with_loose = |i: usize| if i.is_multiple_of(7) { 250.0 } else { dense(i) };
    let (b, a, _) = relaxed::<PlaneStrain>(&pts, with_loose, 0.5, 2);
    let mut moved = 0;
    for (i, (x, y)) in b.iter().zip(&a).enumerate() {
        if i % 7 == 0 {
            assert_eq!(x, y, "particle {i} is dilated, yet relaxed");
        } else if (x - y).abs() > 1e-6 {
            moved += 1;
        }
    }
    assert!(moved > 100, "only {moved} particles relaxed");
    // The dense ones relax among themselves: the loose ones are absent
    // from the averages, so whatever their density the others' increments
    // are the same.
    let (_, a2, _) =
        relaxed::<PlaneStrain>(&pts, |i| if i % 7 == 0 { 500.0 } else { dense(i) }, 0.5, 2);
    for (i, (x, y)) in a.iter().zip(&a2).enumerate() {
        if i % 7 != 0 {
            assert_eq!(x, y, "particle {i} felt the dilated particles' density");
        }
    }
}

#[test]
fn the_share_is_dt_over_the_time_at_most_one_and_zero_when_off() {
    assert_eq!(density_relaxation(1e-4, 0.05), 1e-4 / 0.05);
    assert_eq!(density_relaxation(0.1, 0.05), 1.0);
    assert_eq!(density_relaxation(1e-4, 0.0), 0.0);
    assert_eq!(density_relaxation(0.0, 0.05), 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Densities scattered over a body at rest: one relaxed step keeps
    /// the mass-weighted mean of ln ρ (Σ_P m_P Σ_I N_I ⟨ln ρ⟩_I =
    /// Σ_I M_I ⟨ln ρ⟩_I = Σ_P m_P ln ρ_P; to 1e-12) and shrinks its
    /// variance, more for the larger share; without a share nothing moves.
    /// Why it must: the smoothed value is `A x` with `A_PQ = Σ_I N_I(P)
    /// m_Q N_I(Q) / M_I`, row-stochastic and self-adjoint and positive
    /// semi-definite in the mass-weighted inner product (`m_P A_PQ` is
    /// symmetric), so its eigenvalues lie in [0, 1] and those of the step
    /// `(1 − r) I + r A` in [1 − r, 1], falling with `r`.
    #[test]
    fn relaxation_keeps_the_mean_log_density_and_narrows_its_spread(
        pts in prop::collection::vec(point(), 2..120),
        seed in 0.0..1.0f64,
        chunks in 1usize..4,
    ) {
        let rho = |i: usize| 1000.0 + 600.0 * ((i as f64 * 0.7548 + seed) * 12.9898).sin().abs();
        let (b, a0, m) = relaxed::<PlaneStrain>(&pts, rho, 0.0, chunks);
        prop_assert_eq!(&a0, &b);
        let (mean0, var0) = mean_var(&b, &m);
        let mut last = var0;
        for relax in [0.2, 0.6] {
            for axisymmetric in [false, true] {
                let (_, a, m) = if axisymmetric {
                    relaxed::<Axisymmetric>(&pts, rho, relax, chunks)
                } else {
                    relaxed::<PlaneStrain>(&pts, rho, relax, chunks)
                };
                let (mean, var) = mean_var(&a, &m);
                prop_assert!((mean - mean0).abs() < 1e-12 * mean0.abs(), "mean {} -> {}", mean0, mean);
                prop_assert!(var <= var0 * (1.0 + 1e-12), "variance {} -> {}", var0, var);
                if !axisymmetric {
                    prop_assert!(var <= last * (1.0 + 1e-12), "share {}: {} after {}", relax, var, last);
                    last = var;
                }
            }
        }
    }
}
