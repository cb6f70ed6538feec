//! Constitutive laws for granular material point simulations.
//!
//! Everything here works on one material point at a time and knows nothing of
//! meshes, kinematics or files (ARCHITECTURE.md). Stress is Cauchy, tension
//! positive, stored as a [`Sym3`] whose third diagonal component is `zz`
//! (plane strain) or `θθ` (axisymmetry).

pub mod jaumann;
pub mod linear_elastic;
pub mod material;
pub mod sym3;

pub use jaumann::jaumann_rotate;
pub use linear_elastic::{Elasticity, ElasticityError, LinearElastic};
pub use material::{Material, Update, UpdateCounts};
pub use sym3::Sym3;
