//! The nearly consistent mass `M_α = α M + (1 − α) M_l`
//! (`mpm_core::consistent_mass`, docs/equations.md §Nearly consistent
//! mass): the assembled matrix against its definition, a uniform field
//! reproduced exactly, and the Jacobi sweeps converging to the solution of
//! `M_α x = b` at the rate the module states.

use mpm_constitutive::Sym3;
use mpm_core::consistent_mass::ConsistentMass;
use mpm_core::{NodeConstraints, ParticleInit, Particles, Vec2};
use mpm_mesh::{rectangle, Diagonal, Mesh, ShapeStencil, TriMesh};

/// A pseudo-random number in `[0, 1)`.
fn rng(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// A 4 × 3 mesh with `per_cell` particles of random masses at random
/// places in every cell but the last (whose nodes that no other cell
/// shares stay without mass), and their stencils.
fn layout(per_cell: usize) -> (TriMesh, Particles, Vec<<TriMesh as Mesh>::Stencil>) {
    let mesh = rectangle(0.0, 0.0, 4.0, 3.0, 4, 3, Diagonal::Alternating).unwrap();
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut p = Particles::default();
    let mut stencils = Vec::new();
    for c in 0..mesh.cell_count() as u32 - 1 {
        let [a, b, d] = mesh.cell_nodes(c);
        for _ in 0..per_cell {
            let (mut s, mut t) = (rng(&mut seed), rng(&mut seed));
            if s + t > 1.0 {
                (s, t) = (1.0 - s, 1.0 - t);
            }
            let x = a + (b - a) * s + (d - a) * t;
            let init = ParticleInit {
                position: x,
                velocity: Vec2::zeros(),
                mass: 0.5 + rng(&mut seed),
                volume: 1.0,
                stress: Sym3::ZERO,
                layer: 0,
            };
            p.push(p.len() as u32, &init, c);
            stencils.push(mesh.stencil(c, x));
        }
    }
    (mesh, p, stencils)
}

/// The lumped mass `m_I = Σ_P m_P N_I` and the consistent diagonal
/// `Σ_P m_P N_I²`, from the particles directly.
fn lumped_and_diagonal<S: ShapeStencil>(n: usize, p: &Particles, st: &[S]) -> (Vec<f64>, Vec<f64>) {
    let (mut m, mut d) = (vec![0.0; n], vec![0.0; n]);
    for (i, s) in st.iter().enumerate() {
        for (&k, &v) in s.nodes().iter().zip(s.values()) {
            m[k as usize] += p.mass[i] * v;
            d[k as usize] += p.mass[i] * v * v;
        }
    }
    (m, d)
}

/// `M_α x` from its definition, `(1 − α) m_I x_I + α Σ_P m_P N_I x(X_P)`.
fn apply_m_alpha<S: ShapeStencil>(
    alpha: f64,
    m: &[f64],
    p: &Particles,
    st: &[S],
    x: &[Vec2],
) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = m
        .iter()
        .zip(x)
        .map(|(&m, &x)| x * ((1.0 - alpha) * m))
        .collect();
    for (i, s) in st.iter().enumerate() {
        let xp: Vec2 = s
            .nodes()
            .iter()
            .zip(s.values())
            .map(|(&k, &v)| x[k as usize] * v)
            .sum();
        for (&k, &v) in s.nodes().iter().zip(s.values()) {
            out[k as usize] += xp * (alpha * p.mass[i] * v);
        }
    }
    out
}

/// Each row of the stored off-diagonal part sums to `m_I − M_II` (so the
/// rows of `M_α` sum to the lumped mass), the matrix is symmetric, and
/// two chunks assemble what one does.
#[test]
fn the_assembled_rows_sum_to_the_lumped_mass() {
    let (mesh, p, st) = layout(3);
    let n = mesh.node_count();
    let (m, d) = lumped_and_diagonal(n, &p, &st);
    let mut cm = ConsistentMass::default();
    cm.assemble(&mesh, &[&p], std::slice::from_ref(&st), 1);
    assert_eq!(cm.pattern_builds(), 1);
    let mut two = ConsistentMass::default();
    two.assemble(&mesh, &[&p], std::slice::from_ref(&st), 2);
    for i in 0..n {
        let off: f64 = (0..n).filter(|&j| j != i).map(|j| cm.entry(i, j)).sum();
        assert!(
            (off + d[i] - m[i]).abs() <= 1e-14 * m[i].max(1.0),
            "row {i}: {off} + {} ≠ {}",
            d[i],
            m[i]
        );
        for j in 0..n {
            assert_eq!(cm.entry(i, j), cm.entry(j, i), "({i}, {j})");
            assert!((cm.entry(i, j) - two.entry(i, j)).abs() <= 1e-14 * m[i].max(1.0));
        }
    }
    // Assembling again keeps the pattern.
    cm.assemble(&mesh, &[&p], std::slice::from_ref(&st), 1);
    assert_eq!(cm.pattern_builds(), 1);
}

