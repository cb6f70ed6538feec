//! Wall-law parameters as scenarios give them — friction angles in
//! **degrees**, `c_t` in N/m — and what building a law from them needs.
//!
//! A [`WallLawParams`] struct is what a scenario's `law: Name(…)` parses
//! into (`#[serde(deny_unknown_fields)]`); a registry (`mpm-io`'s
//! `WallLawRegistry`) keeps one per name. It builds its [`ContactLaw`] in a
//! [`WallContext`] (the time step and a typical wall-node mass, for
//! defaults such as [`PenaltyCoulomb::default_c_t`]) and reports the wall
//! friction angle a silo's Janssen initial state assumes when the scenario
//! does not give one.
//!
//! The built-in parameter sets, under the names scenarios use:
//!
//! | RON | law | Janssen's `φ_w` |
//! | --- | --- | --- |
//! | `PenaltyCoulomb(friction_angle, c_t, slip_velocity)` | [`PenaltyCoulomb`] | `friction_angle` |
//! | `MomentumCoulomb(friction_angle)` | [`MomentumCoulomb`] | `friction_angle` |
//! | `Smooth` | [`Smooth`], unilateral | 0° |
//! | `Symmetry` | [`Smooth`], bilateral | 0° |
//! | `Rough` | [`Rough`] | 89° (a no-slip wall: `μ_w` large but finite) |
//!
//! `μ = tan φ_w` with `0 ≤ φ_w < 90°` (docs/equations.md §Frictional wall
//! contact).

use std::convert::Infallible;

use mpm_mesh::{Kinematics, TriMesh};
use serde::de::DeserializeOwned;

use crate::{ContactLaw, MomentumCoulomb, PenaltyCoulomb, Rough, SlipVelocity, Smooth, WallError};

/// What a law's constructor may use besides its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContext {
    /// The time step (s).
    pub dt: f64,
    /// The mass of a wall node whose surrounding cells are full (kg per
    /// metre, or per ring in axisymmetry).
    pub typical_node_mass: f64,
}

impl WallContext {
    /// The context of walls on `mesh` (kinematics `K`) for the time step
    /// `dt` and material of bulk density `density`
    /// ([`typical_node_mass`]).
    pub fn on<K: Kinematics>(mesh: &TriMesh, density: f64, dt: f64) -> WallContext {
        WallContext {
            dt,
            typical_node_mass: typical_node_mass::<K>(mesh, density),
        }
    }
}

/// The mass of a node of `mesh` whose surrounding cells are full of
/// material of bulk density `density`: about two cells' worth (on a
/// triangle mesh six cells share a node, each giving it a third) of the
/// mean cell area, per metre, or per ring at the mesh's mean radius in
/// axisymmetry (`K`). The default penalty's mass scale
/// ([`PenaltyCoulomb::default_c_t`]).
pub fn typical_node_mass<K: Kinematics>(mesh: &TriMesh, density: f64) -> f64 {
    let stats = mesh.stats();
    let area = stats.area / stats.cells as f64;
    let (lo, hi) = mesh.bounding_box();
    let centre = (lo + hi) / 2.0;
    2.0 * density * K::volume_of_area(area, centre)
}

/// A wall law's RON parameters (module docs).
pub trait WallLawParams: DeserializeOwned + 'static {
    /// The law these parameters make.
    type Law: ContactLaw + 'static;
    /// Why the parameters are refused; its message says what to change.
    type Error: std::fmt::Display;

    /// Check the parameters and build the law.
    fn build(&self, context: &WallContext) -> Result<Self::Law, Self::Error>;

    /// The wall friction angle (°) a silo's Janssen initial state assumes
    /// for this wall, checked as [`WallLawParams::build`] checks it.
    fn wall_friction_angle(&self) -> Result<f64, Self::Error>;

    /// What the law says of friction along the wall: by default Coulomb
    /// friction of [`WallLawParams::wall_friction_angle`]; a law that
    /// holds the material without slip (no friction coefficient: what
    /// reads `μ = tan φ_w`, such as EN 1991-4's pressures, cannot take it)
    /// answers [`WallFriction::Sticks`].
    fn friction(&self) -> Result<WallFriction, Self::Error> {
        self.wall_friction_angle().map(WallFriction::Coulomb)
    }
}

