//! Explicit material point method on a fixed mesh of linear triangles
//! (Więckowski 2003; EQUATIONS.md), generic over plane-strain and
//! axisymmetric kinematics.
//!
//! The step is assembled in [`simulation`]; each phase lives in its own
//! module: [`p2g`] (particle to grid), [`grid_update`], [`g2p`] (grid to
//! particle), the stress update in [`group`].

pub mod beverloo;
pub mod constraints;
pub mod damping;
pub mod error;
pub mod g2p;
pub mod grid;
pub mod grid_update;
pub mod group;
pub mod observers;
pub mod outlet;
pub mod p2g;
pub mod particles;
pub mod simulation;
pub mod smoothing;
pub mod solver;
pub mod traction;

pub use constraints::NodeConstraints;
pub use damping::Damping;
pub use error::{SetupError, StepError};
pub use group::{Group, MaterialGroup};
pub use mpm_mesh::{Axisymmetric, Kinematics, KinematicsInfo, PlaneStrain};
pub use observers::Observables;
pub use outlet::Outlet;
pub use particles::{ParticleInit, Particles};
pub use simulation::{LostParticles, Scheme, Simulation, SolverParams, StepReport};
pub use smoothing::VolumetricStrain;
pub use solver::Solver;

pub use mpm_mesh::Vec2;
