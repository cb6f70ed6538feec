//! What a scene assembled in Rust needs, in one `use mpm_io::prelude::*`:
//! the [`SceneBuilder`] and its parts, the two ways to run a built scene
//! ([`run_in_memory`], [`run()`]), the shipped laws' parameters, and the
//! traits a law of one's own implements ([`Material`], [`WallLawParams`]).

pub use crate::build::Built;
pub use crate::builder::{run_in_memory, SceneBuilder};
pub use crate::law::{MaterialLaw, WallLaw};
pub use crate::run::{run, run_with, Progress, RunOptions, Summary};
pub use crate::scenario::{
    BodySpec, DtSpec, ElementKind, FillSpec, InitialStress, KinematicsKind, LostKind, MeshSpec,
    OutletSpec, OutputSpec, Scenario, ShapeKind, ShapeSpec, SolverPreset, SolverSpec, VelocitySpec,
    WallEndsKind,
};
pub use crate::silo::{SiloModel, SiloSpec};
pub use crate::ScenarioError;
pub use mpm_constitutive::{
    DruckerPrager, DruckerPragerParams, LinearElasticParams, Material, PerzynaParams, Sym3,
};
pub use mpm_contact::params::{
    PenaltyCoulombParams, RoughParams, SmoothParams, SymmetryParams, WallLawParams,
};
pub use mpm_core::{Solver, StepError};
