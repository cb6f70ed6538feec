//! Errors of building and stepping a simulation.

use mpm_mesh::Vec2;

/// Why a step could not be completed. The step that fails is the one in
/// which a value went bad (the stability check runs at every step's end),
/// and the run stops there: what it wrote before is kept, and the state it
/// reached (which may hold the values that are not finite) is written
/// last, for the diagnosis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    #[error(
        "step {step} (t = {time:.6} s): particle {particle} left the mesh at ({x:.4}, {y:.4}); \
         enlarge the mesh, or set `lost_particles: Remove` to delete particles that leave it",
        x = position.x, y = position.y
    )]
    ParticleLeftMesh {
        step: u64,
        time: f64,
        particle: u32,
        position: Vec2,
    },
    #[error(
        "step {step} (t = {time:.6} s): the run went unstable at particle {particle} at ({x:.4}, {y:.4}): {reason}; \
         reduce the time step (a smaller Courant number)",
        x = position.x, y = position.y
    )]
    Unstable {
        step: u64,
        time: f64,
        particle: u32,
        position: Vec2,
        reason: String,
    },
    #[error("step {step} (t = {time:.6} s): a source's particles could not be added: {reason}")]
    Source {
        step: u64,
        time: f64,
        reason: String,
    },
}

/// Why a simulation cannot be built as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    #[error("particle at ({x:.4}, {y:.4}) lies outside the mesh: make the mesh cover every body", x = .0.x, y = .0.y)]
    ParticleOutsideMesh(Vec2),
    #[error("particle at ({x:.4}, {y:.4}) has mass {mass} and volume {volume}: both must be positive", x = position.x, y = position.y)]
    BadParticle {
        position: Vec2,
        mass: f64,
        volume: f64,
    },
    #[error(
        "axisymmetric particle at x = {0:.6} m: particles must lie at x > 0 (the axis is x = 0)"
    )]
    ParticleOnAxis(f64),
    #[error("the time step must be positive and finite (got {0})")]
    BadTimeStep(f64),
    #[error("the FLIP fraction must lie in [0, 1] (got {0}): 0 is PIC, 1 is pure FLIP")]
    BadFlip(f64),
    #[error(
        "{0} needs `scheme: Musl` on linear triangles: with USL its affine field keeps the \
         velocity of nodes that carry little mass, and the run goes unstable (docs/equations.md §Transfer schemes)"
    )]
    NeedsMusl(String),
    #[error("the time step control: {0}")]
    BadTimeControl(String),
    #[error("source `{name}`: {reason}")]
    BadSource { name: String, reason: String },
    #[error(
        "source `{name}`: its particle at ({x:.4}, {y:.4}) lies outside the mesh; move the block into the mesh",
        x = position.x, y = position.y
    )]
    SourceOutsideMesh { name: String, position: Vec2 },
}
