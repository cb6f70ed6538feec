//! The parts of a scenario after a silo (if any) has been expanded, each
//! with the key path it comes from (where its errors point) and the name
//! a refusal gives it in the scenario's words: `walls[0] \`side\``, `the
//! silo's wall \`left\``, `mesh.holes[1]`, `silo.inserts[0]`
//! (docs/architecture.md, "Errors").

use mpm_core::{Kinematics, LostParticles};
use mpm_mesh::{DomainPart, Vec2};

use crate::coords::points;
use crate::error::BuildError;
use crate::key_path;
use crate::locate::{Key, KeyPath};
use crate::scenario::{BodySpec, MeshSpec, OutletSpec, Point, Scenario, WallSpec};
use crate::silo::Mouth;

pub(crate) struct Scene<'a> {
    pub mesh: MeshSpec,
    /// `mesh`, or `silo` for the mesh a silo makes.
    pub mesh_at: KeyPath,
    /// A polygon mesh's outline: where it is written and what it is
    /// called (`mesh.outline`, or the outline a silo makes).
    pub outline: (KeyPath, String),
    /// Where each hole of a polygon mesh comes from (`mesh.holes[k]`,
    /// `silo.inserts[k]`).
    pub holes_at: Vec<KeyPath>,
    /// Where each of a polygon mesh's own constraints comes from
    /// (`mesh.constraints[k]`, or `silo` for the outlet's line); walls and
    /// partitions follow them as constraints.
    pub constraints_at: Vec<KeyPath>,
    /// Holes a body may cover (the material flows round them): a polygon
    /// mesh's holes, a silo's inserts.
    pub voids: Vec<Vec<Vec2>>,
    /// Each wall and where its geometry is written (`walls[k].path`, or
    /// the part of the silo that makes it).
    pub walls: Vec<(WallSpec<'a>, KeyPath)>,
    pub partitions: Vec<(Vec<Point>, KeyPath)>,
    /// Each body and its entry (`bodies[k]`, or `silo.fill`).
    pub bodies: Vec<(BodySpec, KeyPath)>,
    /// The scenario's `outlet`, or the silo's outlets.
    pub outlets: Vec<OutletSpec>,
    /// `outlet`, or `silo` for the outlets a silo makes.
    pub outlet_at: KeyPath,
    pub lost_particles: Option<LostParticles>,
    /// A silo's outlets' mouths and gates (`silo::Expanded::mouths`).
    pub mouths: Vec<Mouth>,
}

/// What a refusal calls wall `w`, drawn by what `at` names: `walls[k]
/// \`name\`` for a wall the scenario writes, `the silo's wall \`name\``
/// for one a silo makes.
pub(crate) fn wall_name(w: &WallSpec, at: &KeyPath) -> String {
    match at.keys() {
        [Key::Field("walls"), Key::Index(k), ..] => format!("walls[{k}] `{}`", w.name),
        _ => format!("the silo's wall `{}`", w.name),
    }
}

impl Scene<'_> {
    /// Where a part of the polygon mesh is written and what it is called.
    pub(crate) fn part(&self, part: DomainPart) -> (KeyPath, String) {
        let named = |at: &KeyPath| (at.clone(), at.to_string());
        match part {
            DomainPart::Outline => self.outline.clone(),
            DomainPart::Hole(k) => self
                .holes_at
                .get(k)
                .map_or_else(|| named(&self.mesh_at), named),
            DomainPart::Constraint(k) => {
                let own = self.constraints_at.len();
                let walls = self.walls.len();
                if let Some(at) = self.constraints_at.get(k) {
                    if at.keys().first() == Some(&Key::Field("silo")) {
                        (at.clone(), "the outlet's line".into())
                    } else {
                        named(at)
                    }
                } else if let Some((w, at)) = self.walls.get(k - own) {
                    (at.clone(), wall_name(w, at))
                } else {
                    self.partitions
                        .get(k - own - walls)
                        .map_or_else(|| named(&self.mesh_at), |(_, at)| named(at))
                }
            }
        }
    }
}

