//! The wall-law registry: RON names of wall contact laws → constructors,
//! resolved like the material laws ([`crate::registry`]): a wall's `law:`
//! (in `walls: [(name, path, law, open_at)]` and a silo's `wall:`) is kept
//! as raw RON text, split into `Name` and `(parameters…)`, and the
//! parameters go straight to the law's [`WallLawParams`] struct, so that
//! errors keep their line and column.
//!
//! A law is registered with its parameter type, which builds the
//! [`ContactLaw`](mpm_contact::ContactLaw) in a [`WallContext`] (the time
//! step and a typical wall-node mass, for defaults such as the penalty
//! `c_T`) and reports the wall friction angle a silo's Janssen initial
//! state assumes. A downstream crate registers its own on
//! [`WallLawRegistry::with_builtin`] (see `examples/custom-wall-law`).

use std::marker::PhantomData;
use std::sync::LazyLock;

use mpm_contact::params::{
    MomentumCoulombParams, PenaltyCoulombParams, RoughParams, SmoothParams, SymmetryParams,
};
use mpm_contact::{WallContext, WallFriction, WallLawParams, WallNode, WallPass};

use crate::law_lookup::{parse_params, LawError, LawNames, Table};

/// What the registry keeps per law, its type erased; each method
/// monomorphises the work over it.
trait WallLawEntry: Send + Sync {
    fn wall(
        &self,
        params: &str,
        context: &WallContext,
        name: &str,
        nodes: Vec<WallNode>,
        open_at: Option<f64>,
    ) -> Result<Box<dyn WallPass>, LawError>;

    fn friction(&self, params: &str) -> Result<WallFriction, LawError>;
}

struct Entry<P>(PhantomData<fn() -> P>);

fn invalid(e: impl std::fmt::Display) -> LawError {
    LawError::Invalid(e.to_string())
}

impl<P: WallLawParams> WallLawEntry for Entry<P> {
    fn wall(
        &self,
        params: &str,
        context: &WallContext,
        name: &str,
        nodes: Vec<WallNode>,
        open_at: Option<f64>,
    ) -> Result<Box<dyn WallPass>, LawError> {
        crate::law::wall_of(&parse_params::<P>(params)?, context, name, nodes, open_at)
            .map_err(LawError::Invalid)
    }

    fn friction(&self, params: &str) -> Result<WallFriction, LawError> {
        parse_params::<P>(params)?.friction().map_err(invalid)
    }
}

/// Wall-law names → constructors.
#[derive(Default)]
pub struct WallLawRegistry {
    laws: Table<dyn WallLawEntry>,
}

static BUILTIN: LazyLock<WallLawRegistry> = LazyLock::new(WallLawRegistry::with_builtin);

impl WallLawRegistry {
    /// An empty registry.
    pub fn new() -> Self {
        Self::default()
    }

    /// The laws this workspace ships, under the names scenarios use
    /// ([`mpm_contact::params`]):
    ///
    /// - `PenaltyCoulomb(friction_angle[, c_t, slip_velocity])`;
    /// - `MomentumCoulomb(friction_angle)`;
    /// - `Smooth`, `Symmetry` (bilateral free slip) and `Rough`.
    ///
    /// Friction angles in degrees, `c_t` in N/m.
    pub fn with_builtin() -> Self {
        let mut r = Self::new();
        r.register::<PenaltyCoulombParams>("PenaltyCoulomb");
        r.register::<MomentumCoulombParams>("MomentumCoulomb");
        r.register::<SmoothParams>("Smooth");
        r.register::<SymmetryParams>("Symmetry");
        r.register::<RoughParams>("Rough");
        r
    }

    /// The shipped laws, built once and shared.
    pub fn builtin() -> &'static WallLawRegistry {
        &BUILTIN
    }

    /// Register `name` (as written in RON: `name(…)`, or `name` alone for
    /// a law without parameters) with its parameter type `P`. A later
    /// registration of the same name replaces the earlier one.
    pub fn register<P: WallLawParams>(&mut self, name: &str) {
        self.laws.insert(name, Box::new(Entry::<P>(PhantomData)));
    }

    /// The registered names, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.laws.names()
    }

    pub fn contains(&self, name: &str) -> bool {
        self.laws.get(name).is_some()
    }

    /// Build the wall `wall_name` of law `name` on `nodes` from the law's
    /// parameter text (`(friction_angle: 20.0)`, without the name; empty
    /// for a law written alone), a gate if `open_at` is given. `None` if
    /// `name` is unknown.
    pub fn wall(
        &self,
        name: &str,
        params: &str,
        context: &WallContext,
        wall_name: &str,
        nodes: Vec<WallNode>,
        open_at: Option<f64>,
    ) -> Option<Result<Box<dyn WallPass>, LawError>> {
        self.laws
            .get(name)
            .map(|e| e.wall(params, context, wall_name, nodes, open_at))
    }

    /// The friction law `name` with these parameters says it has
    /// ([`WallLawParams::friction`]: its angle is the one a silo's Janssen
    /// initial state assumes). `None` if `name` is unknown.
    pub fn friction(&self, name: &str, params: &str) -> Option<Result<WallFriction, LawError>> {
        self.laws.get(name).map(|e| e.friction(params))
    }

    /// The wall friction angle (°) law `name` with these parameters
    /// reports, for a silo's Janssen initial state (its
    /// [`WallFriction::angle`]). `None` if `name` is unknown.
    pub fn friction_angle(&self, name: &str, params: &str) -> Option<Result<f64, LawError>> {
        self.friction(name, params)
            .map(|f| f.map(WallFriction::angle))
    }
}

impl LawNames for WallLawRegistry {
    const KIND: &'static str = "wall law";
    const EXAMPLE: &'static str = "PenaltyCoulomb(friction_angle: 20.0)";
    fn law_names(&self) -> Vec<&str> {
        self.names().collect()
    }
}
