//! Frictional wall contact at mesh nodes (EQUATIONS.md §Frictional wall
//! contact; seed §2.3 and §3.4).
//!
//! Walls lie on the boundary of the (fixed) mesh: the outline, the boundary
//! of holes (inserts), and partitions made boundary by
//! [`mpm_mesh::split_along`]. A wall node's normal is therefore the outward
//! normal of the mesh boundary, pointing from the granular body into the
//! wall, with no side to specify.
//!
//! - [`wall_nodes()`] finds a wall's nodes on a mesh, with normals, tributary
//!   lengths, arc lengths and the corner rule ([`WallNode`]).
//! - [`ContactLaw`] corrects one node's free momentum `p* = m v + Δt F` for
//!   the wall and returns the [`ContactForce`] it took. Laws:
//!   [`PenaltyCoulomb`] (the seed's stick/slip penalty law),
//!   [`MomentumCoulomb`] (Bardenhagen et al. 2000), [`Smooth`] (free slip,
//!   optionally bilateral for symmetry lines) and [`Rough`] (no slip).
//! - [`WallPass`] is the object-safe per-wall pass the core calls once per
//!   step, implemented by [`Wall<L>`] with a generic inner loop; it also
//!   recovers [`WallTraction`]s for the wall diagrams.

pub mod error;
pub mod law;
pub mod momentum_coulomb;
pub mod pass;
pub mod penalty_coulomb;
pub mod rough;
pub mod smooth;
pub mod wall_nodes;

pub use error::WallError;
pub use law::{tangent, ContactForce, ContactLaw};
pub use momentum_coulomb::MomentumCoulomb;
pub use pass::{tractions, Wall, WallPass, WallTraction};
pub use penalty_coulomb::{PenaltyCoulomb, PenaltyState, SlipVelocity, DEFAULT_PENALTY_RATIO};
pub use rough::Rough;
pub use smooth::Smooth;
pub use wall_nodes::{wall_nodes, Corner, WallNode, CORNER_ANGLE_DEG};

pub use mpm_mesh::Vec2;
