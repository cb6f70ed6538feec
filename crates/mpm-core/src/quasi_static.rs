//! The quasi-static initial state (seed §4.1; docs/initial-state.md):
//! the particles' stresses at rest under gravity applied in increments,
//! with the laws' own return mappings and Coulomb friction at the wall
//! nodes, solved by the finite element method on the computational mesh.
//!
//! **The discretisation is the dynamic run's own.** The unknowns are the
//! displacements of the nodes the particles' cells touch (the nodes that
//! will carry mass), and the particles are the integration points:
//! `f_int = Σ_P V_P B_Pᵀ σ_P` and `f_ext = Σ_P M_P N_I(x_P) g` are the
//! internal and body forces of P2G (the hoop row of axisymmetry
//! included), so the state found is in equilibrium for the first step of
//! the run that starts from it, not only for a finer FE model of the
//! fill. A cell's few particles give it its stiffness in proportion to
//! how full it is, which a conforming mesh of the fill would not.
//!
//! **Modified Newton: the elastic stiffness of the body, the consistent
//! tangent of the walls.** Drucker–Prager with `g = q` is non-associated,
//! so its consistent tangent is unsymmetric and changes every iteration;
//! the body's part of the matrix is its elastic stiffness, and the residual
//! uses the laws' true stresses: a plastic point is returned to its yield
//! surface by the same `Material::update` the dynamic run calls, from the
//! state at the start of the increment (backward Euler over the increment,
//! no rotation: small strain). The walls' part is their exact tangent for
//! the current stick/slip/open state: a slipping entry's friction `μ F_N`
//! follows its normal penalty force, a coupling `μ k t nᵀ` as stiff as the
//! penalty, and leaving it out of the matrix made the iterations diverge
//! (measured on the Janssen bin of `tests/quasi_static.rs`: the residual
//! grew 100× per iteration). That term is unsymmetric, so the matrix is
//! factorised by faer's sparse LU, the symbolic factorisation computed
//! once and reused, numerically again only when an entry changes state.
//! The convergence is linear (plastic points): on the Janssen bin 100, 68,
//! 62, 51 and 53 iterations to `1e-8` over the five increments, 0.09 s.
//!
//! **Walls** are the penalty stick/slip law of the seed at rest: an entry
//! pressed into its wall carries `F_N = k_N u·n` and `F_T = k_T (u·t − s)`
//! up to `μ F_N` (then it slips, and its anchor `s` moves), and leaves the
//! wall when `u·n < 0` unless bilateral (a symmetry line). `k = 10³` times
//! the node's largest diagonal stiffness: the wall's penetration is a
//! thousandth of the body's own deflection there. Nodes held by the
//! scenario's kinematic conditions have no unknown in those components.

use std::time::Instant;

use faer::prelude::Solve as _;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use mpm_constitutive::{Sym3, UpdateCounts};
use mpm_contact::{tangent, ContactForce, Support};
use mpm_mesh::{Mesh, ShapeStencil, Vec2};

use crate::simulation::Simulation;
use crate::transfer::Transfer;
use crate::Kinematics;

/// How the quasi-static state is solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuasiStatic {
    /// Gravity in this many equal increments (the seed: 5).
    pub increments: u32,
    /// Converged when `‖r‖ ≤ tolerance ‖f_ext‖` (the out-of-balance force
    /// against the applied weight, Euclidean norms over the unknowns).
    pub tolerance: f64,
    /// Iterations allowed in one increment before it is halved.
    pub max_iterations: u32,
    /// How often one increment may be halved before the solve gives up.
    pub max_halvings: u32,
}

impl Default for QuasiStatic {
    fn default() -> Self {
        QuasiStatic {
            increments: 5,
            tolerance: 1e-8,
            max_iterations: 400,
            max_halvings: 4,
        }
    }
}

/// The step length the laws' `update` is given: rate-dependent laws
/// (Perzyna, the filling model's viscosity) relax over it to their
/// rate-independent limit.
const STATIC_DT: f64 = 1.0;

/// The wall penalty over the node's largest diagonal stiffness.
const PENALTY: f64 = 1e3;

