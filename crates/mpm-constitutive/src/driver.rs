//! Single-element (single material point) driver for laboratory paths.
//!
//! Library only: the tests and the CLI's `study` use it to draw stress–strain
//! curves of a law without a mesh. Axes: `y` is the axial direction, `x` the
//! (in-plane) radial one and `zz` the out-of-plane one; every path starts
//! from the isotropic state `σ = −σ_c I` at the confining pressure `σ_c`.
//!
//! Inputs and output rows are **compression positive** (the lab habit):
//! `axial_strain > 0` shortens the sample, `confining > 0` is a pressure.
//! Strains are logarithmic (sums of the increments).

use crate::jaumann::objective_update_one;
use crate::{Material, Sym3, Update};

/// A loading path, compression positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path {
    /// Drained axisymmetric triaxial compression: `ε_yy` imposed, the radial
    /// stress `σ_xx = σ_zz` held at `−confining` by iterating the lateral
    /// strain each increment.
    Triaxial {
        /// The confining pressure (Pa), compression positive.
        confining: f64,
        /// The axial strain to reach.
        axial_strain: f64,
        /// The strain rate (1/s).
        rate: f64,
    },
    /// Drained plane-strain compression: `ε_yy` imposed, `ε_zz = 0`, `σ_xx`
    /// held at `−confining`.
    PlaneStrain {
        /// The confining pressure (Pa), compression positive.
        confining: f64,
        /// The axial strain to reach.
        axial_strain: f64,
        /// The strain rate (1/s).
        rate: f64,
    },
    /// Isotropic compression by the volumetric strain `vol_strain`.
    Isotropic {
        /// The confining pressure (Pa), compression positive.
        confining: f64,
        /// The volumetric strain to reach.
        vol_strain: f64,
        /// The strain rate (1/s).
        rate: f64,
    },
    /// Oedometric (uniaxial-strain) compression: lateral strains zero.
    Oedometric {
        /// The confining pressure (Pa), compression positive.
        confining: f64,
        /// The axial strain to reach.
        axial_strain: f64,
        /// The strain rate (1/s).
        rate: f64,
    },
    /// Undrained (isochoric) triaxial compression: `ε_yy` imposed and
    /// `ε_xx = ε_zz = −ε_yy/2`, so the volume is kept (a saturated sample
    /// without drainage; the stress is the effective one).
    Undrained {
        /// The confining pressure (Pa), compression positive.
        confining: f64,
        /// The axial strain to reach.
        axial_strain: f64,
        /// The strain rate (1/s).
        rate: f64,
    },
    /// Constant-volume simple shear `v_x = γ̇ y` to the engineering shear
    /// strain `shear_strain`: `Δε_xy = Δγ/2` with the spin `Δω_xy = Δγ/2`
    /// applied by the Jaumann (Hughes–Winget) rotation before each update.
    SimpleShear {
        /// The confining pressure (Pa), compression positive.
        confining: f64,
        /// The engineering shear strain `γ` to reach.
        shear_strain: f64,
        /// The strain rate (1/s).
        rate: f64,
    },
}

impl Path {
    /// `(confining, strain, rate)`: the confining pressure, the strain to
    /// reach (axial; volumetric on `Isotropic`, `γ` on `SimpleShear`) and
    /// the strain rate, compression positive.
    pub fn parts(&self) -> (f64, f64, f64) {
        match *self {
            Path::Triaxial {
                confining,
                axial_strain,
                rate,
            }
            | Path::PlaneStrain {
                confining,
                axial_strain,
                rate,
            }
            | Path::Oedometric {
                confining,
                axial_strain,
                rate,
            }
            | Path::Undrained {
                confining,
                axial_strain,
                rate,
            } => (confining, axial_strain, rate),
            Path::Isotropic {
                confining,
                vol_strain,
                rate,
            } => (confining, vol_strain, rate),
            Path::SimpleShear {
                confining,
                shear_strain,
                rate,
            } => (confining, shear_strain, rate),
        }
    }
}

