//! Linear-triangle meshes for the material point method.
//!
//! - [`Kinematics`]: plane strain or axisymmetry, as behaviour shared by
//!   the core and the wall contact.
//! - [`Mesh`]: what the MPM core needs of a mesh (point location, shape
//!   functions, boundary edges, the stable-step length).
//! - [`TriMesh`]: linear triangles with precomputed areas, gradients and
//!   neighbours; point location by neighbour walking ([`locate`]) with a
//!   [`BucketGrid`] fallback.
//! - [`rectangle`]: structured meshes of a box.
//! - [`QuadGrid`]: a structured grid of rectangles with [`Bilinear`] or
//!   uGIMP ([`Gimp`]) shape functions, the second discretisation
//!   (docs/accuracy-vs-speed.md §Structured quadrilateral grid).
//! - [`SmoothTri`]: the triangles with smoothed shape functions (a
//!   particle's box averaged over the cells it covers), free of the jumps
//!   of cell crossing.
//! - [`split_wall_end`]: a wall's end where the material goes on past it
//!   gets a node of its own for the cells beyond.
//! - [`seeding`]: particle seeds — the one lattice ([`seeding::lattice`])
//!   and the sub-triangles of a mesh's cells ([`seeding::per_triangle`]).
//! - [`mesh_polygon`]: constrained-Delaunay meshes of polygonal domains
//!   with holes and interior walls.
//! - [`self_crossing`], [`overlap_area`], [`reach_outside`]: checks of the
//!   polygons a scenario draws (simple, not overlapping, inside the mesh).

#![warn(missing_docs)]

pub mod bucket_grid;
pub mod crossing;
pub mod edge;
pub mod error;
pub mod gmsh;
pub mod kinematics;
pub mod locate;
pub mod mesh;
pub mod outside;
pub mod overlap;
pub mod polygon;
pub mod polyline;
pub mod quad_grid;
pub mod quad_shape;
pub mod seeding;
pub mod smooth_tri;
pub mod split;
pub mod structured;
pub mod tri_mesh;
pub mod wall_ends;

pub use bucket_grid::BucketGrid;
pub use crossing::{self_crossing, Crossing};
pub use edge::outward_normal;
pub use error::MeshError;
pub use gmsh::{read_msh, read_msh_file, GmshError, GmshMesh};
pub use kinematics::{ring_moment, Axisymmetric, Kinematics, KinematicsInfo, PlaneStrain};
pub use locate::{cells_containing, walk, WalkOutcome, LOCATE_TOL, MAX_WALK_STEPS};
pub use mesh::{CellId, FixedStencil, Gradients, InCell, Linear, Mesh, NodeId, ShapeStencil};
pub use outside::{reach_outside, Reach};
pub use overlap::overlap_area;
pub use polygon::{
    mesh_polygon, point_in_loop, signed_area, DomainPart, MeshOptions, PolygonDomain,
    MAX_MIN_ANGLE_DEG,
};
pub use polyline::{Coverage, Gap, Polyline};
pub use quad_grid::{Bilinear, Gimp, QuadGrid, QuadShape, QuadStencil};
pub use seeding::Seed;
pub use smooth_tri::{SmoothStencil, SmoothTri};
pub use split::{split_along, SplitError};
pub use structured::{rectangle, Diagonal};
pub use tri_mesh::{cross, MeshStats, TriMesh, TriStencil, DEGENERATE_TOL};
pub use wall_ends::split_wall_end;

/// A point or vector in the plane (`x` = radius in axisymmetry).
pub type Vec2 = nalgebra::Vector2<f64>;
