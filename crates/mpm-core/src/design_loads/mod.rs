//! The characteristic silo pressures of EN 1991-4:2006 (as restated by
//! published worked examples and open implementations; the standard's text
//! was not at hand, docs/design-loads.md says which items are confirmed):
//! filling and discharge pressures on the vertical walls, the floor's
//! vertical pressure, and a hopper's normal and frictional pressures, for
//! the silo a scenario describes. Patch loads are left out: they have no
//! plane-strain meaning and vanish for squat silos.
//!
//! - Slenderness from `h_c/d_c`: slender `≥ 2`, intermediate between,
//!   squat `≤ 1`.
//! - Filling: Janssen's form for slender silos, the Reimbert-like `Y_R`
//!   form for intermediate and squat ones ([`vertical`]); `p_wf = μ p_hf`.
//! - Discharge: `p_he = C_h p_hf`, `p_we = C_w p_wf`; `C_h = 1.15`,
//!   `C_w = 1.10` (slender), `C_h = 1 + 0.15 C_S`, `C_w = 1 + 0.1 C_S`,
//!   `C_S = h_c/d_c − 1` (intermediate), `1.0` (squat).
//! - The floor (flat bottom): `p_vft = C_b p_vf(h_c)` with `C_b = 1.0`
//!   (the worked example's; the standard raises it for some action
//!   assessment classes — not modelled).
//! - `K = 1.1 (1 − sin φ_i)` unless given; the characteristic values from
//!   the factors `a_K`, `a_μ`, `a_φ` (upper `x a`, lower `x / a`) combined
//!   for the three extremes: the largest horizontal pressure (`K` upper,
//!   `μ` lower, `φ_i` lower), the largest wall friction (`K` upper, `μ`
//!   upper, `φ_i` lower) and the largest vertical load (`K` lower, `μ`
//!   lower, `φ_i` upper), which also gives the hopper's pressures (the
//!   tool's reading). With `K` derived from `φ_i`, `K_m` is taken at the
//!   mean `φ_i` and then factored by `a_K`.

pub mod flow_pattern;
pub mod hopper;
pub mod inputs;
pub mod vertical;

pub use flow_pattern::{ChartPlace, FlowPattern};
pub use hopper::{HopperLoads, HopperPressures, HopperShape};

/// The cross-section of the vertical part of the silo.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Section {
    /// A circular silo of radius `r`: `A/U = r/2`, `d_c = 2r`.
    Circular {
        /// `r` (m).
        radius: f64,
    },
    /// A plane-strain bin of width `W` per unit depth: `A/U = W/2` (the
    /// limit of a long rectangle, the tool's reading), `d_c = W`.
    PlaneBin {
        /// `W` (m).
        width: f64,
    },
}

impl Section {
    /// `A/U` (m).
    pub fn a_over_u(&self) -> f64 {
        match *self {
            Section::Circular { radius } => radius / 2.0,
            Section::PlaneBin { width } => width / 2.0,
        }
    }

    /// The characteristic dimension `d_c` (m).
    pub fn d_c(&self) -> f64 {
        match *self {
            Section::Circular { radius } => 2.0 * radius,
            Section::PlaneBin { width } => width,
        }
    }

    /// The hopper a bin of this section has: conical (circular), a wedge
    /// (plane).
    pub fn hopper_shape(&self) -> HopperShape {
        match self {
            Section::Circular { .. } => HopperShape::Conical,
            Section::PlaneBin { .. } => HopperShape::Wedge,
        }
    }
}

/// The conversion factors of the solid's properties (`1` for none).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Factors {
    /// `a_K`, of the lateral pressure ratio.
    pub a_k: f64,
    /// `a_μ`, of the wall friction coefficient.
    pub a_mu: f64,
    /// `a_φ`, of the angle of internal friction.
    pub a_phi: f64,
}

impl Default for Factors {
    fn default() -> Self {
        Factors {
            a_k: 1.0,
            a_mu: 1.0,
            a_phi: 1.0,
        }
    }
}

/// A hopper below the vertical walls.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Hopper {
    /// Height of the transition above the (virtual) apex (m).
    pub h_h: f64,
    /// The wall's angle from the vertical (°).
    pub beta_deg: f64,
}

