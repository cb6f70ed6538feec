//! A downstream crate that adds its own wall contact law to `silo-mpm`.
//!
//! [`AdhesiveCoulomb`] is Coulomb friction with adhesion: at a wall node
//! the tangential force is limited by
//!
//! ```text
//! |F_T| ≤ c A + μ max(−F_cN, 0),
//! ```
//!
//! `c` the adhesion (Pa), `A` the node's tributary wall area
//! ([`WallNode::area`]: `ℓ × 1 m` in plane strain, the ring's `2π ℓ x̄` in
//! axisymmetry), `μ = tan φ_w`, `F_cN ≤ 0` in compression. It is enforced
//! by momentum exchange ([`mpm_contact::momentum_coulomb::exchange`],
//! docs/equations.md §Frictional wall contact): the normal momentum is
//! cancelled and the tangential momentum reduced by at most `Δt` times the
//! limit, never reversed; no penalty.
//!
//! **Choice: a bonded node is held against separation up to `c A`.** A node
//! that has touched the wall is bonded to it; while bonded it is held at
//! the wall as long as the pull needed, `F_cN = −p*_N/Δt > 0`, is at most
//! `c A` (no friction then: `|F_T| ≤ c A`). A larger pull breaks the bond
//! and the node leaves freely, as at every shipped wall, until it touches
//! again. The history is needed: without it the law could not tell a node
//! that was in contact from one that never was. And holding is needed: a
//! law with adhesion only while pressed loses it in every step in which
//! the node's normal vibration lifts it: tried on the block of the tests
//! (held here from `c* = 863 Pa` on), that variant still slid at `1.5 c*`
//! (3 cm in 0.5 s, at 0.3 m/s at the end) and held only from about `3 c*`.
//!
//! The law is registered under the RON name `AdhesiveCoulomb` next to the
//! shipped wall laws ([`registries`]); scenarios then write
//! `law: AdhesiveCoulomb(friction_angle: 16.7, adhesion: 1500.0)` and run
//! through the stock [`mpm_io::load_str`] and [`mpm_io::run()`], unchanged.

use mpm_contact::{
    friction_coefficient, ContactForce, ContactLaw, Support, Vec2, WallContext, WallError,
    WallLawParams, WallNode,
};
use mpm_io::Registries;

/// Coulomb friction with adhesion (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdhesiveCoulomb {
    /// `μ = tan φ_w`.
    pub mu: f64,
    /// `c` (Pa).
    pub adhesion: f64,
}

impl ContactLaw for AdhesiveCoulomb {
    /// Whether the node is bonded to the wall (it has touched it and the
    /// bond has not broken since).
    type NodeState = bool;

    fn apply(
        &self,
        node: &WallNode,
        bonded: &mut bool,
        _: f64,
        p: &mut Vec2,
        dt: f64,
    ) -> ContactForce {
        let pn = p.dot(&node.normal);
        // c A as an impulse over the step: the bond's strength.
        let bond = dt * self.adhesion * node.area;
        if pn <= 0.0 && !(*bonded && -pn <= bond) {
            *bonded = false;
            return ContactForce::default();
        }
        *bonded = true;
        let limit = bond + self.mu * pn.max(0.0);
        mpm_contact::momentum_coulomb::exchange(node.normal, p, pn, dt, limit)
    }

    /// At rest the quasi-static solve sees the friction alone (the
    /// adhesion holds nothing up in a bin pressed against its walls).
    fn support(&self) -> Support {
        Support {
            mu: self.mu,
            bilateral: false,
        }
    }
}

/// `AdhesiveCoulomb(friction_angle: 16.7, adhesion: 1500.0)` in a scenario.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdhesiveCoulombParams {
    /// `φ_w` (°).
    pub friction_angle: f64,
    /// `c` (Pa).
    pub adhesion: f64,
}

/// Why a set of adhesive-wall parameters is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AdhesionError {
    #[error(transparent)]
    Wall(#[from] WallError),
    #[error(
        "adhesion must be non-negative and finite (got {0} Pa): give `adhesion` in Pa, e.g. 500.0"
    )]
    Adhesion(f64),
}

impl WallLawParams for AdhesiveCoulombParams {
    type Law = AdhesiveCoulomb;
    type Error = AdhesionError;

