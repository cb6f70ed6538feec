//! The RON scenario schema. Every struct refuses unknown fields, so a typo
//! is an error with its line and column, never a silently ignored key.
//!
//! Material and wall laws are not part of this schema: each `law:` (and a
//! silo's `wall:`) is kept as raw RON text and handed to the constructor
//! the registry holds for its name ([`crate::registry`],
//! [`crate::wall_laws`]), so a downstream crate can add laws without
//! touching this file.

pub use crate::law::{MaterialLaw, WallLaw};
use serde::Deserialize;

use crate::gate::GateSwitch;

/// `(x, y)` in metres.
pub type Point = (f64, f64);

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario<'a> {
    /// A short title for reports.
    #[serde(default)]
    pub name: String,
    pub kinematics: KinematicsKind,
    /// Body force per unit mass (m/s²), at most
    /// [`crate::MAX_GRAVITY`] in magnitude.
    #[serde(default = "default_gravity")]
    pub gravity: Point,
    /// Accept a gravity above [`crate::MAX_GRAVITY`] (at
    /// your own risk: the step the wave speed gives may not follow the
    /// motion it drives).
    #[serde(default)]
    pub allow_strong_gravity: bool,
    /// The computational mesh; a `silo` makes its own.
    #[serde(default)]
    pub mesh: Option<MeshSpec>,
    /// A silo built from a few numbers: its mesh, walls, outlet and fill
    /// (see `silo.rs`); `mesh`, `walls`, `bodies`, … add to it.
    #[serde(default, borrow)]
    pub silo: Option<SiloSpec<'a>>,
    #[serde(borrow)]
    pub materials: Vec<MaterialSpec<'a>>,
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub boundaries: Vec<BoundarySpec>,
    #[serde(default)]
    pub tractions: Vec<TractionSpec>,
    /// Walls with contact laws. Each lies on the mesh boundary: the outline,
    /// a hole's outline (an insert), or a partition.
    #[serde(default, borrow)]
    pub walls: Vec<WallSpec<'a>>,
    /// Thin interior walls with material on both sides: the mesh is split
    /// along each (give them a wall too, for contact on both faces).
    #[serde(default)]
    pub partitions: Vec<Vec<Point>>,
    #[serde(default)]
    pub outlet: Option<OutletSpec>,
    /// Where particles enter during the run (filling).
    #[serde(default)]
    pub sources: Vec<SourceSpec>,
    /// Figures to compare with in `mpm report`.
    #[serde(default)]
    pub reference: Option<ReferenceSpec>,
    #[serde(default)]
    pub solver: SolverSpec,
    pub time: TimeSpec,
    #[serde(default)]
    pub output: OutputSpec,
}

