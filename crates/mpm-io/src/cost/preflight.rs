//! Refusals before allocating: a mesh estimated beyond a limit (before
//! meshing), and a fill whose particles would not fit in memory (before
//! seeding). A huge `size` typo or a tiny `Spacing` used to end in an
//! allocation failure and a backtrace; now it is a sentence that says what
//! to change.

use std::path::Path;

use mpm_core::{Axisymmetric, PlaneStrain};
use mpm_mesh::polygon::{estimated_cells, PolygonDomain, MAX_ESTIMATED_CELLS};
use mpm_mesh::{Mesh, TriMesh, Vec2};

use super::memory::{available_memory, bytes, run_bytes, CELL_BYTES};
use crate::error::ScenarioError;
use crate::output::number::duration;
use crate::scenario::{DiagonalKind, FillSpec, KinematicsKind, MeshSpec, Scenario};

/// Triangles made per estimated one by Delaunay refinement at 25°
/// (measured, [`mpm_mesh::polygon::estimated_cells`]).
const REFINEMENT_FACTOR: f64 = 1.55;

/// Seconds per triangle to mesh a polygon: 7.3 s for 1.59e6 (measured).
const MESHING_S_PER_CELL: f64 = 4.6e-6;

/// What a scenario may ask of the machine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// The most triangles a mesh may be estimated at before it is made.
    pub max_cells: f64,
}

impl Limits {
    /// 2e6 estimated triangles: about 3e6 made, 1 GB and 15 s to mesh; the
    /// shipped silos have about 10 000.
    pub const DEFAULT_MAX_CELLS: f64 = 2.0e6;
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_cells: Self::DEFAULT_MAX_CELLS,
        }
    }
}

/// What a mesh is estimated at before it is made.
struct MeshEstimate {
    /// The estimate the limit is on.
    cells: f64,
    /// The triangles expected to be made.
    made: f64,
    /// Where the estimate comes from, for the message.
    how: String,
    /// Seconds to make it, where that is more than filling arrays.
    meshing_s: Option<f64>,
}

/// The scenario's mesh estimated; `None` for a Gmsh file (its size is the
/// file's) or a silo that does not expand (the build says why).
fn mesh_estimate(sc: &Scenario) -> Option<MeshEstimate> {
    let expanded;
    let spec = match (&sc.mesh, &sc.silo) {
        (Some(m), _) => m,
        (None, Some(silo)) => {
            expanded = match sc.kinematics {
                KinematicsKind::PlaneStrain => crate::silo::expand::<PlaneStrain>(silo, None),
                KinematicsKind::Axisymmetric => crate::silo::expand::<Axisymmetric>(silo, None),
            }
            .ok()?
            .mesh;
            &expanded
        }
        (None, None) => return None,
    };
    let pt = |p: &(f64, f64)| Vec2::new(p.0, p.1);
    match spec {
        MeshSpec::Structured {
            cells,
            diagonal,
            elements,
            ..
        } => {
            let per_quad = match diagonal {
                _ if elements.is_grid() => 1.0,
                DiagonalKind::Crossed => 4.0,
                _ => 2.0,
            };
            let n = cells.0 as f64 * cells.1 as f64 * per_quad;
            Some(MeshEstimate {
                cells: n,
                made: n,
                how: format!("cells {} × {}", cells.0, cells.1),
                meshing_s: None,
            })
        }
        MeshSpec::Polygon {
            outline,
            holes,
            size,
            ..
        } => {
            let domain = PolygonDomain {
                outline: outline.iter().map(pt).collect(),
                holes: holes.iter().map(|h| h.iter().map(pt).collect()).collect(),
                constraints: Vec::new(),
            };
            let n = estimated_cells(&domain, *size);
            Some(MeshEstimate {
                cells: n,
                made: n * REFINEMENT_FACTOR,
                how: format!(
                    "size = {size} m over {:.4} m² (area / (√3/4 size²))",
                    domain.area()
                ),
                meshing_s: Some(n * REFINEMENT_FACTOR * MESHING_S_PER_CELL),
            })
        }
        MeshSpec::Gmsh(_) => None,
    }
}

/// Refuse `sc` (from `file`) if its mesh is estimated beyond `limits`, or
/// beyond what the mesher makes at all, before meshing it.
pub fn preflight(sc: &Scenario, file: &Path, limits: &Limits) -> Result<(), ScenarioError> {
    let Some(MeshEstimate {
        cells: n,
        made,
        how,
        meshing_s,
    }) = mesh_estimate(sc)
    else {
        return Ok(());
    };
    if !(n.is_finite() && n > limits.max_cells.min(MAX_ESTIMATED_CELLS)) {
        return Ok(());
    }
    let cost = match meshing_s {
        Some(s) => format!(
            "about {:.1e} made, {} and {} to mesh",
            made,
            bytes(made * CELL_BYTES),
            duration(s)
        ),
        None => format!("{} to hold", bytes(made * CELL_BYTES)),
    };
    let message = if n > MAX_ESTIMATED_CELLS {
        format!(
            "mesh: {how} gives about {n:.2e} triangles, more than the mesher makes \
             ({MAX_ESTIMATED_CELLS:.0e}; {cost}): make the elements larger"
        )
    } else {
        format!(
            "mesh: {how} gives about {n:.2e} triangles, more than the limit of {:.2e} \
             ({cost}): make the elements larger, or pass --max-cells {:.2e} to mesh it anyway",
            limits.max_cells,
            n.ceil()
        )
    };
    Err(ScenarioError::new(file, None, message).of_kind(crate::ErrorKind::TooLarge))
}

/// A fill whose particles would not fit (the sentence says by how much).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct TooManyParticles(pub String);

/// Whether a body filled by `fill` in `poly`, with `seeded` particles
/// already made, fits in this machine's memory for a run on `mesh` (with
/// snapshots); the message says by how much it does not. Called before
/// the body is seeded.
pub fn fits_in_memory(
    mesh: &TriMesh,
    poly: &[Vec2],
    fill: FillSpec,
    seeded: usize,
) -> Result<(), TooManyParticles> {
    let (n, tries) = crate::fill::estimated_count(mesh, poly, fill);
    let total = n + seeded as f64;
    let need = run_bytes(total, mesh.cell_count() as f64, true);
    // Particle ids are u32.
    let ids = f64::from(u32::MAX);
    let available = available_memory().map(|b| b as f64);
    if total < ids && tries < ids && available.is_none_or(|a| need <= a) {
        return Ok(());
    }
    let fill = match fill {
        FillSpec::PerElement(k) => format!("PerElement({k})"),
        FillSpec::Spacing(h) => format!("Spacing({h})"),
    };
    let room = match available {
        Some(a) if need > a => format!("this machine has {} available", bytes(a)),
        _ => format!("particle ids stop at {ids:.3e}"),
    };
    let all = if seeded > 0 {
        format!(" ({total:.2e} with the bodies before)")
    } else {
        String::new()
    };
    Err(TooManyParticles(format!(
        "{fill} would make about {n:.2e} particles{all}, which need about {} \
         to run (≈ {:.0} B each, measured), and {room}: use a coarser fill \
         (a larger Spacing, a smaller PerElement) or a smaller body",
        bytes(need),
        run_bytes(1.0, 0.0, true) - run_bytes(0.0, 0.0, true),
    )))
}
