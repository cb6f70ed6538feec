//! A scenario's laws: each `law:` (a material's, a wall's, a silo's
//! `wall:`) is either the RON text a scenario file writes, resolved by
//! name through the registries ([`crate::registry`], [`crate::wall_laws`]),
//! or a law given by value in Rust ([`crate::builder`]): a user's own
//! [`Material`] or [`WallLawParams`], with no name to register and no text
//! to parse. Both build the same groups and walls.

use std::fmt;
use std::sync::Arc;

use mpm_constitutive::{Material, Sym3};
use mpm_contact::{WallContext, WallLawParams, WallNode, WallPass};
use mpm_core::{Group, MaterialGroup};
use ron::value::RawValue;
use serde::{Deserialize, Deserializer};

/// A material law given by value: what the build asks of it. Every
/// [`Material`] that is [`Clone`] is one.
pub trait GivenMaterial: Send + Sync {
    /// The law's short name ([`Material::name`]).
    fn law_name(&self) -> &'static str;
    /// An empty group of particles of this law with material id
    /// `material_id`.
    fn group(&self, material_id: u32) -> Box<dyn MaterialGroup>;
    /// The index of the first of `stresses` (initial stresses of particles
    /// of mass density `density`) the law refuses, and why
    /// ([`Material::check_initial`]); `None` if it holds them all.
    fn check_initial(
        &self,
        density: f64,
        stresses: &mut dyn Iterator<Item = Sym3>,
    ) -> Option<(usize, String)>;
}

impl<M: Material + Clone> GivenMaterial for M {
    fn law_name(&self) -> &'static str {
        self.name()
    }

    fn group(&self, material_id: u32) -> Box<dyn MaterialGroup> {
        Box::new(Group::new(self.clone(), material_id))
    }

    fn check_initial(
        &self,
        density: f64,
        stresses: &mut dyn Iterator<Item = Sym3>,
    ) -> Option<(usize, String)> {
        first_refused(self, density, stresses)
    }
}

/// The index of the first of `stresses` (of particles of mass density
/// `density`) that `law` refuses ([`Material::check_initial`]), and why.
pub(crate) fn first_refused<M: Material>(
    law: &M,
    density: f64,
    stresses: &mut dyn Iterator<Item = Sym3>,
) -> Option<(usize, String)> {
    stresses.enumerate().find_map(|(i, s)| {
        law.check_initial(&s, density)
            .err()
            .map(|e| (i, e.to_string()))
    })
}

/// The wall `name` on `nodes` with the law `params` build in `context`,
/// a gate opening at `open_at` if given; `Err` with the parameters'
/// refusal.
pub(crate) fn wall_of<P: WallLawParams>(
    params: &P,
    context: &WallContext,
    name: &str,
    nodes: Vec<WallNode>,
    open_at: Option<f64>,
) -> Result<Box<dyn WallPass>, String> {
    let law = params.build(context).map_err(|e| e.to_string())?;
    Ok(gated(
        mpm_contact::Wall::new(name, law, nodes),
        open_at.map(|t| vec![t]),
    ))
}

/// A wall law given by value: its parameters, built into a law once the
/// time step and the typical node mass are known ([`WallContext`]). Every
/// [`WallLawParams`] is one.
pub trait GivenWallLaw: Send + Sync {
    /// The law's name as a scenario writes it: the parameter type's name
    /// without `Params` (`PenaltyCoulomb` for `PenaltyCoulombParams`).
    fn law_name(&self) -> &str;
    /// The wall `name` on `nodes` with this law, a gate opening at
    /// `open_at` if given; `Err` with the law's sentence if its parameters
    /// are refused.
    fn wall(
        &self,
        context: &WallContext,
        name: &str,
        nodes: Vec<WallNode>,
        open_at: Option<f64>,
    ) -> Result<Box<dyn WallPass>, String>;
    /// The friction the law says it has ([`WallLawParams::friction`]).
    fn friction(&self) -> Result<mpm_contact::WallFriction, String>;
}

impl<P: WallLawParams + Send + Sync> GivenWallLaw for P {
    fn law_name(&self) -> &str {
        let full = std::any::type_name::<P>();
        let last = full.rsplit("::").next().unwrap_or(full);
        last.strip_suffix("Params").unwrap_or(last)
    }

    fn wall(
        &self,
        context: &WallContext,
        name: &str,
        nodes: Vec<WallNode>,
        open_at: Option<f64>,
    ) -> Result<Box<dyn WallPass>, String> {
        wall_of(self, context, name, nodes, open_at)
    }

    fn friction(&self) -> Result<mpm_contact::WallFriction, String> {
        WallLawParams::friction(self).map_err(|e| e.to_string())
    }
}

