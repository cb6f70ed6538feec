//! Sinks: where particles leave the model. The step calls every sink once
//! per material group after the particles have moved and been relocated
//! (docs/architecture.md §The step); what a sink takes counts as
//! discharged (the flow rate), and so does a particle that left the mesh
//! from a sink's catch region (the region below an outlet, out of whose
//! sides or bottom a falling particle may leave the mesh before it reaches
//! the box); any other particle that left the mesh counts as removed.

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
    /// Whether a particle that left the mesh from the cell centred at
    /// `from` left through this sink (and counts as discharged). None by
    /// default.
    fn catches(&self, from: Vec2) -> bool {
        let _ = from;
        false
    }
}

/// The outlet: an axis-aligned box below the silo; particles whose
/// position falls inside it are removed at the end of the step and their
/// mass counted as discharged, and so are particles that leave the mesh
/// from a cell whose centre lies in the catch region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outlet {
    pub min: Vec2,
    pub max: Vec2,
    /// `(min, max)` of the catch region the discharge falls through (the
    /// mesh below the outlet); `None`: the box itself.
    pub catch: Option<(Vec2, Vec2)>,
}

/// Whether `x` lies in the box `(min, max)`, edges included.
#[inline]
fn in_box(min: Vec2, max: Vec2, x: Vec2) -> bool {
    x.x >= min.x && x.x <= max.x && x.y >= min.y && x.y <= max.y
}

impl Outlet {
    #[inline]
    pub fn contains(&self, x: Vec2) -> bool {
        in_box(self.min, self.max, x)
    }
}

impl Sink for Outlet {
    fn takes_any(&self, p: &Particles) -> bool {
        p.position
            .par_iter()
            .with_min_len(crate::MIN_LEN)
            .any(|x| self.contains(*x))
    }

    fn mark(&self, p: &Particles, keep: &mut [bool]) {
        for (k, x) in keep.iter_mut().zip(&p.position) {
            if self.contains(*x) {
                *k = false;
            }
        }
    }

    fn catches(&self, from: Vec2) -> bool {
        let (min, max) = self.catch.unwrap_or((self.min, self.max));
        in_box(min, max, from)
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