/// One converged increment.
#[derive(Clone, Debug, PartialEq)]
pub struct IncrementReport {
    /// The share of gravity reached, `0 < load ≤ 1`.
    pub load: f64,
    pub iterations: u32,
    /// `‖r‖ / ‖f_ext‖` after each iteration.
    pub residuals: Vec<f64>,
    /// Numeric factorisations of the stiffness in the increment.
    pub factorisations: u32,
    /// The particles' updates in the converged state.
    pub counts: UpdateCounts,
    /// Wall entries slipping and open (off their wall) at convergence.
    pub slipping: usize,
    pub open: usize,
    /// How often this increment was halved before it converged.
    pub halvings: u32,
}

/// What a quasi-static solve did.
#[derive(Clone, Debug, PartialEq)]
pub struct QuasiStaticReport {
    pub increments: Vec<IncrementReport>,
    /// Unknowns (free displacement components).
    pub unknowns: usize,
    /// Non-zeros of the stiffness and of its Cholesky factor.
    pub nonzeros: usize,
    pub seconds: f64,
    /// The force of each wall on the body at each of its entries, as the
    /// walls' own forces after a step (`Simulation::walls`), in the order
    /// of their entries.
    pub wall_forces: Vec<Vec<ContactForce>>,
}

/// Why a quasi-static solve stopped without a state.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum QuasiStaticError {
    #[error("the quasi-static solve has nothing to solve: no particle lies in the mesh")]
    Empty,
    #[error(
        "the quasi-static stiffness could not be factorised ({0}): the body is not held \
         (no wall or fixed node keeps it from moving as a rigid body); add walls under it \
         or kinematic conditions"
    )]
    Singular(String),
    #[error(
        "the quasi-static increment to {load:.4} of gravity did not converge in {iterations} \
         iterations after {halvings} halvings (relative residuals, last ones: {tail}); \
         loosen `tolerance`, allow more `max_iterations`, or use more `increments`"
    )]
    NotConverged {
        load: f64,
        iterations: u32,
        halvings: u32,
        tail: String,
    },
    #[error(
        "the quasi-static increment to {load:.4} of gravity diverged (a residual is not finite \
         after {iterations} iterations): the body may be a mechanism; check its walls and \
         kinematic conditions"
    )]
    Diverged { load: f64, iterations: u32 },
}

/// A particle as an integration point.
struct Point {
    nodes: [u32; 3],
    values: [f64; 3],
    gradients: [Vec2; 3],
    hoop: [f64; 3],
    volume: f64,
    mass: f64,
}

/// `NONE`: the component is not an unknown.
const NONE: u32 = u32::MAX;

/// One wall entry at rest.
#[derive(Clone, Copy, Debug)]
struct Entry {
    dofs: [u32; 2],
    normal: Vec2,
    support: Support,
    k: f64,
    /// The tangential anchor `s` at the start of the increment.
    anchor: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Status {
    Open,
    Stick,
    /// Slipping, `dF_T/d(u·n) = slope` (`±μ k`).
    Slip {
        slope: f64,
    },
}

impl Entry {
    fn displacement(&self, u: &[f64]) -> Vec2 {
        let c = |d: u32| if d == NONE { 0.0 } else { u[d as usize] };
        Vec2::new(c(self.dofs[0]), c(self.dofs[1]))
    }