/// A uniform velocity's momentum `m_I g` comes back unchanged to the last
/// bit, at every node, after any number of sweeps: `R x = Σ M_IJ (x_J −
/// x_I)` is exactly zero for it. A non-uniform field does change (the
/// solve is not a no-op).
#[test]
fn a_uniform_field_is_reproduced_exactly() {
    let (mesh, p, st) = layout(3);
    let n = mesh.node_count();
    let (m, _) = lumped_and_diagonal(n, &p, &st);
    let active: Vec<bool> = m.iter().map(|&m| m > 0.0).collect();
    assert!(
        active.iter().any(|a| !a),
        "the layout leaves a node without mass"
    );
    let mut cm = ConsistentMass::default();
    cm.assemble(&mesh, &[&p], std::slice::from_ref(&st), 1);
    let g = Vec2::new(0.3, -9.81);
    let b: Vec<Vec2> = m.iter().map(|&m| g * m).collect();
    let mut out = Vec::new();
    for sweeps in [1, 5, 40] {
        cm.momentum((0.5, sweeps), &m, &active, &b, None, &mut out);
        assert_eq!(out, b, "{sweeps} sweeps");
    }
    let tilted: Vec<Vec2> = m
        .iter()
        .zip(mesh.nodes())
        .map(|(&m, x)| Vec2::new(x.x, 0.0) * m)
        .collect();
    cm.momentum((0.5, 5), &m, &active, &tilted, None, &mut out);
    let changed = (0..n).filter(|&i| active[i] && out[i] != tilted[i]).count();
    assert!(changed > n / 2, "{changed} of {n} nodes changed");
}

/// The sweeps solve `M_α x = b`: the residual, against `M_α` applied from
/// its definition over the particles, falls by at least `α` per sweep
/// (the module's bound) and reaches rounding; with a node held, its
/// component is zero and the others solve the reduced system.
#[test]
fn the_sweeps_converge_to_the_solution() {
    let (mesh, p, st) = layout(1);
    let n = mesh.node_count();
    let (m, _) = lumped_and_diagonal(n, &p, &st);
    let active: Vec<bool> = m.iter().map(|&m| m > 0.0).collect();
    let mut cm = ConsistentMass::default();
    cm.assemble(&mesh, &[&p], std::slice::from_ref(&st), 2);
    let mut seed = 7u64;
    let b: Vec<Vec2> = (0..n)
        .map(|i| {
            let v = Vec2::new(rng(&mut seed) - 0.5, rng(&mut seed) - 0.5);
            if active[i] {
                v * m[i]
            } else {
                Vec2::zeros()
            }
        })
        .collect();
    let norm = |v: &[Vec2]| v.iter().map(|v| v.norm_squared()).sum::<f64>().sqrt();
    let alpha = 0.5;
    let residual = |cm: &mut ConsistentMass, sweeps: u32, c: Option<&NodeConstraints>| {
        let mut out = Vec::new();
        cm.momentum((alpha, sweeps), &m, &active, &b, c, &mut out);
        let x: Vec<Vec2> = (0..n)
            .map(|i| {
                let mut v = if active[i] {
                    out[i] / m[i]
                } else {
                    Vec2::zeros()
                };
                if let Some(c) = c {
                    c.apply(i, &mut v);
                }
                v
            })
            .collect();
        let mut r: Vec<Vec2> = apply_m_alpha(alpha, &m, &p, &st, &x)
            .iter()
            .zip(&b)
            .map(|(ax, b)| ax - b)
            .collect();
        if let Some(c) = c {
            for (i, r) in r.iter_mut().enumerate() {
                c.apply(i, r);
            }
        }
        (norm(&r) / norm(&b), x)
    };
    let mut last = f64::INFINITY;
    for sweeps in [1, 2, 4, 8] {
        let (r, _) = residual(&mut cm, sweeps, None);
        println!("{sweeps} sweeps: relative residual {r:.3e}");
        assert!(r < last, "{sweeps} sweeps: {r} after {last}");
        last = r;
    }
    let (r0, _) = residual(&mut cm, 1, None);
    let (r8, _) = residual(&mut cm, 9, None);
    assert!(r8 <= r0 * alpha.powi(8) * 1.0001, "{r0} → {r8}");
    let (r, _) = residual(&mut cm, 80, None);
    assert!(r < 1e-13, "80 sweeps: residual {r}");
    let mut held = NodeConstraints::new(n);
    held.fix_x(5);
    held.fix(6);
    let (r, x) = residual(&mut cm, 80, Some(&held));
    assert!(r < 1e-13, "80 sweeps, two nodes held: residual {r}");
    assert_eq!((x[5].x, x[6]), (0.0, Vec2::zeros()));
    assert!(x[5].y != 0.0);
}
