//! The material registry: RON law names → constructors.
//!
//! A law is registered with its parameter struct (deserialised from the
//! scenario, `#[serde(deny_unknown_fields)]`, physical units, angles in
//! degrees) and a function that checks the parameters and builds the
//! [`Material`]. A downstream crate registers its own laws on
//! [`MaterialRegistry::with_builtin`] and runs the same scenario pipeline
//! (see `examples/custom-material`).
//!
//! Parameters go straight from the scenario's text to the parameter struct
//! (never through `ron::Value`), so a parse error keeps its position; the
//! callers shift it into the file (see [`resolve`]).

use std::collections::BTreeMap;
use std::fmt::Display;
use std::marker::PhantomData;
use std::path::Path;

use mpm_constitutive::{
    run_path, DruckerPragerParams, ElementRow, FillingParams, KolymbasParams, LinearElasticParams,
    Material, PathSpec, PerzynaParams,
};
use mpm_core::{Group, MaterialGroup};
use serde::de::DeserializeOwned;

use crate::error::{location_of, shift, ScenarioError};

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

/// What the registry keeps per law: the law's type is erased here, and each
/// method monomorphises the work over it (one virtual call per use).
trait LawEntry: Send + Sync {
    fn group(&self, params: &str, material_id: u32) -> Result<Box<dyn MaterialGroup>, LawError>;
    fn element(&self, params: &str, spec: &PathSpec) -> Result<Vec<ElementRow>, LawError>;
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
        let p: P = ron::Options::default()
            .from_str(params)
            .map_err(LawError::Parse)?;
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

    fn element(&self, params: &str, spec: &PathSpec) -> Result<Vec<ElementRow>, LawError> {
        Ok(run_path(&self.material(params)?, spec))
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

    /// The laws this workspace ships, under the names scenarios use:
    ///
    /// - `LinearElastic(young, poisson)`;
    /// - `DruckerPrager(young, poisson, friction_angle)`;
    /// - `Perzyna(young, poisson, friction_angle, fluidity, exponent)`;
    /// - `Kolymbas(c1, c2, c3, c4[, floor_pressure, max_substeps])`;
    /// - `Filling(kappa, poisson, e0, p0, friction_angle, bulk_viscosity,
    ///   fluidity, exponent, solid_density)`.
    ///
    /// Units are those of [`mpm_constitutive::params`]: Pa, degrees, 1/s,
    /// Pa·s, kg/m³.
    pub fn with_builtin() -> Self {
        let mut r = Self::new();
        r.register("LinearElastic", |p: LinearElasticParams| p.build());
        r.register("DruckerPrager", |p: DruckerPragerParams| p.build());
        r.register("Perzyna", |p: PerzynaParams| p.build());
        r.register("Kolymbas", |p: KolymbasParams| p.build());
        r.register("Filling", |p: FillingParams| p.build());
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

    /// The registered names, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.laws.keys().map(String::as_str)
    }

    pub fn contains(&self, name: &str) -> bool {
        self.laws.contains_key(name)
    }

    /// Build an empty group of law `name` from its parameter text
    /// (`(young: 1e6, …)`, without the name). `None` if `name` is unknown.
    pub fn group(
        &self,
        name: &str,
        params: &str,
        material_id: u32,
    ) -> Option<Result<Box<dyn MaterialGroup>, LawError>> {
        self.laws.get(name).map(|e| e.group(params, material_id))
    }

    /// Build law `name` from its parameter text and drive one material
    /// point of it along `spec` ([`mpm_constitutive::run_path`]). `None` if
    /// `name` is unknown.
    pub fn element(
        &self,
        name: &str,
        params: &str,
        spec: &PathSpec,
    ) -> Option<Result<Vec<ElementRow>, LawError>> {
        self.laws.get(name).map(|e| e.element(params, spec))
    }
}

/// Split a `law:` value `Name(params…)` into the name and the parameter
/// text `(params…)`, both borrowed from `raw` (leading white space and
/// comments before the name are skipped).
pub fn split_law(raw: &str) -> (&str, &str) {
    let trimmed = skip_blank(raw);
    let name_len = trimmed
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(trimmed.len());
    trimmed.split_at(name_len)
}

/// `s` without leading white space and RON comments (`// …`, `/* … */`).
fn skip_blank(mut s: &str) -> &str {
    loop {
        let t = s.trim_start();
        if let Some(rest) = t.strip_prefix("//") {
            s = rest.find('\n').map_or("", |i| &rest[i..]);
        } else if let Some(rest) = t.strip_prefix("/*") {
            s = rest.find("*/").map_or("", |i| &rest[i + 2..]);
        } else {
            return t;
        }
    }
}

/// Resolve the `law:` value `raw`, a slice of `text` (the whole file
/// `file`), through `op(name, params)` — typically a call to
/// [`MaterialRegistry::group`] or [`MaterialRegistry::element`] — and turn
/// its failures into [`ScenarioError`]s positioned in the file: an unknown
/// or missing name at the name, a parse error at its place inside the
/// parameters, a refused value (with the law's sentence) at the name.
pub fn resolve<T>(
    registry: &MaterialRegistry,
    text: &str,
    file: &Path,
    raw: &str,
    op: impl FnOnce(&str, &str) -> Option<Result<T, LawError>>,
) -> Result<T, ScenarioError> {
    let offset_of = |fragment: &str| {
        (fragment.as_ptr() as usize)
            .saturating_sub(text.as_ptr() as usize)
            .min(text.len())
    };
    let (name, params) = split_law(raw);
    let at_name = location_of(text, offset_of(name));
    let known = || registry.names().collect::<Vec<_>>().join(", ");
    if name.is_empty() {
        return Err(ScenarioError::new(
            file,
            Some(at_name),
            format!(
                "expected a law such as `LinearElastic(young: 1e6, poisson: 0.3)`; known laws: {}",
                known()
            ),
        ));
    }
    match op(name, params) {
        None => Err(ScenarioError::new(
            file,
            Some(at_name),
            format!("unknown law `{name}`; known laws: {}", known()),
        )),
        Some(Ok(v)) => Ok(v),
        Some(Err(LawError::Parse(e))) => {
            let at = shift(location_of(text, offset_of(params)), e.span.start);
            Err(ScenarioError::new(
                file,
                Some(at),
                format!("in `{name}`: {}", e.code),
            ))
        }
        Some(Err(LawError::Invalid(m))) => Err(ScenarioError::new(
            file,
            Some(at_name),
            format!("`{name}`: {m}"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_law_skips_blanks_and_comments() {
        assert_eq!(split_law("  Kolymbas(c1: 1.0)"), ("Kolymbas", "(c1: 1.0)"));
        assert_eq!(
            split_law("// seed\n /* law */ DruckerPrager (young: 1.0)"),
            ("DruckerPrager", " (young: 1.0)")
        );
        assert_eq!(split_law("(young: 1.0)").0, "");
    }
}
