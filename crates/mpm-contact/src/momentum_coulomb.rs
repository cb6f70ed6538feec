//! Momentum-exchange Coulomb friction (Bardenhagen, Brackbill & Sulsky,
//! *The material-point method for granular materials*, CMAME 187, 2000,
//! eq. 10; EQUATIONS.md §Frictional wall contact).
//!
//! For a node moving into the wall (`p*_N > 0`): cancel the normal momentum,
//! `Δp_N = −p*_N`, then reduce the magnitude of the tangential momentum by
//! at most `μ |Δp_N|`, never reversing it:
//!
//! ```text
//! p_T = p*_T − sign(p*_T) min(|p*_T|, μ p*_N),
//! F_cN = −p*_N / Δt,    F_T = (p_T − p*_T) / Δt,    |F_T| ≤ μ |F_cN|.
//! ```
//!
//! No penalty parameter and no history: the node sticks exactly when the
//! Coulomb limit can absorb its whole tangential momentum.

use crate::law::{approach, check_friction, tangent};
use crate::{ContactForce, ContactLaw, Vec2, WallError, WallNode};

/// Momentum-exchange Coulomb friction with coefficient `mu = tan φ_w`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MomentumCoulomb {
    pub mu: f64,
}

impl MomentumCoulomb {
    /// Checked constructor: `mu` finite and `≥ 0`.
    pub fn new(mu: f64) -> Result<MomentumCoulomb, WallError> {
        Ok(MomentumCoulomb {
            mu: check_friction(mu)?,
        })
    }
}

impl ContactLaw for MomentumCoulomb {
    type NodeState = ();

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
        let t = tangent(normal);
        let pt = momentum.dot(&t);
        let dpt = -pt.signum() * pt.abs().min(self.mu * pn);
        *momentum += normal * (-pn) + t * dpt;
        ContactForce {
            normal: -pn / dt,
            tangential: dpt / dt,
        }
    }
}