/// What the code needs of a silo and its solid (mean values).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SiloData {
    /// The vertical part's cross-section.
    pub section: Section,
    /// Height of the vertical walls from the transition (or the floor) to
    /// the equivalent surface (m).
    pub h_c: f64,
    /// Depth of the highest solid-wall contact below the equivalent
    /// surface (m): `0` for a level top.
    pub h_o: f64,
    /// Unit weight `γ = ρ g` (N/m³).
    pub gamma: f64,
    /// The lateral pressure ratio's mean value, if given; else
    /// `1.1 (1 − sin φ_i)`.
    pub k: Option<f64>,
    /// The wall friction coefficient's mean value (vertical walls and
    /// hopper alike).
    pub mu: f64,
    /// The angle of internal friction's mean value (°).
    pub phi_i_deg: f64,
    /// The angle of repose (°).
    pub phi_r_deg: f64,
    /// The conversion factors to the characteristic values.
    pub factors: Factors,
    /// The hopper, if any (a flat floor otherwise).
    pub hopper: Option<Hopper>,
}

/// Why the code's pressures cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// A quantity that must be positive is not.
    #[error("{what} must be a positive number (got {value})")]
    NotPositive {
        /// What it is.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A quantity outside its range.
    #[error("{what} must lie in {range} (got {value})")]
    OutOfRange {
        /// What it is.
        what: &'static str,
        /// The range it must lie in.
        range: &'static str,
        /// The value given.
        value: f64,
    },
    #[error(
        "the equivalent surface's h_o ({h_o} m) must lie above the characteristic depth z_o ({z_o} m)"
    )]
    /// The equivalent surface lies below the characteristic depth.
    SurfaceTooDeep {
        /// `h_o` (m).
        h_o: f64,
        /// `z_o` (m).
        z_o: f64,
    },
    #[error(
        "the steep hopper's wall friction angle ({phi_wh}°) is not below the angle of internal \
         friction ({phi_i}°): the discharge factor F_e is not defined"
    )]
    /// A steep hopper whose wall is not smoother than the solid.
    HopperFriction {
        /// The hopper wall's friction angle (°).
        phi_wh: f64,
        /// The angle of internal friction (°).
        phi_i: f64,
    },
}

/// The slenderness class from `h_c/d_c`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Slenderness {
    /// `h_c/d_c ≥ 2`.
    Slender,
    /// `1 < h_c/d_c < 2`.
    Intermediate,
    /// `h_c/d_c ≤ 1`.
    Squat,
}

impl Slenderness {
    /// The class of a silo of aspect ratio `h_c/d_c`.
    pub fn of(h_c_over_d_c: f64) -> Self {
        if h_c_over_d_c >= 2.0 {
            Slenderness::Slender
        } else if h_c_over_d_c > 1.0 {
            Slenderness::Intermediate
        } else {
            Slenderness::Squat
        }
    }

    /// The discharge factors `(C_h, C_w)`.
    pub fn discharge_factors(self, h_c_over_d_c: f64) -> (f64, f64) {
        match self {
            Slenderness::Slender => (1.15, 1.10),
            Slenderness::Intermediate => {
                let c_s = h_c_over_d_c - 1.0;
                (1.0 + 0.15 * c_s, 1.0 + 0.1 * c_s)
            }
            Slenderness::Squat => (1.0, 1.0),
        }
    }
}

/// One combination of the solid's characteristic values and what follows
/// from it on the vertical walls.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Extreme {
    /// The lateral pressure ratio `K`.
    pub k: f64,
    /// The wall friction coefficient `μ`.
    pub mu: f64,
    /// (°)
    pub phi_i_deg: f64,
    /// `z_o = A/(K μ U)` (m).
    pub z_o: f64,
    /// `p_ho = γ K z_o` (Pa).
    pub p_ho: f64,
    /// The exponent `n` of `Y_R` (unused for a slender silo).
    pub n: f64,
}

