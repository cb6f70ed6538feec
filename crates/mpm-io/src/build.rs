//! Building a simulation from a parsed scenario: mesh, materials, bodies,
//! kinematic conditions, tractions and the time step. Every refusal is a
//! [`ScenarioError`] that says what to change; nothing here panics on user
//! input.

use std::path::{Path, PathBuf};

use mpm_constitutive::Sym3;
use mpm_core::{
    Axisymmetric, Damping, Kinematics, LostParticles, NodeConstraints, ParticleInit, PlaneStrain,
    Scheme, Simulation, Solver, SolverParams,
};
use mpm_mesh::polygon::{mesh_polygon, MeshOptions, PolygonDomain};
use mpm_mesh::structured::{rectangle, Diagonal};
use mpm_mesh::{Mesh, TriMesh, Vec2};

use crate::error::{location_of, shift, Location, ScenarioError};
use crate::fill::{seeds, shape_polygon};
use crate::registry::{LawError, MaterialRegistry};
use crate::scenario::*;

/// A scenario ready to run.
pub struct Built {
    pub solver: Box<dyn Solver>,
    /// The mesh, for `mesh.vtu` (the solver owns its own copy).
    pub mesh: TriMesh,
    pub t_end: f64,
    pub output: OutputSpec,
    /// What `mpm check` prints.
    pub info: BuildInfo,
}

/// Counts and figures of a built scenario.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BuildInfo {
    pub name: String,
    pub kinematics: &'static str,
    pub nodes: usize,
    pub cells: usize,
    pub min_angle_deg: f64,
    pub particles: usize,
    pub materials: Vec<String>,
    pub dt: f64,
    /// `h_min / c_max`: the Courant-1 limit.
    pub dt_stable: f64,
    pub steps: u64,
    pub particle_steps: f64,
    pub mass: f64,
}

/// Parse a scenario's text. Errors carry the line and column.
pub fn parse<'a>(text: &'a str, file: &Path) -> Result<Scenario<'a>, ScenarioError> {
    ron::Options::default()
        .from_str::<Scenario>(text)
        .map_err(|e| {
            ScenarioError::new(
                file,
                Some(Location {
                    line: e.span.start.line,
                    col: e.span.start.col,
                }),
                format!("{}", e.code),
            )
        })
}

/// Build what `scenario` (parsed from `text` of `file`) describes.
pub fn build(
    scenario: &Scenario,
    text: &str,
    file: &Path,
    registry: &MaterialRegistry,
) -> Result<Built, ScenarioError> {
    match scenario.kinematics {
        KinematicsKind::PlaneStrain => build_with::<PlaneStrain>(scenario, text, file, registry),
        KinematicsKind::Axisymmetric => build_with::<Axisymmetric>(scenario, text, file, registry),
    }
}

struct Ctx<'a> {
    text: &'a str,
    file: PathBuf,
}

impl Ctx<'_> {
    fn err(&self, message: impl Into<String>) -> ScenarioError {
        ScenarioError::new(&self.file, None, message)
    }

    fn err_at(&self, offset: usize, message: impl Into<String>) -> ScenarioError {
        ScenarioError::new(&self.file, Some(location_of(self.text, offset)), message)
    }

    /// Byte offset of a fragment borrowed from the text.
    fn offset_of(&self, fragment: &str) -> usize {
        (fragment.as_ptr() as usize).saturating_sub(self.text.as_ptr() as usize)
    }
}

