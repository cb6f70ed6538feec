//! Scenes assembled in Rust: [`SceneBuilder`] puts together what a scenario
//! file describes — the mesh, materials with laws given by value (a user's
//! own [`Material`]), bodies, walls with their laws, outlets, a silo, the
//! solver and the time — with no RON text, and builds it through the same
//! [`crate::build()`] a scenario file goes through, so a scene built here and
//! the same scene written in RON run bit for bit alike (the test
//! `examples/rust-only/tests`). [`run_in_memory`] steps a built scene with
//! an observer and writes no file; [`crate::run()`] writes the usual files.
//!
//! ```no_run
//! use mpm_io::prelude::*;
//!
//! let sand = DruckerPragerParams { young: 1e6, poisson: 0.3, friction_angle: 30.0 }
//!     .build()
//!     .unwrap();
//! let wall = PenaltyCoulombParams::new(20.0);
//! let mut built = SceneBuilder::plane("a bin")
//!     .mesh(MeshSpec::polygon(vec![(-0.5, 0.0), (0.5, 0.0), (0.5, 1.0), (-0.5, 1.0)], 0.05))
//!     .material("sand", 1500.0, sand)
//!     .body(BodySpec::new("sand", ShapeSpec::Rectangle { x: (-0.5, 0.5), y: (0.0, 0.8) }, FillSpec::PerElement(2)))
//!     .wall("bin", vec![(-0.5, 1.0), (-0.5, 0.0), (0.5, 0.0), (0.5, 1.0)], wall)
//!     .time(0.1, DtSpec::Courant(0.5))
//!     .build()
//!     .unwrap();
//! run_in_memory(&mut built, &mut |p, solver| {
//!     if p.step % 100 == 0 {
//!         println!("t = {:.3} s: {} particles", p.time, solver.particle_count());
//!     }
//!     std::ops::ControlFlow::Continue(())
//! })
//! .unwrap();
//! ```

use std::ops::ControlFlow;
use std::path::Path;

use mpm_constitutive::Material;
use mpm_contact::WallLawParams;
use mpm_core::{Solver, StepError};

use crate::build::Built;
use crate::error::ScenarioError;
use crate::law::{MaterialLaw, WallLaw};
use crate::registry::{Laws, Registries};
use crate::run::Progress;
use crate::scenario::{
    BodySpec, DtSpec, FillSpec, InitialStress, KinematicsKind, MaterialSpec, MeshSpec, OutletSpec,
    OutputSpec, Point, ReferenceSpec, Scenario, ShapeSpec, SolverPreset, SolverSpec, TimeSpec,
    VelocitySpec, WallSpec,
};
use crate::silo::SiloSpec;

/// The name errors of a scene built in Rust give as its file.
pub const BUILT_IN_RUST: &str = "scene built in Rust";

/// A scene assembled in code: the [`Scenario`] a scenario file would
/// parse to, with its laws given by value. Each method sets or adds one
/// part and returns the builder; [`SceneBuilder::build`] checks and builds
/// it as a scenario file is (errors name the part by its place in the
/// scenario, `bodies[0]`, `walls[1] \`left\``).
pub struct SceneBuilder<'a> {
    scenario: Scenario<'a>,
}

impl<'a> SceneBuilder<'a> {
    /// An empty scene of `kinematics`, named `name`: gravity −9.81 m/s²
    /// along `y`, the solver's `Silo` preset, `t_end` 1 s with the step
    /// `Courant(0.5)`, the default output.
    pub fn new(name: &str, kinematics: KinematicsKind) -> Self {
        SceneBuilder {
            scenario: Scenario {
                name: name.into(),
                kinematics,
                gravity: (0.0, -9.81),
                allow_strong_gravity: false,
                mesh: None,
                silo: None,
                materials: Vec::new(),
                bodies: Vec::new(),
                boundaries: Vec::new(),
                tractions: Vec::new(),
                walls: Vec::new(),
                partitions: Vec::new(),
                outlet: None,
                sources: Vec::new(),
                reference: None,
                solver: SolverSpec::default(),
                time: TimeSpec {
                    t_end: 1.0,
                    dt: DtSpec::Courant(0.5),
                    allow_unstable_dt: false,
                },
                output: OutputSpec::default(),
            },
        }
    }

