//! A gate across an outlet: the mesh nodes on a straight interior line
//! ([`segment_nodes()`]) holding the material above as a smooth floor
//! (free slip, the material free to leave it) while the gate is closed —
//! closed at first, opening and closing at its switch times
//! ([`Wall::switching_at`]). A silo's outlet gate, and what closes an
//! outlet's mouth in a quasi-static initial state.

use mpm_mesh::{Kinematics, TriMesh, Vec2};

use crate::{segment_nodes, Smooth, Wall, WallError};

/// The contact law of a gate: [`Smooth`], unilateral.
pub const GATE_LAW: Smooth = Smooth { bilateral: false };

/// The gate `name` across the segment `a → b` of `mesh` (its nodes within
/// `tol` of it, [`segment_nodes()`]), with kinematics `K`: closed until
/// `switches[0]`, and again from `switches[1]` to `switches[2]`, … (one
/// switch `f64::INFINITY`: closed throughout).
pub fn gate<K: Kinematics>(
    mesh: &TriMesh,
    name: &str,
    (a, b): (Vec2, Vec2),
    tol: f64,
    switches: Vec<f64>,
) -> Result<Wall<Smooth>, WallError> {
    let nodes = segment_nodes::<K>(mesh, a, b, tol)?;
    Ok(Wall::new(name, GATE_LAW, nodes).switching_at(switches))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WallPass;
    use mpm_mesh::{rectangle, Diagonal, PlaneStrain};

    #[test]
    fn a_gate_is_a_smooth_floor_until_it_opens() {
        let mesh = rectangle(0.0, -1.0, 2.0, 1.0, 4, 4, Diagonal::Alternating).unwrap();
        let (a, b) = (Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0));
        let g = gate::<PlaneStrain>(&mesh, "gate", (a, b), 1e-9, vec![0.5]).unwrap();
        assert_eq!(g.nodes().len(), 5);
        assert!(g.nodes().iter().all(|n| n.normal == Vec2::new(0.0, -1.0)));
        assert!(g.is_active(0.25) && !g.is_active(0.75));
        assert!(!g.law().bilateral);
    }
}
