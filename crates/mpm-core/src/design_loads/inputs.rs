//! What the code's pressures take of a scenario's material and wall law:
//! the unit weight `γ = ρ |g|` and the wall friction coefficient
//! `μ = tan φ_w` (the hopper's slope is geometry:
//! [`crate::silo_geometry::hopper`]).

/// The unit weight `γ = ρ |g|` (N/m³) of a material of bulk density
/// `density` (kg/m³) under the gravity vector `gravity` (m/s²).
pub fn unit_weight(density: f64, gravity: (f64, f64)) -> f64 {
    density * gravity.0.hypot(gravity.1)
}

/// The wall friction coefficient `μ = tan φ_w` of a wall friction angle
/// `phi_w_deg` (°) the code's pressures can take, `0 < φ_w < 90°`; `None`
/// for a wall without friction or an angle out of range.
pub fn wall_friction(phi_w_deg: f64) -> Option<f64> {
    (phi_w_deg > 0.0 && phi_w_deg < 90.0).then(|| phi_w_deg.to_radians().tan())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_is_density_times_the_length_of_gravity() {
        assert_eq!(unit_weight(1500.0, (0.0, -9.81)), 1500.0 * 9.81);
        assert!((unit_weight(2.0, (3.0, -4.0)) - 10.0).abs() < 1e-15);
    }

    #[test]
    fn mu_is_the_tangent_of_a_friction_angle_strictly_inside_0_to_90() {
        assert!((wall_friction(45.0).unwrap() - 1.0).abs() < 1e-15);
        for bad in [0.0, 90.0, -1.0, f64::NAN] {
            assert_eq!(wall_friction(bad), None);
        }
    }
}
