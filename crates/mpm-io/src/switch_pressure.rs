//! The switch pressure (docs/design-loads.md §The switch pressure): in a
//! silo with a hopper, the largest normal wall pressure at the transition
//! in the first moments of discharge against the filled state there, and
//! against EN 1991-4's hopper pressures at the transition.
//!
//! - *At the transition*: the bin walls' nodes within two mesh sizes of
//!   the corner where the hopper meets the vertical wall (`|x| = w`,
//!   `y = transition`), on either side; at each output time the largest
//!   banded `σ_n` among them (the pressure over a wall panel of the
//!   traction band's length, docs §Pressures averaged as a wall feels
//!   them) and the largest nodal one.
//! - *The discharge starts* as the gate first opens, or without a gate
//!   with the first mass discharged.
//! - *Filled*: the last output time up to the discharge's start (with a
//!   gate, the fill at rest behind it); without such a time, the first
//!   output (the initial state).
//! - *The first moments of discharge*: the output times after its start,
//!   to [`FIRST_MOMENTS`] later.
//! - *The code*: the hopper's filling and discharge normal pressures at
//!   the transition (`p_nf`, `p_ne` at `x = h_h`) and the vertical wall's
//!   at its foot (`p_hf`, `p_he` at `z = h_c`).

use std::fmt::Write as _;

use crate::design_run::DesignRun;
use crate::output::number::{pa_text, tick_label};
use crate::output::same_time;
use crate::output::{DesignSilo, TractionSnapshot};

/// How long after the discharge starts the switch is looked for (s).
pub const FIRST_MOMENTS: f64 = 0.5;

/// The largest normal pressure at the transition at one output time (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// The output time (s).
    pub t: f64,
    /// The largest nodal `σ_n`.
    pub nodal: f64,
    /// `None` in files without the banded columns.
    pub band: Option<f64>,
}

impl Reading {
    /// The banded value where there is one, else the nodal.
    pub fn value(&self) -> f64 {
        self.band.unwrap_or(self.nodal)
    }
}

/// The switch pressure of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchPressure {
    /// When the discharge started (s): the gate's opening, or the first
    /// mass discharged.
    pub discharge_start: Option<f64>,
    /// The filled state's reading.
    pub filled: Reading,
    /// The largest banded (else nodal) value in the first moments.
    pub peak: Reading,
    /// The largest nodal value in the first moments.
    pub peak_nodal: Reading,
    /// The code's hopper filling pressure at the transition (Pa).
    pub p_nf: f64,
    /// The code's hopper discharge pressure at the transition (Pa).
    pub p_ne: f64,
    /// The code's vertical-wall filling pressure at its foot (Pa).
    pub p_hf: f64,
    /// The code's vertical-wall discharge pressure at its foot (Pa).
    pub p_he: f64,
}

impl SwitchPressure {
    /// The peak over the filled state (banded, else nodal).
    pub fn ratio(&self) -> f64 {
        self.peak.value() / self.filled.value()
    }
}

/// The largest pressures at the transition of `silo` in `snap`; `None`
/// without a hopper or with no node there.
pub fn at_transition(silo: &DesignSilo, snap: &TractionSnapshot) -> Option<Reading> {
    if silo.transition <= 0.0 {
        return None;
    }
    let reach = 2.0 * silo.band;
    let near: Vec<_> = snap
        .rows
        .iter()
        .filter(|r| silo.walls.contains(&r.wall))
        .filter(|r| (r.x.abs() - silo.half_width).hypot(r.y - silo.transition) <= reach)
        .collect();
    if near.is_empty() {
        return None;
    }
    let nodal = near.iter().map(|r| r.sigma_n).fold(f64::MIN, f64::max);
    let band = near.iter().filter_map(|r| r.sigma_n_band).reduce(f64::max);
    Some(Reading {
        t: snap.t,
        nodal,
        band,
    })
}

/// The switch pressure of `run`, whose discharge started at
/// `discharge_start`; `None` without a hopper, tractions there or a
/// discharge.
pub fn switch_pressure(run: &DesignRun, discharge_start: Option<f64>) -> Option<SwitchPressure> {
    let silo = &run.silo;
    let readings: Vec<Reading> = run
        .tractions
        .snapshots
        .iter()
        .filter_map(|s| at_transition(silo, s))
        .collect();
    let filled = match discharge_start {
        Some(t0) => readings
            .iter()
            .rev()
            .find(|r| r.t < t0 || same_time(r.t, t0)),
        None => None,
    }
    .or(readings.first())
    .copied()?;
    let t0 = discharge_start?;
    let moments: Vec<&Reading> = readings
        .iter()
        .filter(|r| r.t > t0 && !same_time(r.t, t0) && r.t <= t0 + FIRST_MOMENTS + 1e-9)
        .collect();
    let largest = |f: fn(&Reading) -> f64| {
        moments
            .iter()
            .copied()
            .copied()
            .reduce(|a, b| if f(&b) > f(&a) { b } else { a })
    };
    let peak = largest(Reading::value)?;
    let peak_nodal = largest(|r| r.nodal)?;
    let h = run.loads.hopper?;
    let hopper = h.at(h.h_h);
    let wall = run.loads.wall(silo.data.h_c);
    Some(SwitchPressure {
        discharge_start,
        filled,
        peak,
        peak_nodal,
        p_nf: hopper.p_nf,
        p_ne: hopper.p_ne,
        p_hf: wall.p_hf,
        p_he: wall.p_he,
    })
}