/// What a wall law says of friction along the wall
/// ([`WallLawParams::friction`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallFriction {
    /// Coulomb friction of this wall friction angle `φ_w` (°), `μ = tan
    /// φ_w`; 0° is free slip.
    Coulomb(f64),
    /// No slip at all while in contact: no friction coefficient. Janssen's
    /// state takes the angle given here for it (a large but finite `μ_w`).
    Sticks {
        /// The wall friction angle (°) Janssen's state assumes.
        janssen_angle: f64,
    },
}

impl WallFriction {
    /// The wall friction angle (°) a silo's Janssen initial state assumes:
    /// the Coulomb angle, or a sticking law's stand-in.
    pub fn angle(self) -> f64 {
        match self {
            WallFriction::Coulomb(a) => a,
            WallFriction::Sticks { janssen_angle } => janssen_angle,
        }
    }
}

/// `μ = tan φ_w` for a wall friction angle `φ_w ∈ [0, 90)` in degrees.
pub fn friction_coefficient(friction_angle: f64) -> Result<f64, WallError> {
    if (0.0..90.0).contains(&friction_angle) {
        Ok(friction_angle.to_radians().tan())
    } else {
        Err(WallError::FrictionAngle(friction_angle))
    }
}

/// `PenaltyCoulomb(friction_angle: 20.0)`: the seed's penalty stick/slip
/// Coulomb law (§3.4).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PenaltyCoulombParams {
    /// `φ_w` (°).
    pub friction_angle: f64,
    /// The tangential penalty (N/m per node); default
    /// [`PenaltyCoulomb::default_c_t`] of the context's typical node mass
    /// and time step, a tenth of the stability limit `m / Δt²`.
    #[serde(default)]
    pub c_t: Option<f64>,
    /// Which tangential velocity drives the penalty spring: `Final` (after
    /// the contact force, the default here: a sticking node does not creep)
    /// or `Free` (before it, as docs/equations.md states the seed's law; a
    /// sticking node creeps by `Δt F_T / m` per step).
    #[serde(default = "final_slip")]
    pub slip_velocity: SlipVelocity,
}

impl PenaltyCoulombParams {
    /// The law of wall friction angle `friction_angle` (°) with the
    /// default penalty and slip velocity, as
    /// `PenaltyCoulomb(friction_angle: …)` reads.
    pub fn new(friction_angle: f64) -> Self {
        PenaltyCoulombParams {
            friction_angle,
            c_t: None,
            slip_velocity: final_slip(),
        }
    }
}

fn final_slip() -> SlipVelocity {
    SlipVelocity::Final
}

impl WallLawParams for PenaltyCoulombParams {
    type Law = PenaltyCoulomb;
    type Error = WallError;

    fn build(&self, context: &WallContext) -> Result<PenaltyCoulomb, WallError> {
        let c_t = self
            .c_t
            .unwrap_or_else(|| PenaltyCoulomb::default_c_t(context.typical_node_mass, context.dt));
        Ok(
            PenaltyCoulomb::new(friction_coefficient(self.friction_angle)?, c_t)?
                .with_slip_velocity(self.slip_velocity),
        )
    }

    fn wall_friction_angle(&self) -> Result<f64, WallError> {
        friction_coefficient(self.friction_angle).map(|_| self.friction_angle)
    }
}

/// `MomentumCoulomb(friction_angle: 20.0)`: momentum-exchange Coulomb
/// friction (Bardenhagen et al. 2000).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MomentumCoulombParams {
    /// `φ_w` (°).
    pub friction_angle: f64,
}

impl WallLawParams for MomentumCoulombParams {
    type Law = MomentumCoulomb;
    type Error = WallError;

    fn build(&self, _: &WallContext) -> Result<MomentumCoulomb, WallError> {
        MomentumCoulomb::new(friction_coefficient(self.friction_angle)?)
    }

    fn wall_friction_angle(&self) -> Result<f64, WallError> {
        friction_coefficient(self.friction_angle).map(|_| self.friction_angle)
    }
}

