//! Errors of building and stepping a simulation.

use mpm_mesh::Vec2;

/// Why a step could not be completed. The step that fails is the one in
/// which a value went bad (the stability check runs at every step's end),
/// and the run stops there: what it wrote before is kept, and the state it
/// reached (which may hold the values that are not finite) is written
/// last, for the diagnosis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A particle moved out of the mesh, not from a sink's catch region, and
    /// [`LostParticles::Error`](crate::LostParticles::Error) was asked for.
    #[error(
        "step {step} (t = {time:.6} s): particle {particle} left the mesh at ({x:.4}, {y:.4}); \
         enlarge the mesh, or set `lost_particles: Remove` to delete particles that leave it",
        x = position.x, y = position.y
    )]
    ParticleLeftMesh {
        /// The failed step's number, counted from 1 (the steps taken with it).
        step: u64,
        /// The time at the failed step's end (s).
        time: f64,
        /// The particle's id ([`Particles::id`](crate::Particles::id)).
        particle: u32,
        /// Where it moved to, outside the mesh (m).
        position: Vec2,
    },
    /// A particle failed the stability check: its stress, velocity or
    /// position is not finite, its volume collapsed, or it crossed a whole
    /// cell height in one step (the first in the first group that has one).
    #[error(
        "step {step} (t = {time:.6} s): the run went unstable at particle {particle} at ({x:.4}, {y:.4}): {reason}; \
         reduce the time step (a smaller Courant number)",
        x = position.x, y = position.y
    )]
    Unstable {
        /// The failed step's number, counted from 1 (the steps taken with it).
        step: u64,
        /// The time at the failed step's end (s).
        time: f64,
        /// The particle's id ([`Particles::id`](crate::Particles::id)).
        particle: u32,
        /// Its position at the step's end (m; not finite if that is what failed).
        position: Vec2,
        /// Which check it failed.
        reason: Instability,
    },
    /// A source's release could not be added: its block still holds
    /// material at rest, or a released particle was refused (a
    /// [`SetupError`]).
    #[error("step {step} (t = {time:.6} s): a source's particles could not be added: {reason}")]
    Source {
        /// The steps completed before the failed one.
        step: u64,
        /// The time at the failed step's start, when the source released (s).
        time: f64,
        /// Which source and what went wrong, in words.
        reason: String,
    },
}

/// A parameter of [`SolverParams`](crate::SolverParams) that
/// [`SolverParams::validate`](crate::SolverParams::validate) refuses; its
/// `Display` is the field's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Param {
    /// `gravity` (a component not finite).
    Gravity,
    /// `relative_mass_cutoff`.
    RelativeMassCutoff,
    /// `density_floor`.
    DensityFloor,
    /// `gravity_ramp`.
    GravityRamp,
    /// `damping_until`.
    DampingUntil,
    /// `damping`'s local `α`.
    LocalDamping,
    /// `damping`'s viscous coefficient.
    ViscousDamping,
    /// `density_relaxation` out of range.
    DensityRelaxation,
    /// `density_relaxation` on without the nodal average.
    DensityRelaxationWithoutNodalAverage,
    /// `gap_closing.time`.
    GapClosingTime,
    /// `gap_closing.tolerance`.
    GapClosingTolerance,
    /// `gap_closing` on without the nodal average.
    GapClosingWithoutNodalAverage,
    /// `mass`'s nearly consistent `α`.
    MassAlpha,
    /// `mass`'s nearly consistent sweeps.
    MassIterations,
}

impl std::fmt::Display for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Param::Gravity => "gravity",
            Param::RelativeMassCutoff => "relative_mass_cutoff",
            Param::DensityFloor => "density_floor",
            Param::GravityRamp => "gravity_ramp",
            Param::DampingUntil => "damping_until",
            Param::LocalDamping => "damping (local α)",
            Param::ViscousDamping => "damping (viscous coefficient)",
            Param::DensityRelaxation | Param::DensityRelaxationWithoutNodalAverage => {
                "density_relaxation"
            }
            Param::GapClosingTime | Param::GapClosingWithoutNodalAverage => "gap_closing.time",
            Param::GapClosingTolerance => "gap_closing.tolerance",
            Param::MassAlpha => "mass (nearly consistent α)",
            Param::MassIterations => "mass (nearly consistent iterations)",
        })
    }
}