    /// The force of the wall on the body at displacement `u`, and the
    /// entry's status.
    fn force(&self, u: &[f64]) -> (ContactForce, Status) {
        let d = self.displacement(u);
        let gap = d.dot(&self.normal);
        // An entry exactly at its wall is in contact (the fill starts
        // against its walls): it opens only when it moves away.
        if gap < 0.0 && !self.support.bilateral {
            return (ContactForce::default(), Status::Open);
        }
        let f_n = self.k * gap;
        let f_t = self.k * (d.dot(&tangent(self.normal)) - self.anchor);
        let limit = self.support.mu * f_n.abs();
        let (f_t, status) = if f_t.abs() <= limit {
            (f_t, Status::Stick)
        } else {
            let slope = self.support.mu * self.k * f_t.signum() * f_n.signum();
            (limit * f_t.signum(), Status::Slip { slope })
        };
        (
            ContactForce {
                normal: -f_n,
                tangential: -f_t,
            },
            status,
        )
    }
}

impl<K: Kinematics, M: Mesh, T: Transfer> Simulation<K, M, T> {
    /// Replace every particle's stress and material state by the
    /// quasi-static state under the scenario's gravity (module docs), with
    /// the walls active now. Particles do not move.
    pub fn settle(&mut self, qs: &QuasiStatic) -> Result<QuasiStaticReport, QuasiStaticError> {
        let start = Instant::now();
        let mut solve = Solve::new(self)?;
        let mut u = vec![0.0; solve.unknowns];
        let mut reports = Vec::new();
        let (mut load, mut step) = (0.0, 1.0 / qs.increments.max(1) as f64);
        let mut halvings = 0;
        while load < 1.0 - 1e-12 {
            let next = (load + step).min(1.0);
            match solve.increment(self, qs, next, &mut u)? {
                Some(mut report) => {
                    report.halvings = halvings;
                    solve.commit(self, &u);
                    reports.push(report);
                    load = next;
                    halvings = 0;
                }
                None if halvings < qs.max_halvings => {
                    u.copy_from_slice(&solve.committed);
                    step *= 0.5;
                    halvings += 1;
                }
                None => {
                    let tail = solve
                        .last_residuals
                        .iter()
                        .rev()
                        .take(4)
                        .rev()
                        .map(|r| format!("{r:.2e}"))
                        .collect::<Vec<_>>()
                        .join(", ");
                    return Err(QuasiStaticError::NotConverged {
                        load: next,
                        iterations: qs.max_iterations,
                        halvings,
                        tail,
                    });
                }
            }
        }
        let wall_forces = solve.wall_forces(&u);
        Ok(QuasiStaticReport {
            increments: reports,
            unknowns: solve.unknowns,
            nonzeros: solve.nonzeros,
            seconds: start.elapsed().as_secs_f64(),
            wall_forces,
        })
    }
}

/// The solve's fixed data and its state between increments.
struct Solve {
    points: Vec<Point>,
    /// The first point of each group.
    offsets: Vec<usize>,
    /// Per node, the unknowns of its two components.
    dofs: Vec<[u32; 2]>,
    unknowns: usize,
    nonzeros: usize,
    /// Per wall, its entries (in the wall's order; `None`: not active or
    /// on a node without unknowns).
    walls: Vec<Vec<Option<Entry>>>,
    /// `Σ M_P N_I g` at full gravity.
    weight: Vec<f64>,
    /// The elastic stiffness of the points alone, as triplets.
    material: Vec<Triplet<usize, usize, f64>>,
    symbolic: SymbolicLu<usize>,
    /// The converged displacements at the start of the increment.
    committed: Vec<f64>,
    last_residuals: Vec<f64>,
    /// Scratch: strain increments and trial stresses per group.
    de: Vec<Vec<Sym3>>,
    stress: Vec<Vec<Sym3>>,
}

impl Solve {
    fn new<K: Kinematics, M: Mesh, T: Transfer>(
        sim: &Simulation<K, M, T>,
    ) -> Result<Solve, QuasiStaticError> {
        let mesh = &sim.mesh;
        let mut points = Vec::new();
        let mut offsets = Vec::new();
        let mut used = vec![false; mesh.node_count()];
        for g in &sim.groups {
            offsets.push(points.len());
            let p = g.particles();
            for i in 0..p.len() {
                let x = p.position[i];
                let st = mesh.stencil(p.cell[i], x);
                let nodes: [u32; 3] = std::array::from_fn(|a| st.nodes()[a]);
                let values: [f64; 3] = std::array::from_fn(|a| st.values()[a]);
                for &n in &nodes {
                    used[n as usize] = true;
                }
                points.push(Point {
                    nodes,
                    values,
                    gradients: std::array::from_fn(|a| st.gradients()[a]),
                    hoop: values.map(|n| K::hoop_row(n, x)),
                    volume: p.volume[i],
                    mass: p.mass[i],
                });
            }
        }
        offsets.push(points.len());
        if points.is_empty() {
            return Err(QuasiStaticError::Empty);
        }
        let mut dofs = vec![[NONE; 2]; mesh.node_count()];
        let mut unknowns = 0u32;
        for (n, d) in dofs.iter_mut().enumerate() {
            if !used[n] {
                continue;
            }
            let fixed = [sim.constraints.is_x_fixed(n), sim.constraints.is_y_fixed(n)];
            for c in 0..2 {
                if !fixed[c] {
                    d[c] = unknowns;
                    unknowns += 1;
                }
            }
        }
        let unknowns = unknowns as usize;

        let gravity = sim.params.gravity;
        let mut weight = vec![0.0; unknowns];
        let mut material = Vec::with_capacity(points.len() * 36);
        let mut moduli = Vec::with_capacity(points.len());
        for g in &sim.groups {
            for i in 0..g.particles().len() {
                moduli.push(g.elastic_moduli(i));
            }
        }
        let mut diagonal = vec![0.0; unknowns];
        for (pt, &(bulk, shear)) in points.iter().zip(&moduli) {
            let local = point_stiffness(pt, bulk, shear);
            let d = point_dofs(pt, &dofs);
            for a in 0..6 {
                if d[a] == NONE {
                    continue;
                }
                for b in 0..6 {
                    if d[b] != NONE {
                        material.push(Triplet::new(d[a] as usize, d[b] as usize, local[a][b]));
                    }
                }
                diagonal[d[a] as usize] += local[a][a];
            }
            for (a, &n) in pt.values.iter().enumerate() {
                let f = gravity * (pt.mass * n);
                for (c, fc) in [f.x, f.y].into_iter().enumerate() {
                    if d[2 * a + c] != NONE {
                        weight[d[2 * a + c] as usize] += fc;
                    }
                }
            }
        }
        let t = sim.time();
        let walls = sim
            .walls
            .iter()
            .map(|w| {
                let active = w.is_active(t);
                let support = w.support();
                w.nodes()
                    .iter()
                    .map(|e| {
                        let d = dofs[e.node as usize];
                        let stiff = d
                            .iter()
                            .filter(|&&d| d != NONE)
                            .map(|&d| diagonal[d as usize])
                            .fold(0.0, f64::max);
                        (active && stiff > 0.0).then_some(Entry {
                            dofs: d,
                            normal: e.normal,
                            support,
                            k: PENALTY * stiff,
                            anchor: 0.0,
                        })
                    })
                    .collect()
            })
            .collect();
        let pattern =
            SparseColMat::<usize, f64>::try_new_from_triplets(unknowns, unknowns, &material)
                .map_err(|e| QuasiStaticError::Singular(format!("{e:?}")))?;
        let symbolic = SymbolicLu::try_new(pattern.symbolic())
            .map_err(|e| QuasiStaticError::Singular(format!("{e:?}")))?;
        let group_len = |g: usize| offsets[g + 1] - offsets[g];
        let groups = offsets.len() - 1;
        Ok(Solve {
            nonzeros: pattern.compute_nnz(),
            de: (0..groups)
                .map(|g| vec![Sym3::ZERO; group_len(g)])
                .collect(),
            stress: (0..groups)
                .map(|g| vec![Sym3::ZERO; group_len(g)])
                .collect(),
            points,
            offsets,
            dofs,
            unknowns,
            walls,
            weight,
            material,
            symbolic,
            committed: vec![0.0; unknowns],
            last_residuals: Vec::new(),
        })
    }

