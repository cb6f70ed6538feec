//! Sources: where particles enter the model. The step asks every source at
//! its start (before the stencils are built) for the particles due by then;
//! they join their material group at rest or with their given velocity,
//! stress free unless the source says otherwise, and with the material
//! state the law derives from their stress and density
//! ([`mpm_constitutive::Material::init`]).
//!
//! [`Inflow`] releases a block of particles periodically: the paper's
//! filling problem (portions released every 0.2 s, docs/scenarios.md
//! §Filling).

use mpm_checkpoint::{DecodeError, Reader, Writer};
use mpm_mesh::seeding::{lattice, lattice_counts};
use mpm_mesh::{Kinematics, Vec2};

use crate::error::SetupError;
use crate::particles::ParticleInit;

/// Adds particles to the model.
pub trait Source: Send + Sync {
    /// A name for messages.
    fn name(&self) -> &str;
    /// The material group its particles join.
    fn group(&self) -> usize;
    /// Append to `out` the particles due at time `t` (not yet released).
    fn release(&mut self, t: f64, out: &mut Vec<ParticleInit>);
    /// Every particle it will ever release (positions, masses, volumes and
    /// stresses as released; layer tags aside), for checks before the run:
    /// that they lie in the mesh, and the stable step of their material.
    fn particles(&self) -> Vec<ParticleInit>;
    /// Write what the source has done so far (a checkpoint).
    fn save_state(&self, w: &mut Writer);
    /// Take back what [`Source::save_state`] wrote.
    fn load_state(&mut self, r: &mut Reader) -> Result<(), DecodeError>;
}

/// How the particles of a block are laid out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BlockLayout {
    /// `nx × ny` particles at the centres of equal cells.
    Grid {
        /// Particles along `x`.
        nx: usize,
        /// Particles along `y`.
        ny: usize,
    },
    /// A square lattice of this spacing (m), centred in the block.
    Spacing(f64),
}

/// How heavy a block is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BlockAmount {
    /// The bulk density (kg/m³).
    Density(f64),
    /// The mass of one portion (kg per metre of depth in plane strain, of
    /// the whole ring in axisymmetry); each particle gets a share in
    /// proportion to its volume.
    Mass(f64),
}

/// When an [`Inflow`] releases its portions: at `first`, `first + period`,
/// … up to `last` (inclusive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReleaseTimes {
    /// The first release (s).
    pub first: f64,
    /// The time between releases (s).
    pub period: f64,
    /// No portion is released after this time (s).
    pub last: f64,
}

/// A block of particles of one material released periodically (module
/// docs). Portion `k` carries layer tag `first_layer + k /
/// releases_per_layer`, so that consecutive portions can be coloured as
/// one layer.
#[derive(Clone, Debug)]
pub struct Inflow {
    name: String,
    group: usize,
    portion: Vec<ParticleInit>,
    times: ReleaseTimes,
    first_layer: u32,
    releases_per_layer: u32,
    released: u64,
}

impl Inflow {
    /// A block `min`–`max` of `layout` and `amount`, moving at `velocity`,
    /// joining group `group`, released at `times`, with kinematics `K`
    /// (particle volumes are rings in axisymmetry).
    #[allow(clippy::too_many_arguments)]
    pub fn block<K: Kinematics>(
        name: impl Into<String>,
        group: usize,
        (min, max): (Vec2, Vec2),
        layout: BlockLayout,
        amount: BlockAmount,
        velocity: Vec2,
        times: ReleaseTimes,
        (first_layer, releases_per_layer): (u32, u32),
    ) -> Result<Inflow, SetupError> {
        let name = name.into();
        let bad = |m: String| {
            Err(SetupError::BadSource {
                name: name.clone(),
                reason: m,
            })
        };
        let (w, h) = (max.x - min.x, max.y - min.y);
        if !(w > 0.0 && h > 0.0 && w.is_finite() && h.is_finite()) {
            return bad(format!(
                "the block needs min < max in x and y (got ({}, {}) to ({}, {}))",
                min.x, min.y, max.x, max.y
            ));
        }
        let (nx, ny) = match layout {
            BlockLayout::Grid { nx, ny } if nx > 0 && ny > 0 => (nx, ny),
            BlockLayout::Grid { nx, ny } => {
                return bad(format!("the block needs nx, ny ≥ 1 (got {nx} × {ny})"))
            }
            BlockLayout::Spacing(s) if s > 0.0 && s.is_finite() => lattice_counts(max - min, s),
            BlockLayout::Spacing(s) => {
                return bad(format!("the spacing must be positive (got {s} m)"))
            }
        };
        let ReleaseTimes {
            first,
            period,
            last,
        } = times;
        if !(first >= 0.0 && first.is_finite() && last >= first && last.is_finite()) {
            return bad(format!(
                "the releases need 0 ≤ first ≤ last (got first = {first} s, last = {last} s)"
            ));
        }
        if !(period > 0.0 && period.is_finite()) && last > first {
            return bad(format!(
                "the period must be positive when last > first (got {period} s)"
            ));
        }
        if releases_per_layer == 0 {
            return bad("releases_per_layer must be at least 1".into());
        }
        let cell = Vec2::new(w / nx as f64, h / ny as f64);
        let mut portion: Vec<ParticleInit> = lattice(min, cell, (nx, ny), 1, |_| true)
            .into_iter()
            .map(|s| {
                let volume = K::volume_of_area(s.area, s.position);
                ParticleInit {
                    position: s.position,
                    velocity,
                    mass: volume,
                    volume,
                    stress: mpm_constitutive::Sym3::ZERO,
                    layer: first_layer,
                }
            })
            .collect();
        let rho = match amount {
            BlockAmount::Density(rho) => rho,
            BlockAmount::Mass(m) => m / portion.iter().map(|p| p.volume).sum::<f64>(),
        };
        if !(rho > 0.0 && rho.is_finite()) {
            return bad(format!(
                "the block's density (or mass) must be positive (got ρ = {rho} kg/m³)"
            ));
        }
        for p in &mut portion {
            p.mass = rho * p.volume;
        }
        Ok(Inflow {
            name,
            group,
            portion,
            times,
            first_layer,
            releases_per_layer,
            released: 0,
        })
    }

