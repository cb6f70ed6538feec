//! `banded_tractions`: the wall tractions averaged over a band (module docs
//! of `mpm_contact::band`). The nodal traction field is constant over each
//! entry's stretch of the wall, the stretches meeting halfway between
//! neighbouring nodes of a face; the integrals below are of that field,
//! computed here from the nodes' arc lengths alone.

use mpm_contact::{banded_tractions, wall_nodes, ContactForce, Corner, Vec2, WallNode};
use mpm_mesh::{rectangle, split_along, Axisymmetric, Diagonal, PlaneStrain, TriMesh};
use proptest::prelude::*;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

/// Box [0.5, 1.5] × [0, 2] in 5 × 8 quads: h = 0.2 on the floor, 0.25 on
/// the sides (off the axis, for the axisymmetric areas).
fn bin() -> TriMesh {
    rectangle(0.5, 0.0, 1.5, 2.0, 5, 8, Diagonal::Alternating).unwrap()
}

/// Left side down, floor, right side up: three faces, two corners.
fn u_wall() -> [Vec2; 4] {
    [v(0.5, 2.0), v(0.5, 0.0), v(1.5, 0.0), v(1.5, 2.0)]
}

/// Forces that vary from entry to entry (a fixed pseudo-random sequence).
fn varied_forces(n: usize) -> Vec<ContactForce> {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| ContactForce {
            normal: -1000.0 * next(),
            tangential: 400.0 * (next() - 0.5),
        })
        .collect()
}

/// `∫ σ ds` of the nodal field over `[a, b]` on the face of `nodes` whose
/// entries `face` lists (in order of arc length), with the length of
/// `[a, b]` that lies on the face.
fn nodal_integral(
    nodes: &[WallNode],
    forces: &[ContactForce],
    face: &[usize],
    (a, b): (f64, f64),
) -> ((f64, f64), f64) {
    let s = |k: usize| nodes[face[k]].arc_length;
    let last = face.len() - 1;
    let (mut int_n, mut int_t) = (0.0, 0.0);
    for k in 0..face.len() {
        let lo = if k == 0 {
            s(0)
        } else {
            0.5 * (s(k - 1) + s(k))
        };
        let hi = if k == last {
            s(last)
        } else {
            0.5 * (s(k) + s(k + 1))
        };
        let covered = (hi.min(b) - lo.max(a)).max(0.0);
        let (n, f) = (&nodes[face[k]], &forces[face[k]]);
        int_n += covered * f.normal / n.area;
        int_t += covered * f.tangential / n.area;
    }
    ((int_n, int_t), (b.min(s(last)) - a.max(s(0))).max(0.0))
}

/// Each face's entries, told apart by their normals (exact on a
/// rectangle), in order of arc length.
fn faces_by_normal(nodes: &[WallNode]) -> Vec<Vec<usize>> {
    let mut faces: Vec<(Vec2, Vec<usize>)> = Vec::new();
    for (i, n) in nodes.iter().enumerate() {
        match faces
            .iter_mut()
            .find(|(m, _)| (m - n.normal).norm() < 1e-12)
        {
            Some((_, f)) => f.push(i),
            None => faces.push((n.normal, vec![i])),
        }
    }
    faces.into_iter().map(|(_, f)| f).collect()
}

#[test]
fn a_band_times_its_length_is_the_integral_of_the_nodal_tractions() {
    let nodes = wall_nodes::<PlaneStrain>(&bin(), &u_wall(), 1e-9).unwrap();
    let forces = varied_forces(nodes.len());
    let faces = faces_by_normal(&nodes);
    assert_eq!(faces.len(), 3);
    for band in [0.1, 0.3, 0.45, 0.7, 3.0] {
        let banded = banded_tractions(&nodes, &forces, band);
        for face in &faces {
            for &i in face {
                let s = nodes[i].arc_length;
                let ((int_n, int_t), length) =
                    nodal_integral(&nodes, &forces, face, (s - 0.5 * band, s + 0.5 * band));
                let (bn, bt) = (banded[i].sigma_n * length, banded[i].tau * length);
                assert!(
                    (bn - int_n).abs() <= 1e-12 * int_n.abs().max(1.0),
                    "{bn} {int_n}"
                );
                assert!(
                    (bt - int_t).abs() <= 1e-12 * int_t.abs().max(1.0),
                    "{bt} {int_t}"
                );
            }
        }
    }
}

#[test]
fn a_band_over_a_whole_face_carries_the_face_s_resultant() {
    let nodes = wall_nodes::<Axisymmetric>(&bin(), &u_wall(), 1e-9).unwrap();
    let forces = varied_forces(nodes.len());
    let banded = banded_tractions(&nodes, &forces, 100.0);
    for face in faces_by_normal(&nodes) {
        let area: f64 = face.iter().map(|&i| nodes[i].area).sum();
        let total: f64 = face.iter().map(|&i| forces[i].normal).sum();
        for &i in &face {
            let r = banded[i].sigma_n * area;
            assert!((r - total).abs() <= 1e-12 * total.abs(), "{r} {total}");
        }
    }
}

