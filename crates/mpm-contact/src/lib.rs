//! Frictional wall contact at mesh nodes (docs/equations.md §Frictional wall
//! contact; seed §2.3 and §3.4).
//!
//! Walls lie on the boundary of the (fixed) mesh: the outline, the boundary
//! of holes (inserts), and partitions made boundary by
//! [`mpm_mesh::split_along`]. A wall node's normal is therefore the outward
//! normal of the mesh boundary, pointing from the granular body into the
//! wall, with no side to specify.
//!
//! - [`wall_nodes()`] finds a wall's nodes on a mesh, with normals, tributary
//!   lengths and areas, arc lengths and the corner rule ([`WallNode`]);
//!   [`segment_nodes()`] those of a straight line through the mesh (a
//!   gate). Both are generic over the [`Kinematics`](mpm_mesh::Kinematics),
//!   which fix the area; nothing after them is.
//! - [`ContactLaw`] corrects one node's free momentum `p* = m v + Δt F` for
//!   the wall entry ([`WallNode`]: normal, tributary length and area) and
//!   returns the [`ContactForce`] it took. Laws:
//!   [`PenaltyCoulomb`] (the seed's stick/slip penalty law),
//!   [`MomentumCoulomb`] (Bardenhagen et al. 2000), [`Smooth`] (free slip,
//!   optionally bilateral for symmetry lines) and [`Rough`] (no slip).
//! - [`gate()`]: a smooth floor across an outlet while closed.
//! - [`WallPass`] is the object-safe per-wall pass, implemented by
//!   [`Wall<L>`] with a generic inner loop; it also recovers
//!   [`WallTraction`]s for the wall diagrams; [`banded_tractions`] averages
//!   them over a band of the wall, as a wall panel feels them. [`SharedNodes::enforce`]
//!   runs the active walls' passes once per step, the nodes several
//!   entries share (corners) normals first, then friction.
//! - [`params`]: the laws' parameters as scenarios give them (degrees) and
//!   the [`WallLawParams`] trait a registry builds laws through, in a
//!   [`WallContext`].

#![warn(missing_docs)]

pub mod band;
pub mod error;
pub mod gate;
pub mod law;
pub mod momentum_coulomb;
pub mod params;
pub mod pass;
pub mod penalty_coulomb;
pub mod rough;
pub mod segment_nodes;
pub mod shared_nodes;
pub mod smooth;
pub mod wall_nodes;

pub use band::{banded_tractions, faces};
pub use error::WallError;
pub use gate::gate;
pub use law::{approach, check_friction, tangent, ContactForce, ContactLaw, Support};
pub use momentum_coulomb::MomentumCoulomb;
pub use params::{
    friction_coefficient, typical_node_mass, WallContext, WallFriction, WallLawParams,
};
pub use pass::{is_closed, tractions, PassStep, Phase, Wall, WallPass, WallTraction};
pub use penalty_coulomb::{PenaltyCoulomb, PenaltyState, SlipVelocity, DEFAULT_PENALTY_RATIO};
pub use rough::Rough;
pub use segment_nodes::segment_nodes;
pub use shared_nodes::{enforce, SharedNodes};
pub use smooth::Smooth;
pub use wall_nodes::{wall_nodes, Corner, WallNode, CORNER_ANGLE_DEG};

pub use mpm_mesh::Vec2;
