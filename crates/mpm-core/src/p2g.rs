//! Particle-to-grid mapping (seed eqs. 17–23, docs/equations.md §Discrete
//! equations): lumped mass, momentum, body force and internal force.
//!
//! The scatter runs in parallel over a fixed number of chunks, the first
//! into the grid's sums, each other into its own partial grid, and the
//! partials are added in chunk order: for a given thread count the result
//! is identical from run to run.

use std::ops::Range;

use mpm_mesh::{Mesh, ShapeStencil, Vec2};
use rayon::prelude::*;

use crate::grid::{MomentumSums, NodalSums, Sums};
use crate::particles::Particles;
use crate::transfer::Transfer;
use crate::Kinematics;

/// Scatter mass, momentum and force of particles `range` of `p` (with
/// transfer states `states`, at their `stencils` on `mesh`: its node
/// coordinates and the stencils' gradients, [`Mesh::gradient_table`]).
///
/// `(m v)_I += N_I M_P v_PI` with `v_PI` the velocity the transfer carries
/// to node `I` ([`Transfer::node_velocity`]; `V_P` for PIC/FLIP), and
/// `f_I += M_P N_I b − V_P B_Iᵀ σ_P`, where the hoop row of `B`
/// (axisymmetry) adds `−V_P σ_θθ N_I / x_P` to the radial force.
pub fn scatter_all<K: Kinematics, T: Transfer, M: Mesh>(
    out: &mut NodalSums,
    p: &Particles,
    states: &[T::State],
    stencils: &[M::Stencil],
    mesh: &M,
    range: Range<usize>,
    gravity: Vec2,
) {
    let (nodes, gradients) = (mesh.nodes(), mesh.gradient_table());
    // Three arrays of one length: one bounds check a node, not three.
    let mass = &mut out.mass[..];
    let momentum = &mut out.momentum[..mass.len()];
    let force = &mut out.force[..mass.len()];
    for i in range {
        let st = &stencils[i];
        let (m, v, vol, s, x) = (
            p.mass[i],
            p.velocity[i],
            p.volume[i],
            p.stress[i],
            p.position[i],
        );
        let carried = T::carried(&states[i], st, nodes, x);
        let mb = gravity * m;
        let grads = st.gradients(gradients);
        for ((&node, &n), g) in st.nodes().iter().zip(st.values()).zip(grads) {
            let k = node as usize;
            let mv = T::node_velocity(&carried, v, offset::<T>(nodes, k, x)) * m;
            mass[k] += m * n;
            momentum[k] += mv * n;
            let hoop = K::hoop_row(n, x);
            let fint = Vec2::new(
                s.xx * g.x + s.xy * g.y + s.zz * hoop,
                s.xy * g.x + s.yy * g.y,
            );
            force[k] += mb * n - fint * vol;
        }
    }
}

/// Scatter the momentum of the updated particle velocities (the MUSL
/// re-map, at the stencils of the step's start: the masses are the first
/// scatter's, bit for bit). The particle velocities alone, whatever the
/// transfer: APIC's affine part would give back `v*` itself
/// ([`crate::transfer::Apic`]).
pub fn scatter_momentum<S: ShapeStencil>(
    out: &mut MomentumSums,
    p: &Particles,
    stencils: &[S],
    range: Range<usize>,
) {
    for i in range {
        let st = &stencils[i];
        let mv = p.velocity[i] * p.mass[i];
        for (&node, &n) in st.nodes().iter().zip(st.values()) {
            out.momentum[node as usize] += mv * n;
        }
    }
}

/// `x_I − x_P` where the transfer uses it (no load, no bounds check
/// otherwise).
#[inline(always)]
fn offset<T: Transfer>(nodes: &[Vec2], k: usize, x: Vec2) -> Vec2 {
    if T::AFFINE {
        nodes[k] - x
    } else {
        Vec2::zeros()
    }
}

/// The `c`-th of `chunks` contiguous ranges of `0..len`.
pub fn chunk_range(len: usize, chunks: usize, c: usize) -> Range<usize> {
    let size = len.div_ceil(chunks.max(1));
    let start = (c * size).min(len);
    start..((c + 1) * size).min(len)
}

