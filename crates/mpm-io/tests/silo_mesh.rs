//! The silo builder's mesh: `silo.even_boundary: true` divides every wall
//! evenly, where by default the refinement splits a wall piece that an
//! interior point comes close to (docs/accuracy-vs-speed.md §Wall
//! pressures node to node).

use crate::common;

use common::{load, root};
use mpm_mesh::Mesh;

/// The heights of the mesh nodes on the plane DP silo's left wall
/// (`x = −0.8`), from the floor to the wall's top, sorted.
fn left_wall_heights(text: &str) -> Vec<f64> {
    let built = load(text).unwrap_or_else(|e| panic!("{e}"));
    let mut y: Vec<f64> = built
        .mesh
        .nodes()
        .iter()
        .filter(|p| (p.x + 0.8).abs() < 1e-9 && p.y >= -1e-9)
        .map(|p| p.y)
        .collect();
    y.sort_by(f64::total_cmp);
    y
}

fn spacings(y: &[f64]) -> Vec<f64> {
    y.windows(2).map(|w| w[1] - w[0]).collect()
}

#[test]
fn an_even_boundary_puts_the_wall_nodes_at_equal_spacing() {
    let shipped = std::fs::read_to_string(root().join("scenarios/plane-discharge-dp.ron")).unwrap();
    assert!(shipped.contains("        size: 0.047,\n"));
    let even = shipped.replace(
        "        size: 0.047,\n",
        "        size: 0.047,\n        even_boundary: true,\n",
    );
    // The 2.0 m wall in ⌈2.0 / 0.047⌉ = 43 pieces.
    let d = spacings(&left_wall_heights(&even));
    assert_eq!(d.len(), 43, "{d:?}");
    for s in &d {
        assert!((s - 2.0 / 43.0).abs() < 1e-9, "{d:?}");
    }
    // By default some pieces are split in two by the refinement.
    let d = spacings(&left_wall_heights(&shipped));
    assert!(d.len() > 43, "{d:?}");
    assert!(d.iter().any(|s| (s - 1.0 / 43.0).abs() < 1e-9), "{d:?}");
}
