//! Perfectly rough (no-slip) walls: a node moving into the wall
//! (`p*_N > 0`) is stopped, `p = 0`; a node moving away separates freely.
//! Unbounded friction: `|F_T|` is not limited by `μ |F_cN|`.

use crate::law::Support;
use crate::law::{approach, tangent};
use crate::{ContactForce, ContactLaw, Vec2, WallNode};

/// No slip while in contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rough;

impl ContactLaw for Rough {
    type NodeState = ();

    fn support(&self) -> Support {
        Support {
            mu: f64::INFINITY,
            bilateral: false,
        }
    }

    fn apply(
        &self,
        node: &WallNode,
        _state: &mut (),
        _mass: f64,
        momentum: &mut Vec2,
        dt: f64,
    ) -> ContactForce {
        let normal = node.normal;
        let Some(pn) = approach(normal, *momentum) else {
            return ContactForce::default();
        };
        let pt = momentum.dot(&tangent(normal));
        *momentum = Vec2::zeros();
        ContactForce {
            normal: -pn / dt,
            tangential: -pt / dt,
        }
    }
}
