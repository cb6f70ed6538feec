//! Sinks: where particles leave the model. The step calls every sink once
//! per material group after the particles have moved and been relocated
//! (docs/architecture.md §The step); what a sink takes counts as
//! discharged (the flow rate), apart from particles that left the mesh,
//! which count as removed.

use mpm_mesh::Vec2;

use crate::particles::Particles;

/// Takes particles out of the model.
pub trait Sink: Send + Sync {
    /// Whether the sink takes a particle at `x`.
    fn takes(&self, x: Vec2) -> bool;
}

/// The outlet: an axis-aligned box below the silo; particles whose
/// position falls inside it are removed at the end of the step and their
/// mass counted as discharged.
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

impl Sink for Outlet {
    #[inline]
    fn takes(&self, x: Vec2) -> bool {
        self.contains(x)
    }
}

/// The keep-flags of `p` against `sinks`, or `None` if no sink takes any
/// of its particles (the common case: no allocation).
pub(crate) fn keep_flags(p: &Particles, sinks: &[Box<dyn Sink>]) -> Option<Vec<bool>> {
    use rayon::prelude::*;
    let taken = |x: &Vec2| sinks.iter().any(|s| s.takes(*x));
    if !p.position.par_iter().any(taken) {
        return None;
    }
    Some(p.position.iter().map(|x| !taken(x)).collect())
}
