//! The time step (docs/equations.md §Time step control): a
//! [`TimeController`] chooses each step's `Δt`, and a [`Clock`] adds the
//! steps up.
//!
//! - [`FixedStep`]: one `Δt` throughout (the seed's choice; the scenario
//!   builder checks it against the initial stable limit `h_min / c`).
//! - [`CourantStep`]: `Δt = C h_min / max_P (c_P + |V_P|)` from the
//!   current dilatational wave speeds `c_P` and particle speeds, clamped
//!   to `[min, max]` and re-evaluated every `every` steps. A law whose
//!   stiffness grows with compaction (the filling model, Kolymbas) raises
//!   `c_P` as it is loaded, so a step fixed from the initial state can
//!   become unstable (measured: the filling-model drop of
//!   `tests/fingerprints/tiny-filling-drop.ron` at Courant 0.5 fixed from
//!   the start goes unstable at step 310).

use mpm_checkpoint::{DecodeError, Reader, Record, Writer};

use crate::error::SetupError;

/// Chooses each step's `Δt`.
pub trait TimeController: Send + Sync {
    /// The step to take as step number `step` (counted from 0) from time
    /// `t`; `limit()` is the Courant-1 step `h_min / max (c_P + |V_P|)` of
    /// the current state, computed only when called (a pass over the
    /// particles). Asking twice for the same step gives the same answer.
    fn next(&mut self, step: u64, t: f64, limit: &mut dyn FnMut() -> f64) -> f64;

    /// The largest step it may take (for a penalty that must stay stable
    /// at every step); `f64::INFINITY` if unbounded.
    fn max_step(&self) -> f64;

    /// A short description for `mpm check`.
    fn describe(&self) -> String;

    /// Write the controller's state (a checkpoint).
    fn save_state(&self, w: &mut Writer);

    /// Take back what [`TimeController::save_state`] wrote.
    fn load_state(&mut self, r: &mut Reader) -> Result<(), DecodeError>;
}

/// One `Δt` for every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedStep(pub f64);

impl TimeController for FixedStep {
    fn next(&mut self, _step: u64, _t: f64, _limit: &mut dyn FnMut() -> f64) -> f64 {
        self.0
    }

    fn max_step(&self) -> f64 {
        self.0
    }

    fn describe(&self) -> String {
        format!("fixed {:.4e} s", self.0)
    }

    /// Nothing: the step is the scenario's.
    fn save_state(&self, _w: &mut Writer) {}

    fn load_state(&mut self, _r: &mut Reader) -> Result<(), DecodeError> {
        Ok(())
    }
}

/// `Δt = courant × limit`, clamped to `[min, max]`, re-evaluated every
/// `every` steps (module docs); with an end time ([`CourantStep::until`])
/// the last steps are shortened to end on it: the last one if it would
/// pass it, or the last two shared equally if one full step would leave
/// less than a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CourantStep {
    /// The Courant number `C`, `0 < C ≤ 1`.
    pub courant: f64,
    /// The shortest step (s).
    pub min: f64,
    /// The longest step (s).
    pub max: f64,
    /// The steps between evaluations of the limit.
    pub every: u64,
    /// The time the last step ends on (s; `∞` by default: no end,
    /// [`CourantStep::until`]).
    pub end: f64,
    last: f64,
}

impl CourantStep {
    /// Checked: `0 < courant ≤ 1`, `0 < min ≤ max`, `every ≥ 1`.
    pub fn new(courant: f64, min: f64, max: f64, every: u64) -> Result<CourantStep, SetupError> {
        let bad = |m: String| Err(SetupError::BadTimeControl(m));
        if !(courant > 0.0 && courant <= 1.0) {
            return bad(format!(
                "the Courant number must lie in (0, 1] (got {courant}); 0.1–0.5 is usual"
            ));
        }
        if !(min > 0.0 && min.is_finite() && max >= min) {
            return bad(format!(
                "the step bounds need 0 < min ≤ max (got min = {min} s, max = {max} s)"
            ));
        }
        if every == 0 {
            return bad("`every` must be at least 1 (steps between evaluations)".into());
        }
        Ok(CourantStep {
            courant,
            min,
            max,
            every,
            end: f64::INFINITY,
            last: f64::NAN,
        })
    }

    /// End the run's last step at `end` exactly.
    pub fn until(self, end: f64) -> CourantStep {
        CourantStep { end, ..self }
    }
}

impl TimeController for CourantStep {
    fn next(&mut self, step: u64, t: f64, limit: &mut dyn FnMut() -> f64) -> f64 {
        if step.is_multiple_of(self.every) || self.last.is_nan() {
            let dt = self.courant * limit();
            // No particle (or none moving and all stress-free laws with
            // zero stiffness): the upper bound.
            self.last = if dt.is_finite() {
                dt.clamp(self.min, self.max)
            } else {
                self.max
            };
        }
        let remaining = self.end - t;
        if remaining <= self.last {
            remaining.max(0.0)
        } else if remaining < 2.0 * self.last {
            0.5 * remaining
        } else {
            self.last
        }
    }

    fn max_step(&self) -> f64 {
        self.max
    }

    fn describe(&self) -> String {
        format!(
            "Courant {} every {} step(s), in [{:.3e}, {:.3e}] s",
            self.courant, self.every, self.min, self.max
        )
    }

    /// The step chosen at the last evaluation.
    fn save_state(&self, w: &mut Writer) {
        w.f64(self.last);
    }

    fn load_state(&mut self, r: &mut Reader) -> Result<(), DecodeError> {
        self.last = r.f64()?;
        Ok(())
    }
}

