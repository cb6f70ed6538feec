//! Gap closing (`gap_closing.rs`): particles denser than the grid around
//! them dilate towards it, only where a gap and not a free surface makes
//! the grid's density low, and not at all in a uniform packing.

use mpm_core::gap_closing::{GapClosing, GridDensity};
use mpm_core::{Axisymmetric, Kinematics, PlaneStrain, Vec2};
use mpm_mesh::{rectangle, CellId, Diagonal, Mesh, ShapeStencil, TriMesh};

const RHO: f64 = 1500.0;
/// Initial density: the grid's density is never read below it.
const RHO0: f64 = 1000.0;
/// Points per metre of the lattice (5 per element side of the 6 × 6 mesh).
const PER_M: f64 = 30.0;

fn mesh() -> TriMesh {
    rectangle(0.1, 0.1, 1.1, 1.1, 6, 6, Diagonal::Alternating).unwrap()
}

/// A lattice of points at density `RHO` (each one lattice cell of area)
/// on the mesh, where `keep(y)`; their cells, stencils and the nodal
/// masses they scatter.
struct Cloud {
    cells: Vec<CellId>,
    stencils: Vec<<TriMesh as Mesh>::Stencil>,
    nodal_mass: Vec<f64>,
}

fn cloud(mesh: &TriMesh, keep: impl Fn(f64) -> bool) -> Cloud {
    let n = PER_M as usize;
    let mut c = Cloud {
        cells: Vec::new(),
        stencils: Vec::new(),
        nodal_mass: vec![0.0; mesh.node_count()],
    };
    let m = RHO / (PER_M * PER_M);
    for i in 0..n {
        for j in 0..n {
            let x = Vec2::new(
                0.1 + (i as f64 + 0.5) / PER_M,
                0.1 + (j as f64 + 0.5) / PER_M,
            );
            if !keep(x.y) {
                continue;
            }
            let cell = mesh.locate(x, None).unwrap();
            let st = mesh.stencil(cell, x);
            for (&k, &w) in st.nodes().iter().zip(st.values()) {
                c.nodal_mass[k as usize] += m * w;
            }
            c.cells.push(cell);
            c.stencils.push(st);
        }
    }
    c
}

/// Dilation only, beyond `tolerance`.
fn dilate(tolerance: f64) -> GapClosing {
    GapClosing {
        time: 1.0,
        tolerance,
        both_ways: false,
    }
}

/// Every particle's increment at share 1 and `closing`.
fn increments_of(mesh: &TriMesh, c: &Cloud, closing: &GapClosing) -> Vec<f64> {
    let mut grid = GridDensity::new::<PlaneStrain, _>(mesh);
    grid.cover([&c.cells[..]]);
    c.stencils
        .iter()
        .map(|st| grid.increment(st, &c.nodal_mass, RHO, RHO0, 1.0, closing))
        .collect()
}

/// Every particle's increment at share 1 and `tolerance`.
fn increments(mesh: &TriMesh, c: &Cloud, tolerance: f64) -> Vec<f64> {
    increments_of(mesh, c, &dilate(tolerance))
}

/// Both ways, beyond `tolerance`.
fn both_ways(tolerance: f64) -> GapClosing {
    GapClosing {
        both_ways: true,
        ..dilate(tolerance)
    }
}

/// The lumped nodal volumes partition the mesh: they sum to its area
/// (plane strain) and to the volume of its ring, `Σ 2π x_c A_e` with the
/// one-point rule (axisymmetry), to 1e-12.
#[test]
fn nodal_volumes_add_up_to_the_mesh() {
    let mesh = mesh();
    let plane: f64 = GridDensity::new::<PlaneStrain, _>(&mesh)
        .nodal_volumes()
        .iter()
        .sum();
    assert!((plane - 1.0).abs() < 1e-12, "{plane}");
    let ring: f64 = GridDensity::new::<Axisymmetric, _>(&mesh)
        .nodal_volumes()
        .iter()
        .sum();
    // The centroids' x average to the square's 0.6 m over equal areas.
    let expected = Axisymmetric::volume_of_area(1.0, Vec2::new(0.6, 0.0));
    assert!(
        (ring / expected - 1.0).abs() < 1e-12,
        "{ring} vs {expected}"
    );
}

/// On a grid of quads the nodal volumes are the bilinear grid's, with
/// uGIMP functions too: at a cell's centroid its stencil weighs the
/// cell's four corners only (a uGIMP stencil's nine entries depend on
/// where the point is, so the nodes of a stencil taken elsewhere are not
/// the cell's: the volumes were wrong before, and a uGIMP filling with
/// gap closing lost 42 % of its mass through the floor).
#[test]
fn nodal_volumes_on_a_grid_are_the_cells_corners_shares() {
    use mpm_mesh::{Bilinear, Gimp, QuadGrid};
    let bilinear = QuadGrid::new(0.1, 0.1, 1.1, 1.1, 4, 5, Bilinear).unwrap();
    let gimp = QuadGrid::new(0.1, 0.1, 1.1, 1.1, 4, 5, Gimp::PerSide(3)).unwrap();
    let b = GridDensity::new::<PlaneStrain, _>(&bilinear);
    let g = GridDensity::new::<PlaneStrain, _>(&gimp);
    let quarter = 0.25 * 0.25 * 0.2;
    for (k, (vb, vg)) in b.nodal_volumes().iter().zip(g.nodal_volumes()).enumerate() {
        let (i, j) = (k % 5, k / 5);
        let cells = [i > 0, i < 4].iter().filter(|&&c| c).count()
            * [j > 0, j < 5].iter().filter(|&&c| c).count();
        assert!(
            (vb - cells as f64 * quarter).abs() < 1e-14,
            "node {k}: {vb}"
        );
        assert!(
            (vg - vb).abs() < 1e-14,
            "node {k}: uGIMP {vg}, bilinear {vb}"
        );
    }
}

