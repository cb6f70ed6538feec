//! Shared fixtures for the integration tests: domains and a small
//! deterministic random generator (no extra dependency).
#![allow(dead_code)]

use mpm_mesh::{mesh_polygon, MeshOptions, PolygonDomain, TriMesh, Vec2};

/// SplitMix64: deterministic, good enough for test points.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

pub fn pts(v: &[(f64, f64)]) -> Vec<Vec2> {
    v.iter().map(|&(x, y)| Vec2::new(x, y)).collect()
}

/// L-shaped domain: the 2 × 2 square minus its upper-right unit quarter,
/// area 3, with a re-entrant corner at (1, 1).
pub fn l_shape() -> PolygonDomain {
    PolygonDomain::new(pts(&[
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ]))
}

/// A 2 × 2 square with a 0.5 × 0.5 square hole and a triangular hole:
/// area 4 − 0.25 − 0.045 = 3.705.
pub fn square_with_holes() -> PolygonDomain {
    PolygonDomain {
        outline: pts(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]),
        holes: vec![
            pts(&[(0.5, 0.5), (0.5, 1.0), (1.0, 1.0), (1.0, 0.5)]), // clockwise on purpose
            pts(&[(1.3, 1.3), (1.6, 1.3), (1.3, 1.6)]),
        ],
        constraints: vec![],
    }
}

/// Silo-like domain: a 1.6 m × 3 m box `[-0.8, 0.8] × [0, 3]` above a
/// 0.1 m wide, 0.3 m deep slot outlet region `[-0.05, 0.05] × [-0.3, 0]`.
/// Area 4.8 + 0.03 = 4.83 m².
///
/// Constraints: the orifice line across the slot top (joins two outline
/// vertices), a vertical partition from (0, 2) up to the top edge (a
/// T-junction inside an outline edge), a horizontal bar crossing the
/// partition at (0, 2.5), and a free-standing inclined insert wall.
pub fn silo() -> PolygonDomain {
    PolygonDomain {
        outline: pts(&[
            (-0.8, 0.0),
            (-0.05, 0.0),
            (-0.05, -0.3),
            (0.05, -0.3),
            (0.05, 0.0),
            (0.8, 0.0),
            (0.8, 3.0),
            (-0.8, 3.0),
        ]),
        holes: vec![],
        constraints: vec![
            pts(&[(-0.05, 0.0), (0.05, 0.0)]),
            pts(&[(0.0, 2.0), (0.0, 3.0)]),
            pts(&[(-0.3, 2.5), (0.3, 2.5)]),
            pts(&[(-0.5, 0.6), (-0.1, 1.2), (-0.1, 1.4)]),
        ],
    }
}

pub const L_SIZE: f64 = 0.08;
pub const SILO_SIZE: f64 = 0.05;

pub fn l_mesh() -> TriMesh {
    mesh_polygon(&l_shape(), &MeshOptions::new(L_SIZE)).expect("L-shape meshes")
}

pub fn silo_mesh() -> TriMesh {
    mesh_polygon(&silo(), &MeshOptions::new(SILO_SIZE)).expect("silo meshes")
}