    /// Iterate to the state at `load` from the committed one; `None` if it
    /// does not converge in `max_iterations`.
    fn increment<K: Kinematics, M: Mesh, T: Transfer>(
        &mut self,
        sim: &mut Simulation<K, M, T>,
        qs: &QuasiStatic,
        load: f64,
        u: &mut [f64],
    ) -> Result<Option<IncrementReport>, QuasiStaticError> {
        let f_ext: Vec<f64> = self.weight.iter().map(|w| w * load).collect();
        let scale = norm(&f_ext).max(f64::MIN_POSITIVE);
        let mut statuses = self.statuses(u);
        let mut factor = self.factorise(&statuses)?;
        let mut factorisations = 1;
        let mut residuals = Vec::new();
        let mut r = vec![0.0; self.unknowns];
        for iteration in 1..=qs.max_iterations {
            let counts = self.residual(sim, &f_ext, u, &mut r);
            let rel = norm(&r) / scale;
            residuals.push(rel);
            if !rel.is_finite() {
                return Err(QuasiStaticError::Diverged {
                    load,
                    iterations: iteration,
                });
            }
            let now = self.statuses(u);
            if rel <= qs.tolerance && now == statuses {
                let slipping = now
                    .iter()
                    .filter(|s| matches!(s, Status::Slip { .. }))
                    .count();
                let open = now.iter().filter(|s| **s == Status::Open).count();
                return Ok(Some(IncrementReport {
                    load,
                    iterations: iteration - 1,
                    residuals,
                    factorisations,
                    counts,
                    slipping,
                    open,
                    halvings: 0,
                }));
            }
            if now != statuses {
                statuses = now;
                factor = self.factorise(&statuses)?;
                factorisations += 1;
            }
            factor.solve_in_place(faer::ColMut::from_slice_mut(&mut r));
            for (ui, di) in u.iter_mut().zip(&r) {
                *ui += di;
            }
        }
        self.last_residuals = residuals;
        Ok(None)
    }

