//! A body's particles from its seeds ([`mpm_mesh::seeding`]): each seed's
//! area becomes a volume (a ring's in axisymmetry, [`Kinematics`]), the
//! volume a mass at the body's density, its height a layer tag, its
//! place an initial velocity and, under the body's own weight, an initial
//! stress ([`InitialState`]).
//!
//! ```
//! use mpm_core::body::{particles, Body, InitialVelocity};
//! use mpm_core::{PlaneStrain, Vec2, ZeroStress};
//! use mpm_mesh::seeding::lattice_in;
//!
//! let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|p| Vec2::new(p.0, p.1));
//! let seeds = lattice_in(&square, 0.25);
//! let body = Body {
//!     density: 1500.0,
//!     gravity: 9.81,
//!     layers: 2,
//!     velocity: InitialVelocity::Rest,
//!     state: &ZeroStress,
//! };
//! let p = particles::<PlaneStrain>(&square, &seeds, &body);
//! assert_eq!(p.len(), 16);
//! let mass: f64 = p.iter().map(|p| p.mass).sum();
//! assert!((mass - 1500.0).abs() < 1e-9);
//! ```

use mpm_mesh::seeding::Seed;
use mpm_mesh::{Kinematics, Vec2};

use crate::initial_state::{BodyLoad, InitialState};
use crate::particles::ParticleInit;

/// How a body moves at the start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InitialVelocity {
    /// At rest.
    Rest,
    /// A rigid motion: `v = translation + ω × (x − centre)`.
    Rigid {
        /// The velocity of the centre (m/s).
        translation: Vec2,
        /// The angular velocity ω (rad/s, counter-clockwise positive).
        angular: f64,
        /// The centre of the rotation (m).
        centre: Vec2,
    },
    /// An axial sine, `v = (A sin(k x), 0)`: a vibrating bar's first
    /// mode.
    AxialSine {
        /// The amplitude `A` (m/s).
        amplitude: f64,
        /// The wavenumber `k` (rad/m).
        wavenumber: f64,
    },
}

impl InitialVelocity {
    /// The velocity at `x`.
    pub fn at(&self, x: Vec2) -> Vec2 {
        match *self {
            InitialVelocity::Rest => Vec2::zeros(),
            InitialVelocity::Rigid {
                translation,
                angular,
                centre,
            } => {
                let r = x - centre;
                Vec2::new(translation.x - angular * r.y, translation.y + angular * r.x)
            }
            InitialVelocity::AxialSine {
                amplitude,
                wavenumber,
            } => Vec2::new(amplitude * (wavenumber * x.x).sin(), 0.0),
        }
    }
}

/// What a body's particles are made of, besides where they are.
#[derive(Clone, Copy)]
pub struct Body<'a> {
    /// The bulk density (kg/m³).
    pub density: f64,
    /// The magnitude of gravity (m/s²), for the initial stress.
    pub gravity: f64,
    /// The horizontal layers the body is tagged in, equal in height (at
    /// least 1).
    pub layers: u32,
    /// How it moves at the start.
    pub velocity: InitialVelocity,
    /// Its initial stress.
    pub state: &'a dyn InitialState,
}

/// The lowest and highest `y` of `outline`.
pub fn vertical_span(outline: &[Vec2]) -> (f64, f64) {
    outline
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        })
}

/// The layer (`0..layers`) of height `y` in a body spanning `ymin..ymax`
/// cut into `layers` equal horizontal layers, counted from the bottom;
/// heights outside go to the nearest layer.
pub fn layer_of(y: f64, (ymin, ymax): (f64, f64), layers: u32) -> u32 {
    (((y - ymin) / (ymax - ymin)) * layers as f64)
        .floor()
        .clamp(0.0, (layers - 1) as f64) as u32
}