/// A law written by its name alone: its parameter type (a unit struct),
/// the law it builds and its friction (the wall friction angle it reports
/// is the friction's [`WallFriction::angle`]).
macro_rules! unit_params {
    ($(#[$doc:meta])* $params:ident => $law:ty = $value:expr, friction: $friction:expr) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
        pub struct $params;

        impl WallLawParams for $params {
            type Law = $law;
            type Error = Infallible;

            fn build(&self, _: &WallContext) -> Result<$law, Infallible> {
                Ok($value)
            }

            fn wall_friction_angle(&self) -> Result<f64, Infallible> {
                Ok($friction.angle())
            }

            fn friction(&self) -> Result<WallFriction, Infallible> {
                Ok($friction)
            }
        }
    };
}

unit_params! {
    /// `Smooth`: free slip; the material may leave the wall.
    SmoothParams => Smooth = Smooth { bilateral: false }, friction: WallFriction::Coulomb(0.0)
}

unit_params! {
    /// `Symmetry`: free slip, bilateral (a symmetry line).
    SymmetryParams => Smooth = Smooth { bilateral: true }, friction: WallFriction::Coulomb(0.0)
}

unit_params! {
    /// `Rough`: no slip while in contact ([`WallFriction::Sticks`]); it
    /// reports 89°, since Janssen's state needs a finite `μ_w = tan φ_w`.
    RoughParams => Rough = Rough, friction: WallFriction::Sticks { janssen_angle: 89.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_angles_of_90_degrees_and_more_are_refused() {
        assert_eq!(friction_coefficient(0.0), Ok(0.0));
        assert!((friction_coefficient(45.0).unwrap() - 1.0).abs() < 1e-15);
        for bad in [90.0, 95.0, -1.0, f64::NAN] {
            assert!(matches!(
                friction_coefficient(bad),
                Err(WallError::FrictionAngle(_))
            ));
        }
        let p = MomentumCoulombParams {
            friction_angle: 95.0,
        };
        assert_eq!(p.wall_friction_angle(), Err(WallError::FrictionAngle(95.0)));
    }

    #[test]
    fn the_default_penalty_comes_from_the_context() {
        let p = PenaltyCoulombParams {
            friction_angle: 20.0,
            c_t: None,
            slip_velocity: SlipVelocity::Final,
        };
        let context = WallContext {
            dt: 1e-3,
            typical_node_mass: 2.0,
        };
        let law = p.build(&context).unwrap();
        assert_eq!(law.c_t, PenaltyCoulomb::default_c_t(2.0, 1e-3));
        assert_eq!(law.slip_velocity, SlipVelocity::Final);
        assert_eq!(p.wall_friction_angle(), Ok(20.0));
    }

    #[test]
    fn a_law_says_whether_it_sticks_or_has_a_friction_coefficient() {
        assert_eq!(
            PenaltyCoulombParams::new(20.0).friction(),
            Ok(WallFriction::Coulomb(20.0))
        );
        assert_eq!(SmoothParams.friction(), Ok(WallFriction::Coulomb(0.0)));
        let rough = RoughParams.friction().unwrap();
        assert_eq!(
            rough,
            WallFriction::Sticks {
                janssen_angle: 89.0
            }
        );
        assert_eq!(RoughParams.wall_friction_angle(), Ok(rough.angle()));
        // A refused angle is refused by the default as by the angle.
        let bad = MomentumCoulombParams {
            friction_angle: 95.0,
        };
        assert_eq!(bad.friction(), Err(WallError::FrictionAngle(95.0)));
    }

    #[test]
    fn a_typical_node_carries_two_mean_cells_of_material() {
        use mpm_mesh::{rectangle, Axisymmetric, Diagonal, PlaneStrain};
        // 2 m × 1 m in 4 × 2 squares cut in two: cells of 1/8 m².
        let mesh = rectangle(0.0, 0.0, 2.0, 1.0, 4, 2, Diagonal::Alternating).unwrap();
        let m = typical_node_mass::<PlaneStrain>(&mesh, 1000.0);
        assert!((m - 250.0).abs() < 1e-9, "{m}");
        // In axisymmetry a ring at the mean radius r = 1 m: 2π r times.
        let m = typical_node_mass::<Axisymmetric>(&mesh, 1000.0);
        assert!((m - 250.0 * 2.0 * std::f64::consts::PI).abs() < 1e-9, "{m}");
        let c = WallContext::on::<PlaneStrain>(&mesh, 1000.0, 1e-4);
        assert_eq!((c.dt, c.typical_node_mass), (1e-4, 250.0));
    }
}
