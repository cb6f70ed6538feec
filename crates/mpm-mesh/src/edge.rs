//! The outward normal of a boundary edge: the one edge normal of the
//! workspace (surface tractions in `mpm-core`, wall nodes and gates in
//! `mpm-contact`, the step's check of particles beyond a wall).

use crate::Vec2;

/// The outward unit normal of the edge `a → b` of a boundary oriented
/// with the domain on its left ([`crate::Mesh::boundary_edges`] run
/// counter-clockwise round the outline, clockwise round holes): the edge
/// direction turned a quarter clockwise, `(d_y, −d_x) / |d|`.
pub fn outward_normal(a: Vec2, b: Vec2) -> Vec2 {
    let d = b - a;
    Vec2::new(d.y, -d.x) / d.norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_is_a_unit_vector_to_the_right_of_the_edge() {
        // Along +x with the domain above: the normal points down.
        assert_eq!(
            outward_normal(Vec2::new(1.0, 2.0), Vec2::new(4.0, 2.0)),
            Vec2::new(0.0, -1.0)
        );
        let n = outward_normal(Vec2::new(0.0, 0.0), Vec2::new(3.0, 4.0));
        assert!((n - Vec2::new(0.8, -0.6)).norm() < 1e-15);
    }
}