/// A lattice filling the whole mesh: the grid's density is the particles'
/// to within the sampling of the lumped mass (measured here: up to 0.028
/// in ln ρ for this regular lattice; scattered points read more), so with
/// the tolerance of the filling scenario (0.2) nothing dilates; without a
/// tolerance 432 of the 900 particles do, on nothing but that sampling.
#[test]
fn a_uniform_packing_is_left_alone() {
    let mesh = mesh();
    let c = cloud(&mesh, |_| true);
    let with_band = increments(&mesh, &c, 0.2);
    assert!(with_band.iter().all(|&d| d == 0.0), "{with_band:?}");
    let both = increments_of(&mesh, &c, &both_ways(0.2));
    assert!(both.iter().all(|&d| d == 0.0), "{both:?}");
    let without = increments(&mesh, &c, 0.0);
    let largest = without.iter().copied().fold(0.0, f64::max);
    assert!(
        without.iter().filter(|&&d| d > 0.0).count() > 100 && largest < 0.05,
        "largest {largest}"
    );
}

/// Two blocks half an element apart (the gap a landed portion leaves):
/// the particles next to the gap read a grid lighter than themselves and
/// dilate (48 of them by more than 0.05 at share 1, the largest by 0.21:
/// they read 0.41 in ln ρ lighter); none far from it; and no increment is
/// ever negative.
#[test]
fn particles_beside_a_gap_dilate() {
    let mesh = mesh();
    let gap = |y: f64| (0.52..0.6).contains(&y);
    let c = cloud(&mesh, |y| !gap(y));
    let d = increments(&mesh, &c, 0.2);
    assert!(d.iter().all(|&x| x >= 0.0));
    let ys: Vec<f64> = (0..c.stencils.len())
        .map(|i| {
            // The particle's y from its stencil: Σ N_I y_I.
            let st = &c.stencils[i];
            st.nodes()
                .iter()
                .zip(st.values())
                .map(|(&k, &n)| n * mesh.nodes()[k as usize].y)
                .sum()
        })
        .collect();
    let near = (0..d.len())
        .filter(|&i| (ys[i] - 0.56).abs() < 0.1)
        .filter(|&i| d[i] > 0.05)
        .count();
    assert!(near > 20, "only {near} particles beside the gap dilate");
    let far = (0..d.len())
        .filter(|&i| (ys[i] - 0.56).abs() > 0.35 && d[i] > 0.0)
        .count();
    assert_eq!(far, 0, "{far} particles far from the gap dilate");
    // Both ways: the same dilations (the particles beside the gap read
    // a lighter grid, none a denser one by more than the band).
    assert_eq!(increments_of(&mesh, &c, &both_ways(0.2)), d);
}

/// Particles standing closer than their volumes allow (the mass beside
/// the filling silo's walls, docs/scenarios.md §4): the grid reads them
/// 1.5 × denser than they are (ln 1.5 = 0.405). Dilation alone leaves
/// them so; both ways every one compacts by `ln 1.5 − 0.2` at share 1,
/// to within the lattice's sampling (0.028, `a_uniform_packing_is_left_alone`).
#[test]
fn crowded_particles_compact_only_both_ways() {
    let mesh = mesh();
    let mut c = cloud(&mesh, |_| true);
    for m in &mut c.nodal_mass {
        *m *= 1.5;
    }
    let one_way = increments(&mesh, &c, 0.2);
    assert!(one_way.iter().all(|&d| d == 0.0), "{one_way:?}");
    let expected = -(1.5f64.ln() - 0.2);
    let both = increments_of(&mesh, &c, &both_ways(0.2));
    for d in &both {
        assert!((d - expected).abs() < 0.03, "{d} against {expected}");
    }
}

/// A block filling the lower half: the elements cut by its surface are
/// partly empty and their nodes read light, yet the surface particles do
/// not dilate, because the nodes above them have empty elements around
/// them (they are not covered). The grid there is light indeed: read
/// without the guard (a mesh whose every element holds a particle) the
/// same particles would dilate.
#[test]
fn a_free_surface_is_not_a_gap() {
    let mesh = mesh();
    let c = cloud(&mesh, |y| y < 0.52);
    let d = increments(&mesh, &c, 0.2);
    assert!(d.iter().all(|&x| x == 0.0), "{d:?}");
    let mut everywhere = GridDensity::new::<PlaneStrain, _>(&mesh);
    let all: Vec<CellId> = (0..mesh.cell_count() as CellId).collect();
    everywhere.cover([&all[..]]);
    let unguarded = c
        .stencils
        .iter()
        .filter(|st| everywhere.increment(*st, &c.nodal_mass, RHO, RHO0, 1.0, &dilate(0.2)) > 0.0)
        .count();
    assert!(unguarded > 20, "{unguarded}");
}