/// The scene of `sc`; `silo_wall_friction`: the friction angle the silo's
/// wall law reports.
pub(crate) fn scene<'a, K: Kinematics>(
    sc: &Scenario<'a>,
    silo_wall_friction: Option<f64>,
) -> Result<Scene<'a>, BuildError> {
    let entries = |name: &'static str, n: usize| (0..n).map(move |k| key_path![name, k]);
    let own = |mesh: MeshSpec| {
        let (holes, constraints) = match &mesh {
            MeshSpec::Polygon {
                holes, constraints, ..
            } => (holes.clone(), constraints.len()),
            _ => (Vec::new(), 0),
        };
        Scene {
            outline: (key_path!["mesh", "outline"], "mesh.outline".into()),
            holes_at: (0..holes.len())
                .map(|k| key_path!["mesh", "holes", k])
                .collect(),
            constraints_at: (0..constraints)
                .map(|k| key_path!["mesh", "constraints", k])
                .collect(),
            voids: holes.iter().map(|h| points(h)).collect(),
            mesh,
            mesh_at: key_path!["mesh"],
            walls: sc
                .walls
                .iter()
                .cloned()
                .zip(entries("walls", sc.walls.len()).map(|at| at.join("path")))
                .collect(),
            partitions: sc
                .partitions
                .iter()
                .cloned()
                .zip(entries("partitions", sc.partitions.len()))
                .collect(),
            bodies: sc
                .bodies
                .iter()
                .cloned()
                .zip(entries("bodies", sc.bodies.len()))
                .collect(),
            outlets: sc.outlet.into_iter().collect(),
            outlet_at: key_path!["outlet"],
            lost_particles: None,
            mouths: Vec::new(),
        }
    };
    let scene = match (&sc.silo, &sc.mesh) {
        (Some(_), Some(_)) => Err(BuildError::at(
            key_path!["mesh"],
            "give either `silo` or `mesh`: a silo makes its own mesh",
        )),
        (None, None) => Err(BuildError::at(
            KeyPath::root(),
            "the scenario needs a `mesh` (or a `silo`)",
        )),
        (None, Some(mesh)) => Ok(own(mesh.clone())),
        (Some(silo), None) => {
            if sc.outlet.is_some() {
                return Err(BuildError::at(
                    key_path!["outlet"],
                    "a silo makes its own outlet: remove `outlet`",
                ));
            }
            let e = crate::silo::expand::<K>(silo, silo_wall_friction)?;
            let mut scene = own(e.mesh);
            scene.mesh_at = key_path!["silo"];
            scene.outline = (
                key_path!["silo"],
                "the silo's outline (from half_width, height, outlet, hopper, catch_depth and \
                 the inserts on the axis)"
                    .into(),
            );
            scene.holes_at = e.holes_at;
            scene.constraints_at = vec![key_path!["silo"]; scene.constraints_at.len()];
            scene.voids = e.voids.iter().map(|v| points(v)).collect();
            scene.walls.splice(0..0, e.walls);
            scene.partitions.extend(e.partitions);
            if let Some(body) = e.body {
                scene.bodies.insert(0, (body, key_path!["silo", "fill"]));
            }
            scene.outlets = e.outlets;
            scene.outlet_at = key_path!["silo"];
            scene.lost_particles = Some(LostParticles::Remove);
            scene.mouths = e.mouths;
            Ok(scene)
        }
    }?;
    check_wall_names(&scene)?;
    Ok(scene)
}

/// The walls' names tell them apart in `wall_tractions.csv` and
/// `geometry.json`: a wall the scenario writes may not take the name of
/// an earlier one, of a wall the silo makes or of the outlet's gate
/// (issue 34 item 2).
fn check_wall_names(scene: &Scene) -> Result<(), BuildError> {
    let gates: Vec<String> = crate::silo::gates(&scene.mouths).map(|(n, ..)| n).collect();
    for (i, (w, at)) in scene.walls.iter().enumerate() {
        let [Key::Field("walls"), Key::Index(k), ..] = at.keys() else {
            continue;
        };
        let taken = match scene.walls[..i].iter().find(|(o, _)| o.name == w.name) {
            Some((o, o_at)) => Some(wall_name(o, o_at)),
            None if gates.contains(&w.name) => Some("the silo's outlet gate".into()),
            None => None,
        };
        if let Some(other) = taken {
            return Err(BuildError::at(
                key_path!["walls", *k, "name"],
                format!(
                    "{}: {other} has that name already; give each wall a name of its own \
                     (wall_tractions.csv and geometry.json tell the walls apart by it)",
                    wall_name(w, at)
                ),
            ));
        }
    }
    Ok(())
}