    fn build(&self, _: &WallContext) -> Result<AdhesiveCoulomb, AdhesionError> {
        let c = self.adhesion;
        if !(c.is_finite() && c >= 0.0) {
            return Err(AdhesionError::Adhesion(c));
        }
        Ok(AdhesiveCoulomb {
            mu: friction_coefficient(self.friction_angle)?,
            adhesion: c,
        })
    }

    /// A silo's Janssen state takes the friction alone.
    fn wall_friction_angle(&self) -> Result<f64, AdhesionError> {
        Ok(friction_coefficient(self.friction_angle).map(|_| self.friction_angle)?)
    }
}

/// The shipped material and wall laws plus `AdhesiveCoulomb`.
pub fn registries() -> Registries {
    let mut r = Registries::with_builtin();
    r.wall_laws
        .register::<AdhesiveCoulombParams>("AdhesiveCoulomb");
    r
}

/// The scenario this crate ships: a block held on a 45° incline.
pub const SCENARIO: &str = include_str!("../scenario.ron");

/// Load and run a scenario with the registries, as `mpm run` does.
pub use mpm_io::downstream::{run_scenario, Error};

#[cfg(test)]
mod tests {
    use super::*;

    /// A floor node `n = (0, −1)`, `t = (1, 0)` of area 0.5 m², Δt = 0.01 s,
    /// c = 100 Pa: the bond is `c A = 50 N`, an impulse of 0.5 N s. Pressed
    /// with `p*_N = 0.04 N s` (`F_cN = −4 N`) the shear limit is
    /// `c A + μ |F_cN| = 50 + 0.25 × 4 = 51 N`, an impulse of 0.51 N s.
    fn apply(bonded: &mut bool, p: Vec2) -> (Vec2, ContactForce) {
        let law = AdhesiveCoulomb {
            mu: 0.25,
            adhesion: 100.0,
        };
        let node = WallNode {
            area: 0.5,
            ..WallNode::unit(Vec2::new(0.0, -1.0))
        };
        let mut p = p;
        let f = law.apply(&node, bonded, 2.0, &mut p, 0.01);
        (p, f)
    }

    #[test]
    fn adhesion_adds_c_a_to_the_coulomb_limit() {
        // |p*_T| = 0.5 N s ≤ 0.51: the node stops, and is bonded.
        let mut bonded = false;
        let (q, f) = apply(&mut bonded, Vec2::new(0.5, -0.04));
        assert_eq!(q, Vec2::zeros());
        assert!((f.normal + 4.0).abs() < 1e-12 && (f.tangential + 50.0).abs() < 1e-12);
        assert!(bonded);
        // |p*_T| = 1 N s: it slides on, slowed by the whole limit, 51 N.
        let (q, f) = apply(&mut false, Vec2::new(1.0, -0.04));
        assert!((q.x - 0.49).abs() < 1e-12 && q.y == 0.0);
        assert!((f.tangential + 51.0).abs() < 1e-12);
    }

    #[test]
    fn a_bonded_node_is_held_against_separation_up_to_c_a() {
        // Pulled away with 0.3 N s < 0.5 N s: held, with F_cN = +30 N and
        // the adhesion alone against slip (no friction under tension).
        let mut bonded = true;
        let (q, f) = apply(&mut bonded, Vec2::new(1.0, 0.3));
        assert!(bonded && q.y == 0.0 && (q.x - 0.5).abs() < 1e-12);
        assert!((f.normal - 30.0).abs() < 1e-12 && (f.tangential + 50.0).abs() < 1e-12);
        // Pulled with 0.6 N s > 0.5 N s: the bond breaks, the node leaves.
        let p = Vec2::new(1.0, 0.6);
        assert_eq!(apply(&mut bonded, p), (p, ContactForce::default()));
        assert!(!bonded);
        // A node that was never bonded separates freely.
        let p = Vec2::new(0.3, 0.04);
        assert_eq!(apply(&mut false, p), (p, ContactForce::default()));
    }

    #[test]
    fn parameters_refuse_unphysical_values() {
        let p = |friction_angle, adhesion| {
            AdhesiveCoulombParams {
                friction_angle,
                adhesion,
            }
            .build(&WallContext {
                dt: 1e-3,
                typical_node_mass: 1.0,
            })
        };
        assert!(matches!(p(20.0, -1.0), Err(AdhesionError::Adhesion(_))));
        assert!(matches!(p(95.0, 1.0), Err(AdhesionError::Wall(_))));
        assert_eq!(p(45.0, 10.0).unwrap().adhesion, 10.0);
    }
}