/// The pressures at one depth of the vertical walls (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallPressures {
    /// Horizontal pressure after filling.
    pub p_hf: f64,
    /// Wall friction after filling.
    pub p_wf: f64,
    /// Vertical pressure in the solid after filling.
    pub p_vf: f64,
    /// Horizontal pressure in discharge, `C_h p_hf`.
    pub p_he: f64,
    /// Wall friction in discharge, `C_w p_wf`.
    pub p_we: f64,
}

/// Janssen's pressures at one depth, with the same `K` and `μ` (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JanssenPressures {
    /// Horizontal pressure.
    pub p_h: f64,
    /// Wall friction.
    pub p_w: f64,
    /// Vertical pressure.
    pub p_v: f64,
}

/// The code's characteristic pressures for one silo.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignLoads {
    /// The silo and its solid, as given.
    pub data: SiloData,
    /// `A/U` (m).
    pub a_over_u: f64,
    /// `d_c` (m).
    pub d_c: f64,
    /// The slenderness class.
    pub slenderness: Slenderness,
    /// The discharge factor `C_h` of the horizontal pressure.
    pub c_h: f64,
    /// The discharge factor `C_w` of the wall friction.
    pub c_w: f64,
    /// The largest horizontal pressure's values (`K` up, `μ` down).
    pub max_normal: Extreme,
    /// The largest wall friction's values (`K` up, `μ` up).
    pub max_friction: Extreme,
    /// The largest vertical load's values (`K` down, `μ` down).
    pub max_vertical: Extreme,
    /// `p_vft = C_b p_vf(h_c)`, `C_b = 1` (Pa).
    pub p_vft: f64,
    /// The hopper's factors, if there is one.
    pub hopper: Option<HopperLoads>,
}

fn positive(what: &'static str, value: f64) -> Result<f64, DesignError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DesignError::NotPositive { what, value })
    }
}

fn angle(what: &'static str, value: f64) -> Result<f64, DesignError> {
    if value.is_finite() && value > 0.0 && value < 90.0 {
        Ok(value)
    } else {
        Err(DesignError::OutOfRange {
            what,
            range: "(0°, 90°)",
            value,
        })
    }
}

impl DesignLoads {
    /// Check `data` and compute the code's factors.
    pub fn new(data: SiloData) -> Result<Self, DesignError> {
        let a_over_u = positive("A/U", data.section.a_over_u())?;
        let d_c = data.section.d_c();
        let h_c = positive("h_c", data.h_c)?;
        if !(data.h_o.is_finite() && data.h_o >= 0.0) {
            return Err(DesignError::OutOfRange {
                what: "h_o",
                range: "[0, z_o)",
                value: data.h_o,
            });
        }
        positive("γ", data.gamma)?;
        positive("the wall friction coefficient μ", data.mu)?;
        angle("the angle of internal friction φ_i", data.phi_i_deg)?;
        angle("the angle of repose φ_r", data.phi_r_deg)?;
        if let Some(k) = data.k {
            if !(k.is_finite() && k > 0.0 && k < 1.0) {
                return Err(DesignError::OutOfRange {
                    what: "K",
                    range: "(0, 1)",
                    value: k,
                });
            }
        }
        let f = data.factors;
        for (what, a) in [("a_K", f.a_k), ("a_μ", f.a_mu), ("a_φ", f.a_phi)] {
            if !(a.is_finite() && a >= 1.0) {
                return Err(DesignError::OutOfRange {
                    what,
                    range: "[1, ∞)",
                    value: a,
                });
            }
        }
        let k_m = data
            .k
            .unwrap_or_else(|| 1.1 * crate::initial_state::jaky(data.phi_i_deg));
        let extreme = |k_up: bool, mu_up: bool, phi_up: bool| -> Result<Extreme, DesignError> {
            let k = if k_up { k_m * f.a_k } else { k_m / f.a_k };
            let mu = if mu_up {
                data.mu * f.a_mu
            } else {
                data.mu / f.a_mu
            };
            let phi_i_deg = if phi_up {
                data.phi_i_deg * f.a_phi
            } else {
                data.phi_i_deg / f.a_phi
            };
            if phi_i_deg >= 90.0 {
                return Err(DesignError::OutOfRange {
                    what: "the upper angle of internal friction a_φ φ_i",
                    range: "(0°, 90°)",
                    value: phi_i_deg,
                });
            }
            let z_o = vertical::characteristic_depth(a_over_u, k, mu);
            if data.h_o >= z_o {
                return Err(DesignError::SurfaceTooDeep { h_o: data.h_o, z_o });
            }
            Ok(Extreme {
                k,
                mu,
                phi_i_deg,
                z_o,
                p_ho: data.gamma * k * z_o,
                n: vertical::reimbert_exponent(data.phi_r_deg.to_radians(), data.h_o, z_o),
            })
        };
        let max_normal = extreme(true, false, false)?;
        let max_friction = extreme(true, true, false)?;
        let max_vertical = extreme(false, false, true)?;
        let ratio = h_c / d_c;
        let slenderness = Slenderness::of(ratio);
        let (c_h, c_w) = slenderness.discharge_factors(ratio);
        let mut loads = DesignLoads {
            data,
            a_over_u,
            d_c,
            slenderness,
            c_h,
            c_w,
            max_normal,
            max_friction,
            max_vertical,
            p_vft: 0.0,
            hopper: None,
        };
        loads.p_vft = loads.vertical_pressure(h_c, &max_vertical);
        if let Some(h) = data.hopper {
            positive("the hopper's height above its apex h_h", h.h_h)?;
            let beta_deg = angle("the hopper's angle from the vertical β", h.beta_deg)?;
            let e = &max_vertical;
            loads.hopper = Some(
                HopperLoads::new(
                    data.section.hopper_shape(),
                    h.h_h,
                    beta_deg.to_radians(),
                    e.mu,
                    data.gamma,
                    e.k,
                    e.phi_i_deg.to_radians(),
                    loads.p_vft,
                )
                .ok_or(DesignError::HopperFriction {
                    phi_wh: e.mu.atan().to_degrees(),
                    phi_i: e.phi_i_deg,
                })?,
            );
        }
        Ok(loads)
    }

