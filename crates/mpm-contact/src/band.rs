//! Wall tractions averaged over a band of the wall, as a wall panel feels
//! them (docs/design-loads.md §Pressures averaged as a wall feels them).
//!
//! The nodal traction `σ_I = F_I / A_I` ([`WallTraction::at`]) is read as
//! constant over the entry's stretch of the wall, `[lo_I, hi_I]` in arc
//! length. The banded traction at entry `i` is the mean of that field
//! over the band `[s_i − b/2, s_i + b/2]`, weighted by area:
//!
//! `σ_b = Σ_J w_J F_J / Σ_J w_J A_J`, `w_J = |[lo_J, hi_J] ∩ band| / (hi_J − lo_J)`
//!
//! the fraction of entry `J`'s stretch the band covers. So the band's
//! resultant, `σ_b Σ w_J A_J`, is that of the nodes it covers (each
//! counted by the part covered), a uniform field is unchanged, and in
//! plane strain (`A_J = hi_J − lo_J`, times 1 m) `σ_b` times the band's
//! length is the integral of the nodal tractions over it. Near a face's
//! end the band is cut there (it covers less of the wall, not another
//! face).
//!
//! # Faces
//!
//! A band averages one face of the wall: the entries that follow each
//! other along the wall (arc lengths at most their two tributary lengths
//! apart) with normals within [`CORNER_ANGLE_DEG`] of each other. A corner
//! ends one face and starts the next (its two entries go one to each); the
//! two faces of a partition, which share arc lengths, stay apart by their
//! opposite normals. Within a face the stretches tile the wall: they meet
//! halfway between neighbouring entries, and a face's first and last
//! stretches reach out past the entry by what is left of its tributary
//! length (nothing at a corner or a wall's end, where the tributary length
//! is the inner half-edge).

use crate::{ContactForce, WallNode, WallTraction, CORNER_ANGLE_DEG};

/// The traction of every entry of `nodes` (with `forces`, one per entry)
/// averaged over a band of length `band` centred on it (module docs). A
/// band of length `0` gives the nodal tractions, [`WallTraction::at`].
///
/// # Panics
///
/// If `forces` and `nodes` differ in length.
pub fn banded_tractions(
    nodes: &[WallNode],
    forces: &[ContactForce],
    band: f64,
) -> Vec<WallTraction> {
    assert_eq!(nodes.len(), forces.len(), "one force per wall entry");
    let mut out: Vec<WallTraction> = nodes
        .iter()
        .zip(forces)
        .map(|(n, f)| WallTraction::at(n, f))
        .collect();
    if band.is_nan() || band <= 0.0 {
        return out;
    }
    for face in faces(nodes) {
        for &(i, _) in &face {
            let s = nodes[i].arc_length;
            let (a, b) = (s - 0.5 * band, s + 0.5 * band);
            let (mut fn_, mut ft, mut area) = (0.0, 0.0, 0.0);
            for &(j, (lo, hi)) in &face {
                let w = if hi > lo {
                    ((hi.min(b) - lo.max(a)) / (hi - lo)).max(0.0)
                } else if (a..=b).contains(&lo) {
                    1.0
                } else {
                    0.0
                };
                if w > 0.0 {
                    fn_ += w * forces[j].normal;
                    ft += w * forces[j].tangential;
                    area += w * nodes[j].area;
                }
            }
            if area > 0.0 {
                out[i].sigma_n = fn_ / area;
                out[i].tau = ft / area;
            }
        }
    }
    out
}

/// The faces of a wall (module docs): each a list of its entries in order
/// of arc length, with the stretch `[lo, hi]` of arc length each stands
/// for.
pub fn faces(nodes: &[WallNode]) -> Vec<Vec<(usize, (f64, f64))>> {
    let cos_corner = CORNER_ANGLE_DEG.to_radians().cos();
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by(|&i, &j| nodes[i].arc_length.total_cmp(&nodes[j].arc_length));
    let mut faces: Vec<Vec<usize>> = Vec::new();
    for i in order {
        let n = &nodes[i];
        let follows = |face: &Vec<usize>| {
            let last = &nodes[*face.last().expect("a face has an entry")];
            let gap = n.arc_length - last.arc_length;
            let reach = (last.length + n.length) * (1.0 + 1e-9);
            gap > 0.0 && gap <= reach && last.normal.dot(&n.normal) >= cos_corner
        };
        // The face whose last entry is nearest behind this one.
        let face = faces.iter_mut().filter(|f| follows(f)).max_by(|f, g| {
            let s = |f: &Vec<usize>| nodes[*f.last().unwrap()].arc_length;
            s(f).total_cmp(&s(g))
        });
        match face {
            Some(f) => f.push(i),
            None => faces.push(vec![i]),
        }
    }
    faces
        .into_iter()
        .map(|face| {
            let s = |k: usize| nodes[face[k]].arc_length;
            let last = face.len() - 1;
            (0..face.len())
                .map(|k| {
                    let lo = (k > 0).then(|| 0.5 * (s(k - 1) + s(k)));
                    let hi = (k < last).then(|| 0.5 * (s(k) + s(k + 1)));
                    // What is left of the tributary length past a face's end.
                    let inner = lo.map_or(0.0, |l| s(k) - l) + hi.map_or(0.0, |h| h - s(k));
                    let rest = (nodes[face[k]].length - inner).max(0.0);
                    let stretch = match (lo, hi) {
                        (Some(l), Some(h)) => (l, h),
                        (None, Some(h)) => (s(k) - rest, h),
                        (Some(l), None) => (l, s(k) + rest),
                        (None, None) => (s(k) - 0.5 * rest, s(k) + 0.5 * rest),
                    };
                    (face[k], stretch)
                })
                .collect()
        })
        .collect()
}
