//! Properties of the linear shape functions: partition of unity, linear
//! reproduction, `Σ ∇N_I = 0`, `Σ x_I ⊗ ∇N_I = I`, Kronecker delta.

use crate::common;

use std::sync::OnceLock;

use mpm_mesh::{rectangle, Diagonal, Mesh, ShapeStencil, TriMesh, Vec2};
use nalgebra::Matrix2;
use proptest::prelude::*;

fn meshes() -> &'static [TriMesh] {
    static M: OnceLock<Vec<TriMesh>> = OnceLock::new();
    M.get_or_init(|| {
        vec![
            rectangle(-0.8, 0.0, 0.8, 3.0, 9, 17, Diagonal::Alternating).unwrap(),
            rectangle(0.0, 0.0, 1.0, 1.0, 5, 3, Diagonal::Crossed).unwrap(),
            common::l_mesh(),
            common::silo_mesh(),
        ]
    })
}

/// A point of `cell` with barycentric weights from (u, v) ∈ [0,1]² folded
/// into the triangle.
fn point_in(m: &TriMesh, cell: u32, u: f64, v: f64) -> Vec2 {
    let (u, v) = if u + v > 1.0 {
        (1.0 - u, 1.0 - v)
    } else {
        (u, v)
    };
    let p = m.cell_nodes(cell);
    p[0] + (p[1] - p[0]) * u + (p[2] - p[0]) * v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn partition_of_unity_and_linear_reproduction(k in 0usize..4, c in 0.0f64..1.0, u in 0.0f64..1.0, v in 0.0f64..1.0) {
        let m = &meshes()[k];
        let cell = ((c * m.cell_count() as f64) as u32).min(m.cell_count() as u32 - 1);
        let x = point_in(m, cell, u, v);
        let s = m.stencil(cell, x);
        let n = m.nodes();
        // Σ N = 1, N ≥ 0 inside (tolerance 1e-12: round-off of O(1) values).
        let sum: f64 = s.values().iter().sum();
        prop_assert!((sum - 1.0).abs() < 1e-12, "Σ N = {}", sum);
        prop_assert!(s.values().iter().all(|&w| w > -1e-12), "{:?}", s.values());
        // Σ N_I x_I = x (coordinates up to 3 m: tolerance 1e-12 m).
        let xr: Vec2 = s.nodes().iter().zip(s.values()).map(|(&i, &w)| n[i as usize] * w).sum();
        prop_assert!((xr - x).norm() < 1e-12, "Σ N x = {:?}, x = {:?}", xr, x);
        // Σ ∇N = 0, relative to |∇N| ~ 1/h.
        let g: Vec2 = s.gradients(m.gradient_table()).iter().sum();
        let scale: f64 = s.gradients(m.gradient_table()).iter().map(|g| g.norm()).sum();
        prop_assert!(g.norm() < 1e-13 * scale, "Σ ∇N = {:?}", g);
        // Σ x_I ⊗ ∇N_I = I (entries |x||∇N| ≲ 3/0.05: tolerance 1e-11).
        let mut t = Matrix2::zeros();
        for (&i, gi) in s.nodes().iter().zip(s.gradients(m.gradient_table())) {
            t += n[i as usize] * gi.transpose();
        }
        prop_assert!((t - Matrix2::identity()).abs().max() < 1e-11, "Σ x ⊗ ∇N = {}", t);
        // A linear field f = a + b·x is interpolated exactly, with exact gradient.
        let (a, b) = (0.7, Vec2::new(-1.3, 2.1));
        let f = |p: Vec2| a + b.dot(&p);
        let fi: f64 = s.nodes().iter().zip(s.values()).map(|(&i, &w)| w * f(n[i as usize])).sum();
        prop_assert!((fi - f(x)).abs() < 1e-11);
        let gf: Vec2 = s.nodes().iter().zip(s.gradients(m.gradient_table())).map(|(&i, &gi)| gi * f(n[i as usize])).sum();
        prop_assert!((gf - b).norm() < 1e-10, "∇f = {:?}", gf);
    }

    #[test]
    fn random_triangles_any_orientation_have_valid_shape_functions(
        p in proptest::array::uniform6(-10.0f64..10.0), u in 0.0f64..1.0, v in 0.0f64..1.0
    ) {
        let nodes = vec![Vec2::new(p[0], p[1]), Vec2::new(p[2], p[3]), Vec2::new(p[4], p[5])];
        let l2max = (0..3).map(|i| (nodes[(i + 1) % 3] - nodes[i]).norm_squared()).fold(0.0, f64::max);
        let area = 0.5 * ((nodes[1] - nodes[0]).perp(&(nodes[2] - nodes[0]))).abs();
        prop_assume!(area > 1e-3 * l2max); // skip slivers: tolerances below assume shape
        let m = TriMesh::new(nodes.clone(), vec![[0, 1, 2]]).unwrap();
        prop_assert!((m.cell_area(0) - area).abs() < 1e-12 * area.max(1.0));
        let x = point_in(&m, 0, u, v);
        let s = m.stencil(0, x);
        prop_assert!((s.values().iter().sum::<f64>() - 1.0).abs() < 1e-11);
        // Kronecker delta: N_I(x_J) = δ_IJ.
        for j in 0..3 {
            let sj = m.stencil(0, nodes[s.nodes()[j] as usize]);
            for i in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                prop_assert!((sj.values()[i] - want).abs() < 1e-10, "N_{}(x_{}) = {}", i, j, sj.values()[i]);
            }
        }
        let mut t = Matrix2::zeros();
        for (&i, gi) in s.nodes().iter().zip(s.gradients(m.gradient_table())) {
            t += nodes[i as usize] * gi.transpose();
        }
        prop_assert!((t - Matrix2::identity()).abs().max() < 1e-9, "Σ x ⊗ ∇N = {}", t);
    }
}

#[test]
fn gradient_norm_is_reciprocal_altitude() {
    // |∇N_i| = 1/h_i: for the right triangle (0,0), (4,0), (0,3) the
    // altitudes are 3 (onto x-axis leg, from node 2)... node 0: onto the
    // hypotenuse 2.4; node 1: 4; node 2: 3.
    let m = TriMesh::new(
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(0.0, 3.0),
        ],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let g = m.gradients(0);
    for (gi, h) in g.iter().zip([2.4, 4.0, 3.0]) {
        assert!((gi.norm() - 1.0 / h).abs() < 1e-15, "{gi:?}");
    }
}