fn default_gravity() -> Point {
    (0.0, -9.81)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum KinematicsKind {
    PlaneStrain,
    /// `x` is the radius, `y` the axis; masses are of whole rings.
    Axisymmetric,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum MeshSpec {
    /// A rectangle split into `cells.0 × cells.1` quads, two (or four)
    /// triangles each, or kept as quads of a structured grid
    /// (`elements: Bilinear` or `Gimp(n)`).
    Structured {
        x: (f64, f64),
        y: (f64, f64),
        cells: (usize, usize),
        #[serde(default)]
        diagonal: DiagonalKind,
        #[serde(default)]
        elements: ElementKind,
    },
    /// Constrained Delaunay triangulation of a polygon, refined to a target
    /// element size and minimum angle.
    Polygon {
        outline: Vec<Point>,
        #[serde(default)]
        holes: Vec<Vec<Point>>,
        /// Interior polylines that must be mesh edges (walls, partitions).
        #[serde(default)]
        constraints: Vec<Vec<Point>>,
        size: f64,
        #[serde(default = "default_min_angle")]
        min_angle: f64,
        /// Divide the outline, holes, walls and constraints evenly at
        /// `size` and add no point on them while refining (README §Silos, walls and outlets):
        /// every wall node has the same share of the wall, so the nodal
        /// tractions do not alternate where refinement would have split an
        /// edge in two.
        #[serde(default)]
        even_boundary: bool,
    },
    /// A mesh of linear triangles from Gmsh (`.msh` 2.2 or 4.1 ASCII),
    /// the path relative to the scenario file. Walls are then given by
    /// `walls` paths that follow its boundary edges.
    Gmsh(String),
}

fn default_min_angle() -> f64 {
    25.0
}

/// The cells of a structured mesh and their shape functions
/// (docs/accuracy-vs-speed.md, "Structured quadrilateral grid").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
pub enum ElementKind {
    /// Linear triangles, each quad cut along `diagonal`.
    #[default]
    Triangles,
    /// The quads themselves, bilinear shape functions (4 nodes).
    Bilinear,
    /// The quads with uGIMP shape functions (9 nodes): a particle stands
    /// for a box of half the cell over `n` each way, as a `PerElement(n)`
    /// fill makes them.
    Gimp(u32),
}

impl ElementKind {
    /// Whether the cells are the grid's quads rather than triangles.
    pub fn is_grid(self) -> bool {
        self != ElementKind::Triangles
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
pub enum DiagonalKind {
    Right,
    Left,
    #[default]
    Alternating,
    Crossed,
}

/// A named material: density and a law from the registry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec<'a> {
    pub name: String,
    /// Mass density (kg/m³).
    pub density: f64,
    /// `LawName(parameters…)`, e.g. `LinearElastic(young: 1e6, poisson: 0.3)`.
    #[serde(borrow)]
    pub law: MaterialLaw<'a>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name of one of `materials`.
    pub material: String,
    pub shape: ShapeSpec,
    pub fill: FillSpec,
    #[serde(default)]
    pub velocity: VelocitySpec,
    /// Number of horizontal layers to tag by initial height (flow-pattern
    /// pictures colour by layer).
    #[serde(default = "one")]
    pub layers: u32,
    /// The initial stress.
    #[serde(default)]
    pub stress: InitialStress,
}

/// The stress a body starts with.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InitialStress {
    #[default]
    Zero,
    /// At rest under gravity: `σ_v = −ρ g (y_top − y)` from the overburden
    /// (`y_top` the shape's top), `σ_h = K0 σ_v` in-plane and out of plane.
    /// Give `k0`, or `friction_angle` (°) for Jaky's `K0 = 1 − sin φ`.
    Geostatic {
        #[serde(default)]
        k0: Option<f64>,
        #[serde(default)]
        friction_angle: Option<f64>,
    },
    /// At rest in a bin with frictional vertical walls (Janssen 1895):
    /// `σ_v = ρ g R/(μ K)(1 − exp(−μ K z/R))` at depth `z`, `σ_h = K σ_v`,
    /// and the wall friction's shear `τ = ((x − centre)/w) μ K σ_v`, growing
    /// linearly from the bin's centre line (`centre`, default `0`; the axis
    /// in axisymmetry) to the walls at `centre ± w`. `R` is the hydraulic radius (`w` in plane strain, `w/2` in
    /// axisymmetry), `μ = tan φ_w`, `K` as for `Geostatic`. In a `silo`
    /// the wall friction and `R` come from the silo when left out.
    Janssen {
        #[serde(default)]
        k0: Option<f64>,
        #[serde(default)]
        friction_angle: Option<f64>,
        #[serde(default)]
        wall_friction_angle: Option<f64>,
        #[serde(default)]
        hydraulic_radius: Option<f64>,
        #[serde(default)]
        centre: f64,
    },
    /// At rest, solved by the finite element method on the mesh with the
    /// particles as integration points (docs/initial-state.md): gravity in
    /// `increments` (default 5, as the seed), each converged to a relative
    /// out-of-balance force below `tolerance` (default 1e-8), the laws'
    /// own plasticity and the walls' Coulomb friction. Every body of the
    /// scenario must ask for it (the solve is one for all of them).
    QuasiStaticFem {
        #[serde(default = "five")]
        increments: u32,
        #[serde(default = "tight")]
        tolerance: f64,
    },
}

fn one() -> u32 {
    1
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ShapeSpec {
    Rectangle { x: (f64, f64), y: (f64, f64) },
    Polygon(Vec<Point>),
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FillSpec {
    /// `n × n` particles in every mesh triangle whose centroid lies in the
    /// shape (`n = 2` gives the seed's 4 particles per element).
    PerElement(u32),
    /// A square lattice of the given spacing (m), clipped to the shape.
    Spacing(f64),
}

#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum VelocitySpec {
    #[default]
    Rest,
    /// A rigid motion: translation plus rotation `ω` (rad/s,
    /// counter-clockwise) about `centre`.
    Rigid {
        #[serde(default)]
        translation: Point,
        #[serde(default)]
        angular: f64,
        #[serde(default)]
        centre: Point,
    },
    /// `v_x = amplitude · sin(wavenumber · x)`, `v_y = 0` (the vibrating
    /// bar's mode shape).
    AxialSine { amplitude: f64, wavenumber: f64 },
}

/// A set of mesh nodes, or of boundary edges whose two ends are in it.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Region {
    /// Nodes on the vertical line `x = value`.
    X(f64),
    /// Nodes on the horizontal line `y = value`.
    Y(f64),
    /// Nodes inside the box (inclusive).
    Box { min: Point, max: Point },
    /// Nodes on the segment from `a` to `b`.
    Segment { a: Point, b: Point },
    /// Nodes on the circle of `radius` about `centre`.
    Circle { centre: Point, radius: f64 },
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    pub at: Region,
    pub condition: Condition,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Condition {
    /// `v = 0`.
    Fixed,
    /// `v_x = 0` (a roller on a vertical wall).
    FixX,
    /// `v_y = 0` (a roller on a horizontal wall).
    FixY,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TractionSpec {
    /// A normal pressure (Pa, compression positive) on the boundary edges
    /// in the region: `t = −p n`.
    Pressure { on: Region, pressure: f64 },
    /// A traction vector (Pa) on the boundary edges in the region.
    Vector { on: Region, traction: Point },
}

/// A wall: a polyline on the mesh boundary and its contact law.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec<'a> {
    pub name: String,
    pub path: Vec<Point>,
    /// `LawName(parameters…)` from the wall-law registry, e.g.
    /// `PenaltyCoulomb(friction_angle: 20.0)`, `MomentumCoulomb(…)`,
    /// `Smooth`, `Symmetry`, `Rough` ([`mpm_contact::params`]).
    #[serde(borrow)]
    pub law: WallLaw<'a>,
    /// A gate: the wall acts while `t <` this, then opens (s).
    #[serde(default)]
    pub open_at: Option<f64>,
}

/// Where particles leave the model, and how the flow rate is reported.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutletSpec {
    /// Particles inside this box are removed as discharge.
    pub min: Point,
    pub max: Point,
    /// The flow rate is the discharged mass over this moving window (s).
    #[serde(default = "default_flow_window")]
    pub flow_window: f64,
    /// The summary's mean flow rate is taken over `(t0, t1)` (default: the
    /// second half of the run).
    #[serde(default)]
    pub mean_over: Option<(f64, f64)>,
    /// Factor from the model to the whole silo: 2 for a half model cut at a
    /// symmetry line (plane strain); 1 otherwise (axisymmetric models
    /// already hold whole rings).
    #[serde(default = "one_f64")]
    pub symmetry_factor: f64,
    /// The opening for Beverloo's rate: the slot's width (plane strain) or
    /// the outlet's radius (axisymmetry), m.
    #[serde(default)]
    pub opening: Option<f64>,
    /// `(min, max)` of the catch region below the outlet: a particle that
    /// leaves the mesh from a cell centred in it counts as discharged
    /// (default: the box itself; a silo's is its whole catch region).
    #[serde(default)]
    pub catch: Option<(Point, Point)>,
}

/// Figures to compare a run with (e.g. the seed's), for `mpm report`.
#[derive(Debug, Clone, Default, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Where the figures come from.
    pub source: String,
    /// A reference mean flow rate (kg/(m s) or kg/s).
    #[serde(default)]
    pub flow_rate: Option<f64>,
    /// `(t, σ_max, τ_max)` of the wall tractions (Pa).
    #[serde(default)]
    pub tractions: Vec<(f64, f64, f64)>,
}

fn default_flow_window() -> f64 {
    0.1
}

fn one_f64() -> f64 {
    1.0
}

/// A source of particles.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SourceSpec {
    /// A block of particles of one material released periodically, at
    /// rest (or at `velocity`) and stress free: at `first`, `first +
    /// period`, … up to `last` (s). `releases_per_layer` consecutive
    /// portions share one layer tag, numbered on from `first_layer`.
    Inflow {
        name: String,
        material: String,
        /// The block: `(min, max)` corners (m).
        region: (Point, Point),
        particles: BlockParticles,
        amount: BlockAmountSpec,
        #[serde(default)]
        velocity: Point,
        first: f64,
        #[serde(default)]
        period: f64,
        last: f64,
        #[serde(default = "one")]
        releases_per_layer: u32,
        #[serde(default)]
        first_layer: u32,
    },
}