/// A path in `steps` equal increments, at the mass density `density` (the
/// filling model's `ε_vol` and the hypoplastic void ratio follow from it,
/// through [`Material::init`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSpec {
    /// The path.
    pub path: Path,
    /// Its increments.
    pub steps: usize,
    /// The mass density (kg/m³).
    pub density: f64,
}

impl PathSpec {
    /// `path` in `steps` increments at `ρ = 1500 kg/m³` (docs/scenarios.md).
    pub fn new(path: Path, steps: usize) -> Self {
        PathSpec {
            path,
            steps,
            density: 1500.0,
        }
    }
}

/// One state along the path, compression positive except `sigma_shear`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementRow {
    /// The time (s) at the strain rate of the path.
    pub time: f64,
    /// `−Σ Δε_yy`.
    pub strain_axial: f64,
    /// `−Σ tr Δε`.
    pub strain_vol: f64,
    /// Engineering shear strain `Σ Δγ` (simple shear only).
    pub strain_shear: f64,
    /// `−σ_yy`.
    pub sigma_axial: f64,
    /// `−σ_xx`.
    pub sigma_radial: f64,
    /// `−σ_zz`.
    pub sigma_out_of_plane: f64,
    /// `σ_xy`.
    pub sigma_shear: f64,
    /// The mean pressure `p = −tr σ/3`.
    pub p: f64,
    /// The equivalent shear stress `q = √(3/2 s : s)`.
    pub q: f64,
    /// What the update of this increment did (`Elastic` for the first row).
    pub update: Update,
    /// The stress itself, tension positive.
    pub stress: Sym3,
}

struct Totals {
    time: f64,
    axial: f64,
    vol: f64,
    shear: f64,
}

fn row(t: &Totals, s: &Sym3, update: Update) -> ElementRow {
    ElementRow {
        time: t.time,
        strain_axial: t.axial,
        strain_vol: t.vol,
        strain_shear: t.shear,
        sigma_axial: -s.yy,
        sigma_radial: -s.xx,
        sigma_out_of_plane: -s.zz,
        sigma_shear: s.xy,
        p: s.pressure(),
        q: s.q(),
        update,
        stress: *s,
    }
}

/// The lateral strain `δ` that zeroes the residual of `eval(δ)` (the first
/// item: `σ_xx − target`): secant iteration from `guess` (the previous
/// increment's `δ`) and `guess + probe`, to `tol`. Returns the best `δ` and
/// what `eval` gave there.
fn solve_lateral<T: Clone>(
    eval: impl Fn(f64) -> (f64, T),
    tol: f64,
    guess: f64,
    probe: f64,
) -> (f64, T) {
    let (mut d0, mut d1) = (guess, guess + probe);
    let mut e0 = eval(d0);
    if e0.0.abs() <= tol {
        return (d0, e0.1);
    }
    let mut e1 = eval(d1);
    let mut best = if e1.0.abs() < e0.0.abs() {
        (d1, e1.clone())
    } else {
        (d0, e0.clone())
    };
    for _ in 0..100 {
        if e1.0.abs() <= tol {
            return (d1, e1.1);
        }
        let denom = e1.0 - e0.0;
        if denom == 0.0 || !denom.is_finite() {
            break;
        }
        let d2 = d1 - e1.0 * (d1 - d0) / denom;
        if !d2.is_finite() {
            break;
        }
        (d0, e0) = (d1, e1);
        d1 = d2;
        e1 = eval(d1);
        if e1.0.abs() < best.1 .0.abs() {
            best = (d1, e1.clone());
        }
    }
    (best.0, best.1 .1)
}