    /// Every active wall entry's status at `u`, in order.
    fn statuses(&self, u: &[f64]) -> Vec<Status> {
        self.walls
            .iter()
            .flatten()
            .flatten()
            .map(|e| e.force(u).1)
            .collect()
    }

    /// The LU factors of the points' elastic stiffness plus the walls'
    /// tangents for `statuses` (a slipping entry's friction follows its
    /// normal force: the unsymmetric `μ k t nᵀ`).
    fn factorise(&self, statuses: &[Status]) -> Result<Lu<usize, f64>, QuasiStaticError> {
        let mut triplets = self.material.clone();
        for (e, s) in self.walls.iter().flatten().flatten().zip(statuses) {
            let (n, t) = (e.normal, tangent(e.normal));
            // (row direction, column direction, coefficient)
            let terms: &[(Vec2, Vec2, f64)] = match *s {
                Status::Open => &[],
                Status::Slip { slope } => &[(n, n, e.k), (t, n, slope)],
                Status::Stick => &[(n, n, e.k), (t, t, e.k)],
            };
            for &(row, col, k) in terms {
                for (&da, ra) in e.dofs.iter().zip([row.x, row.y]) {
                    for (&db, cb) in e.dofs.iter().zip([col.x, col.y]) {
                        if da != NONE && db != NONE {
                            triplets.push(Triplet::new(da as usize, db as usize, k * ra * cb));
                        }
                    }
                }
            }
        }
        let k = SparseColMat::<usize, f64>::try_new_from_triplets(
            self.unknowns,
            self.unknowns,
            &triplets,
        )
        .map_err(|e| QuasiStaticError::Singular(format!("{e:?}")))?;
        Lu::try_new_with_symbolic(self.symbolic.clone(), k.as_ref())
            .map_err(|e| QuasiStaticError::Singular(format!("{e:?}")))
    }

    /// The strain increments of every point from the committed state to
    /// `u`, into `self.de`.
    fn strains(&mut self, u: &[f64]) {
        let du = |d: u32, c: &[f64]| {
            if d == NONE {
                0.0
            } else {
                u[d as usize] - c[d as usize]
            }
        };
        for g in 0..self.de.len() {
            let pts = &self.points[self.offsets[g]..self.offsets[g + 1]];
            for (de, pt) in self.de[g].iter_mut().zip(pts) {
                let (mut xx, mut xy, mut yx, mut yy, mut zz) = (0.0, 0.0, 0.0, 0.0, 0.0);
                for a in 0..3 {
                    let d = self.dofs[pt.nodes[a] as usize];
                    let (ux, uy) = (du(d[0], &self.committed), du(d[1], &self.committed));
                    let gr = pt.gradients[a];
                    xx += ux * gr.x;
                    xy += ux * gr.y;
                    yx += uy * gr.x;
                    yy += uy * gr.y;
                    zz += ux * pt.hoop[a];
                }
                *de = Sym3::new(xx, yy, zz, 0.5 * (xy + yx));
            }
        }
    }

