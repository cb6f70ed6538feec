//! Surface tractions on mesh boundary edges: the seed's `∫_Γσ N_I t ds`
//! (docs/equations.md §Discrete equations). The mesh is fixed, so for tractions
//! that do not change in time the nodal forces are computed once.

use mpm_mesh::Vec2;

use crate::Kinematics;

/// Add to `forces` the consistent nodal forces of a traction `t` that is
/// constant along the edge `a → b`. In plane strain each end gets `t L / 2`;
/// in axisymmetry `∫ N_a t 2π r ds` with `r` linear along the edge gives
/// `2π t L (2 r_a + r_b) / 6` at `a`.
pub fn add_edge_traction<K: Kinematics>(
    forces: &mut [Vec2],
    nodes: &[Vec2],
    edge: [u32; 2],
    t: Vec2,
) {
    let (ia, ib) = (edge[0] as usize, edge[1] as usize);
    let (xa, xb) = (nodes[ia], nodes[ib]);
    forces[ia] += t * K::edge_weight(xa, xb);
    forces[ib] += t * K::edge_weight(xb, xa);
}

/// Outward unit normal of a boundary edge oriented with the domain on its
/// left.
pub fn outward_normal(a: Vec2, b: Vec2) -> Vec2 {
    let d = b - a;
    Vec2::new(d.y, -d.x) / d.norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Axisymmetric, PlaneStrain};

    #[test]
    fn plane_edge_force_is_traction_times_length() {
        let nodes = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0)];
        let mut f = [Vec2::zeros(); 2];
        add_edge_traction::<PlaneStrain>(&mut f, &nodes, [0, 1], Vec2::new(0.0, -3.0));
        assert_eq!(f[0], Vec2::new(0.0, -3.0));
        assert_eq!(f[1], Vec2::new(0.0, -3.0));
    }

    #[test]
    fn axisymmetric_edge_force_integrates_ring_area() {
        // A pressure on the annulus r ∈ [1, 2] at y = 0: total force
        // p π (2² − 1²) = 3π p.
        let nodes = [Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0)];
        let mut f = [Vec2::zeros(); 2];
        add_edge_traction::<Axisymmetric>(&mut f, &nodes, [0, 1], Vec2::new(0.0, 1.0));
        let total = f[0].y + f[1].y;
        assert!((total - 3.0 * std::f64::consts::PI).abs() < 1e-12);
    }
}