/// How a block's particles are laid out.
#[derive(Debug, Clone, Copy, Deserialize)]
pub enum BlockParticles {
    /// `nx × ny` particles at the centres of equal cells.
    Grid(usize, usize),
    /// A square lattice of this spacing (m).
    Spacing(f64),
}

/// How heavy a block is.
#[derive(Debug, Clone, Copy, Deserialize)]
pub enum BlockAmountSpec {
    /// Bulk density (kg/m³).
    Density(f64),
    /// Mass of one portion (kg per metre, or of the whole ring).
    Mass(f64),
}

/// The solver's options. The four that decide whether a silo flows
/// (`scheme`, `flip`, `volumetric`, `density_floor`) are `None` when not
/// written and then take the `preset`'s value ([`crate::solver_settings`]).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// What the four options below default to: `Silo` (the default: what
    /// the shipped discharge scenarios run with) or `Seed` (the paper's).
    #[serde(default)]
    pub preset: SolverPreset,
    #[serde(default)]
    pub scheme: Option<SchemeKind>,
    /// How particle and grid velocities exchange: `PicFlip` (the blend of
    /// `flip`) or `Apic`.
    #[serde(default)]
    pub transfer: TransferKind,
    /// PIC/FLIP blend: `0` = PIC, `1` = FLIP.
    #[serde(default)]
    pub flip: Option<f64>,
    #[serde(default)]
    pub damping: DampingSpec,
    /// Damping acts while `t <` this (s); default: the whole run.
    #[serde(default)]
    pub damping_until: Option<f64>,
    /// Gravity grows linearly from zero over this time (s): a slow,
    /// monotonic loading (the seed applies gravity in increments).
    #[serde(default)]
    pub gravity_ramp: f64,
    /// Small-mass cutoff relative to the largest nodal mass.
    #[serde(default = "default_mass_cutoff")]
    pub mass_cutoff: f64,
    #[serde(default)]
    pub lost_particles: LostKind,
    /// `Element` (the seed's) or `NodalAverage` (volumetric strain averaged
    /// at the nodes, against the locking of linear triangles).
    #[serde(default)]
    pub volumetric: Option<VolumetricKind>,
    /// A particle's density stays above this fraction of its initial one
    /// (`0`: no floor). Beyond it the grains have come apart.
    #[serde(default)]
    pub density_floor: Option<f64>,
    /// With `volumetric: NodalAverage`: the particles' densities relax
    /// towards the mean around them over this time (s; `0`, the default:
    /// off). Against particles of one element holding different densities
    /// for good (portions landing at different times);
    /// `mpm_core::smoothing::density_relaxation`.
    #[serde(default)]
    pub density_relaxation: f64,
    /// With `volumetric: NodalAverage`: particles denser than the grid
    /// around them by more than `tolerance` (in `ln ρ`) dilate towards it
    /// over `time` (s), closing the gaps a single velocity field leaves
    /// between portions that land on each other (`None`, the default:
    /// off); `mpm_core::gap_closing`.
    #[serde(default)]
    pub gap_closing: Option<GapClosingSpec>,
    /// The mass matrix nodal momenta are turned into velocities with:
    /// `Lumped` (the default, the seed's) or `NearlyConsistent(alpha: 0.5,
    /// iterations: 3)`, `M_α = α M + (1 − α) M_l` solved by that many
    /// Jacobi sweeps (docs/equations.md §Nearly consistent mass).
    #[serde(default)]
    pub mass: Option<MassSpec>,
    /// The shape functions on a mesh of triangles: `Linear` (the element's
    /// own, the seed's) or `Smooth(n)`, a particle standing for the box a
    /// `PerElement(n)` fill gives it and weighing the nodes by the box's
    /// means over the triangles it covers (docs/equations.md §Smooth shape
    /// functions on triangles). Default: the preset's.
    #[serde(default)]
    pub shape: Option<ShapeKind>,
    /// A wall's end where the material goes on past it (the outlet's edge,
    /// a partition's tip): `Split`, the cells beyond get a node of their
    /// own, or `Held`, the seed's, the wall holds the node and with it the
    /// material beyond (docs/equations.md §Wall ends). Default: the
    /// preset's.
    #[serde(default)]
    pub wall_ends: Option<WallEndsKind>,
}