    /// The release times `first + k period` up to `last`.
    pub fn release_count(&self) -> u64 {
        let ReleaseTimes {
            first,
            period,
            last,
        } = self.times;
        if last > first {
            ((last - first) / period + 1e-9).floor() as u64 + 1
        } else {
            1
        }
    }

    /// One portion, as it is released (layer of the first).
    pub fn portion(&self) -> &[ParticleInit] {
        &self.portion
    }

    /// Portions released so far.
    pub fn released(&self) -> u64 {
        self.released
    }

    fn time_of(&self, k: u64) -> f64 {
        self.times.first + k as f64 * self.times.period
    }
}

impl Source for Inflow {
    fn name(&self) -> &str {
        &self.name
    }

    fn group(&self) -> usize {
        self.group
    }

    fn release(&mut self, t: f64, out: &mut Vec<ParticleInit>) {
        // A release is due once the clock has reached its time, up to a
        // rounding of the summed steps.
        let tol = 1e-9 * self.times.period.max(1e-6);
        while self.released < self.release_count() && self.time_of(self.released) <= t + tol {
            let layer = self.first_layer + (self.released / self.releases_per_layer as u64) as u32;
            out.extend(self.portion.iter().map(|p| ParticleInit { layer, ..*p }));
            self.released += 1;
        }
    }

    fn particles(&self) -> Vec<ParticleInit> {
        self.portion.clone()
    }

    /// The count of portions released.
    fn save_state(&self, w: &mut Writer) {
        w.str(&self.name);
        w.u64(self.released);
    }

    fn load_state(&mut self, r: &mut Reader) -> Result<(), DecodeError> {
        let name = r.str()?;
        if name != self.name {
            return Err(DecodeError::Mismatch(format!(
                "the source `{name}` where this run has `{}`",
                self.name
            )));
        }
        self.released = r.u64()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mpm_mesh::{Axisymmetric, PlaneStrain};

    fn block<K: Kinematics>(amount: BlockAmount, times: ReleaseTimes) -> Inflow {
        Inflow::block::<K>(
            "hopper feed",
            0,
            (Vec2::new(0.1, 1.0), Vec2::new(0.3, 1.1)),
            BlockLayout::Grid { nx: 16, ny: 9 },
            amount,
            Vec2::zeros(),
            times,
            (0, 4),
        )
        .unwrap()
    }

    #[test]
    fn a_portion_weighs_what_was_asked() {
        let times = ReleaseTimes {
            first: 0.0,
            period: 0.2,
            last: 42.0,
        };
        let b = block::<PlaneStrain>(BlockAmount::Mass(20.0), times);
        assert_eq!(b.portion().len(), 144);
        let m: f64 = b.portion().iter().map(|p| p.mass).sum();
        assert!((m - 20.0).abs() < 1e-12, "{m}");
        // 0.2 × 0.1 m² at 1000 kg/m³ is the seed's 20 kg portion.
        let d = block::<PlaneStrain>(BlockAmount::Density(1000.0), times);
        let m: f64 = d.portion().iter().map(|p| p.mass).sum();
        assert!((m - 20.0).abs() < 1e-12, "{m}");
        assert_eq!(b.release_count(), 211);
        // Rings: the volume grows with the radius, so does the mass.
        let a = block::<Axisymmetric>(BlockAmount::Mass(20.0), times);
        let m: f64 = a.portion().iter().map(|p| p.mass).sum();
        assert!((m - 20.0).abs() < 1e-12, "{m}");
        assert!(a.portion()[15].mass > a.portion()[0].mass);
    }

    #[test]
    fn portions_are_released_on_time_with_a_layer_per_four() {
        let times = ReleaseTimes {
            first: 0.1,
            period: 0.2,
            last: 1.5,
        };
        let mut b = block::<PlaneStrain>(BlockAmount::Density(1000.0), times);
        assert_eq!(b.release_count(), 8);
        let mut out = Vec::new();
        b.release(0.05, &mut out);
        assert!(out.is_empty());
        b.release(0.1, &mut out);
        assert_eq!(out.len(), 144);
        // A step that jumps over two release times releases both.
        b.release(0.5 + 1e-12, &mut out);
        assert_eq!(out.len(), 3 * 144);
        b.release(10.0, &mut out);
        assert_eq!(out.len(), 8 * 144);
        let layers: Vec<u32> = out.chunks(144).map(|c| c[0].layer).collect();
        assert_eq!(layers, [0, 0, 0, 0, 1, 1, 1, 1]);
        assert_eq!(b.released(), 8);
    }

    #[test]
    fn bad_blocks_are_refused_naming_the_source() {
        let times = ReleaseTimes {
            first: 0.0,
            period: 0.0,
            last: 1.0,
        };
        let e = Inflow::block::<PlaneStrain>(
            "feed",
            0,
            (Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0)),
            BlockLayout::Grid { nx: 2, ny: 2 },
            BlockAmount::Density(1000.0),
            Vec2::zeros(),
            times,
            (0, 1),
        )
        .unwrap_err();
        assert!(e.to_string().contains("`feed`"), "{e}");
        assert!(e.to_string().contains("period"), "{e}");
    }
}
