//! A silo's gate schedule (`silo.gate`): the gate across the outlet is
//! closed at first, and opens and closes at the times the scenario lists,
//! e.g. `gate: Some([Open(0.5), Close(1.0), Open(1.5)])`. The older
//! `gate_open_at: Some(t)` is the schedule `[Open(t)]` (docs/scenarios.md
//! §Gate schedule).

use serde::Deserialize;

use crate::error::BuildError;
use crate::key_path;
use crate::locate::KeyPath;

/// One switch of the gate.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub enum GateSwitch {
    /// The gate opens (stops holding the material) at this time (s).
    Open(f64),
    /// The gate closes again at this time (s).
    Close(f64),
}

/// The gate's switch times, ascending (closed before the first, then open
/// and closed in turn; `None`: no gate), from `silo.gate` or
/// `silo.gate_open_at`, checked: both given, a schedule that does not
/// start with `Open` or alternate, and times that are not ≥ 0 and
/// increasing are refused at the key.
pub fn switch_times(
    schedule: Option<&[GateSwitch]>,
    open_at: Option<f64>,
) -> Result<Option<Vec<f64>>, BuildError> {
    let Some(schedule) = schedule else {
        return Ok(open_at.map(|t| vec![t]));
    };
    if open_at.is_some() {
        return Err(BuildError::at(
            key_path!["silo", "gate"],
            "silo.gate and silo.gate_open_at both given: write the schedule alone \
             (`gate_open_at: Some(t)` is `gate: Some([Open(t)])`)",
        ));
    }
    schedule_times(schedule, &key_path!["silo", "gate"]).map(Some)
}

/// The switch times of the schedule written at `at` (`silo.gate`, or an
/// outlet's `silo.outlets[k].gate`), checked as [`switch_times`] says.
pub fn schedule_times(schedule: &[GateSwitch], at: &KeyPath) -> Result<Vec<f64>, BuildError> {
    if schedule.is_empty() {
        return Err(BuildError::at(
            at.clone(),
            format!(
                "{at} lists no switch: give at least `[Open(t)]`, or leave the key out \
                 for no gate"
            ),
        ));
    }
    let mut times = Vec::with_capacity(schedule.len());
    for (k, s) in schedule.iter().enumerate() {
        let (t, opens) = match *s {
            GateSwitch::Open(t) => (t, true),
            GateSwitch::Close(t) => (t, false),
        };
        let bad = |m: String| Err(BuildError::at(at.join(k), m));
        if opens != (k % 2 == 0) {
            let want = if k % 2 == 0 { "Open" } else { "Close" };
            return bad(format!(
                "{at}[{k}] must be {want}(…): the gate is closed at first, so the \
                 schedule opens it, closes it, opens it, … in turn"
            ));
        }
        if !(t.is_finite() && t >= 0.0) {
            return bad(format!("{at}[{k}] must be a time ≥ 0 s (got {t})"));
        }
        if let Some(&before) = times.last() {
            if t <= before {
                return bad(format!(
                    "{at}[{k}] at {t} s is not after the switch before it ({before} s): \
                     list the switches in time order"
                ));
            }
        }
        times.push(t);
    }
    Ok(times)
}

/// The name of a silo's outlet gate among the walls (of its first
/// outlet's: [`gate_name`]).
pub(crate) const GATE: &str = "gate";

/// The name of the gate of a silo's outlet `k` among the walls: [`GATE`]
/// for the first outlet's, `gate{k}` for another's.
pub(crate) fn gate_name(k: usize) -> String {
    match k {
        0 => GATE.into(),
        k => format!("{GATE}{k}"),
    }
}

/// Whether `name` is the name of an outlet's gate ([`gate_name`]).
pub(crate) fn is_gate(name: &str) -> bool {
    name.strip_prefix(GATE)
        .is_some_and(|k| k.is_empty() || k.parse::<usize>().is_ok_and(|k| k > 0))
}