    /// The horizontal filling pressure `p_ho Y(z)` with one set of values.
    fn horizontal_pressure(&self, z: f64, e: &Extreme) -> f64 {
        let y = match self.slenderness {
            Slenderness::Slender => vertical::janssen_y(z, e.z_o),
            _ => vertical::reimbert_y(z, self.data.h_o, e.z_o, e.n),
        };
        e.p_ho * y
    }

    /// The mean vertical filling stress with one set of values.
    fn vertical_pressure(&self, z: f64, e: &Extreme) -> f64 {
        match self.slenderness {
            Slenderness::Slender => e.p_ho / e.k * vertical::janssen_y(z, e.z_o),
            _ => self.data.gamma * vertical::reimbert_z_v(z, self.data.h_o, e.z_o, e.n),
        }
    }

    /// The filling and discharge pressures on the vertical walls at depth
    /// `z` below the equivalent surface: `p_hf` with the largest
    /// horizontal pressure's values, `p_wf` with the largest friction's,
    /// `p_vf` with the largest vertical load's.
    pub fn wall(&self, z: f64) -> WallPressures {
        let p_hf = self.horizontal_pressure(z, &self.max_normal);
        let p_wf = self.max_friction.mu * self.horizontal_pressure(z, &self.max_friction);
        WallPressures {
            p_hf,
            p_wf,
            p_vf: self.vertical_pressure(z, &self.max_vertical),
            p_he: self.c_h * p_hf,
            p_we: self.c_w * p_wf,
        }
    }

    /// Janssen's pressures at depth `z` with the largest horizontal
    /// pressure's `K` and `μ`: `p_h = p_ho Y_J`, `p_w = μ p_h`,
    /// `p_v = p_h / K`.
    pub fn janssen(&self, z: f64) -> JanssenPressures {
        let e = &self.max_normal;
        let p_h = e.p_ho * vertical::janssen_y(z, e.z_o);
        JanssenPressures {
            p_h,
            p_w: e.mu * p_h,
            p_v: p_h / e.k,
        }
    }

    /// The hopper's pressures at height `x` above its apex, if it has one.
    pub fn hopper_at(&self, x: f64) -> Option<HopperPressures> {
        self.hopper.map(|h| h.at(x))
    }
}