#[test]
fn a_uniform_nodal_field_is_unchanged_by_the_band() {
    // Both kinematics (the axisymmetric areas grow with the radius), every
    // entry, corners included.
    let m = bin();
    let plane = wall_nodes::<PlaneStrain>(&m, &u_wall(), 1e-9).unwrap();
    let axisymmetric = wall_nodes::<Axisymmetric>(&m, &u_wall(), 1e-9).unwrap();
    for nodes in [plane, axisymmetric] {
        assert!(nodes.iter().any(|n| n.corner == Corner::Convex));
        let forces: Vec<ContactForce> = nodes
            .iter()
            .map(|n| ContactForce {
                normal: -2500.0 * n.area,
                tangential: 700.0 * n.area,
            })
            .collect();
        for band in [0.0, 0.2, 0.55, 10.0] {
            for t in banded_tractions(&nodes, &forces, band) {
                assert!((t.sigma_n + 2500.0).abs() < 1e-9, "{band}: {t:?}");
                assert!((t.tau - 700.0).abs() < 1e-9, "{band}: {t:?}");
            }
        }
    }
}

#[test]
fn a_band_of_zero_length_gives_the_nodal_tractions() {
    let nodes = wall_nodes::<PlaneStrain>(&bin(), &u_wall(), 1e-9).unwrap();
    let forces = varied_forces(nodes.len());
    for (n, (f, t)) in nodes
        .iter()
        .zip(forces.iter().zip(banded_tractions(&nodes, &forces, 0.0)))
    {
        assert_eq!(t, mpm_contact::WallTraction::at(n, f));
    }
}

#[test]
fn the_faces_of_a_partition_are_banded_apart() {
    // Partition x = 0.9, y ∈ [0.5, 1.5]: both faces share arc lengths;
    // each face carries its own uniform traction, which its band keeps.
    let part = [v(0.9, 0.5), v(0.9, 1.5)];
    let m = split_along(&bin(), &part, 1e-9).unwrap();
    let nodes = wall_nodes::<PlaneStrain>(&m, &part, 1e-9).unwrap();
    let sigma = |n: &WallNode| if n.normal.x > 0.0 { -1000.0 } else { -300.0 };
    let forces: Vec<ContactForce> = nodes
        .iter()
        .map(|n| ContactForce {
            normal: sigma(n) * n.area,
            tangential: 0.0,
        })
        .collect();
    for (n, t) in nodes.iter().zip(banded_tractions(&nodes, &forces, 0.6)) {
        assert!((t.sigma_n - sigma(n)).abs() < 1e-9, "{n:?}: {t:?}");
    }
}

/// A straight wall on `x = 0` through nodes at the arc lengths `s`
/// (increasing from 0), tributary lengths half of each adjacent edge.
fn straight_wall(s: &[f64]) -> Vec<WallNode> {
    let last = s.len() - 1;
    (0..s.len())
        .map(|k| {
            let before = if k > 0 { s[k] - s[k - 1] } else { 0.0 };
            let after = if k < last { s[k + 1] - s[k] } else { 0.0 };
            WallNode::new::<PlaneStrain>(
                k as u32,
                v(0.0, -s[k]),
                v(-1.0, 0.0),
                0.5 * (before + after),
                0.0,
                s[k],
                Corner::None,
            )
        })
        .collect()
}

proptest! {
    /// On walls of any spacing, with any forces and band: the band's
    /// traction times the length it covers is the nodal field's integral.
    #[test]
    fn the_band_integrates_the_nodal_field_on_any_spacing(
        edges in prop::collection::vec(0.01f64..0.3, 2..40),
        normal in prop::collection::vec(-5000.0f64..0.0, 41),
        tangential in prop::collection::vec(-2000.0f64..2000.0, 41),
        band in 0.0f64..2.0,
    ) {
        let mut s = vec![0.0];
        for e in &edges {
            s.push(s.last().unwrap() + e);
        }
        let nodes = straight_wall(&s);
        let forces: Vec<ContactForce> = (0..nodes.len())
            .map(|k| ContactForce { normal: normal[k], tangential: tangential[k] })
            .collect();
        let face: Vec<usize> = (0..nodes.len()).collect();
        let banded = banded_tractions(&nodes, &forces, band);
        for (i, b) in banded.iter().enumerate() {
            let ((int_n, int_t), length) =
                nodal_integral(&nodes, &forces, &face, (s[i] - 0.5 * band, s[i] + 0.5 * band));
            if band == 0.0 {
                prop_assert_eq!(b.sigma_n, forces[i].normal / nodes[i].area);
                continue;
            }
            prop_assert!((b.sigma_n * length - int_n).abs() <= 1e-9 * int_n.abs().max(1.0));
            prop_assert!((b.tau * length - int_t).abs() <= 1e-9 * int_t.abs().max(1.0));
        }
    }
}