/// `solver.shape`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum ShapeKind {
    /// The element's own linear functions.
    Linear,
    /// Box means for particles of an `n × n` fill (`mpm_mesh::SmoothTri`).
    Smooth(u32),
}

/// `solver.wall_ends`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum WallEndsKind {
    /// The wall holds the node at its end.
    Held,
    /// The cells beyond the end get a node of their own
    /// (`mpm_mesh::split_wall_end`).
    Split,
}

/// `gap_closing: Some((time: 0.05, tolerance: 0.2))`; `both_ways: true`
/// compacts particles looser than the grid as well, as a change of their
/// volume and state (`mpm_core::gap_closing`, "Both ways").
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GapClosingSpec {
    pub time: f64,
    pub tolerance: f64,
    #[serde(default)]
    pub both_ways: bool,
}

/// `solver.mass`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum MassSpec {
    /// The row-sum mass.
    #[default]
    Lumped,
    /// `α M + (1 − α) M_l`, `0 ≤ α < 1`, by `iterations ≥ 1` Jacobi sweeps
    /// preconditioned by the lumped mass.
    NearlyConsistent { alpha: f64, iterations: u32 },
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            preset: SolverPreset::default(),
            scheme: None,
            transfer: TransferKind::PicFlip,
            flip: None,
            damping: DampingSpec::None,
            damping_until: None,
            gravity_ramp: 0.0,
            mass_cutoff: default_mass_cutoff(),
            lost_particles: LostKind::Error,
            volumetric: None,
            density_floor: None,
            density_relaxation: 0.0,
            gap_closing: None,
            mass: None,
            shape: None,
            wall_ends: None,
        }
    }
}

