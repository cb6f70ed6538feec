//! The mesh a simulation runs on, made from the scene's triangles: the
//! triangle mesh itself, or the structured grid of quads it was cut from
//! (`mesh: Structured(…, elements: Bilinear | Gimp(n))`,
//! docs/accuracy-vs-speed.md, "Structured quadrilateral grid").
//!
//! A grid's scene keeps its triangles (each quad cut along the same
//! diagonal, with the grid's node numbering and boundary): walls, node
//! constraints, tractions and the checks of bodies against the mesh read
//! them, and since they share the grid's nodes and boundary edges, what
//! they find holds on the grid. Only the simulation, the `PerElement`
//! fills and the picture of the mesh see the quads.

use mpm_mesh::polygon::point_in_loop as contains;
use mpm_mesh::seeding::{lattice, per_triangle, Seed};
use mpm_mesh::{Bilinear, Gimp, Mesh, QuadGrid, QuadShape, SmoothTri, TriMesh, Vec2};

use crate::error::BuildError;
use crate::fill::seeds_with;
use crate::key_path;
use crate::scenario::{ElementKind, FillSpec, MeshSpec, ShapeKind};

/// [`crate::fill::seeds`] for a run on `mesh` (a `PerElement` fill fills
/// its cells).
pub(crate) fn seeds_on<M: RunMesh>(
    mesh: &M,
    poly: &[Vec2],
    voids: &[Vec<Vec2>],
    fill: FillSpec,
) -> Vec<Seed> {
    seeds_with(|poly, n| mesh.per_element(poly, n), poly, voids, fill)
}

/// A mesh a scenario can run on.
pub(crate) trait RunMesh: Mesh + Clone + 'static {
    /// What its cells are, for `mpm check`.
    const CELLS: &'static str;
    /// The mesh of the scene whose triangles are `tri` and whose mesh the
    /// scenario gives as `spec` (`None`: a silo's), with the shape
    /// functions `shape` asks for on triangles.
    fn from_scene(
        tri: &TriMesh,
        spec: Option<&MeshSpec>,
        shape: ShapeKind,
    ) -> Result<Self, BuildError>;
    /// The seeds of a `PerElement(n)` fill of `poly`: `n` per side of
    /// each cell whose centre lies in it.
    fn per_element(&self, poly: &[Vec2], n: usize) -> Vec<Seed>;
    /// The cells as quads (node ids counter-clockwise), `None` for
    /// triangles (the scene's own).
    fn quads(&self) -> Option<Vec<[u32; 4]>>;
}

impl RunMesh for TriMesh {
    const CELLS: &'static str = "triangles";
    fn from_scene(
        tri: &TriMesh,
        _spec: Option<&MeshSpec>,
        _shape: ShapeKind,
    ) -> Result<Self, BuildError> {
        Ok(tri.clone())
    }
    fn per_element(&self, poly: &[Vec2], n: usize) -> Vec<Seed> {
        per_triangle(self, poly, n)
    }
    fn quads(&self) -> Option<Vec<[u32; 4]>> {
        None
    }
}

impl RunMesh for SmoothTri {
    const CELLS: &'static str = "triangles, smooth shape functions";
    fn from_scene(
        tri: &TriMesh,
        _spec: Option<&MeshSpec>,
        shape: ShapeKind,
    ) -> Result<Self, BuildError> {
        let n = match shape {
            ShapeKind::Smooth(n) => n,
            ShapeKind::Linear => unreachable!("build dispatches on the shape"),
        };
        SmoothTri::new(tri.clone(), n).map_err(|_| {
            BuildError::at(
                key_path!["solver", "shape"],
                format!(
                    "solver.shape = Smooth({n}): give the particles per cell side of the fill,                      at least 1 (PerElement(n)'s n)"
                ),
            )
        })
    }
    fn per_element(&self, poly: &[Vec2], n: usize) -> Vec<Seed> {
        per_triangle(self.triangles(), poly, n)
    }
    fn quads(&self) -> Option<Vec<[u32; 4]>> {
        None
    }
}

/// The shape functions of `elements`, for a grid of `S`.
pub(crate) trait GridShape: QuadShape + 'static {
    const CELLS: &'static str;
    fn of(elements: ElementKind) -> Option<Self>;
}

impl GridShape for Bilinear {
    const CELLS: &'static str = "bilinear quads";
    fn of(elements: ElementKind) -> Option<Self> {
        (elements == ElementKind::Bilinear).then_some(Bilinear)
    }
}

impl GridShape for Gimp {
    const CELLS: &'static str = "uGIMP quads";
    fn of(elements: ElementKind) -> Option<Self> {
        match elements {
            ElementKind::Gimp(n) => Some(Gimp::PerSide(n)),
            _ => None,
        }
    }
}

