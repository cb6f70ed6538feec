//! Linear-triangle meshes for the material point method.

pub mod mesh;

pub use mesh::{CellId, Mesh, NodeId, ShapeStencil};

/// A point or vector in the plane (`x` = radius in axisymmetry).
pub type Vec2 = nalgebra::Vector2<f64>;
