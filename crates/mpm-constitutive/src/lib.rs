//! Constitutive laws for granular material point simulations.
//!
//! Everything here works on one material point at a time and knows nothing of
//! meshes, kinematics or files (docs/architecture.md). Stress is Cauchy, tension
//! positive, stored as a [`Sym3`] whose third diagonal component is `zz`
//! (plane strain) or `θθ` (axisymmetry).
//!
//! Laws (each with a parameter struct in physical units, angles in degrees):
//! [`LinearElastic`] ([`LinearElasticParams`]), [`DruckerPrager`]
//! ([`DruckerPragerParams`]), [`Perzyna`] ([`PerzynaParams`]), [`Kolymbas`]
//! ([`KolymbasParams`]), the filling model [`Filling`]
//! ([`FillingParams`]), the μ(I) rheology [`MuI`] ([`MuIParams`],
//! friction as coefficients) and von Wolffersdorff's hypoplasticity with
//! the void ratio [`WolffersdorffHypoplastic`] ([`WolffersdorffParams`]).
//! [`driver`] runs one material point along laboratory
//! paths.

pub mod driver;
pub mod drucker_prager;
pub mod filling;
pub mod jaumann;
pub mod kolymbas;
pub mod linear_elastic;
pub mod material;
pub mod mu_i;
pub mod params;
pub mod perzyna;
pub mod range;
pub mod sym3;
pub mod wolffersdorff;

pub use driver::{run_path, ElementRow, Path, PathSpec};
pub use drucker_prager::{return_to_cone, DruckerPrager, DruckerPragerParams};
pub use filling::{Filling, FillingParams, FillingState};
pub use jaumann::{jaumann_rotate, objective_update};
pub use kolymbas::{Kolymbas, KolymbasParams};
pub use linear_elastic::{Elasticity, ElasticityError, LinearElastic};
pub use material::{moduli_from_constrained, update_each, Material, Update, UpdateCounts};
pub use mu_i::{mu_i_overstress, MuI, MuIParams};
pub use params::{dp_slope, LinearElasticParams, ParamError};
pub use perzyna::{overstress_q, perzyna_return, Perzyna, PerzynaParams};
pub use range::{density_for_pressure, range_warnings, RangeWarning, PRESSURE_LIMIT};
pub use sym3::Sym3;
pub use wolffersdorff::{
    InitialVoidRatio, WolffersdorffHypoplastic, WolffersdorffParams, WolffersdorffState,
};