/// Which stability check a particle failed ([`StepError::Unstable`]);
/// its `Display` says it in words (`its stress is not finite`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Instability {
    /// Some of its stress, velocity and position are not finite (each
    /// flag: that one is not).
    NotFinite {
        /// The stress is not finite.
        stress: bool,
        /// The velocity is not finite.
        velocity: bool,
        /// The position is not finite.
        position: bool,
    },
    /// Its volume collapsed to this (m³ per metre, or per ring): not
    /// positive, or NaN.
    VolumeCollapsed(f64),
    /// Its speed (m/s) carries it across a whole cell in one step.
    CellCrossed(f64),
}

impl std::fmt::Display for Instability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Instability::NotFinite {
                stress,
                velocity,
                position,
            } => {
                let spoiled: Vec<&str> = [
                    ("stress", stress),
                    ("velocity", velocity),
                    ("position", position),
                ]
                .into_iter()
                .filter(|(_, bad)| *bad)
                .map(|(what, _)| what)
                .collect();
                match spoiled.split_last() {
                    Some((last, [])) => write!(f, "its {last} is not finite"),
                    Some((last, rest)) => {
                        write!(f, "its {} and {last} are not finite", rest.join(", "))
                    }
                    None => write!(f, "it is not finite"),
                }
            }
            Instability::VolumeCollapsed(v) => write!(f, "its volume collapsed to {v:e}"),
            Instability::CellCrossed(speed) => write!(
                f,
                "its speed {speed:.4e} m/s carries it across a whole cell in one step"
            ),
        }
    }
}

/// Why a simulation cannot be built as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// A particle that no cell of the mesh contains (its position, m).
    #[error("particle at ({x:.4}, {y:.4}) lies outside the mesh: make the mesh cover every body", x = .0.x, y = .0.y)]
    ParticleOutsideMesh(Vec2),
    /// A particle whose mass or volume is not positive and finite.
    #[error("particle at ({x:.4}, {y:.4}) has mass {mass} and volume {volume}: both must be positive", x = position.x, y = position.y)]
    BadParticle {
        /// Its position (m).
        position: Vec2,
        /// Its mass ([`ParticleInit::mass`](crate::ParticleInit::mass)).
        mass: f64,
        /// Its volume ([`ParticleInit::volume`](crate::ParticleInit::volume)).
        volume: f64,
    },
    /// An axisymmetric particle not at `x > 0` (its `x`, m).
    #[error(
        "axisymmetric particle at x = {0:.6} m: particles must lie at x > 0 (the axis is x = 0)"
    )]
    ParticleOnAxis(f64),
    /// [`SolverParams::dt`](crate::SolverParams::dt) not positive and finite (s).
    #[error("the time step must be positive and finite (got {0})")]
    BadTimeStep(f64),
    /// A solver parameter outside its range ([`SolverParams::validate`](crate::SolverParams::validate)).
    #[error("the solver's {param} must be {range} (got {value})")]
    BadParameter {
        /// Which parameter.
        param: Param,
        /// Its value.
        value: f64,
        /// What it must be.
        range: &'static str,
    },
    /// A FLIP fraction outside `[0, 1]`.
    #[error("the FLIP fraction must lie in [0, 1] (got {0}): 0 is PIC, 1 is pure FLIP")]
    BadFlip(f64),
    /// A transfer that needs [`Scheme::Musl`](crate::Scheme::Musl) given
    /// another scheme (the transfer's [`Transfer::describe`](crate::Transfer::describe)).
    #[error(
        "{0} needs `scheme: Musl` on linear triangles: with USL its affine field keeps the \
         velocity of nodes that carry little mass, and the run goes unstable (docs/equations.md §Transfer schemes)"
    )]
    NeedsMusl(String),
    /// A time controller's parameters refused (what is wrong, in words).
    #[error("the time step control: {0}")]
    BadTimeControl(String),
    /// A source refused: its block, layout, amount or release times, or
    /// a material group that does not exist.
    #[error("source `{name}`: {reason}")]
    BadSource {
        /// The source's name ([`Source::name`](crate::Source::name)).
        name: String,
        /// What is wrong, in words.
        reason: String,
    },
    /// A particle a source will release that lies outside the mesh (or is
    /// not admitted by the kinematics: at `x ≤ 0` in axisymmetry).
    #[error(
        "source `{name}`: its particle at ({x:.4}, {y:.4}) lies outside the mesh; move the block into the mesh",
        x = position.x, y = position.y
    )]
    SourceOutsideMesh {
        /// The source's name ([`Source::name`](crate::Source::name)).
        name: String,
        /// The particle's position (m).
        position: Vec2,
    },
}
