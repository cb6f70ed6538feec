//! A downstream crate that adds its own constitutive laws to `silo-mpm`.
//!
//! [`VonMises`] is an elastic–perfectly plastic law with the von Mises (J2)
//! yield surface `q = σ_y`, returned radially (backward Euler, closed form);
//! [`VonMisesHardening`] hardens it linearly with the accumulated plastic
//! strain, a history each particle keeps in its state ([`Hardened`]). Both
//! implement [`mpm_constitutive::Material`] and are registered under the
//! RON names `VonMises` and `VonMisesHardening` next to the shipped laws
//! ([`registry`]); scenarios then write `law: VonMises(young: 1.0e6,
//! poisson: 0.3, yield_stress: 2.0e3)` and run through the stock
//! [`mpm_io::load_str`] and [`mpm_io::run()`], unchanged. Both pass the
//! plugin kit (`mpm_constitutive::testing`, tests/kit.rs).
//!
//! The law is isotropic, so it is objective by construction: the core
//! rotates the old stress with the Jaumann (Hughes–Winget) rotation before
//! each update (docs/equations.md §Objective stress rate) and the update sees the
//! strain increment in the rotated frame.
//!
//! `VonMises` keeps no history (`State = ()`). `VonMisesHardening` does: it
//! implements [`mpm_constitutive::Record`] for its state, with the
//! [`Writer`](mpm_constitutive::Writer), [`Reader`](mpm_constitutive::Reader)
//! and [`DecodeError`](mpm_constitutive::DecodeError) mpm-constitutive
//! re-exports, so checkpoints carry it and no other dependency is needed
//! (mpm_constitutive's crate docs, § A law with state; tests/restart.rs
//! stops a run of it and restarts it bit-identical).

mod hardening;
mod von_mises;

use mpm_io::MaterialRegistry;

pub use hardening::{Hardened, VonMisesHardening, VonMisesHardeningParams, ON_SURFACE};
pub use von_mises::{radial_return, VonMises, VonMisesError, VonMisesParams};

/// The shipped laws plus `VonMises` and `VonMisesHardening`.
pub fn registry() -> MaterialRegistry {
    let mut r = MaterialRegistry::with_builtin();
    r.register("VonMises", |p: VonMisesParams| p.build());
    r.register("VonMisesHardening", |p: VonMisesHardeningParams| p.build());
    r
}

/// The scenario this crate ships: a von Mises block slumping under its own
/// weight on a fixed base.
pub const SCENARIO: &str = include_str!("../scenario.ron");

/// The same block of the hardening law, with a snapshot (and a checkpoint)
/// every 0.05 s.
pub const HARDENING_SCENARIO: &str = include_str!("../hardening.ron");

/// Load and run a scenario with a registry, as `mpm run` does.
pub use mpm_io::downstream::{run_scenario, Error};
