//! The material registry: RON law names → constructors.
//!
//! A law is registered with its parameter struct (deserialised from the
//! scenario, `#[serde(deny_unknown_fields)]`) and a function that checks the
//! parameters and builds the [`Material`]. A downstream crate registers its
//! own laws on [`MaterialRegistry::with_builtin`] and runs the same scenario
//! pipeline (see `examples/custom-material`).

use std::collections::BTreeMap;
use std::fmt::Display;
use std::marker::PhantomData;

use mpm_constitutive::{LinearElastic, Material};
use mpm_core::{Group, MaterialGroup};
use serde::de::DeserializeOwned;

/// Why a law could not be built from its RON text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawError {
    /// The parameters do not parse; the position is within the text given.
    #[error("{0}")]
    Parse(ron::error::SpannedError),
    /// The parameters parse but are refused (unphysical values).
    #[error("{0}")]
    Invalid(String),
}

/// What the registry keeps per law.
trait LawEntry: Send + Sync {
    fn group(&self, params: &str, material_id: u32) -> Result<Box<dyn MaterialGroup>, LawError>;
}

struct Entry<P, M, E> {
    build: fn(P) -> Result<M, E>,
    _marker: PhantomData<fn(P) -> (M, E)>,
}

impl<P, M, E> Entry<P, M, E>
where
    P: DeserializeOwned,
    E: Display,
{
    fn material(&self, params: &str) -> Result<M, LawError> {
        let p: P = ron::from_str(params).map_err(LawError::Parse)?;
        (self.build)(p).map_err(|e| LawError::Invalid(e.to_string()))
    }
}

impl<P, M, E> LawEntry for Entry<P, M, E>
where
    P: DeserializeOwned + 'static,
    M: Material,
    E: Display + 'static,
{
    fn group(&self, params: &str, material_id: u32) -> Result<Box<dyn MaterialGroup>, LawError> {
        Ok(Box::new(Group::new(self.material(params)?, material_id)))
    }
}

/// Law names → constructors.
#[derive(Default)]
pub struct MaterialRegistry {
    laws: BTreeMap<String, Box<dyn LawEntry>>,
}

impl MaterialRegistry {
    /// An empty registry.
    pub fn new() -> Self {
        Self::default()
    }

    /// The laws this workspace ships.
    pub fn with_builtin() -> Self {
        let mut r = Self::new();
        r.register("LinearElastic", |p: LinearElasticParams| {
            LinearElastic::new(p.young, p.poisson)
        });
        r
    }

    /// Register `name` (as written in RON: `name(…)`) with its parameter
    /// type `P` and a checked constructor. A later registration of the same
    /// name replaces the earlier one.
    pub fn register<P, M, E>(&mut self, name: &str, build: fn(P) -> Result<M, E>)
    where
        P: DeserializeOwned + 'static,
        M: Material,
        E: Display + 'static,
    {
        self.laws.insert(
            name.to_string(),
            Box::new(Entry {
                build,
                _marker: PhantomData,
            }),
        );
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.laws.keys().map(String::as_str)
    }

    pub fn contains(&self, name: &str) -> bool {
        self.laws.contains_key(name)
    }

    /// Build an empty group of law `name` from its parameter text
    /// (`(young: 1e6, …)`, without the name).
    pub fn group(
        &self,
        name: &str,
        params: &str,
        material_id: u32,
    ) -> Option<Result<Box<dyn MaterialGroup>, LawError>> {
        self.laws.get(name).map(|e| e.group(params, material_id))
    }
}

/// Parameters of [`LinearElastic`] in a scenario.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearElasticParams {
    /// Young's modulus (Pa).
    pub young: f64,
    /// Poisson's ratio, `−1 < ν < 0.5`.
    pub poisson: f64,
}
