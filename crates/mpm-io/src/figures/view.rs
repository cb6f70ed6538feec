//! What the spatial pictures of one run share.

use super::canvas::world_image_size;
use crate::output::GeometryFile;

/// What the spatial pictures of one run share: the scene, the world box
/// shown and the particle spacing (for the dot size).
#[derive(Clone, Debug)]
pub(crate) struct View {
    pub geometry: GeometryFile,
    /// The titles of the x and y axes.
    pub axis_labels: (String, String),
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// The particles' initial spacing (m).
    pub spacing: f64,
}

impl View {
    pub fn size(&self, footer: u32) -> (u32, u32) {
        world_image_size(self.x, self.y, footer)
    }
}
