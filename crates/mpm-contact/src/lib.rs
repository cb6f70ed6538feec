//! Wall contact at mesh nodes (EQUATIONS.md §Frictional wall contact).
//!
//! Only the trait lives here for now; the laws arrive with the walls issue.

use mpm_mesh::Vec2;

/// A mesh node on a wall, with the wall's outward unit normal (from the
/// granular body into the wall) and its tributary wall area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallNode {
    pub node: u32,
    pub normal: Vec2,
    pub area: f64,
}

/// The force a wall exerted on a node over a step, split along the wall.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Normal component (`≤ 0`: the wall pushes; walls never pull).
    pub normal: f64,
    /// Tangential component along `t = (−n_y, n_x)`.
    pub tangential: f64,
}

/// A contact law acting on the grid momentum of a wall node.
pub trait ContactLaw: Send + Sync {
    /// Per-node history (stick/slip state, the previous tangential force).
    type NodeState: Clone + Send + Sync + Default;

    /// Correct `momentum` (the node's `m v*` after the free grid update) for
    /// the wall; `force` is the node's total force this step.
    fn apply(
        &self,
        wall: &WallNode,
        state: &mut Self::NodeState,
        mass: f64,
        momentum: &mut Vec2,
        force: Vec2,
        dt: f64,
    ) -> ContactForce;
}