    /// A builder that starts from `scenario` (a scenario file's, parsed
    /// with [`crate::parse()`], to change in code).
    pub fn from_scenario(scenario: Scenario<'a>) -> Self {
        SceneBuilder { scenario }
    }

    /// [`SceneBuilder::new`] in plane strain.
    pub fn plane(name: &str) -> Self {
        Self::new(name, KinematicsKind::PlaneStrain)
    }

    /// [`SceneBuilder::new`] in axisymmetry (`x` the radius).
    pub fn axisymmetric(name: &str) -> Self {
        Self::new(name, KinematicsKind::Axisymmetric)
    }

    /// The computational mesh ([`MeshSpec::polygon`], a structured grid,
    /// a Gmsh file); a silo makes its own.
    pub fn mesh(mut self, mesh: MeshSpec) -> Self {
        self.scenario.mesh = Some(mesh);
        self
    }

    /// The body force per unit mass (m/s²).
    pub fn gravity(mut self, gravity: Point) -> Self {
        self.scenario.gravity = gravity;
        self
    }

    /// Add material `name` of bulk density `density` (kg/m³) and law
    /// `law`, by value; bodies name it.
    pub fn material(mut self, name: &str, density: f64, law: impl Material + Clone) -> Self {
        self.scenario.materials.push(MaterialSpec {
            name: name.into(),
            density,
            law: MaterialLaw::given(law),
        });
        self
    }

    /// Add a body: a shape of one material, filled with particles.
    pub fn body(mut self, body: BodySpec) -> Self {
        self.scenario.bodies.push(body);
        self
    }

    /// Add wall `name` along `path` (on the mesh's boundary) with the
    /// contact law of parameters `law` (e.g.
    /// [`mpm_contact::params::PenaltyCoulombParams`]).
    pub fn wall(self, name: &str, path: Vec<Point>, law: impl WallLawParams + Send + Sync) -> Self {
        self.gate(name, path, law, None)
    }

    /// [`SceneBuilder::wall`] that opens (stops acting) at `open_at` (s)
    /// if given.
    pub fn gate(
        mut self,
        name: &str,
        path: Vec<Point>,
        law: impl WallLawParams + Send + Sync,
        open_at: Option<f64>,
    ) -> Self {
        self.scenario.walls.push(WallSpec {
            name: name.into(),
            path,
            law: WallLaw::given(law),
            open_at,
        });
        self
    }

    /// Add a thin interior wall with material on both sides (the mesh is
    /// split along it; give it a wall too).
    pub fn partition(mut self, path: Vec<Point>) -> Self {
        self.scenario.partitions.push(path);
        self
    }

    /// The outlet: where particles leave as discharge.
    pub fn outlet(mut self, outlet: OutletSpec) -> Self {
        self.scenario.outlet = Some(outlet);
        self
    }

    /// A silo built from a few numbers ([`SiloSpec`]): its mesh, walls,
    /// outlets and fill; its `wall` law given with [`WallLaw::given`].
    pub fn silo(mut self, silo: SiloSpec<'a>) -> Self {
        self.scenario.silo = Some(silo);
        self
    }

    /// The solver's settings ([`SolverSpec::silo`], [`SolverSpec::seed`],
    /// or either with fields changed).
    pub fn solver(mut self, solver: SolverSpec) -> Self {
        self.scenario.solver = solver;
        self
    }

    /// Run to `t_end` (s) with the step `dt`.
    pub fn time(mut self, t_end: f64, dt: DtSpec) -> Self {
        self.scenario.time.t_end = t_end;
        self.scenario.time.dt = dt;
        self
    }

    /// What a run writes, and how often ([`crate::run()`]).
    pub fn output(mut self, output: OutputSpec) -> Self {
        self.scenario.output = output;
        self
    }

    /// Figures to compare the run with in its report.
    pub fn reference(mut self, reference: ReferenceSpec) -> Self {
        self.scenario.reference = Some(reference);
        self
    }

