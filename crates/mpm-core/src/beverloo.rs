//! Beverloo's discharge rate (seed eq. 24, docs/equations.md §Reference formulas):
//! `W = 45 ρ A0 sqrt(g D_h0)` with `W` in g/min, `ρ` in g/cm³, `A0` in cm²,
//! `g` in cm/s² and `D_h0 = D_h − 1.4 d` in cm (`d` the grain size; the seed
//! takes `d = 0`). `D_h = 4 A0 / perimeter` is the hydraulic diameter.

/// Beverloo's rate in kg/s for an outlet of area `a0` (m²) and hydraulic
/// diameter `d_h` (m), bulk density `rho` (kg/m³), gravity `g` (m/s²) and
/// grain size `d` (m).
pub fn beverloo(rho: f64, a0: f64, d_h: f64, g: f64, d: f64) -> f64 {
    let rho_cgs = rho / 1000.0; // g/cm³
    let a0_cgs = a0 * 1e4; // cm²
    let g_cgs = g * 100.0; // cm/s²
    let dh0_cgs = ((d_h - 1.4 * d) * 100.0).max(0.0); // cm
    let grams_per_minute = 45.0 * rho_cgs * a0_cgs * (g_cgs * dh0_cgs).sqrt();
    grams_per_minute / 1000.0 / 60.0
}

/// Per metre of a long slot of width `b` (plane strain): `A0 = b × 1 m`,
/// `D_h = 2b`. kg/(m s).
pub fn beverloo_slot(rho: f64, b: f64, g: f64, d: f64) -> f64 {
    beverloo(rho, b, 2.0 * b, g, d)
}

/// A circular outlet of radius `r` (axisymmetry): `A0 = π r²`, `D_h = 2r`.
/// kg/s.
pub fn beverloo_circle(rho: f64, r: f64, g: f64, d: f64) -> f64 {
    beverloo(rho, std::f64::consts::PI * r * r, 2.0 * r, g, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_plane_silo_rate() {
        // docs/scenarios.md §1: b = 0.40 m, ρ = 1500 kg/m³ → 1261 kg/(m s).
        let w = beverloo_slot(1500.0, 0.40, 9.81, 0.0);
        assert!((w - 1261.0).abs() < 1.0, "{w}");
    }

    #[test]
    fn circle_scales_with_the_five_halves_power() {
        let (a, b) = (
            beverloo_circle(1500.0, 0.05, 9.81, 0.0),
            beverloo_circle(1500.0, 0.10, 9.81, 0.0),
        );
        assert!((b / a - 2f64.powf(2.5)).abs() < 1e-12);
    }
}
