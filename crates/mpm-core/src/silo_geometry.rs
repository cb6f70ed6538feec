//! The geometry of a silo section as the silo builder draws it (outlet
//! centred on `x = 0` at `y = 0`, the bin's walls at `x = ±w`, a hopper
//! from the outlets' outer edges up to the transition at height `h_t`, or
//! a flat floor): the outline of a fill of level top, and a hopper's slope
//! as EN 1991-4 reads it ([`crate::design_loads::Hopper`]).

use mpm_mesh::Vec2;

use crate::design_loads::Hopper;

/// A silo section: what its fills and hopper are drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SiloSection {
    /// The bin's half-width (its radius in axisymmetry), `w` (m).
    pub half_width: f64,
    /// The outer edges of the outlets, `x` of the leftmost's left edge
    /// and of the rightmost's right edge (m): the floor or hopper runs
    /// from them to the walls.
    pub outlet_edges: (f64, f64),
    /// The height of the transition from hopper to vertical walls, `0`
    /// for a flat bottom (m).
    pub transition: f64,
}

impl SiloSection {
    /// The outline of a fill of the bin up to the level `height`: from
    /// the right outlet edge along the floor or up the hopper (to the
    /// level, if it lies below the transition) and up the right wall,
    /// back along the level and down the left side (`half`: down the axis
    /// `x = 0` of a half or axisymmetric model instead), counter-clockwise.
    pub fn fill_outline(&self, height: f64, half: bool) -> Vec<Vec2> {
        let (w, (lo, hi)) = (self.half_width, self.outlet_edges);
        let right = self.fill_side(hi, w, height);
        if half {
            let mut p = vec![Vec2::new(0.0, 0.0)];
            p.extend(right.iter().copied());
            p.push(Vec2::new(0.0, height));
            p
        } else {
            let mut p = right;
            p.extend(self.fill_side(lo, -w, height).into_iter().rev());
            p
        }
    }

    /// One side of a fill up to `height`, from the outlet edge `edge`
    /// to the wall at `wall` and up it to the level.
    fn fill_side(&self, edge: f64, wall: f64, height: f64) -> Vec<Vec2> {
        let t = self.transition;
        let mut p = vec![Vec2::new(edge, 0.0)];
        if t > 0.0 {
            if height <= t {
                let x = edge + (wall - edge) * height / t;
                p.push(Vec2::new(x, height));
            } else {
                p.push(Vec2::new(wall, t));
                p.push(Vec2::new(wall, height));
            }
        } else {
            p.push(Vec2::new(wall, 0.0));
            p.push(Vec2::new(wall, height));
        }
        p
    }
}

/// The hopper of a bin of half-width (radius) `half_width` narrowing to
/// an outlet of half-width `outlet` over `height`: `tan β = (w − b) / h`
/// from the vertical, the virtual apex `h_h = w / tan β` below the
/// transition.
pub fn hopper(half_width: f64, outlet: f64, height: f64) -> Hopper {
    let tan_beta = (half_width - outlet) / height;
    Hopper {
        h_h: half_width / tan_beta,
        beta_deg: tan_beta.atan().to_degrees(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[Vec2]) -> Vec<(f64, f64)> {
        v.iter().map(|p| (p.x, p.y)).collect()
    }

    #[test]
    fn a_flat_bin_fills_to_a_rectangle_round_the_outlet() {
        let s = SiloSection {
            half_width: 1.0,
            outlet_edges: (-0.2, 0.2),
            transition: 0.0,
        };
        assert_eq!(
            pts(&s.fill_outline(2.0, false)),
            [
                (0.2, 0.0),
                (1.0, 0.0),
                (1.0, 2.0),
                (-1.0, 2.0),
                (-1.0, 0.0),
                (-0.2, 0.0)
            ]
        );
        let half = SiloSection {
            outlet_edges: (0.0, 0.2),
            ..s
        };
        assert_eq!(
            pts(&half.fill_outline(2.0, true)),
            [(0.0, 0.0), (0.2, 0.0), (1.0, 0.0), (1.0, 2.0), (0.0, 2.0)]
        );
    }

    #[test]
    fn a_hopper_fill_follows_the_slopes_and_stops_on_them_below_the_transition() {
        let s = SiloSection {
            half_width: 1.0,
            outlet_edges: (-0.2, 0.2),
            transition: 0.8,
        };
        assert_eq!(
            pts(&s.fill_outline(2.0, false)),
            [
                (0.2, 0.0),
                (1.0, 0.8),
                (1.0, 2.0),
                (-1.0, 2.0),
                (-1.0, 0.8),
                (-0.2, 0.0)
            ]
        );
        // Half-way up the hopper: half-way out along each slope.
        let low = pts(&s.fill_outline(0.4, false));
        assert_eq!(low.len(), 4);
        assert!((low[1].0 - 0.6).abs() < 1e-15 && low[1].1 == 0.4, "{low:?}");
        assert!((low[2].0 + 0.6).abs() < 1e-15 && low[2].1 == 0.4, "{low:?}");
    }

    #[test]
    fn a_hopper_of_45_degrees_has_its_apex_a_half_width_below() {
        // w − b = h: β = 45°, h_h = w / tan β = w.
        let h = hopper(1.0, 0.25, 0.75);
        assert!(
            (h.beta_deg - 45.0).abs() < 1e-12 && (h.h_h - 1.0).abs() < 1e-12,
            "{h:?}"
        );
    }
}
