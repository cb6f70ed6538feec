//! Building a scenario's walls: each wall's nodes on the mesh
//! ([`mpm_contact::wall_nodes()`]) with its contact law from the
//! [`WallLawRegistry`], the outlet's gate, and the friction angle a silo's
//! wall law reports for Janssen's initial state. Law errors are placed in
//! the file at the wall's `law:` (or the silo's `wall:`), as material laws'
//! are ([`crate::registry::resolve`]); geometry errors name the wall and
//! point at what draws it (its `path`, or the part of a silo that makes
//! it), as does an error of a law no scenario writes (a half silo's
//! symmetry line).

use std::marker::PhantomData;
use std::path::Path;

use mpm_contact::{WallContext, WallError, WallFriction, WallPass};
use mpm_core::Kinematics;
use mpm_mesh::{TriMesh, Vec2};

use crate::coords::{points, tolerance};
use crate::error::{BuildError, ErrorKind, ScenarioError};
use crate::geometry_checks::short;
use crate::key_path;
use crate::law::WallLaw;
use crate::law_lookup::resolve;
use crate::locate::KeyPath;
use crate::scenario::{Point, WallSpec};
use crate::scene::wall_name;
use crate::silo::SiloSpec;
use crate::wall_laws::WallLawRegistry;

/// What every wall of one scenario is built with, for kinematics `K`.
pub(crate) struct Walls<'a, K> {
    mesh: &'a TriMesh,
    laws: &'a WallLawRegistry,
    context: WallContext,
    text: &'a str,
    file: &'a Path,
    _kinematics: PhantomData<K>,
}

impl<'a, K: Kinematics> Walls<'a, K> {
    /// Walls on `mesh` with laws from `laws`, for the time step `dt` and
    /// material of bulk density `density` (for the typical node mass),
    /// written in `text` of `file`.
    pub(crate) fn new(
        mesh: &'a TriMesh,
        density: f64,
        dt: f64,
        laws: &'a WallLawRegistry,
        text: &'a str,
        file: &'a Path,
    ) -> Self {
        Walls {
            mesh,
            laws,
            context: WallContext::on::<K>(mesh, density, dt),
            text,
            file,
            _kinematics: PhantomData,
        }
    }

    /// Wall `k` of the scene, drawn by what `at` names: its nodes on the
    /// mesh and its contact law.
    pub(crate) fn build_wall(
        &self,
        w: &WallSpec,
        at: &KeyPath,
    ) -> Result<Box<dyn WallPass>, BuildError> {
        let name = wall_name(w, at);
        let geometry = |m: String| BuildError::at(at.clone(), m).about(&name);
        if w.path.len() < 2 {
            return Err(geometry("a wall needs at least two points".into()));
        }
        let nodes = mpm_contact::wall_nodes::<K>(self.mesh, &points(&w.path), tolerance(self.mesh))
            .map_err(|e| geometry(in_scenario_words(e)))?;
        let raw = match &w.law {
            WallLaw::Ron(raw) => raw.get_ron(),
            WallLaw::Given(law) => {
                return law
                    .wall(&self.context, &w.name, nodes, w.open_at)
                    .map_err(|m| {
                        let e = ScenarioError::new(
                            self.file,
                            None,
                            format!("`{}`: {m}", law.law_name()),
                        );
                        BuildError::Placed(e.of_kind(ErrorKind::LawParameters)).about(&name)
                    })
            }
        };
        resolve(self.laws, self.text, self.file, raw, |law, params| {
            self.laws
                .wall(law, params, &self.context, &w.name, nodes, w.open_at)
        })
        .map_err(|e| {
            match e.location {
                Some(_) => BuildError::Placed(e),
                None => BuildError::at(at.clone(), e.message),
            }
            .about(&name)
        })
    }

    /// A gate across the outlet: the mesh nodes on the segment `a → b` (an
    /// interior line of the mesh) act as a smooth floor for the material
    /// above until `switches[0]`, and again from `switches[1]` to
    /// `switches[2]`, … (a silo's `gate` or `gate_open_at`, where errors
    /// point).
    pub(crate) fn gate(
        &self,
        name: &str,
        a: Point,
        b: Point,
        switches: Vec<f64>,
    ) -> Result<Box<dyn WallPass>, BuildError> {
        let ends = (Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
        let gate = mpm_contact::gate::<K>(self.mesh, name, ends, tolerance(self.mesh), switches)
            .map_err(|e| {
                BuildError::at(
                    key_path!["silo", "gate_open_at"],
                    format!("the outlet's gate meets no mesh edge: {e}"),
                )
            })?;
        Ok(Box::new(gate))
    }
}

/// Why a wall's path is not on the mesh, in the scenario's words (no
/// tolerance to raise, no function to call).
fn in_scenario_words(e: WallError) -> String {
    let along = "a wall must run along the mesh's boundary (the outline, a hole's outline, or a \
                 partition); check its points against the mesh";
    match e {
        WallError::NoBoundaryEdges { x0, y0, x1, y1, .. } => format!(
            "no boundary edge of the mesh lies on its path from ({}, {}) to ({}, {}): {along}",
            short(x0),
            short(y0),
            short(x1),
            short(y1)
        ),
        WallError::PartlyOffBoundary {
            segment,
            x0,
            y0,
            x1,
            y1,
            length,
            covered,
        } => format!(
            "the segment {segment} of its path, ({}, {})–({}, {}), lies on the mesh's boundary \
             over {} m of its {} m: {along}",
            short(x0),
            short(y0),
            short(x1),
            short(y1),
            short(covered),
            short(length)
        ),
        WallError::NonFinitePoint { index, x, y } => {
            format!("point {index} ({x}, {y}) of its path is not a finite number")
        }
        other => other.to_string(),
    }
}

/// The friction the law of `silo`'s `wall:` says it has (its angle the
/// one Janssen's initial state assumes; `None` without a silo), with
/// errors placed at that law in `text` of `file`.
pub(crate) fn silo_wall_friction(
    silo: Option<&SiloSpec>,
    laws: &WallLawRegistry,
    text: &str,
    file: &Path,
) -> Result<Option<WallFriction>, ScenarioError> {
    let Some(silo) = silo else {
        return Ok(None);
    };
    let raw = match &silo.wall {
        WallLaw::Ron(raw) => raw.get_ron(),
        WallLaw::Given(law) => {
            return law.friction().map(Some).map_err(|m| {
                ScenarioError::new(file, None, format!("silo.wall: `{}`: {m}", law.law_name()))
                    .of_kind(ErrorKind::LawParameters)
            })
        }
    };
    resolve(laws, text, file, raw, |law, params| {
        laws.friction(law, params)
    })
    .map(Some)
    .map_err(|mut e| {
        e.message = format!("silo.wall: {}", e.message);
        e
    })
}