/// Simulated time as the sum of the steps taken. A run of equal steps is
/// added up as `t₀ + n Δt` (one rounding, however many steps), a new run
/// starts wherever `Δt` changes; so a fixed step gives `t = n Δt` and an
/// adaptive one the plain sum.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Clock {
    start: f64,
    steps_since: u64,
    dt: f64,
    /// Steps over the whole run.
    pub steps: u64,
    /// The smallest step taken (s; `0` before the first).
    pub dt_min: f64,
    /// The largest step taken (s; `0` before the first).
    pub dt_max: f64,
}

impl Clock {
    /// The simulated time (s).
    pub fn time(&self) -> f64 {
        self.start + self.steps_since as f64 * self.dt
    }

    /// Add a step of `dt`; returns the new time.
    pub fn advance(&mut self, dt: f64) -> f64 {
        if dt != self.dt {
            self.start = self.time();
            self.steps_since = 0;
            self.dt = dt;
        }
        self.steps_since += 1;
        if self.steps == 0 {
            (self.dt_min, self.dt_max) = (dt, dt);
        } else {
            self.dt_min = self.dt_min.min(dt);
            self.dt_max = self.dt_max.max(dt);
        }
        self.steps += 1;
        self.time()
    }

    /// Write every field (a checkpoint).
    pub fn save(&self, w: &mut Writer) {
        w.put(&[self.start, self.dt, self.dt_min, self.dt_max]);
        w.u64(self.steps_since);
        w.u64(self.steps);
    }

    /// The clock [`Clock::save`] wrote.
    pub fn load(r: &mut Reader) -> Result<Clock, DecodeError> {
        let [start, dt, dt_min, dt_max] = <[f64; 4]>::read(r)?;
        Ok(Clock {
            start,
            dt,
            dt_min,
            dt_max,
            steps_since: r.u64()?,
            steps: r.u64()?,
        })
    }

    /// The mean step so far (`0` before the first).
    pub fn dt_mean(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.time() / self.steps as f64
        }
    }
}

/// The step `dt` rounded down so that a whole number of steps ends at
/// `t_end` (`dt` itself when `t_end` is not a positive time): a
/// `Courant(c)` step, `t_end / ⌈t_end / dt⌉`.
pub fn whole_steps(dt: f64, t_end: f64) -> f64 {
    if t_end.is_finite() && t_end > 0.0 {
        t_end / (t_end / dt).ceil()
    } else {
        dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_steps_end_at_t_end_and_never_exceed_the_step() {
        for (dt, t_end) in [(3e-4, 1.0), (1.25e-4, 2.5), (0.7, 0.7), (0.3, 0.1)] {
            let d = whole_steps(dt, t_end);
            let n = (t_end / d).round();
            assert!(
                d <= dt && (n * d - t_end).abs() < 1e-12 * t_end,
                "{dt} {t_end}: {d}"
            );
            // No more steps than needed: one step fewer would be longer than `dt`.
            assert!(
                t_end / (n - 1.0) > dt || n == 1.0,
                "{dt} {t_end}: {n} steps"
            );
        }
        assert_eq!(whole_steps(0.25, f64::INFINITY), 0.25);
        assert_eq!(whole_steps(0.25, 0.0), 0.25);
    }

    #[test]
    fn equal_steps_add_up_without_drift() {
        let mut c = Clock::default();
        for _ in 0..10_000 {
            c.advance(1e-4);
        }
        assert_eq!(c.time(), 10_000.0 * 1e-4);
        // A naive sum drifts by many ulps.
        let naive: f64 = (0..10_000).map(|_| 1e-4).sum();
        assert_ne!(naive, c.time());
    }

    #[test]
    fn changing_steps_are_summed() {
        let mut c = Clock::default();
        c.advance(0.1);
        c.advance(0.2);
        c.advance(0.2);
        c.advance(0.05);
        assert!((c.time() - 0.55).abs() < 1e-15);
        assert_eq!((c.dt_min, c.dt_max, c.steps), (0.05, 0.2, 4));
    }

    #[test]
    fn courant_step_is_clamped_and_evaluated_every_n_steps() {
        let mut s = CourantStep::new(0.5, 1e-3, 1e-2, 3).unwrap();
        let mut calls = 0;
        let mut limit = || {
            calls += 1;
            4e-3
        };
        let dts: Vec<f64> = (0..6).map(|k| s.next(k, 0.0, &mut limit)).collect();
        assert_eq!(dts, vec![2e-3; 6]);
        assert_eq!(calls, 2);
        let mut tiny = || 1e-9;
        assert_eq!(s.next(6, 0.0, &mut tiny), 1e-3);
        let mut none = || f64::INFINITY;
        assert_eq!(s.next(9, 0.0, &mut none), 1e-2);
        // Towards an end time: the last step lands on it, and no sliver of
        // a step is left over.
        let mut e = CourantStep::new(0.5, 1e-4, 1.0, 1).unwrap().until(1.0);
        let mut fixed = || 0.4;
        let (mut t, mut steps) = (0.0, Vec::new());
        while t < 1.0 {
            let dt = e.next(0, t, &mut fixed);
            steps.push(dt);
            t += dt;
        }
        assert_eq!(t, 1.0);
        assert_eq!(steps.len(), 5);
        assert!(steps.iter().all(|&d| d > 0.1 && d <= 0.2), "{steps:?}");
        assert!(CourantStep::new(1.5, 1e-3, 1e-2, 1).is_err());
        assert!(CourantStep::new(0.5, 1e-2, 1e-3, 1).is_err());
        assert!(CourantStep::new(0.5, 1e-3, 1e-2, 0).is_err());
    }
}