    /// The scenario so far, to change what no method sets (boundary
    /// conditions, tractions, sources, a fixed step above the stable
    /// limit, …).
    pub fn scenario_mut(&mut self) -> &mut Scenario<'a> {
        &mut self.scenario
    }

    /// The scenario so far.
    pub fn scenario(&self) -> &Scenario<'a> {
        &self.scenario
    }

    /// Check and build the scene, with the shipped laws for any law
    /// written in RON (a silo's symmetry line, a scenario file's laws).
    pub fn build(&self) -> Result<Built, ScenarioError> {
        self.build_with(&Registries::with_builtin())
    }

    /// [`SceneBuilder::build`] with `registry`'s laws.
    pub fn build_with(&self, registry: &dyn Laws) -> Result<Built, ScenarioError> {
        crate::build(&self.scenario, "", Path::new(BUILT_IN_RUST), registry)
    }
}

impl SolverSpec {
    /// The settings the shipped silos run with (the default): MUSL, FLIP,
    /// the nodal average of the volumetric strain, the density floor at
    /// half the initial density, linear shape functions, wall ends held.
    pub fn silo() -> Self {
        SolverSpec::default()
    }

    /// The seed's settings: USL, PIC, the element's volumetric strain, no
    /// density floor.
    pub fn seed() -> Self {
        SolverSpec {
            preset: SolverPreset::Seed,
            ..SolverSpec::default()
        }
    }
}

impl MeshSpec {
    /// A polygon `outline` triangulated to the element size `size` (m),
    /// no holes or interior lines, a minimum angle of 25°, the boundary
    /// refined as the triangulation needs.
    pub fn polygon(outline: Vec<Point>, size: f64) -> Self {
        MeshSpec::Polygon {
            outline,
            holes: Vec::new(),
            constraints: Vec::new(),
            size,
            min_angle: 25.0,
            even_boundary: false,
        }
    }
}

impl BodySpec {
    /// A body of `material` in `shape`, filled by `fill`, at rest, stress
    /// free, one layer.
    pub fn new(material: &str, shape: ShapeSpec, fill: FillSpec) -> Self {
        BodySpec {
            material: material.into(),
            shape,
            fill,
            velocity: VelocitySpec::Rest,
            layers: 1,
            stress: InitialStress::Zero,
        }
    }
}

impl OutletSpec {
    /// An outlet box from `min` to `max`: particles in it are discharged;
    /// the flow rate over a 0.1 s window, its mean over the second half
    /// of the run, no symmetry factor, no Beverloo opening.
    pub fn new(min: Point, max: Point) -> Self {
        OutletSpec {
            min,
            max,
            flow_window: 0.1,
            mean_over: None,
            symmetry_factor: 1.0,
            opening: None,
            catch: None,
        }
    }
}

/// Step `built` to its end time, writing no file: `observe` is called
/// after every step with where the run stands (`output` set at the steps
/// a run would write a snapshot after, `output.every`) and the solver
/// (particles, walls, discharge); returning [`ControlFlow::Break`] stops
/// the run there.
/// Returns the steps taken, or the error a step stopped with.
pub fn run_in_memory(
    built: &mut Built,
    observe: &mut dyn FnMut(Progress, &dyn Solver) -> ControlFlow<()>,
) -> Result<u64, StepError> {
    let t_end = built.t_end;
    let total = built.planned_steps.unwrap_or(built.info.steps);
    let every = built.output.every;
    let solver = &mut *built.solver;
    let (mut k, mut next_output) = (0u64, every);
    loop {
        solver.step()?;
        k += 1;
        let (t, dt) = (solver.time(), solver.dt());
        let last = crate::run::ends_here(built.planned_steps, k, t, t_end, dt);
        let output = crate::run::output_due(last, every, next_output, t, dt);
        if output {
            next_output += every;
        }
        let progress = Progress {
            step: k,
            steps: total.max(k),
            time: t,
            t_end,
            output,
        };
        if observe(progress, solver).is_break() || last {
            return Ok(k);
        }
    }
}
