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

/// A uniformly random point of the triangle `a b d`.
fn point_in(a: Vec2, b: Vec2, d: Vec2, seed: &mut u64) -> Vec2 {
    let (mut s, mut t) = (rng(seed), rng(seed));
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    a + (b - a) * s + (d - a) * t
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
            let x = point_in(a, b, d, &mut seed);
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

/// The two solves the issue names, side by side on a mesh of the plane
/// silo's size (3 111 nodes, 6 000 triangles, 4 particles each): per step,
/// the assembly and three solves (`v*`, `v`, the MUSL re-map) by three
/// Jacobi sweeps, against the assembly, faer's sparse Cholesky numeric
/// factorisation with the symbolic one reused, and three solves. A
/// measurement, run by hand (`cargo test --release -p mpm-core --test
/// consistent_mass -- --ignored --nocapture`; docs/accuracy-vs-speed.md);
/// it checks that both reach the same solution.
#[test]
#[ignore = "a timing, run by hand"]
fn jacobi_sweeps_against_a_sparse_cholesky() {
    use faer::prelude::Solve as _;
    use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
    use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
    use faer::Side;
    use std::time::Instant;

    let mesh = rectangle(0.0, 0.0, 6.0, 5.0, 60, 50, Diagonal::Alternating).unwrap();
    let n = mesh.node_count();
    let mut seed = 3u64;
    let mut p = Particles::default();
    let mut st = Vec::new();
    for c in 0..mesh.cell_count() as u32 {
        let [a, b, d] = mesh.cell_nodes(c);
        for _ in 0..4 {
            let x = point_in(a, b, d, &mut seed);
            let init = ParticleInit {
                position: x,
                velocity: Vec2::zeros(),
                mass: 1.0,
                volume: 1.0,
                stress: Sym3::ZERO,
                layer: 0,
            };
            p.push(p.len() as u32, &init, c);
            st.push(mesh.stencil(c, x));
        }
    }
    let (m, _) = lumped_and_diagonal(n, &p, &st);
    let active = vec![true; n];
    let b: Vec<Vec2> = (0..n)
        .map(|i| Vec2::new(rng(&mut seed) - 0.5, rng(&mut seed)) * m[i])
        .collect();
    let alpha = 0.5;
    let mut cm = ConsistentMass::default();
    cm.assemble(&mesh, &[&p], std::slice::from_ref(&st), 1);
    // The Cholesky's pattern: the stored one with the diagonal, by
    // columns (symmetric, so the rows), and where each row's diagonal goes.
    let (start, cols, _) = cm.rows();
    let (mut col_ptr, mut row_idx, mut diag) = (vec![0usize], Vec::new(), Vec::new());
    for i in 0..n {
        let row = &cols[start[i]..start[i + 1]];
        let k = row.partition_point(|&j| (j as usize) < i);
        row_idx.extend(row[..k].iter().map(|&j| j as usize));
        diag.push(row_idx.len());
        row_idx.push(i);
        row_idx.extend(row[k..].iter().map(|&j| j as usize));
        col_ptr.push(row_idx.len());
    }
    let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
    let llt_symbolic = SymbolicLlt::try_new(symbolic.as_ref(), Side::Lower).unwrap();
    let mut values = vec![0.0; symbolic.row_idx().len()];
    let rounds = 50;
    let (mut jacobi, mut cholesky, mut assembly) = (0.0, 0.0, 0.0);
    let (mut x_j, mut x_c) = (Vec::new(), vec![0.0; 2 * n]);
    for _ in 0..rounds {
        let t = Instant::now();
        cm.assemble(&mesh, &[&p], std::slice::from_ref(&st), 1);
        assembly += t.elapsed().as_secs_f64();
        for _ in 0..3 {
            cm.momentum((alpha, 3), &m, &active, &b, None, &mut x_j);
        }
        jacobi += t.elapsed().as_secs_f64();

        let t = Instant::now();
        cm.assemble(&mesh, &[&p], std::slice::from_ref(&st), 1);
        let (start, _, off) = cm.rows();
        for i in 0..n {
            let (lo, hi) = (start[i], start[i + 1]);
            let d = diag[i];
            let k = d - (col_ptr_of(&symbolic, i));
            let row_sum: f64 = off[lo..hi].iter().sum();
            for (q, &v) in off[lo..hi].iter().enumerate() {
                let slot = if q < k {
                    col_ptr_of(&symbolic, i) + q
                } else {
                    col_ptr_of(&symbolic, i) + q + 1
                };
                values[slot] = alpha * v;
            }
            // M_II = m_I − Σ_{J≠I} M_IJ; M_α,II = (1 − α) m_I + α M_II.
            values[d] = m[i] - alpha * row_sum;
        }
        let a = SparseColMatRef::new(symbolic.as_ref(), &values);
        let llt = Llt::try_new_with_symbolic(llt_symbolic.clone(), a, Side::Lower).unwrap();
        for _ in 0..3 {
            for (i, b) in b.iter().enumerate() {
                x_c[i] = b.x;
                x_c[n + i] = b.y;
            }
            llt.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut x_c, n, 2));
        }
        cholesky += t.elapsed().as_secs_f64();
    }
    let (jacobi, cholesky, assembly) = (
        jacobi / rounds as f64,
        cholesky / rounds as f64,
        assembly / rounds as f64,
    );
    let mut exact = Vec::new();
    cm.momentum((alpha, 80), &m, &active, &b, None, &mut exact);
    let (mut d3, mut dc, mut norm) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..n {
        let x = exact[i] / m[i];
        d3 = d3.max((x_j[i] / m[i] - x).norm());
        dc = dc.max((Vec2::new(x_c[i], x_c[n + i]) - x).norm());
        norm = norm.max(x.norm());
    }
    println!(
        "{n} nodes, {} particles: assembly {:.3} ms; assembly + 3 solves by 3 Jacobi sweeps {:.3} ms; assembly + \
         numeric Cholesky (symbolic reused) + 3 solves {:.3} ms ({:.1} ×); largest difference from \
         the converged solution: 3 sweeps {:.1e}, Cholesky {:.1e} (of {norm:.2})",
        p.len(),
        1e3 * assembly,
        1e3 * jacobi,
        1e3 * cholesky,
        cholesky / jacobi,
        d3 / norm,
        dc / norm
    );
    assert!(dc / norm < 1e-12, "Cholesky off by {dc}");
    assert!(d3 / norm < 0.05, "3 sweeps off by {d3}");
}

/// Where column `i` starts in `s`.
fn col_ptr_of(s: &faer::sparse::SymbolicSparseColMat<usize>, i: usize) -> usize {
    s.col_ptr()[i]
}