/// The report's subsection *The switch pressure at the transition*.
pub fn section(md: &mut String, s: &SwitchPressure) {
    let band = |r: &Reading| r.band.map_or("—".into(), pa_text);
    let _ = writeln!(
        md,
        "### The switch pressure at the transition\n\nThe largest σ_n within two mesh sizes of the transition (banded over the traction band; nodal beside it), filled (the last output up to the discharge's start: the gate's opening, or the first mass discharged) and over the first {FIRST_MOMENTS} s of discharge (from t = {} s):\n\n| | t (s) | σ_n banded (Pa) | σ_n nodal (Pa) |\n|---|---|---|---|\n| filled | {} | {} | {} |\n| largest in discharge (banded) | {} | {} | {} |\n| largest in discharge (nodal) | {} | {} | {} |\n",
        s.discharge_start.map_or("—".into(), tick_label),
        tick_label(s.filled.t),
        band(&s.filled),
        pa_text(s.filled.nodal),
        tick_label(s.peak.t),
        band(&s.peak),
        pa_text(s.peak.nodal),
        tick_label(s.peak_nodal.t),
        band(&s.peak_nodal),
        pa_text(s.peak_nodal.nodal),
    );
    let _ = writeln!(
        md,
        "Switch over filled: **{:.2}** (banded; nodal {:.2}), {} s after the discharge starts. Against the code at the transition: filled {:.2} of the hopper's p_nf = {} Pa, the switch {:.2} of its discharge p_ne = {} Pa and {:.2} of the vertical wall's p_he = {} Pa at its foot (p_hf = {} Pa).\n",
        s.ratio(),
        s.peak_nodal.nodal / s.filled.nodal,
        tick_label(s.peak.t - s.discharge_start.unwrap_or(0.0)),
        s.filled.value() / s.p_nf,
        pa_text(s.p_nf),
        s.peak.value() / s.p_ne,
        pa_text(s.p_ne),
        s.peak.value() / s.p_he,
        pa_text(s.p_he),
        pa_text(s.p_hf),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::TractionRow;

    fn row(x: f64, y: f64, sigma: f64) -> TractionRow {
        TractionRow {
            wall: "right".into(),
            s: 0.0,
            x,
            y,
            sigma_n: sigma,
            tau: 0.0,
            sigma_n_band: Some(0.5 * sigma),
            tau_band: Some(0.0),
        }
    }

    fn silo() -> DesignSilo {
        let data = mpm_core::design_loads::SiloData {
            section: mpm_core::design_loads::Section::PlaneBin { width: 1.2 },
            h_c: 0.6,
            h_o: 0.0,
            gamma: 14715.0,
            k: None,
            mu: 0.36,
            phi_i_deg: 29.38,
            phi_r_deg: 29.38,
            factors: Default::default(),
            hopper: Some(mpm_core::design_loads::Hopper {
                h_h: 1.6667,
                beta_deg: 19.8,
            }),
        };
        DesignSilo {
            model: "Whole".into(),
            half_width: 0.6,
            outlet: 0.15,
            outlet_edges: None,
            transition: 1.25,
            surface: 1.85,
            band: 0.047,
            walls: vec!["left".into(), "right".into()],
            data,
        }
    }

    #[test]
    fn only_the_nodes_by_the_transition_count() {
        let silo = silo();
        let snap = TractionSnapshot {
            t: 0.3,
            rows: vec![
                row(0.58, 1.20, 9.0e3), // by the corner
                row(0.6, 1.30, 7.0e3),  // by the corner, on the vertical wall
                row(0.4, 0.70, 50.0e3), // down the hopper: not counted
                row(0.6, 1.60, 40.0e3), // up the wall: not counted
            ],
        };
        let r = at_transition(&silo, &snap).unwrap();
        assert_eq!((r.t, r.nodal, r.band), (0.3, 9.0e3, Some(4.5e3)));
        let flat = DesignSilo {
            transition: 0.0,
            ..silo
        };
        assert_eq!(at_transition(&flat, &snap), None);
    }

    #[test]
    fn filled_up_to_the_start_and_the_largest_in_the_first_moments() {
        let silo = silo();
        let loads = mpm_core::design_loads::DesignLoads::new(silo.data).unwrap();
        // σ_n by the corner at each output; the gate opens at 0.2 s.
        let history = [
            (0.1, 5.0e3),
            (0.2, 6.0e3),
            (0.3, 1.0e3),
            (0.4, 15.0e3),
            (0.6, 12.0e3),
            (0.8, 20.0e3), // after the first moments: not the switch
        ];
        let snapshots = history
            .iter()
            .map(|&(t, p)| TractionSnapshot {
                t,
                rows: vec![row(0.6, 1.25, p)],
            })
            .collect();
        let run = DesignRun {
            silo,
            loads,
            tractions: crate::output::TractionTable { snapshots },
            frames: Vec::new(),
        };
        let s = switch_pressure(&run, Some(0.2)).unwrap();
        assert_eq!((s.filled.t, s.filled.nodal), (0.2, 6.0e3));
        assert_eq!((s.peak.t, s.peak.band), (0.4, Some(7.5e3)));
        assert_eq!(s.peak_nodal.nodal, 15.0e3);
        assert!((s.ratio() - 2.5).abs() < 1e-12);
        // The code at the transition: p_ne = F_e p_vft > p_nf.
        assert!(s.p_ne > s.p_nf && s.p_nf > 0.0);
        // Without a discharge there is no switch.
        assert_eq!(switch_pressure(&run, None), None);
    }
}
