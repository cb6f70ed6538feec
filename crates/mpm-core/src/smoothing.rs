//! Nodal averaging of the volumetric strain increment, against the
//! volumetric locking of linear triangles.
//!
//! A linear triangle has one strain per element, so a plastically
//! incompressible flow (`g = q`) imposes about one volume constraint per
//! element on two velocity unknowns per node: with about two triangles per
//! node the mesh can hardly deform at constant volume, and the material
//! locks, stiff and over-pressured. The cure used in FE for linear
//! triangles and tetrahedra (averaged nodal pressure, Bonet & Burton 1998;
//! strain smoothing in MPM codes on simplex meshes) keeps each particle's
//! deviatoric increment and replaces its volumetric one by a nodal average:
//!
//! ```text
//! Δθ_I = Σ_P m_P N_I(x_P) Δθ_P / Σ_P m_P N_I(x_P),   Δθ̄_P = Σ_I N_I(x_P) Δθ_I,
//! Δε_P ← Δε_P + (Δθ̄_P − Δθ_P) I / d,
//! ```
//!
//! with `Δθ = tr Δε` and `d = 2` (plane strain: the in-plane normal
//! components) or `3` (axisymmetry). The nodal value is a weighted mean of
//! particle values, so it never leaves their range; a uniform volumetric
//! increment is reproduced exactly, and so is every deviatoric one.

use std::ops::Range;

use mpm_constitutive::Sym3;
use mpm_mesh::ShapeStencil;
use rayon::prelude::*;

use crate::grid::Sums;
use crate::p2g;
use crate::particles::Particles;
use crate::Kinematics;

/// How the volumetric part of each particle's strain increment is taken.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VolumetricStrain {
    /// From the particle's own element, as the seed does (locks in nearly
    /// incompressible plastic flow).
    #[default]
    Element,
    /// Averaged over the nodes of the particle's element (see the module).
    NodalAverage,
}

/// `Σ m N Δθ` at each node (the weights `Σ m N` are the lumped nodal
/// masses the step has already scattered).
#[derive(Clone, Debug, Default)]
pub struct VolumetricSums(Vec<f64>);

impl Sums for VolumetricSums {
    fn zeros(n: usize) -> Self {
        VolumetricSums(vec![0.0; n])
    }

    fn reset(&mut self) {
        self.0.fill(0.0);
    }

    fn sum_of(&mut self, parts: &[Self]) {
        self.0
            .par_iter_mut()
            .enumerate()
            .with_min_len(crate::NODE_MIN_LEN)
            .for_each(|(i, a)| {
                *a = parts.iter().map(|p| p.0[i]).sum();
            });
    }
}

/// Scratch space of the averaging, kept between steps.
#[derive(Clone, Debug, Default)]
pub struct Smoother {
    sums: VolumetricSums,
    partials: Vec<VolumetricSums>,
}

fn scatter<S: ShapeStencil>(
    out: &mut VolumetricSums,
    p: &Particles,
    stencils: &[S],
    range: Range<usize>,
) {
    for i in range {
        let m_theta = p.mass[i] * p.strain_increment[i].trace();
        for (&node, &n) in stencils[i].nodes().iter().zip(stencils[i].values()) {
            out.0[node as usize] += n * m_theta;
        }
    }
}

impl Smoother {
    /// Replace the volumetric part of every particle's strain increment
    /// (already computed) by its nodal average over all `sets`, whose
    /// lumped nodal masses `Σ m N` (from the same stencils) are `mass`.
    pub fn apply<K: Kinematics, S: ShapeStencil>(
        &mut self,
        sets: &mut [&mut Particles],
        stencils: &[Vec<S>],
        mass: &[f64],
        chunks: usize,
    ) {
        let nodes = mass.len();
        if self.sums.0.len() != nodes {
            self.sums = VolumetricSums::zeros(nodes);
        }
        {
            let shared: Vec<&Particles> = sets.iter().map(|p| &**p).collect();
            p2g::parallel_scatter(
                &mut self.sums,
                &mut self.partials,
                nodes,
                &shared,
                chunks,
                |out, s, range| scatter(out, shared[s], &stencils[s], range),
            );
        }
        // Δθ_I in place of Σ m N Δθ.
        self.sums
            .0
            .par_iter_mut()
            .zip(mass.par_iter())
            .with_min_len(crate::NODE_MIN_LEN)
            .for_each(|(t, &m)| *t = if m > 0.0 { *t / m } else { 0.0 });
        let nodal = &self.sums.0;
        for (p, st) in sets.iter_mut().zip(stencils) {
            p.strain_increment
                .par_iter_mut()
                .zip(st.par_iter())
                .with_min_len(crate::MIN_LEN)
                .for_each(|(de, st)| {
                    let mean: f64 = st
                        .nodes()
                        .iter()
                        .zip(st.values())
                        .map(|(&k, &n)| n * nodal[k as usize])
                        .sum();
                    spread::<K>(de, mean - de.trace());
                });
        }
    }
}

/// `Δε + d I / dims` on the normal components that carry volume
/// ([`Kinematics::VOLUMETRIC_DIMS`]).
#[inline(always)]
fn spread<K: Kinematics>(de: &mut Sym3, d: f64) {
    let share = d / K::VOLUMETRIC_DIMS as f64;
    de.xx += share;
    de.yy += share;
    if K::VOLUMETRIC_DIMS == 3 {
        de.zz += share;
    }
}