fn build_with<K: Kinematics>(
    sc: &Scenario,
    text: &str,
    file: &Path,
    registry: &MaterialRegistry,
) -> Result<Built, ScenarioError> {
    let ctx = Ctx {
        text,
        file: file.to_path_buf(),
    };
    let mesh = build_mesh(&sc.mesh).map_err(|m| ctx.err(m))?;
    let solver_params = solver_params(&sc.solver, sc.gravity).map_err(|m| ctx.err(m))?;
    let constraints = constraints(&mesh, &sc.boundaries).map_err(|m| ctx.err(m))?;
    let mut sim = Simulation::<K, TriMesh>::new(mesh.clone(), solver_params, constraints)
        .map_err(|e| ctx.err(e.to_string()))?;

    // Materials, each a group.
    let mut densities = Vec::new();
    for (id, m) in sc.materials.iter().enumerate() {
        let raw = m.law.get_ron();
        if !(m.density.is_finite() && m.density > 0.0) {
            return Err(ctx.err_at(
                ctx.offset_of(raw),
                format!(
                    "material `{}`: density must be positive (got {} kg/m³); give the bulk density, e.g. 1500.0",
                    m.name, m.density
                ),
            ));
        }
        if sc.materials[..id].iter().any(|o| o.name == m.name) {
            return Err(ctx.err_at(
                ctx.offset_of(raw),
                format!("material `{}` is defined twice", m.name),
            ));
        }
        let group = law_group(&ctx, registry, raw, id as u32)?;
        sim.add_group(group);
        densities.push(m.density);
    }

    // Bodies.
    let mut seeded = 0usize;
    for (b, body) in sc.bodies.iter().enumerate() {
        let Some(mid) = sc.materials.iter().position(|m| m.name == body.material) else {
            let known: Vec<_> = sc.materials.iter().map(|m| m.name.as_str()).collect();
            return Err(ctx.err(format!(
                "body {b}: no material named `{}` (known: {})",
                body.material,
                known.join(", ")
            )));
        };
        check_fill(body.fill).map_err(|m| ctx.err(format!("body {b}: {m}")))?;
        if body.layers == 0 {
            return Err(ctx.err(format!("body {b}: `layers` must be at least 1")));
        }
        let poly = shape_polygon(&body.shape);
        if poly.len() < 3 {
            return Err(ctx.err(format!("body {b}: a shape needs at least three points")));
        }
        let seeds = seeds(&mesh, &poly, body.fill);
        if seeds.is_empty() {
            return Err(ctx.err(format!(
                "body {b}: its shape holds no particle; check the shape against the mesh and the fill"
            )));
        }
        let (ymin, ymax) = poly
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        let rho = densities[mid];
        let inits: Vec<ParticleInit> = seeds
            .iter()
            .map(|s| {
                let volume = K::volume_of_area(s.area, s.position);
                let layer = (((s.position.y - ymin) / (ymax - ymin)) * body.layers as f64)
                    .floor()
                    .clamp(0.0, (body.layers - 1) as f64) as u32;
                ParticleInit {
                    position: s.position,
                    velocity: initial_velocity(body.velocity, s.position),
                    mass: rho * volume,
                    volume,
                    stress: Sym3::ZERO,
                    layer,
                }
            })
            .collect();
        seeded += inits.len();
        sim.add_particles(mid, &inits)
            .map_err(|e| ctx.err(format!("body {b}: {e}")))?;
    }
    if seeded == 0 {
        return Err(ctx.err("the scenario has no particles: add a body"));
    }

    // Surface tractions.
    if !sc.tractions.is_empty() {
        let forces = traction_forces::<K>(&mesh, &sc.tractions).map_err(|m| ctx.err(m))?;
        sim.set_external_forces(forces);
    }

    // Time step.
    let dt_stable = sim.stable_dt(1.0);
    let dt = match sc.time.dt {
        DtSpec::Courant(c) => {
            if !(c > 0.0 && c <= 1.0) {
                return Err(ctx.err(format!(
                    "time.dt: the Courant number must lie in (0, 1] (got {c}); 0.1–0.5 is usual"
                )));
            }
            c * dt_stable
        }
        DtSpec::Fixed(dt) => {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(ctx.err(format!(
                    "time.dt: the time step must be positive (got {dt} s)"
                )));
            }
            if dt > dt_stable && !sc.time.allow_unstable_dt {
                return Err(ctx.err(format!(
                    "time.dt = {dt:.4e} s is above the stable limit h_min/c = {dt_stable:.4e} s \
                     (h_min = {:.4e} m, c = {:.4e} m/s); use a smaller dt or Courant(0.5), \
                     or set `allow_unstable_dt: true` to run anyway",
                    mesh.min_height(),
                    sim.max_wave_speed()
                )));
            }
            dt
        }
    };
    if !(sc.time.t_end.is_finite() && sc.time.t_end > 0.0) {
        return Err(ctx.err(format!(
            "time.t_end must be positive (got {} s)",
            sc.time.t_end
        )));
    }
    sim.set_dt(dt);

    let stats = mesh.stats();
    let steps = (sc.time.t_end / dt - 1e-9).ceil().max(1.0) as u64;
    let particles = sim.particle_count();
    let info = BuildInfo {
        name: sc.name.clone(),
        kinematics: K::NAME,
        nodes: stats.nodes,
        cells: stats.cells,
        min_angle_deg: stats.min_angle_deg,
        particles,
        materials: sim
            .groups()
            .iter()
            .zip(&sc.materials)
            .map(|(g, m)| {
                format!(
                    "{} ({}, {} particles)",
                    m.name,
                    g.law_name(),
                    g.particles().len()
                )
            })
            .collect(),
        dt,
        dt_stable,
        steps,
        particle_steps: steps as f64 * particles as f64,
        mass: sim.observe().mass,
    };
    Ok(Built {
        solver: Box::new(sim),
        mesh,
        t_end: sc.time.t_end,
        output: sc.output,
        info,
    })
}

