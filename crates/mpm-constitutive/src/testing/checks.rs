//! Each property of the kit for one input: `Ok`, or why not (the kit adds
//! the law, the property and the input).

use crate::jaumann::{objective_update_one, rotate};
use crate::{unit_strain, Material, Record, Sym3, Update, UpdateCounts, Writer};

/// One particle's step as a run makes it: from `state` and `stress`, the
/// strain increment `de` and the in-plane spin increment `dw` over `dt`
/// ([`objective_update_one`]). What the kit draws, and names when a
/// property fails.
#[derive(Clone, Debug, PartialEq)]
pub struct Step<S> {
    /// The particle's history before the step.
    pub state: S,
    /// The stress before the step.
    pub stress: Sym3,
    /// The strain increment (extension positive).
    pub de: Sym3,
    /// The spin increment `Δω_xy`.
    pub dw: f64,
    /// The step's length (s).
    pub dt: f64,
}

impl<S: Clone> Step<S> {
    /// The state, stress and outcome after the step through `law`.
    pub fn run<M: Material<State = S> + ?Sized>(&self, law: &M) -> (S, Sym3, Update) {
        let (mut state, mut stress) = (self.state.clone(), self.stress);
        let u = objective_update_one(law, &mut state, &mut stress, &self.de, self.dw, self.dt);
        (state, stress, u)
    }
}

/// The bits of each component (signed zeros and NaNs told apart).
pub(crate) fn bits(s: &Sym3) -> [u64; 4] {
    s.to_array().map(f64::to_bits)
}

/// A state's bits: what a checkpoint writes of it.
pub(crate) fn state_bytes<S: Record>(state: &S) -> Vec<u8> {
    let mut w = Writer::new();
    state.write(&mut w);
    w.into_bytes()
}

/// `Ok` if `holds` (a comparison that NaN fails), else why.
fn ensure(holds: bool, why: impl FnOnce() -> String) -> Result<(), String> {
    if holds {
        Ok(())
    } else {
        Err(why())
    }
}

/// A superposed rigid in-plane rotation `R` by `theta` of the step's old
/// stress and strain increment turns the stress after the step by `R`:
/// `step(RσRᵀ, RΔεRᵀ, Δω) = R step(σ, Δε, Δω) Rᵀ` (in-plane rotations
/// commute, so the spin's rotation and `R` do), to `tol` relative to the
/// larger of the two stress norms (at least 1 Pa).
pub(crate) fn objectivity<M: Material + ?Sized>(
    law: &M,
    step: &Step<M::State>,
    theta: f64,
    tol: f64,
) -> Result<(), String> {
    let r = (theta.cos(), theta.sin());
    let (_, a, ua) = step.run(law);
    let turned = Step {
        stress: rotate(&step.stress, r),
        de: rotate(&step.de, r),
        ..step.clone()
    };
    let (_, b, ub) = turned.run(law);
    let scale = a.norm().max(step.stress.norm()).max(1.0);
    let err = (rotate(&a, r) - b).norm() / scale;
    ensure(err <= tol, || {
        format!(
            "the rotated problem's stress is off the rotated stress by {err:e} of it \
             (tolerance {tol:e}): {b:?} against {:?} ({ua:?}, {ub:?})",
            rotate(&a, r)
        )
    })?;
    Ok(())
}

/// `law`'s [`Material::update_block`] of the block `(state, stress, de)`
/// gives every particle, bit for bit, the stress and state (as a
/// checkpoint writes it) its [`Material::update`] gives, and the counts of
/// those updates.
pub(crate) fn block_update<M: Material + ?Sized>(
    law: &M,
    particles: &[(M::State, Sym3, Sym3)],
    dt: f64,
) -> Result<(), String> {
    let mut states: Vec<M::State> = particles.iter().map(|p| p.0.clone()).collect();
    let mut stresses: Vec<Sym3> = particles.iter().map(|p| p.1).collect();
    let de: Vec<Sym3> = particles.iter().map(|p| p.2).collect();
    let counts = law.update_block(&mut states, &mut stresses, &de, dt);
    let mut want = UpdateCounts::default();
    let n = particles.len();
    for (i, (state, stress, de)) in particles.iter().enumerate() {
        let (mut state, mut one) = (state.clone(), *stress);
        want.record(law.update(&mut state, &mut one, de, dt));
        ensure(bits(&stresses[i]) == bits(&one), || {
            format!(
                "particle {i} of {n}: the block gives {:?}, `update` {one:?}",
                stresses[i]
            )
        })?;
        ensure(state_bytes(&states[i]) == state_bytes(&state), || {
            format!("particle {i} of {n}: the block's state is not the one `update` gives")
        })?;
    }
    ensure(counts == want, || {
        format!("the block counts {counts:?}, the particles' updates {want:?}")
    })?;
    Ok(())
}

