//! Checks of values the build passes on without using them itself: the
//! gravity vector, the output intervals, the flow rate's averaging
//! interval and the times gates open. Each refusal names the key and what
//! to write instead (docs/architecture.md, "Errors").

use crate::error::BuildError;
use crate::key_path;
use crate::locate::KeyPath;
use crate::scenario::{OutputSpec, Point};

/// `gravity` must be a finite vector.
pub(crate) fn check_gravity(g: Point) -> Result<(), BuildError> {
    if g.0.is_finite() && g.1.is_finite() {
        return Ok(());
    }
    Err(BuildError::at(
        key_path!["gravity"],
        format!(
            "gravity must be a finite vector (got ({}, {}) m/s²): give it in m/s², e.g. (0.0, -9.81), \
             or leave it out for that default",
            g.0, g.1
        ),
    ))
}

/// The output intervals must be times `≥ 0`.
pub(crate) fn check_output(o: &OutputSpec) -> Result<(), BuildError> {
    for (key, value, zero) in [
        ("every", o.every, "0 for the first and last snapshots only"),
        ("series_every", o.series_every, "0 for a row every step"),
        (
            "traction_window",
            o.traction_window,
            "0 for the last step's tractions",
        ),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(BuildError::at(
                key_path!["output", key],
                format!("output.{key} must be a time ≥ 0 s (got {value}); {zero}"),
            ));
        }
    }
    if !o.profile_above.is_finite() {
        return Err(BuildError::at(
            key_path!["output", "profile_above"],
            format!(
                "output.profile_above must be a height in m (got {})",
                o.profile_above
            ),
        ));
    }
    Ok(())
}

/// The flow rate's averaging interval `mean_over` (written at `at`) must
/// lie in the run, `0 ≤ t0 < t1 ≤ t_end`.
pub(crate) fn check_mean_over(
    mean_over: Option<(f64, f64)>,
    at: KeyPath,
    t_end: f64,
) -> Result<(), BuildError> {
    let Some((t0, t1)) = mean_over else {
        return Ok(());
    };
    if t0 >= 0.0 && t0 < t1 && t1 <= t_end {
        return Ok(());
    }
    Err(BuildError::at(
        at.clone(),
        format!(
            "{at} must be an interval (t0, t1) with 0 ≤ t0 < t1 ≤ t_end = {t_end} s (got ({t0}, {t1})): \
             the mean flow rate is taken over it; leave it out for the second half of the run"
        ),
    ))
}

/// A gate's opening time (`what`, written at `at`) must be a time `≥ 0`.
pub(crate) fn check_open_at(
    open_at: Option<f64>,
    at: KeyPath,
    what: &str,
) -> Result<(), BuildError> {
    match open_at {
        Some(t) if t.is_nan() || t < 0.0 => Err(BuildError::at(
            at,
            format!(
                "{what} must be a time ≥ 0 s (got {t}): the gate holds until then; \
                 leave it out for no gate"
            ),
        )),
        _ => Ok(()),
    }
}