/// Split `Name(params…)` and build the group from the registry.
fn law_group(
    ctx: &Ctx,
    registry: &MaterialRegistry,
    raw: &str,
    id: u32,
) -> Result<Box<dyn mpm_core::MaterialGroup>, ScenarioError> {
    let trimmed = raw.trim_start();
    let start = ctx.offset_of(trimmed);
    let name_len = trimmed
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(trimmed.len());
    let name = &trimmed[..name_len];
    let params = &trimmed[name_len..];
    let known = || registry.names().collect::<Vec<_>>().join(", ");
    if name.is_empty() {
        return Err(ctx.err_at(
            start,
            format!(
                "expected a law such as `LinearElastic(young: 1e6, poisson: 0.3)`; known laws: {}",
                known()
            ),
        ));
    }
    match registry.group(name, params, id) {
        None => Err(ctx.err_at(
            start,
            format!("unknown law `{name}`; known laws: {}", known()),
        )),
        Some(Ok(g)) => Ok(g),
        Some(Err(LawError::Parse(e))) => {
            let at = shift(location_of(ctx.text, ctx.offset_of(params)), e.span.start);
            Err(ScenarioError::new(
                &ctx.file,
                Some(at),
                format!("in `{name}`: {}", e.code),
            ))
        }
        Some(Err(LawError::Invalid(m))) => Err(ctx.err_at(start, format!("`{name}`: {m}"))),
    }
}

fn build_mesh(spec: &MeshSpec) -> Result<TriMesh, String> {
    let pt = |p: &Point| Vec2::new(p.0, p.1);
    match spec {
        MeshSpec::Structured {
            x,
            y,
            cells,
            diagonal,
        } => {
            let d = match diagonal {
                DiagonalKind::Right => Diagonal::Right,
                DiagonalKind::Left => Diagonal::Left,
                DiagonalKind::Alternating => Diagonal::Alternating,
                DiagonalKind::Crossed => Diagonal::Crossed,
            };
            rectangle(x.0, y.0, x.1, y.1, cells.0, cells.1, d).map_err(|e| format!("mesh: {e}"))
        }
        MeshSpec::Polygon {
            outline,
            holes,
            constraints,
            size,
            min_angle,
        } => {
            let domain = PolygonDomain {
                outline: outline.iter().map(pt).collect(),
                holes: holes.iter().map(|h| h.iter().map(pt).collect()).collect(),
                constraints: constraints
                    .iter()
                    .map(|c| c.iter().map(pt).collect())
                    .collect(),
            };
            mesh_polygon(
                &domain,
                &MeshOptions {
                    target_size: *size,
                    min_angle_deg: *min_angle,
                },
            )
            .map_err(|e| format!("mesh: {e}"))
        }
    }
}

fn solver_params(s: &SolverSpec, gravity: Point) -> Result<SolverParams, String> {
    if !(0.0..=1.0).contains(&s.flip) {
        return Err(format!(
            "solver.flip must lie in [0, 1] (got {}): 0 is PIC, 1 is FLIP",
            s.flip
        ));
    }
    if !(s.mass_cutoff >= 0.0 && s.mass_cutoff < 1.0) {
        return Err(format!(
            "solver.mass_cutoff must lie in [0, 1) (got {})",
            s.mass_cutoff
        ));
    }
    let damping = match s.damping {
        DampingSpec::None => Damping::None,
        DampingSpec::Local(a) if (0.0..1.0).contains(&a) => Damping::Local { alpha: a },
        DampingSpec::Local(a) => {
            return Err(format!(
                "solver.damping: Local(α) needs 0 ≤ α < 1 (got {a})"
            ))
        }
        DampingSpec::Viscous(c) if c >= 0.0 && c.is_finite() => Damping::Viscous { coefficient: c },
        DampingSpec::Viscous(c) => {
            return Err(format!(
                "solver.damping: Viscous(c) needs c ≥ 0 in 1/s (got {c})"
            ))
        }
    };
    Ok(SolverParams {
        dt: 1.0, // set once the wave speed is known
        gravity: Vec2::new(gravity.0, gravity.1),
        scheme: match s.scheme {
            SchemeKind::Usl => Scheme::Usl,
            SchemeKind::Musl => Scheme::Musl,
        },
        flip: s.flip,
        relative_mass_cutoff: s.mass_cutoff,
        damping,
        damping_until: s.damping_until.unwrap_or(f64::INFINITY),
        lost_particles: match s.lost_particles {
            LostKind::Error => LostParticles::Error,
            LostKind::Remove => LostParticles::Remove,
        },
    })
}

