//! Loads on inserts and partitions: the resultant force the material puts
//! on each of some walls, `−Σ (F_cN n + F_T t)` over the wall's entries
//! (the wall's [`WallPass::resultant`] is its force on the material),
//! averaged over the steps between two rows of the series (nodal forces
//! fluctuate from step to step). Per metre of depth in plane strain; the
//! whole ring in axisymmetry, whose horizontal resultant is zero by
//! symmetry (the `x` component summed is the ring's radial thrust, not a
//! resultant).

use mpm_contact::{ContactForce, WallPass};
use mpm_mesh::Vec2;

/// The sums of the chosen walls' loads over the steps since the last
/// [`WallLoads::take`].
#[derive(Debug, Clone, Default)]
pub struct WallLoads {
    /// The walls (indices into the solver's walls) whose loads are summed.
    walls: Vec<usize>,
    sums: Vec<Vec2>,
    steps: usize,
}

impl WallLoads {
    /// The loads on `walls` (indices into the solver's walls), none summed
    /// yet.
    pub fn new(walls: Vec<usize>) -> WallLoads {
        let sums = vec![Vec2::zeros(); walls.len()];
        WallLoads {
            walls,
            sums,
            steps: 0,
        }
    }

    /// The walls whose loads are summed.
    pub fn walls(&self) -> &[usize] {
        &self.walls
    }

    /// Add this step's loads.
    pub fn accumulate(&mut self, walls: &[Box<dyn WallPass>]) {
        for (sum, &k) in self.sums.iter_mut().zip(&self.walls) {
            *sum -= walls[k].resultant();
        }
        self.steps += 1;
    }

    /// Make the sums one sample of `forces` (per wall and entry, a
    /// quasi-static solve's).
    pub fn set(&mut self, walls: &[Box<dyn WallPass>], forces: &[Vec<ContactForce>]) {
        for (sum, &k) in self.sums.iter_mut().zip(&self.walls) {
            *sum = -walls[k]
                .nodes()
                .iter()
                .zip(&forces[k])
                .map(|(n, f)| f.vector(n.normal))
                .sum::<Vec2>();
        }
        self.steps = 1;
    }

    /// The mean load on each wall since the last take (the walls' last
    /// forces if no step was summed); the sums start afresh.
    pub fn take(&mut self, walls: &[Box<dyn WallPass>]) -> Vec<Vec2> {
        let out = if self.steps > 0 {
            self.sums.iter().map(|s| s / self.steps as f64).collect()
        } else {
            self.walls.iter().map(|&k| -walls[k].resultant()).collect()
        };
        self.sums.iter_mut().for_each(|s| *s = Vec2::zeros());
        self.steps = 0;
        out
    }
}

/// The sums so far and their count (a checkpoint); the walls are the
/// scenario's.
impl mpm_checkpoint::Record for WallLoads {
    fn write(&self, w: &mut mpm_checkpoint::Writer) {
        w.put(&self.walls);
        w.put(&self.sums);
        w.put(&self.steps);
    }
    fn read(r: &mut mpm_checkpoint::Reader) -> Result<WallLoads, mpm_checkpoint::DecodeError> {
        Ok(WallLoads {
            walls: r.get()?,
            sums: r.get()?,
            steps: r.get()?,
        })
    }
}