/// The defaults of a scenario's `solver.scheme`, `flip`, `volumetric` and
/// `density_floor` (the values are in [`crate::solver_settings`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
pub enum SolverPreset {
    /// MUSL, FLIP, the nodal-average volumetric strain and a density floor
    /// of 0.5: the settings the shipped discharge scenarios run with (the
    /// seed's lock or blow up in a silo; `scenarios/*.ron` say why).
    #[default]
    Silo,
    /// USL, PIC, each element's own volumetric strain, no density floor:
    /// the seed's (Więckowski 2003).
    Seed,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
pub enum TransferKind {
    #[default]
    PicFlip,
    /// The affine particle-in-cell transfer (Jiang et al. 2015).
    Apic,
}

fn default_mass_cutoff() -> f64 {
    1e-9
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum VolumetricKind {
    Element,
    NodalAverage,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum SchemeKind {
    Usl,
    Musl,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
pub enum DampingSpec {
    #[default]
    None,
    /// Local non-viscous damping with coefficient `α ∈ [0, 1)`.
    Local(f64),
    /// Mass-proportional viscous damping (1/s).
    Viscous(f64),
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
pub enum LostKind {
    #[default]
    Error,
    Remove,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    pub t_end: f64,
    pub dt: DtSpec,
    /// Accept a fixed `dt` above the stable limit (at your own risk).
    #[serde(default)]
    pub allow_unstable_dt: bool,
}

#[derive(Debug, Clone, Copy, Deserialize)]
pub enum DtSpec {
    /// A fixed step (s).
    Fixed(f64),
    /// A fixed step `C h_min / c` from the initial wave speed,
    /// `0 < C ≤ 1`, rounded down so that a whole number of steps ends at
    /// `t_end`.
    Courant(f64),
    /// `C h_min / max (c_P + |V_P|)` from the current wave and particle
    /// speeds, clamped to `[min, max]` (s), re-evaluated every `every`
    /// steps (default 1); the last step ends at `t_end`.
    Adaptive {
        courant: f64,
        min: f64,
        max: f64,
        #[serde(default = "one_u64")]
        every: u64,
    },
}

fn one_u64() -> u64 {
    1
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Particle snapshots (VTU) every this many seconds (`0`: only the
    /// first and last).
    #[serde(default)]
    pub every: f64,
    /// Rows of `series.csv` every this many seconds (`0`: every step).
    #[serde(default)]
    pub series_every: f64,
    #[serde(default = "yes")]
    pub particles: bool,
    /// Wall tractions are averaged over this time before each output (s):
    /// nodal contact forces fluctuate from step to step. `0`: the last
    /// step's.
    #[serde(default = "default_traction_window")]
    pub traction_window: f64,
    /// Wall tractions are also averaged over bands of this length along
    /// the walls (m), as a wall panel feels them (`wall_tractions.csv`'s
    /// `sigma_n_band`, `tau_band`). Default: a tenth of the bin's width
    /// (`2 silo.half_width`) for a silo, else a tenth of the mesh's width
    /// (twice its largest radius in axisymmetry); `0`: the nodal
    /// tractions ([`band_length`]).
    #[serde(default)]
    pub traction_band: Option<f64>,
    /// The summary's velocity profile counts the particles above this
    /// height (m; default `0`, the outlet's level): e.g. the top of an
    /// insert, to see whether the whole section above it moves.
    #[serde(default)]
    pub profile_above: f64,
}

fn default_traction_window() -> f64 {
    0.01
}

/// The length of the bands `output.traction_band` asks for, or its
/// default: a tenth of the bin's width, `2 half_width`, for a silo
/// (`silo_half_width`), else a tenth of the mesh's width `x_max − x_min`
/// (its diameter `2 x_max` in axisymmetry).
pub fn band_length(
    output: &OutputSpec,
    silo_half_width: Option<f64>,
    (x_min, x_max): (f64, f64),
    axisymmetric: bool,
) -> f64 {
    let width = match silo_half_width {
        Some(w) => 2.0 * w,
        None if axisymmetric => 2.0 * x_max,
        None => x_max - x_min,
    };
    output.traction_band.unwrap_or(0.1 * width)
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            every: 0.0,
            series_every: 0.0,
            particles: true,
            traction_window: default_traction_window(),
            traction_band: None,
            profile_above: 0.0,
        }
    }
}

fn yes() -> bool {
    true
}

fn five() -> u32 {
    5
}

fn tight() -> f64 {
    1e-8
}

// The silo block (`silo: Some((…))`), which `crate::silo` expands.

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiloSpec<'a> {
    /// `Whole`, `Half` (plane strain, symmetric about `x = 0`) or
    /// `Axisymmetric` (must match the scenario's kinematics).
    pub model: SiloModel,
    /// Half the bin's width, or its radius (m).
    pub half_width: f64,
    /// Height of the vertical walls' top above the outlet level (m).
    pub height: f64,
    /// Half the outlet slot's width, or the outlet's radius (m): one
    /// outlet, centred on `x = 0` (instead of `outlets`).
    #[serde(default)]
    pub outlet: Option<f64>,
    /// The outlets of a whole plane model, from left to right, each with
    /// its centre, half-width and gate (instead of `outlet`).
    #[serde(default)]
    pub outlets: Vec<SiloOutlet>,
    /// A hopper between the outlet and the vertical walls; flat bottom if
    /// absent.
    #[serde(default)]
    pub hopper: Option<HopperSpec>,
    /// Depth of the catch region below the outlet (m).
    pub catch_depth: f64,
    /// Inserts: polygons that are holes in the domain, with walls. In a
    /// half or axisymmetric model an insert may stand on the axis (an edge
    /// on `x = 0`).
    #[serde(default)]
    pub inserts: Vec<Vec<Point>>,
    /// Thin partitions (silo-in-silo tubes): polylines with walls on both
    /// faces.
    #[serde(default)]
    pub partitions: Vec<Vec<Point>>,
    /// Target element size (m) and smallest angle (°) of the mesh.
    pub size: f64,
    #[serde(default = "default_min_angle")]
    pub min_angle: f64,
    /// Every wall and boundary piece divided evenly (`⌈ℓ / h⌉` equal
    /// edges), none split by the mesh's refinement
    /// ([`mpm_mesh::MeshOptions::even_boundary`]): the wall nodes stand at
    /// equal spacing, and the wall pressures in flow scatter less from node
    /// to node (docs/accuracy-vs-speed.md §Wall pressures node to node).
    /// Default `false`.
    #[serde(default)]
    pub even_boundary: bool,
    /// The contact law of every wall (bin, hopper, bottom, inserts,
    /// partitions), from the wall-law registry as a wall's `law:`.
    #[serde(borrow)]
    pub wall: WallLaw<'a>,
    /// A gate closes the outlet until this time (s).
    #[serde(default)]
    pub gate_open_at: Option<f64>,
    /// The gate's schedule: closed at first, then `[Open(t0), Close(t1),
    /// Open(t2), …]` ([`crate::gate`]; instead of `gate_open_at`).
    #[serde(default)]
    pub gate: Option<Vec<GateSwitch>>,
    /// The fill at the start; `None` (or left out): the silo starts empty,
    /// to be filled by the scenario's `sources`.
    #[serde(default)]
    pub fill: Option<SiloFill>,
    /// Flow-rate window and averaging interval (see `OutletSpec`).
    #[serde(default = "default_flow_window")]
    pub flow_window: f64,
    #[serde(default)]
    pub mean_over: Option<(f64, f64)>,
    /// The solid's values for the design view's code pressures
    /// (docs/design-loads.md); read only by the design view, never by the
    /// run.
    #[serde(default)]
    pub design: Option<DesignSpec>,
}

impl SiloSpec<'_> {
    /// The outlets' outer edges: the `x` of the first one's left edge and
    /// of the last one's right edge, `(−outlet, outlet)` for one central
    /// outlet (as written: [`expand`](crate::silo::expand) checks them;
    /// `(0, 0)` for none).
    pub fn outlet_edges(&self) -> (f64, f64) {
        match (self.outlet, self.outlets.first(), self.outlets.last()) {
            (Some(b), ..) => (-b, b),
            (None, Some(first), Some(last)) => (
                first.centre - first.half_width,
                last.centre + last.half_width,
            ),
            _ => (0.0, 0.0),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum SiloModel {
    Whole,
    Half,
    Axisymmetric,
}

/// One outlet of `silo.outlets`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiloOutlet {
    /// The slot's centre (`x`, m).
    pub centre: f64,
    /// Half the slot's width (m).
    pub half_width: f64,
    /// This outlet's gate, `[Open(t0), Close(t1), …]` as `silo.gate`; the
    /// silo's `gate` or `gate_open_at` if left out.
    #[serde(default)]
    pub gate: Option<Vec<GateSwitch>>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HopperSpec {
    /// Height of the hopper's top (the transition) above the outlet (m).
    pub height: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiloFill {
    pub material: String,
    /// Height of the fill's level surface above the outlet (m).
    pub height: f64,
    pub fill: FillSpec,
    #[serde(default = "ten")]
    pub layers: u32,
    #[serde(default)]
    pub stress: InitialStress,
}

fn ten() -> u32 {
    10
}

/// `silo.design`: the solid's values for the code's pressures that the
/// scenario does not give elsewhere (all optional).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// The lateral pressure ratio's mean value `K_m`; default
    /// `1.1 (1 − sin φ_i)`.
    #[serde(default)]
    pub k: Option<f64>,
    /// The angle of internal friction `φ_i` (°); default the fill's
    /// initial stress's `friction_angle`.
    #[serde(default)]
    pub friction_angle: Option<f64>,
    /// The angle of repose `φ_r` (°); default `φ_i`.
    #[serde(default)]
    pub repose_angle: Option<f64>,
    /// The conversion factors (≥ 1; default 1: mean values only).
    #[serde(default = "one_factor")]
    pub a_k: f64,
    #[serde(default = "one_factor")]
    pub a_mu: f64,
    #[serde(default = "one_factor")]
    pub a_phi: f64,
}

/// A conversion factor left out: 1.
fn one_factor() -> f64 {
    1.0
}
