//! P2G by a colouring of cells, the alternative to the step's per-thread
//! partial grids (`p2g::parallel_scatter`) that issue 11 asked to measure.
//!
//! Cells that share no node get one colour (greedy, in cell order); each
//! step the particles are bucketed by cell, colour by colour (a counting
//! sort, stable in particle index); then, colour after colour, tasks of
//! whole cells of that colour scatter straight into the one grid. No two
//! tasks of a colour touch a node, so no partial grids are reset or summed,
//! and the sums do not depend on the thread count, but every colour is a
//! parallel loop of its own and the particles are read in bucket order.
//! The kernel is `p2g::scatter_all`'s for plane strain and PIC/FLIP.

use std::ops::Range;

use mpm_core::grid::NodalSums;
use mpm_core::{Particles, Vec2};
use mpm_mesh::{Mesh, ShapeStencil, TriMesh};
use rayon::prelude::*;

type Stencil = <TriMesh as Mesh>::Stencil;

/// At least this many particles a task (the step's `MIN_LEN`).
const TASK_LEN: usize = 256;

/// Each cell's colour, and the cells in colour order.
pub struct Colouring {
    colour: Vec<u8>,
    /// The cells sorted by colour (then by index).
    cells: Vec<u32>,
    /// Where each colour's cells start in `cells` (one more entry).
    starts: Vec<usize>,
}

impl Colouring {
    /// Greedy: each cell takes the lowest colour that no cell sharing one
    /// of its nodes has yet.
    pub fn greedy(mesh: &TriMesh) -> Colouring {
        let mut cells_of = vec![Vec::new(); mesh.node_count()];
        for (c, tri) in mesh.cells().iter().enumerate() {
            for &n in tri {
                cells_of[n as usize].push(c);
            }
        }
        let mut colour = vec![u8::MAX; mesh.cell_count()];
        for (c, tri) in mesh.cells().iter().enumerate() {
            let mut taken = 0u64;
            for &n in tri {
                for &d in &cells_of[n as usize] {
                    if colour[d] != u8::MAX {
                        taken |= 1 << colour[d];
                    }
                }
            }
            let k = (!taken).trailing_zeros();
            assert!(k < 64, "more than 64 colours");
            colour[c] = k as u8;
        }
        let colours = colour.iter().map(|&k| k as usize + 1).max().unwrap_or(0);
        let mut cells: Vec<u32> = (0..mesh.cell_count() as u32).collect();
        cells.sort_by_key(|&c| colour[c as usize]);
        let mut starts = vec![0; colours + 1];
        for &k in &colour {
            starts[k as usize + 1] += 1;
        }
        for k in 0..colours {
            starts[k + 1] += starts[k];
        }
        Colouring {
            colour,
            cells,
            starts,
        }
    }

    pub fn colours(&self) -> usize {
        self.starts.len() - 1
    }

    /// Whether no two cells of one colour share a node.
    pub fn is_proper(&self, mesh: &TriMesh) -> bool {
        let mut seen = vec![0u64; mesh.node_count()];
        mesh.cells().iter().zip(&self.colour).all(|(tri, &k)| {
            tri.iter().all(|&n| {
                let fresh = seen[n as usize] & 1 << k == 0;
                seen[n as usize] |= 1 << k;
                fresh
            })
        })
    }
}

/// The particles in bucket order and, per colour, the tasks (ranges of
/// that order holding whole cells).
#[derive(Default)]
pub struct Buckets {
    order: Vec<u32>,
    tasks: Vec<Vec<Range<usize>>>,
    /// Scratch: where each cell's particles start in `order`.
    start: Vec<usize>,
}

