//! The outlet: a region (below the silo) where particles are removed. The
//! removed mass is the discharge (ARCHITECTURE.md §Boundaries of the
//! problem).

use mpm_mesh::Vec2;

/// An axis-aligned box; particles whose position falls inside it are
/// removed at the end of the step and their mass counted as discharged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outlet {
    pub min: Vec2,
    pub max: Vec2,
}

impl Outlet {
    #[inline]
    pub fn contains(&self, x: Vec2) -> bool {
        x.x >= self.min.x && x.x <= self.max.x && x.y >= self.min.y && x.y <= self.max.y
    }
}