/// Run `f(sums, set, range)` over every particle set split into `chunks`
/// ranges: the first chunk into `total` (for `nodes` nodes, reset first),
/// each other into its own partial sums, then add the partials to `total`
/// in chunk order. At each node that is the sum of the chunks' sums in
/// chunk order, each chunk's summed from +0.0 in particle order, so the
/// result does not depend on how rayon schedules the chunks.
///
/// (A sum from +0.0 is never −0.0 in round-to-nearest, so the first
/// chunk's sums in `total` are bit for bit what `-0.0 + Σ` or `0.0 + Σ`
/// over all the chunks' partials gives at the first addition: no partial
/// grid is needed for it.)
pub fn parallel_scatter<T, F>(
    total: &mut T,
    partials: &mut Vec<T>,
    nodes: usize,
    sets: &[&Particles],
    chunks: usize,
    f: F,
) where
    T: Sums,
    F: Fn(&mut T, usize, Range<usize>) + Sync,
{
    let chunks = chunks.max(1);
    partials.resize_with(chunks - 1, || T::zeros(nodes));
    rayon::iter::once(&mut *total)
        .chain(partials.par_iter_mut())
        .enumerate()
        .for_each(|(c, part)| {
            part.reset();
            for (s, set) in sets.iter().enumerate() {
                f(part, s, chunk_range(set.len(), chunks, c));
            }
        });
    if !partials.is_empty() {
        total.add(partials);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleInit;
    use mpm_constitutive::Sym3;

    /// Nodal scalars, for the scatter's order of additions.
    struct Scalars(Vec<f64>);

    impl Sums for Scalars {
        fn zeros(n: usize) -> Self {
            Scalars(vec![0.0; n])
        }
        fn reset(&mut self) {
            self.0.fill(0.0);
        }
        fn add(&mut self, parts: &[Self]) {
            crate::grid::block_add(&mut self.0, 0, parts.iter().map(|p| &p.0[..]));
        }
    }

    /// With the first chunk scattered into the total, the scatter gives,
    /// bit for bit, what the partial grids of every chunk (each from +0.0)
    /// summed at each node give, from −0.0 (`Iterator::sum`) as from +0.0:
    /// signed zeros (a node that only −0.0 reaches), cancellation to zero
    /// and rounding included, for 1 to 4 chunks.
    #[test]
    fn the_first_chunk_in_the_total_is_the_sum_of_every_chunks_partial() {
        let (nodes, n) = (7, 61);
        let value = |i: usize| match i % 6 {
            0 => -0.0,
            1 => 0.0,
            2 => -(i as f64) * 1e-3,
            3 => 1e16,
            4 => -1e16,
            _ => i as f64 * 0.37,
        };
        // The last node only gets −0.0.
        let node = |i: usize| {
            if i.is_multiple_of(12) {
                nodes - 1
            } else {
                i * 5 % (nodes - 1)
            }
        };
        let mut set = Particles::default();
        let init = ParticleInit {
            position: Vec2::zeros(),
            velocity: Vec2::zeros(),
            mass: 1.0,
            volume: 1.0,
            stress: Sym3::ZERO,
            layer: 0,
        };
        for i in 0..n {
            set.push(i as u32, &init, 0);
        }
        let scatter = |out: &mut Scalars, _: usize, range: Range<usize>| {
            for i in range {
                out.0[node(i)] += value(i);
            }
        };
        for chunks in 1..=4 {
            let (mut total, mut partials) = (Scalars(vec![f64::NAN; nodes]), Vec::new());
            parallel_scatter(&mut total, &mut partials, nodes, &[&set], chunks, scatter);
            let parts: Vec<Scalars> = (0..chunks)
                .map(|c| {
                    let mut part = Scalars::zeros(nodes);
                    scatter(&mut part, 0, chunk_range(n, chunks, c));
                    part
                })
                .collect();
            for k in 0..nodes {
                let from_negative: f64 = parts.iter().map(|p| p.0[k]).sum();
                let from_positive = parts.iter().fold(0.0, |a, p| a + p.0[k]);
                let got = total.0[k].to_bits();
                assert_eq!(got, from_negative.to_bits(), "{chunks} chunks, node {k}");
                assert_eq!(got, from_positive.to_bits(), "{chunks} chunks, node {k}");
            }
        }
    }

    #[test]
    fn chunks_cover_the_range_once() {
        for len in [0, 1, 7, 100] {
            for chunks in 1..5 {
                let total: usize = (0..chunks).map(|c| chunk_range(len, chunks, c).len()).sum();
                assert_eq!(total, len);
            }
        }
    }
}
