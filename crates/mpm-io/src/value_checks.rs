//! Checks of values the build passes on without using them itself: the
//! gravity vector (finite, and of a physical magnitude), the output intervals, the flow rate's averaging
//! interval and the times gates open. Each refusal names the key and what
//! to write instead (docs/architecture.md, "Errors").

use crate::error::BuildError;
use crate::key_path;
use crate::locate::KeyPath;
use crate::scenario::{OutputSpec, Point};

/// The largest gravity a scenario may give without
/// `allow_strong_gravity: true`: 1000 m/s², about 100 g, a geotechnical
/// centrifuge's. A hundred times the Earth's and more, the explicit step
/// from the wave speed no longer follows the motion (`-9810` failed at
/// step 13 asking for a smaller step, `-1e300` at step 1).
pub const MAX_GRAVITY: f64 = 1000.0;

/// `gravity` must be a finite vector, of at most [`MAX_GRAVITY`] unless
/// `allow_strong`.
pub(crate) fn check_gravity(g: Point, allow_strong: bool) -> Result<(), BuildError> {
    if !(g.0.is_finite() && g.1.is_finite()) {
        return Err(BuildError::at(
            key_path!["gravity"],
            format!(
                "gravity must be a finite vector (got ({}, {}) m/s²): give it in m/s², e.g. (0.0, -9.81), \
                 or leave it out for that default",
                g.0, g.1
            ),
        ));
    }
    let magnitude = g.0.hypot(g.1);
    if magnitude > MAX_GRAVITY && !allow_strong {
        return Err(BuildError::at(
            key_path!["gravity"],
            format!(
                "gravity ({}, {}) m/s² is {:.3e} times the Earth's, above {MAX_GRAVITY} m/s² (about \
                 100 g, a centrifuge's): give it in m/s², e.g. (0.0, -9.81), or set \
                 `allow_strong_gravity: true` to run anyway",
                g.0,
                g.1,
                magnitude / 9.81
            ),
        ));
    }
    Ok(())
}

/// The output intervals must be times `≥ 0`, the traction band a length
/// `≥ 0`.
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
    if let Some(band) = o.traction_band.filter(|b| !(b.is_finite() && *b >= 0.0)) {
        return Err(BuildError::at(
            key_path!["output", "traction_band"],
            format!(
                "output.traction_band must be a length ≥ 0 m (got {band}); 0 for the nodal \
                 tractions alone, or leave it out for a tenth of the bin's width"
            ),
        ));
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
