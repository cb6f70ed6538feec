//! Sinks: where particles leave the model. The step calls every sink once
//! per material group after the particles have moved and been relocated
//! (docs/architecture.md §The step); what a sink takes counts as
//! discharged (the flow rate), apart from particles that left the mesh,
//! which count as removed.

use mpm_mesh::Vec2;
use rayon::prelude::*;

use crate::particles::Particles;

/// Takes particles out of the model. One call per group and step, the
/// loop over its particles inside.
pub trait Sink: Send + Sync {
    /// Whether the sink takes any particle of `p`.
    fn takes_any(&self, p: &Particles) -> bool;
    /// Clear `keep[i]` for each particle of `p` the sink takes.
    fn mark(&self, p: &Particles, keep: &mut [bool]);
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
    fn takes_any(&self, p: &Particles) -> bool {
        p.position.par_iter().any(|x| self.contains(*x))
    }

    fn mark(&self, p: &Particles, keep: &mut [bool]) {
        for (k, x) in keep.iter_mut().zip(&p.position) {
            if self.contains(*x) {
                *k = false;
            }
        }
    }
}

/// The keep-flags of `p` against `sinks`, or `None` if no sink takes any
/// of its particles (the common case: no allocation).
pub(crate) fn keep_flags(p: &Particles, sinks: &[Box<dyn Sink>]) -> Option<Vec<bool>> {
    let takers: Vec<&dyn Sink> = sinks
        .iter()
        .filter(|s| s.takes_any(p))
        .map(|s| &**s)
        .collect();
    if takers.is_empty() {
        return None;
    }
    let mut keep = vec![true; p.len()];
    for s in takers {
        s.mark(p, &mut keep);
    }
    Some(keep)
}