fn check_fill(fill: FillSpec) -> Result<(), String> {
    match fill {
        FillSpec::PerElement(n) if n == 0 || n > 10 => Err(format!(
            "PerElement({n}): give 1 to 10 (n² particles per element; 2 is the seed's 4 per element)"
        )),
        FillSpec::Spacing(h) if !(h.is_finite() && h > 0.0) => {
            Err(format!("Spacing({h}): the particle spacing must be positive (m)"))
        }
        _ => Ok(()),
    }
}

fn initial_velocity(v: VelocitySpec, x: Vec2) -> Vec2 {
    match v {
        VelocitySpec::Rest => Vec2::zeros(),
        VelocitySpec::Rigid {
            translation,
            angular,
            centre,
        } => {
            let r = x - Vec2::new(centre.0, centre.1);
            Vec2::new(translation.0 - angular * r.y, translation.1 + angular * r.x)
        }
        VelocitySpec::AxialSine {
            amplitude,
            wavenumber,
        } => Vec2::new(amplitude * (wavenumber * x.x).sin(), 0.0),
    }
}

/// A tolerance for matching nodes to regions: a millionth of the mesh size.
fn tolerance(mesh: &TriMesh) -> f64 {
    let (lo, hi) = mesh.bounding_box();
    1e-6 * (hi - lo).norm()
}

fn in_region(r: &Region, x: Vec2, tol: f64) -> bool {
    match *r {
        Region::X(v) => (x.x - v).abs() <= tol,
        Region::Y(v) => (x.y - v).abs() <= tol,
        Region::Box { min, max } => {
            x.x >= min.0 - tol && x.x <= max.0 + tol && x.y >= min.1 - tol && x.y <= max.1 + tol
        }
        Region::Segment { a, b } => {
            let (a, b) = (Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
            let d = b - a;
            let t = ((x - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (a + d * t - x).norm() <= tol
        }
        Region::Circle { centre, radius } => {
            ((x - Vec2::new(centre.0, centre.1)).norm() - radius).abs() <= tol.max(1e-9 * radius)
        }
    }
}

fn constraints(mesh: &TriMesh, specs: &[BoundarySpec]) -> Result<NodeConstraints, String> {
    let tol = tolerance(mesh);
    let mut c = NodeConstraints::new(mesh.node_count());
    for (k, b) in specs.iter().enumerate() {
        let mut hit = 0;
        for (i, x) in mesh.nodes().iter().enumerate() {
            if in_region(&b.at, *x, tol) {
                hit += 1;
                match b.condition {
                    Condition::Fixed => c.fix(i),
                    Condition::FixX => c.fix_x(i),
                    Condition::FixY => c.fix_y(i),
                }
            }
        }
        if hit == 0 {
            return Err(format!(
                "boundaries[{k}]: {:?} matches no mesh node; check it against the mesh",
                b.at
            ));
        }
    }
    Ok(c)
}

fn traction_forces<K: Kinematics>(
    mesh: &TriMesh,
    specs: &[TractionSpec],
) -> Result<Vec<Vec2>, String> {
    let tol = tolerance(mesh);
    let nodes = mesh.nodes();
    let mut f = vec![Vec2::zeros(); mesh.node_count()];
    for (k, t) in specs.iter().enumerate() {
        let on = match t {
            TractionSpec::Pressure { on, .. } | TractionSpec::Vector { on, .. } => on,
        };
        let mut hit = 0;
        for &[a, b] in mesh.boundary_edges() {
            let (xa, xb) = (nodes[a as usize], nodes[b as usize]);
            if !(in_region(on, xa, tol) && in_region(on, xb, tol)) {
                continue;
            }
            hit += 1;
            let traction = match *t {
                TractionSpec::Pressure { pressure, .. } => {
                    -mpm_core::traction::outward_normal(xa, xb) * pressure
                }
                TractionSpec::Vector { traction, .. } => Vec2::new(traction.0, traction.1),
            };
            mpm_core::traction::add_edge_traction::<K>(&mut f, nodes, [a, b], traction);
        }
        if hit == 0 {
            return Err(format!(
                "tractions[{k}]: {on:?} contains no boundary edge of the mesh; check it against the mesh"
            ));
        }
    }
    Ok(f)
}
