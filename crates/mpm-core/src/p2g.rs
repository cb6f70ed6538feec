//! Particle-to-grid mapping (seed eqs. 17–23, docs/equations.md §Discrete
//! equations): lumped mass, momentum, body force and internal force.
//!
//! The scatter runs in parallel over a fixed number of chunks, each into its
//! own partial grid, and the partials are summed in chunk order: for a given
//! thread count the result is identical from run to run.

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

/// Run `f(partial, set, range)` over every particle set split into `chunks`
/// ranges, each chunk into its own partial sums, then sum the partials into
/// `total` in chunk order (with one chunk, straight into `total`). `total`
/// (for `nodes` nodes) is reset first.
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
    if chunks <= 1 {
        total.reset();
        for (s, set) in sets.iter().enumerate() {
            f(total, s, 0..set.len());
        }
        return;
    }
    partials.resize_with(chunks, || T::zeros(nodes));
    partials.par_iter_mut().enumerate().for_each(|(c, part)| {
        part.reset();
        for (s, set) in sets.iter().enumerate() {
            f(part, s, chunk_range(set.len(), chunks, c));
        }
    });
    total.sum_of(partials);
}

#[cfg(test)]
mod tests {
    use super::*;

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