/// The particles of `body` (its outline `outline`) at `seeds`: each one's
/// volume `K::volume_of_area` (a ring's in axisymmetry) and mass `ρ V`,
/// its layer by height within the outline ([`layer_of`]), its initial
/// velocity, and its initial stress under the body's weight (its top the
/// outline's highest point).
pub fn particles<K: Kinematics>(
    outline: &[Vec2],
    seeds: &[Seed],
    body: &Body,
) -> Vec<ParticleInit> {
    let span = vertical_span(outline);
    let load = BodyLoad {
        density: body.density,
        gravity: body.gravity,
        top: span.1,
    };
    seeds
        .iter()
        .map(|s| {
            let volume = K::volume_of_area(s.area, s.position);
            ParticleInit {
                position: s.position,
                velocity: body.velocity.at(s.position),
                mass: body.density * volume,
                volume,
                stress: body.state.stress(s.position, &load),
                layer: layer_of(s.position.y, span, body.layers),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Axisymmetric, Geostatic, PlaneStrain, ZeroStress};
    use mpm_mesh::seeding::lattice;

    fn square(side: f64) -> [Vec2; 4] {
        [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)].map(|p| Vec2::new(p.0, p.1))
    }

    #[test]
    fn a_plane_body_holds_its_density_times_its_area() {
        let seeds = lattice(Vec2::zeros(), Vec2::new(0.5, 0.5), (4, 4), 2, |_| true);
        let body = Body {
            density: 1200.0,
            gravity: 0.0,
            layers: 1,
            velocity: InitialVelocity::Rest,
            state: &ZeroStress,
        };
        let p = particles::<PlaneStrain>(&square(2.0), &seeds, &body);
        let (m, v): (f64, f64) = p
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.mass, a.1 + p.volume));
        // 2 m × 2 m × 1 m of depth.
        assert!(
            (v - 4.0).abs() < 1e-12 && (m - 4800.0).abs() < 1e-9,
            "{m} {v}"
        );
        assert!(p
            .iter()
            .all(|p| p.layer == 0 && p.velocity == Vec2::zeros()));
    }

    #[test]
    fn an_axisymmetric_body_holds_its_rings_volume() {
        // The annulus r ∈ [0, 1], 1 m high: V = π r² h = π.
        let seeds = lattice(Vec2::zeros(), Vec2::new(0.01, 0.1), (100, 10), 1, |_| true);
        let body = Body {
            density: 1.0,
            gravity: 0.0,
            layers: 1,
            velocity: InitialVelocity::Rest,
            state: &ZeroStress,
        };
        let v: f64 = particles::<Axisymmetric>(&square(1.0), &seeds, &body)
            .iter()
            .map(|p| p.volume)
            .sum();
        assert!((v - std::f64::consts::PI).abs() < 1e-9, "{v}");
    }

    #[test]
    fn layers_cut_the_body_into_equal_heights_from_the_bottom() {
        let span = (1.0, 3.0);
        assert_eq!(layer_of(1.0, span, 4), 0);
        assert_eq!(layer_of(1.49, span, 4), 0);
        assert_eq!(layer_of(1.51, span, 4), 1);
        assert_eq!(layer_of(2.99, span, 4), 3);
        // The top and beyond go to the top layer, below to the bottom one.
        assert_eq!(layer_of(3.0, span, 4), 3);
        assert_eq!(layer_of(0.0, span, 4), 0);
    }

    #[test]
    fn a_rigid_rotation_moves_each_point_perpendicular_to_its_radius() {
        let v = InitialVelocity::Rigid {
            translation: Vec2::new(1.0, -2.0),
            angular: 3.0,
            centre: Vec2::new(0.5, 0.5),
        };
        // r = (1, 0): ω × r = (0, 3).
        assert_eq!(v.at(Vec2::new(1.5, 0.5)), Vec2::new(1.0, 1.0));
        let sine = InitialVelocity::AxialSine {
            amplitude: 2.0,
            wavenumber: std::f64::consts::FRAC_PI_2,
        };
        assert!((sine.at(Vec2::new(1.0, 7.0)) - Vec2::new(2.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn the_stress_is_the_states_under_the_bodys_own_weight() {
        let seeds = [Seed {
            position: Vec2::new(0.5, 0.25),
            area: 0.01,
        }];
        let body = Body {
            density: 1000.0,
            gravity: 10.0,
            layers: 1,
            velocity: InitialVelocity::Rest,
            state: &Geostatic { k0: 0.5 },
        };
        let p = particles::<PlaneStrain>(&square(1.0), &seeds, &body);
        // 0.75 m below the top: σ_yy = −ρ g d = −7500 Pa, σ_xx = K0 σ_yy.
        let s = p[0].stress;
        assert!(
            (s.yy + 7500.0).abs() < 1e-9 && (s.xx + 3750.0).abs() < 1e-9,
            "{s:?}"
        );
    }
}