/// From finite input the step gives a finite stress, and the state after
/// it a finite, non-negative wave speed and a finite stored energy at
/// `density`.
pub(crate) fn finite<M: Material + ?Sized>(
    law: &M,
    step: &Step<M::State>,
    density: f64,
) -> Result<(), String> {
    let (state, s, _) = step.run(law);
    ensure(s.is_finite(), || {
        format!("the stress after the step is {s:?}")
    })?;
    let c = law.wave_speed(&state, &s, density);
    ensure(c.is_finite() && c >= 0.0, || {
        format!("the wave speed is {c} at {s:?}")
    })?;
    let w = law.stored_energy_density(&state, &s);
    ensure(w.is_finite(), || {
        format!("the stored energy is {w} at {s:?}")
    })?;
    Ok(())
}

/// After the step, a zero increment (no strain, no spin) keeps the stress:
/// within `tol` relative to its norm, or bit for bit with the state too
/// (as a checkpoint writes it) for `tol = 0`.
pub(crate) fn zero_increment<M: Material + ?Sized>(
    law: &M,
    step: &Step<M::State>,
    tol: f64,
) -> Result<(), String> {
    let (state, stress, _) = step.run(law);
    let still = Step {
        state: state.clone(),
        stress,
        de: Sym3::ZERO,
        dw: 0.0,
        dt: step.dt,
    };
    let (after, s, u) = still.run(law);
    if tol == 0.0 {
        ensure(bits(&s) == bits(&stress), || {
            format!("a zero increment moves {stress:?} to {s:?} ({u:?})")
        })?;
        ensure(state_bytes(&after) == state_bytes(&state), || {
            format!("a zero increment changes the state ({u:?})")
        })?;
    } else {
        let err = (s - stress).norm() / stress.norm().max(1.0);
        ensure(err <= tol, || {
            format!(
                "a zero increment moves {stress:?} to {s:?} ({u:?}): {err:e} of it \
                 (tolerance {tol:e})"
            )
        })?;
    }
    Ok(())
}

/// After the step the yield function `f` of the state and stress is at
/// most `tol (‖σ‖ + 1 Pa)`: the stress is on or inside the yield surface.
pub(crate) fn admissibility<M: Material + ?Sized>(
    law: &M,
    step: &Step<M::State>,
    f: &dyn Fn(&M::State, &Sym3) -> f64,
    tol: f64,
) -> Result<(), String> {
    let (state, s, u) = step.run(law);
    let v = f(&state, &s);
    let bound = tol * (s.norm() + 1.0);
    ensure(v <= bound, || {
        format!("after the step ({u:?}) the yield function is {v:e} > {bound:e} at {s:?}")
    })?;
    Ok(())
}

/// How much of the elastic strain of the stress (`‖σ‖/M` of the larger
/// stress of the step's start and end, `M = K + 4G/3` from
/// [`Material::elastic_moduli`]) a difference step of the tangent check
/// is: central differences are then off by about `1e-12` of the
/// tangent (truncation) and `1e-10` (rounding).
const TANGENT_STEP: f64 = 1e-6;

/// A kink is taken to lie between the points when the forward and the
/// backward differences differ by more than this part of the tangent (a
/// smooth update's differ by about [`TANGENT_STEP`]).
const KINK_GAP: f64 = 1e-3;

/// [`Material::tangent`] at the step's `(state, stress, de, dt)` is the
/// central difference of [`Material::update`] in each strain component
/// `(ε_xx, ε_yy, ε_zz, γ_xy)`, to `tol` of the largest entry: `Ok(true)`;
/// `Ok(false)`, not checked, where the forward and backward differences
/// disagree (a kink of the update between their points: yield, an apex).
pub(crate) fn tangent<M: Material + ?Sized>(
    law: &M,
    step: &Step<M::State>,
    density: f64,
    tol: f64,
) -> Result<bool, String> {
    let at = |de: &Sym3| {
        let (mut state, mut s) = (step.state.clone(), step.stress);
        law.update(&mut state, &mut s, de, step.dt);
        s
    };
    let end = at(&step.de);
    let base = end.to_array();
    let (k, g) = law.elastic_moduli(&step.state, &step.stress, density);
    let scale = step.stress.norm().max(end.norm()).max(1.0);
    let h = TANGENT_STEP * scale / (k + 4.0 / 3.0 * g);
    let moved = |j: usize, sign: f64| at(&(step.de + unit_strain(j) * (sign * h))).to_array();
    let mut gap = 0.0f64;
    let columns: [[f64; 4]; 4] = std::array::from_fn(|j| {
        let (up, down) = (moved(j, 1.0), moved(j, -1.0));
        std::array::from_fn(|i| {
            let (fwd, bwd) = ((up[i] - base[i]) / h, (base[i] - down[i]) / h);
            gap = gap.max((fwd - bwd).abs());
            0.5 * (fwd + bwd)
        })
    });
    let fd: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| columns[j][i]));
    let size = fd.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let smooth = gap <= KINK_GAP * size;
    if !smooth {
        return Ok(false);
    }
    let given = law.tangent(&step.state, &step.stress, &step.de, step.dt);
    let err = (0..16).fold(0.0f64, |m, n| {
        m.max((given[n / 4][n % 4] - fd[n / 4][n % 4]).abs())
    });
    ensure(err <= tol * size, || {
        format!(
            "the tangent is off the central differences by {:e} of its largest entry (tolerance \
         {tol:e}): {given:?} against {fd:?}",
            err / size
        )
    })?;
    Ok(true)
}