    /// `r = f_ext + f_wall − f_int` at `u` (trial stresses from the
    /// committed state); the points' update counts.
    fn residual<K: Kinematics, M: Mesh, T: Transfer>(
        &mut self,
        sim: &mut Simulation<K, M, T>,
        f_ext: &[f64],
        u: &[f64],
        r: &mut [f64],
    ) -> UpdateCounts {
        self.strains(u);
        let mut counts = UpdateCounts::default();
        for (g, group) in sim.groups.iter_mut().enumerate() {
            counts = counts.merge(group.static_update(
                &self.de[g],
                STATIC_DT,
                false,
                &mut self.stress[g],
            ));
        }
        r.copy_from_slice(f_ext);
        for g in 0..self.stress.len() {
            let pts = &self.points[self.offsets[g]..self.offsets[g + 1]];
            for (s, pt) in self.stress[g].iter().zip(pts) {
                for a in 0..3 {
                    let d = self.dofs[pt.nodes[a] as usize];
                    let gr = pt.gradients[a];
                    let f = [
                        s.xx * gr.x + s.xy * gr.y + s.zz * pt.hoop[a],
                        s.xy * gr.x + s.yy * gr.y,
                    ];
                    for c in 0..2 {
                        if d[c] != NONE {
                            r[d[c] as usize] -= pt.volume * f[c];
                        }
                    }
                }
            }
        }
        for e in self.walls.iter().flatten().flatten() {
            let f = e.force(u).0.vector(e.normal);
            for (c, fc) in [f.x, f.y].into_iter().enumerate() {
                if e.dofs[c] != NONE {
                    r[e.dofs[c] as usize] += fc;
                }
            }
        }
        counts
    }

    /// Make `u` the state: the particles' stresses and states, the walls'
    /// anchors, the committed displacements.
    fn commit<K: Kinematics, M: Mesh, T: Transfer>(
        &mut self,
        sim: &mut Simulation<K, M, T>,
        u: &[f64],
    ) {
        self.strains(u);
        for (g, group) in sim.groups.iter_mut().enumerate() {
            group.static_update(&self.de[g], STATIC_DT, true, &mut self.stress[g]);
        }
        for e in self.walls.iter_mut().flatten().flatten() {
            let (f, status) = e.force(u);
            let along = e.displacement(u).dot(&tangent(e.normal));
            e.anchor = match status {
                Status::Open => along,
                // F_T = −f.tangential = k (u·t − s)
                _ => along + f.tangential / e.k,
            };
        }
        self.committed.copy_from_slice(u);
    }

    fn wall_forces(&self, u: &[f64]) -> Vec<Vec<ContactForce>> {
        self.walls
            .iter()
            .map(|w| {
                w.iter()
                    .map(|e| e.map(|e| e.force(u).0).unwrap_or_default())
                    .collect()
            })
            .collect()
    }
}

/// The unknowns of a point's six displacement components (`NONE` where
/// held).
fn point_dofs(pt: &Point, dofs: &[[u32; 2]]) -> [u32; 6] {
    std::array::from_fn(|k| dofs[pt.nodes[k / 2] as usize][k % 2])
}

/// `V Bᵀ D B` of a point, over its nodes' components `(x₀, y₀, x₁, …)`,
/// with `D` isotropic of moduli `K`, `G` over the strains
/// `(ε_xx, ε_yy, ε_zz, γ_xy)`.
fn point_stiffness(pt: &Point, bulk: f64, shear: f64) -> [[f64; 6]; 6] {
    let lambda = bulk - 2.0 / 3.0 * shear;
    let b: [[f64; 4]; 6] = std::array::from_fn(|k| {
        let (a, c) = (k / 2, k % 2);
        let g = pt.gradients[a];
        if c == 0 {
            [g.x, 0.0, pt.hoop[a], g.y]
        } else {
            [0.0, g.y, 0.0, g.x]
        }
    });
    let d = |i: usize, j: usize| -> f64 {
        match (i, j) {
            (3, 3) => shear,
            (3, _) | (_, 3) => 0.0,
            _ if i == j => lambda + 2.0 * shear,
            _ => lambda,
        }
    };
    std::array::from_fn(|a| {
        std::array::from_fn(|c| {
            let mut s = 0.0;
            for i in 0..4 {
                for j in 0..4 {
                    s += b[a][i] * d(i, j) * b[c][j];
                }
            }
            s * pt.volume
        })
    })
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
