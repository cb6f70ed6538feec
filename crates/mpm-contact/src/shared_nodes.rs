//! Enforcing the active walls, and the nodes several entries share.
//!
//! Most wall nodes have one entry: its law corrects the node's free
//! momentum, normal and friction at once ([`Phase::Alone`]). A node with
//! several entries — a corner of one wall (two entries, one per side; see
//! [`mod@crate::wall_nodes`]) or a node two walls share (the floor's end
//! on the outer wall, a symmetry line's foot) — is enforced in three
//! phases over all its entries, of every wall:
//!
//! 1. [`Phase::Hold`]: each entry in turn cancels its normal momentum
//!    ([`ContactLaw::hold`](crate::ContactLaw::hold)), and holds what it
//!    cancelled, `p*_N`. Two sequential half-plane projections, as the
//!    corner rule describes: the node ends with no velocity into either
//!    wall.
//! 2. [`Phase::Friction`]: each entry in turn applies its law to the
//!    momentum with its own `p*_N` given back: the law cancels it again
//!    (its normal force is its own `−p*_N/Δt`) and its friction acts on the
//!    tangential momentum the other walls left, with its own limit
//!    `μ |F_cN|`.
//! 3. [`Phase::Close`]: each entry cancels what the others' friction pushed
//!    into its wall, and adds it to its normal force.
//!
//! Why normals first: enforced one after the other, law by law, the first
//! entry's friction takes the node's push into the second wall as friction,
//! up to its limit `μ |F_cN|` — at a bin's bottom corner the floor's last
//! node showed `τ = tan φ_w σ_N` exactly, and the side wall's normal force
//! there was what the floor's friction left. The push into a wall is that
//! wall's normal force; a friction acts only against what the node could
//! slide. At an orthogonal corner both normals stop the node, so neither
//! friction acts (a sticking history keeps its force).
//!
//! Entries alone at their node are enforced exactly as before the phases
//! existed, so a wall with no shared node gives bit-identical results.

use crate::pass::{PassStep, Phase};
use crate::{Vec2, WallPass};

/// How many entries of the active walls each node has (scratch kept
/// between steps, all zeros between calls).
#[derive(Clone, Debug, Default)]
pub struct SharedNodes {
    count: Vec<u8>,
}

impl SharedNodes {
    /// Correct the free momenta `momentum` (indexed by mesh node) for the
    /// active `walls`, in their order (module docs). Nodes with
    /// `mass ≤ mass_cutoff` are skipped.
    pub fn enforce(
        &mut self,
        walls: &mut [&mut dyn WallPass],
        mass: &[f64],
        momentum: &mut [Vec2],
        mass_cutoff: f64,
        dt: f64,
    ) {
        self.count.resize(mass.len(), 0);
        let mut any_shared = false;
        for w in walls.iter() {
            for e in w.nodes() {
                let c = &mut self.count[e.node as usize];
                *c = c.saturating_add(1);
                any_shared |= *c > 1;
            }
        }
        let step = PassStep {
            mass,
            shared: &self.count,
            mass_cutoff,
            dt,
        };
        let phases: &[Phase] = if any_shared {
            &[Phase::Alone, Phase::Hold, Phase::Friction, Phase::Close]
        } else {
            &[Phase::Alone]
        };
        for &phase in phases {
            for w in walls.iter_mut() {
                w.apply(phase, &step, momentum);
            }
        }
        for w in walls.iter() {
            for e in w.nodes() {
                self.count[e.node as usize] = 0;
            }
        }
    }
}

/// [`SharedNodes::enforce`] with a scratch of its own: one pass of `walls`
/// (tests, single-node studies).
pub fn enforce(
    walls: &mut [&mut dyn WallPass],
    mass: &[f64],
    momentum: &mut [Vec2],
    mass_cutoff: f64,
    dt: f64,
) {
    SharedNodes::default().enforce(walls, mass, momentum, mass_cutoff, dt);
}