impl Buckets {
    /// Bucket the particles of cells `cell` by `colouring`.
    pub fn fill(&mut self, colouring: &Colouring, cell: &[u32]) {
        let cells = colouring.colour.len();
        let count = &mut self.start;
        count.clear();
        count.resize(cells + 1, 0);
        for &c in cell {
            count[c as usize] += 1;
        }
        // Prefix sums in colour order: a cell's start is the particles of
        // every cell before it in `colouring.cells`.
        self.tasks.clear();
        let mut at = 0;
        for k in 0..colouring.colours() {
            let mut tasks = Vec::new();
            let mut task_start = at;
            for &c in &colouring.cells[colouring.starts[k]..colouring.starts[k + 1]] {
                let n = count[c as usize];
                count[c as usize] = at;
                at += n;
                if at - task_start >= TASK_LEN {
                    tasks.push(task_start..at);
                    task_start = at;
                }
            }
            if at > task_start {
                tasks.push(task_start..at);
            }
            self.tasks.push(tasks);
        }
        self.order.resize(cell.len(), 0);
        for (i, &c) in cell.iter().enumerate() {
            let slot = &mut count[c as usize];
            self.order[*slot] = i as u32;
            *slot += 1;
        }
    }
}

impl Buckets {
    /// `p` and `stencils` permuted into bucket order, with buckets over
    /// them in that order: what the scatter reads if the particles are
    /// kept in bucket order (only the arrays it reads are permuted).
    pub fn sorted(
        &self,
        p: &Particles,
        stencils: &[Stencil],
    ) -> (Buckets, Particles, Vec<Stencil>) {
        let pick = |i: &u32| *i as usize;
        let mut q = p.clone();
        q.mass = self.order.iter().map(|i| p.mass[pick(i)]).collect();
        q.velocity = self.order.iter().map(|i| p.velocity[pick(i)]).collect();
        q.volume = self.order.iter().map(|i| p.volume[pick(i)]).collect();
        q.stress = self.order.iter().map(|i| p.stress[pick(i)]).collect();
        let st = self.order.iter().map(|i| stencils[pick(i)]).collect();
        let buckets = Buckets {
            order: (0..self.order.len() as u32).collect(),
            tasks: self.tasks.clone(),
            start: Vec::new(),
        };
        (buckets, q, st)
    }
}

/// The nodal arrays, written by tasks that touch disjoint nodes.
#[derive(Clone, Copy)]
struct Shared {
    mass: *mut f64,
    momentum: *mut Vec2,
    force: *mut Vec2,
}

impl Shared {
    /// Add to node `k`'s sums.
    ///
    /// # Safety
    /// `k` is a node of the arrays, and no other thread writes it now.
    unsafe fn add(self, k: usize, mass: f64, momentum: Vec2, force: Vec2) {
        unsafe {
            *self.mass.add(k) += mass;
            *self.momentum.add(k) += momentum;
            *self.force.add(k) += force;
        }
    }
}

// SAFETY: the tasks of one colour write disjoint nodes (a proper
// colouring: `Colouring::is_proper`), and colours run one after another.
unsafe impl Send for Shared {}
unsafe impl Sync for Shared {}

/// Reset `out` and scatter mass, momentum and force of every particle of
/// `p` (plane strain, PIC/FLIP) colour by colour in `buckets`' order.
pub fn scatter(
    out: &mut NodalSums,
    p: &Particles,
    stencils: &[Stencil],
    mesh: &TriMesh,
    buckets: &Buckets,
    gravity: Vec2,
) {
    out.mass.fill(0.0);
    out.momentum.fill(Vec2::zeros());
    out.force.fill(Vec2::zeros());
    let shared = Shared {
        mass: out.mass.as_mut_ptr(),
        momentum: out.momentum.as_mut_ptr(),
        force: out.force.as_mut_ptr(),
    };
    let nodes = out.mass.len();
    let gradients = mesh.gradient_table();
    for tasks in &buckets.tasks {
        tasks.par_iter().for_each(|r| {
            for &i in &buckets.order[r.clone()] {
                let i = i as usize;
                let st = &stencils[i];
                let (m, v, vol, s) = (p.mass[i], p.velocity[i], p.volume[i], p.stress[i]);
                let mb = gravity * m;
                let mv = v * m;
                for ((&node, &n), g) in st
                    .nodes()
                    .iter()
                    .zip(st.values())
                    .zip(st.gradients(gradients))
                {
                    let k = node as usize;
                    assert!(k < nodes);
                    let fint = Vec2::new(s.xx * g.x + s.xy * g.y, s.xy * g.x + s.yy * g.y);
                    // SAFETY: `k` is in bounds, and no other task of this
                    // colour writes node `k` (see `Shared`).
                    unsafe { shared.add(k, m * n, mv * n, mb * n - fint * vol) }
                }
            }
        });
    }
}