/// `w` boxed, as a gate with the switch times `switches` if given
/// ([`mpm_contact::Wall::switching_at`]).
pub(crate) fn gated<L: mpm_contact::ContactLaw + 'static>(
    w: mpm_contact::Wall<L>,
    switches: Option<Vec<f64>>,
) -> Box<dyn WallPass> {
    match switches {
        Some(times) => Box::new(w.switching_at(times)),
        None => Box::new(w),
    }
}

/// A material's `law:`: written in RON (`DruckerPrager(young: 1e6, …)`),
/// or given by value.
#[derive(Clone)]
pub enum MaterialLaw<'a> {
    /// As a scenario file writes it, resolved by name in the
    /// [`MaterialRegistry`](crate::MaterialRegistry).
    Ron(&'a RawValue),
    /// Given in Rust.
    Given(Arc<dyn GivenMaterial>),
}

/// A wall's `law:` (or a silo's `wall:`): written in RON
/// (`PenaltyCoulomb(friction_angle: 20.0)`), or given by value.
#[derive(Clone)]
pub enum WallLaw<'a> {
    /// As a scenario file writes it, resolved by name in the
    /// [`WallLawRegistry`](crate::WallLawRegistry).
    Ron(&'a RawValue),
    /// Given in Rust.
    Given(Arc<dyn GivenWallLaw>),
}

impl<'a> MaterialLaw<'a> {
    /// `law` given by value.
    pub fn given(law: impl Material + Clone) -> Self {
        MaterialLaw::Given(Arc::new(law))
    }

    /// The RON text, if the law is written in RON.
    pub fn ron(&self) -> Option<&'a str> {
        match self {
            MaterialLaw::Ron(raw) => Some(raw.get_ron()),
            MaterialLaw::Given(_) => None,
        }
    }
}

impl<'a> WallLaw<'a> {
    /// The parameters `law` given by value.
    pub fn given(law: impl WallLawParams + Send + Sync) -> Self {
        WallLaw::Given(Arc::new(law))
    }

    /// The RON text, if the law is written in RON.
    pub fn ron(&self) -> Option<&'a str> {
        match self {
            WallLaw::Ron(raw) => Some(raw.get_ron()),
            WallLaw::Given(_) => None,
        }
    }

    /// The law's name: the name written in RON, or the given law's
    /// [`GivenWallLaw::law_name`].
    pub fn name(&self) -> &str {
        match self {
            WallLaw::Ron(raw) => split_law(raw.get_ron()).0,
            WallLaw::Given(law) => law.law_name(),
        }
    }
}

impl<'de: 'a, 'a> Deserialize<'de> for MaterialLaw<'a> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        <&'a RawValue>::deserialize(d).map(MaterialLaw::Ron)
    }
}

impl<'de: 'a, 'a> Deserialize<'de> for WallLaw<'a> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        <&'a RawValue>::deserialize(d).map(WallLaw::Ron)
    }
}

impl fmt::Debug for MaterialLaw<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MaterialLaw::Ron(raw) => write!(f, "{}", raw.get_ron()),
            MaterialLaw::Given(law) => write!(f, "{} (given)", law.law_name()),
        }
    }
}

impl fmt::Debug for WallLaw<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WallLaw::Ron(raw) => write!(f, "{}", raw.get_ron()),
            WallLaw::Given(law) => write!(f, "{} (given)", law.law_name()),
        }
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
pub(crate) fn skip_blank(mut s: &str) -> &str {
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

#[cfg(test)]
mod tests {
    use super::*;
    use mpm_contact::params::{PenaltyCoulombParams, SmoothParams};

    #[test]
    fn split_law_skips_blanks_and_comments() {
        assert_eq!(split_law("  Kolymbas(c1: 1.0)"), ("Kolymbas", "(c1: 1.0)"));
        assert_eq!(
            split_law("// seed\n /* law */ DruckerPrager (young: 1.0)"),
            ("DruckerPrager", " (young: 1.0)")
        );
        assert_eq!(split_law("(young: 1.0)").0, "");
        assert_eq!(split_law("Smooth"), ("Smooth", ""));
    }

    #[test]
    fn a_given_wall_law_is_named_as_a_scenario_names_it() {
        assert_eq!(
            WallLaw::given(PenaltyCoulombParams::new(20.0)).name(),
            "PenaltyCoulomb"
        );
        assert_eq!(WallLaw::given(SmoothParams).name(), "Smooth");
        let raw = RawValue::from_ron(" MomentumCoulomb(friction_angle: 3.0)").unwrap();
        assert_eq!(WallLaw::Ron(raw).name(), "MomentumCoulomb");
        assert_eq!(WallLaw::Ron(raw).ron(), Some(raw.get_ron()));
        assert_eq!(WallLaw::given(SmoothParams).ron(), None);
    }
}