impl<S: GridShape> RunMesh for QuadGrid<S> {
    const CELLS: &'static str = S::CELLS;
    fn from_scene(
        _tri: &TriMesh,
        spec: Option<&MeshSpec>,
        _shape: ShapeKind,
    ) -> Result<Self, BuildError> {
        let at = || key_path!["mesh", "elements"];
        let Some(MeshSpec::Structured {
            x,
            y,
            cells,
            elements,
            ..
        }) = spec
        else {
            return Err(BuildError::at(
                at(),
                "mesh.elements: only a Structured mesh can be a grid of quads",
            ));
        };
        let shape = S::of(*elements).expect("build dispatches on the elements");
        QuadGrid::new(x.0, y.0, x.1, y.1, cells.0, cells.1, shape).map_err(|e| {
            let why = match elements {
                ElementKind::Gimp(0) => {
                    "Gimp(n) takes the particles per cell side, at least 1 (the fill's PerElement(n))"
                        .to_string()
                }
                _ => e.to_string(),
            };
            BuildError::at(at(), format!("mesh.elements = {elements:?}: {why}"))
        })
    }

    fn per_element(&self, poly: &[Vec2], n: usize) -> Vec<Seed> {
        let origin = self.nodes()[0];
        lattice(origin, self.cell_size(), self.divisions(), n, |c| {
            contains(poly, c)
        })
    }

    fn quads(&self) -> Option<Vec<[u32; 4]>> {
        let (nx, ny) = self.divisions();
        let mut q = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                q.push([
                    self.node_id(i, j),
                    self.node_id(i + 1, j),
                    self.node_id(i + 1, j + 1),
                    self.node_id(i, j + 1),
                ]);
            }
        }
        Some(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mpm_mesh::{rectangle, Diagonal};

    fn spec(elements: ElementKind) -> MeshSpec {
        MeshSpec::Structured {
            x: (0.5, 1.7),
            y: (-0.3, 2.2),
            cells: (3, 7),
            diagonal: Default::default(),
            elements,
        }
    }

    #[test]
    fn a_grid_shares_its_triangles_nodes_and_boundary() {
        let tri = rectangle(0.5, -0.3, 1.7, 2.2, 3, 7, Diagonal::Right).unwrap();
        let grid = QuadGrid::<Gimp>::from_scene(
            &tri,
            Some(&spec(ElementKind::Gimp(2))),
            ShapeKind::Linear,
        )
        .unwrap();
        assert_eq!(grid.nodes(), tri.nodes());
        let sorted = |e: &[[u32; 2]]| {
            let mut e = e.to_vec();
            e.sort();
            e
        };
        assert_eq!(sorted(grid.boundary_edges()), sorted(tri.boundary_edges()));
        // Each quad holds its two triangles' corners.
        let quads = grid.quads().unwrap();
        assert_eq!(quads.len(), 21);
        for (k, t) in tri.cells().iter().enumerate() {
            assert!(t.iter().all(|n| quads[k / 2].contains(n)), "{k}: {t:?}");
        }
    }

    #[test]
    fn a_grid_fill_puts_n_by_n_particles_in_each_cell() {
        let tri = rectangle(0.5, -0.3, 1.7, 2.2, 3, 7, Diagonal::Right).unwrap();
        let grid = QuadGrid::<Bilinear>::from_scene(
            &tri,
            Some(&spec(ElementKind::Bilinear)),
            ShapeKind::Linear,
        )
        .unwrap();
        // The cells of rows 0..=3, whose centres lie below y = 1.0 (3.64
        // cells up).
        let poly = [(0.5, -0.3), (1.7, -0.3), (1.7, 1.0), (0.5, 1.0)].map(|p| Vec2::new(p.0, p.1));
        for n in 1..4 {
            let s = grid.per_element(&poly, n);
            assert_eq!(s.len(), 3 * 4 * n * n);
            let area: f64 = s.iter().map(|s| s.area).sum();
            let cell = 0.4 * 2.5 / 7.0;
            assert!((area - 12.0 * cell).abs() < 1e-12, "{area}");
            // Every cell's seeds have the cell's centre as their centroid.
            for c in s.chunks(n * n) {
                let centre = c.iter().fold(Vec2::zeros(), |a, s| a + s.position) / (n * n) as f64;
                let local = (centre - Vec2::new(0.5, -0.3)).component_div(&grid.cell_size());
                assert!((local.map(|v| v - v.floor()) - Vec2::repeat(0.5)).norm() < 1e-9);
            }
        }
    }

    #[test]
    fn gimp_of_zero_particles_per_side_is_refused_at_the_elements() {
        let tri = rectangle(0.5, -0.3, 1.7, 2.2, 3, 7, Diagonal::Right).unwrap();
        let e = QuadGrid::<Gimp>::from_scene(
            &tri,
            Some(&spec(ElementKind::Gimp(0))),
            ShapeKind::Linear,
        )
        .unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("mesh.elements") && text.contains("at least 1"),
            "{text}"
        );
    }
}
