//! Typed errors for wall geometry and contact-law parameters. These are
//! errors in input (scenario data); bugs are asserts.

/// Why a wall could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WallError {
    /// The wall polyline has fewer than two points.
    #[error("wall polyline has {count} points, needs at least 2")]
    TooFewPoints { count: usize },

    /// A polyline point is NaN or infinite.
    #[error("wall polyline point {index} = ({x}, {y}) is not finite")]
    NonFinitePoint { index: usize, x: f64, y: f64 },

    /// The matching tolerance is not finite and positive.
    #[error("wall tolerance {tol} must be finite and positive")]
    InvalidTolerance { tol: f64 },

    /// No boundary edge of the mesh lies on the polyline.
    #[error(
        "no boundary edge of the mesh lies on the wall polyline from ({x0}, {y0}) to ({x1}, {y1}) \
         (within {tol}): a wall must follow the mesh boundary (the outline, a hole, or a \
         partition the mesh is split along); check the polyline's coordinates against the mesh"
    )]
    NoBoundaryEdges {
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        tol: f64,
    },

    /// Part of a polyline segment is not covered by boundary edges.
    #[error(
        "wall polyline segment {segment} ({x0}, {y0})–({x1}, {y1}) of length {length} is covered \
         by boundary edges over only {covered}: part of the wall is not on the mesh boundary"
    )]
    PartlyOffBoundary {
        segment: usize,
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        length: f64,
        covered: f64,
    },

    /// A straight line through the mesh (a gate) meets fewer than two
    /// mesh nodes.
    #[error(
        "the segment from ({x0}, {y0}) to ({x1}, {y1}) passes within tol = {tol} of {count} mesh \
         node(s), needs at least 2: it must run along mesh edges (make it a constraint of the mesh)"
    )]
    SegmentMissesMesh {
        count: usize,
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        tol: f64,
    },

    /// A wall friction angle (degrees, as scenarios give it) is out of
    /// range.
    #[error("friction_angle must lie in [0, 90)° (got {0}°); the seed's walls have 20°")]
    FrictionAngle(f64),

    /// A contact-law parameter is out of range.
    #[error("invalid {name} = {value}: {expected}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
}
