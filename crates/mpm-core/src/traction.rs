//! Surface tractions on mesh boundary edges: the seed's `∫_Γσ N_I t ds`
//! (docs/equations.md §Discrete equations). The mesh is fixed, so for tractions
//! that do not change in time the nodal forces are computed once.

use mpm_mesh::{Mesh, TriMesh, Vec2};

use crate::Kinematics;

/// A load on a stretch of the mesh boundary, constant along each edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfaceLoad {
    /// A pressure `p` (Pa) pushing on the surface: the traction `−p n`,
    /// `n` the edge's [`outward_normal`].
    Pressure(f64),
    /// A traction vector (Pa), the same on every edge.
    Vector(Vec2),
}

impl SurfaceLoad {
    /// The traction on the boundary edge `a → b`.
    pub fn traction(&self, a: Vec2, b: Vec2) -> Vec2 {
        match *self {
            SurfaceLoad::Pressure(p) => -outward_normal(a, b) * p,
            SurfaceLoad::Vector(t) => t,
        }
    }
}

/// Add to `forces` (one per node of `mesh`) the consistent nodal forces
/// of `load` on every boundary edge of `mesh` whose two ends lie `on` the
/// stretch ([`add_edge_traction`]); the number of edges loaded (none: the
/// stretch holds no boundary edge).
pub fn add_boundary_load<K: Kinematics>(
    forces: &mut [Vec2],
    mesh: &TriMesh,
    on: impl Fn(Vec2) -> bool,
    load: SurfaceLoad,
) -> usize {
    let nodes = mesh.nodes();
    let mut loaded = 0;
    for &[a, b] in mesh.boundary_edges() {
        let (xa, xb) = (nodes[a as usize], nodes[b as usize]);
        if !(on(xa) && on(xb)) {
            continue;
        }
        loaded += 1;
        add_edge_traction::<K>(forces, nodes, [a, b], load.traction(xa, xb));
    }
    loaded
}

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

pub use mpm_mesh::outward_normal;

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

    #[test]
    fn a_pressure_on_the_top_pushes_down_with_p_times_the_width() {
        // The unit square of 2 × 2 cells: a pressure of 5 Pa on y = 1.
        let mesh =
            mpm_mesh::rectangle(0.0, 0.0, 1.0, 1.0, 2, 2, mpm_mesh::Diagonal::Alternating).unwrap();
        let mut f = vec![Vec2::zeros(); mesh.node_count()];
        let top = |x: Vec2| (x.y - 1.0).abs() < 1e-12;
        let n = add_boundary_load::<PlaneStrain>(&mut f, &mesh, top, SurfaceLoad::Pressure(5.0));
        assert_eq!(n, 2);
        let total = f.iter().fold(Vec2::zeros(), |a, f| a + f);
        assert!((total - Vec2::new(0.0, -5.0)).norm() < 1e-12, "{total:?}");
        // A vector traction on the left side: along it, 3 Pa × 1 m.
        let mut g = vec![Vec2::zeros(); mesh.node_count()];
        let left = |x: Vec2| x.x.abs() < 1e-12;
        let load = SurfaceLoad::Vector(Vec2::new(0.0, 3.0));
        assert_eq!(
            add_boundary_load::<PlaneStrain>(&mut g, &mesh, left, load),
            2
        );
        let total = g.iter().fold(Vec2::zeros(), |a, f| a + f);
        assert!((total - Vec2::new(0.0, 3.0)).norm() < 1e-12, "{total:?}");
        // A stretch with no boundary edge loads nothing.
        let inside = |x: Vec2| (x - Vec2::new(0.5, 0.5)).norm() < 1e-12;
        assert_eq!(
            add_boundary_load::<PlaneStrain>(&mut g, &mesh, inside, load),
            0
        );
    }
}