/// Drive `law` along `spec` and return the initial row plus one row per
/// increment.
pub fn run_path<M: Material>(law: &M, spec: &PathSpec) -> Vec<ElementRow> {
    let (confining, total, rate) = spec.path.parts();
    let n = spec.steps.max(1);
    let inc = total / n as f64;
    let dt = if rate > 0.0 { inc.abs() / rate } else { 0.0 };
    let mut stress = Sym3::isotropic(-confining);
    let mut state = law.init(&stress, spec.density);
    let mut t = Totals {
        time: 0.0,
        axial: 0.0,
        vol: 0.0,
        shear: 0.0,
    };
    let mut rows = Vec::with_capacity(n + 1);
    rows.push(row(&t, &stress, Update::Elastic));
    let mut lateral = 0.0;
    let probe = 1e-3 * inc.abs() + 1e-300;
    for _ in 0..n {
        let (de, update) = match spec.path {
            Path::Triaxial { .. } | Path::PlaneStrain { .. } => {
                let triaxial = matches!(spec.path, Path::Triaxial { .. });
                let make = |d: f64| Sym3::new(d, -inc, if triaxial { d } else { 0.0 }, 0.0);
                let eval = |d: f64| {
                    let mut st = state.clone();
                    let mut s = stress;
                    let u = law.update(&mut st, &mut s, &make(d), dt);
                    (s.xx + confining, (st, s, u))
                };
                let tol = 1e-10 * confining.abs().max(1.0);
                let (d, (st, s, u)) = solve_lateral(eval, tol, lateral, probe);
                lateral = d;
                state = st;
                stress = s;
                (make(d), u)
            }
            Path::Isotropic { .. } | Path::Oedometric { .. } | Path::Undrained { .. } => {
                let de = match spec.path {
                    Path::Isotropic { .. } => Sym3::isotropic(-inc / 3.0),
                    Path::Oedometric { .. } => Sym3::new(0.0, -inc, 0.0, 0.0),
                    _ => Sym3::new(0.5 * inc, -inc, 0.5 * inc, 0.0),
                };
                let u = law.update(&mut state, &mut stress, &de, dt);
                (de, u)
            }
            Path::SimpleShear { .. } => {
                // v_x = γ̇ y: d_xy = γ̇/2 and w_xy = ½(∂v_x/∂y − ∂v_y/∂x) = γ̇/2
                // (docs/equations.md §Objective stress rate).
                // The step's own update: rotated by the spin, then the law.
                let de = Sym3::new(0.0, 0.0, 0.0, 0.5 * inc);
                let u = objective_update_one(law, &mut state, &mut stress, &de, 0.5 * inc, dt);
                t.shear += inc;
                (de, u)
            }
        };
        t.time += dt;
        t.axial -= de.yy;
        t.vol -= de.trace();
        rows.push(row(&t, &stress, update));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LinearElastic;

    #[test]
    fn elastic_triaxial_follows_young_modulus() {
        // Drained triaxial on a Hookean body: Δσ_a = E ε_a, ε_r = −ν ε_a
        // (small strain; log-strain sums make it exact for the rate form).
        let law = LinearElastic::new(1e6, 0.3).unwrap();
        let rows = run_path(
            &law,
            &PathSpec::new(
                Path::Triaxial {
                    confining: 1e5,
                    axial_strain: 0.01,
                    rate: 1.0,
                },
                50,
            ),
        );
        let last = rows.last().unwrap();
        assert!((last.sigma_radial - 1e5).abs() < 1e-4);
        assert!(
            (last.sigma_axial - 1e5 - 1e6 * 0.01).abs() < 1e-3,
            "{last:?}"
        );
        assert!((last.strain_vol - 0.01 * (1.0 - 2.0 * 0.3)).abs() < 1e-12);
    }

    #[test]
    fn elastic_simple_shear_gives_g_gamma_to_first_order() {
        let law = LinearElastic::new(1e6, 0.25).unwrap();
        let rows = run_path(
            &law,
            &PathSpec::new(
                Path::SimpleShear {
                    confining: 1e4,
                    shear_strain: 1e-4,
                    rate: 1.0,
                },
                10,
            ),
        );
        let last = rows.last().unwrap();
        // τ = G γ with G = 4e5 Pa; the rotation term is O(γ²).
        assert!((last.sigma_shear / 40.0 - 1.0).abs() < 1e-3, "{last:?}");
        assert!((last.p - 1e4).abs() < 1e-9);
    }
}
