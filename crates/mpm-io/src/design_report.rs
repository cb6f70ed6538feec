//! The design view's part of `report.md` (docs/design-loads.md): the
//! code's figures for the silo, the largest ratios computed/code per output
//! time, bin wall and part with where they are, and what the material
//! mobilised (`σ_h/σ_v` near the walls, `τ/σ_n` on them) beside the `K`
//! and `μ` the code used. Read from `design_loads.json`,
//! `wall_tractions.csv` and the particle frames; nothing when the run
//! folder has no `design_loads.json` (no silo). With a hopper, the switch
//! pressure at the transition ([`crate::switch_pressure`]).

use std::fmt::Write as _;
use std::path::Path;

use mpm_core::design_loads::{DesignLoads, Section, Slenderness};

use crate::design_view::{
    mobilised_friction, mobilised_lateral, ratios, summary_of, Largest, Part, RATIO_FLOOR,
};
use crate::output::number::{pa_text, tick_label};
use crate::output::{read_particles_vtu, same_time, OutputError, RunLayout};

pub use crate::design_run::{load, Design, DesignRun};

fn four(v: f64) -> String {
    tick_label(v)
}

fn largest(l: Option<Largest>, part: Part) -> (String, String) {
    match l {
        Some(l) => (
            format!("{:.3}", l.ratio),
            match (part, l.depth) {
                (Part::Wall, Some(z)) => format!("z = {}", four(z)),
                (Part::Hopper, _) => format!("y = {}", four(l.y)),
                _ => format!("x = {}", four(l.x)),
            },
        ),
        None => ("—".into(), "".into()),
    }
}

fn code_figures(md: &mut String, d: &DesignLoads) {
    let data = &d.data;
    let section = match data.section {
        Section::Circular { radius } => format!("circular, r = {} m: A/U = r/2", four(radius)),
        Section::PlaneBin { width } => format!(
            "plane bin, W = {} m per unit depth: A/U = W/2 (a long rectangle's limit)",
            four(width)
        ),
    };
    let class = match d.slenderness {
        Slenderness::Slender => "slender (Janssen)",
        Slenderness::Intermediate => "intermediate (Y_R)",
        Slenderness::Squat => "squat (Y_R)",
    };
    let e = &d.max_normal;
    let _ = writeln!(md, "| | |\n|---|---|");
    let _ = writeln!(md, "| section | {section}, A/U = {} m |", four(d.a_over_u));
    let _ = writeln!(
        md,
        "| h_c, d_c | {} m, {} m: h_c/d_c = {}, {class} |",
        four(data.h_c),
        four(d.d_c),
        four(data.h_c / d.d_c)
    );
    let k_from = if data.k.is_some() {
        "given"
    } else {
        "1.1 (1 − sin φ_i)"
    };
    let _ = writeln!(
        md,
        "| K ({k_from}), μ, φ_i, φ_r | {}, {}, {}°, {}° (largest normal pressure's values) |",
        four(e.k),
        four(e.mu),
        four(e.phi_i_deg),
        four(data.phi_r_deg)
    );
    let f = data.factors;
    let _ = writeln!(
        md,
        "| a_K, a_μ, a_φ | {}, {}, {} |",
        four(f.a_k),
        four(f.a_mu),
        four(f.a_phi)
    );
    let _ = writeln!(
        md,
        "| z_o, p_ho | {} m, {} Pa |",
        four(e.z_o),
        pa_text(e.p_ho)
    );
    let _ = writeln!(
        md,
        "| C_h, C_w (discharge) | {}, {} |",
        four(d.c_h),
        four(d.c_w)
    );
    let w = d.wall(data.h_c);
    let _ = writeln!(
        md,
        "| at z = h_c: p_hf, p_he, p_wf, p_we | {}, {}, {}, {} Pa |",
        pa_text(w.p_hf),
        pa_text(w.p_he),
        pa_text(w.p_wf),
        pa_text(w.p_we)
    );
    let _ = writeln!(md, "| floor p_vft (C_b = 1) | {} Pa |", pa_text(d.p_vft));
    if let Some(h) = &d.hopper {
        let _ = writeln!(
            md,
            "| hopper | {}, β = {}°: F = {} (filling), {} (discharge) |",
            if h.steep { "steep" } else { "shallow" },
            four(h.beta.to_degrees()),
            four(h.f_filling),
            four(h.f_discharge)
        );
    }
    let _ = writeln!(
        md,
        "\nPatch loads are left out (no plane-strain meaning; they vanish for squat silos).\n"
    );
}

/// The design view's Markdown for the run in `run_dir` (empty without a
/// silo).
pub fn design_section(run_dir: &Path) -> Result<String, OutputError> {
    let mut md = String::new();
    let run = match load(run_dir)? {
        Design::None => return Ok(md),
        Design::Refused(why) => {
            let _ = writeln!(
                md,
                "## Design loads (EN 1991-4)\n\nNot given: {why}. The run itself is not affected.\n"
            );
            return Ok(md);
        }
        Design::Run(r) => r,
    };
    let _ = writeln!(md, "## Design loads (EN 1991-4)\n");
    let _ = writeln!(
        md,
        "The code's characteristic pressures for this silo (docs/design-loads.md), from the run's own γ, K, μ and geometry:\n"
    );
    code_figures(&mut md, &run.loads);
    if !run.tractions.snapshots.is_empty() {
        ratio_table(&mut md, &run);
    }
    mobilised_table(&mut md, &run)?;
    if let Some(sp) = crate::switch_pressure::switch_pressure(&run, discharge_start(run_dir)?) {
        crate::switch_pressure::section(&mut md, &sp);
    }
    Ok(md)
}

/// A part's largest σ_n/p_he after t = 0: the time, the wall, where.
type Worst = Option<(f64, String, Largest)>;

/// The largest ratios computed/code per output time, bin wall and part,
/// then each part's largest σ_n over the code's discharge pressure after
/// t = 0.
fn ratio_table(md: &mut String, run: &DesignRun) {
    let (silo, loads) = (&run.silo, &run.loads);
    let _ = writeln!(
        md,
        "Largest ratio computed/code at each output time, per bin wall and part (σ_n against the code's normal pressure, |τ| against its frictional one; z is the depth below the fill's initial level top; away from the corners and wall ends, where the code's value is at least {} % of its largest on that part):\n",
        (100.0 * RATIO_FLOOR).round()
    );
    let _ = writeln!(
        md,
        "| t (s) | wall | part | σ_n / filling | at | σ_n / discharge | at | τ / filling | at | τ / discharge | at |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    // The largest σ_n/p_he after t = 0 on each part (wall, floor,
    // hopper), over the bin's walls.
    let mut worst: [Worst; 3] = [None, None, None];
    for snap in &run.tractions.snapshots {
        for r in ratios(silo, loads, snap) {
            let cells = [
                r.sigma_filling,
                r.sigma_discharge,
                r.tau_filling,
                r.tau_discharge,
            ]
            .map(|l| largest(l, r.part));
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                four(snap.t),
                r.wall,
                r.part.name(),
                cells[0].0,
                cells[0].1,
                cells[1].0,
                cells[1].1,
                cells[2].0,
                cells[2].1,
                cells[3].0,
                cells[3].1
            );
            let slot = &mut worst[r.part as usize];
            if let (true, Some(l)) = (snap.t > 0.0, r.sigma_discharge) {
                if slot.as_ref().is_none_or(|w| l.ratio > w.2.ratio) {
                    *slot = Some((snap.t, r.wall.clone(), l));
                }
            }
        }
    }
    worst_list(md, worst);
    md.push('\n');
}

/// Each part's largest σ_n over the code's discharge pressure after t = 0,
/// as a list (nothing where no part has one).
fn worst_list(md: &mut String, worst: [Worst; 3]) {
    let mut first = true;
    for (part, w) in [Part::Wall, Part::Floor, Part::Hopper]
        .into_iter()
        .zip(worst)
    {
        let Some((t, wall, l)) = w else { continue };
        if first {
            let _ = writeln!(
                md,
                "\nLargest σ_n over the code's discharge pressure after t = 0:\n"
            );
            first = false;
        }
        let _ = writeln!(
            md,
            "- {}: {:.3} ({} Pa against {} Pa) at t = {} s on `{wall}`, x = {}, y = {} m{}",
            part.name(),
            l.ratio,
            pa_text(l.computed),
            pa_text(l.code),
            four(t),
            four(l.x),
            four(l.y),
            l.depth
                .filter(|_| part == Part::Wall)
                .map_or(String::new(), |z| format!(", z = {} m", four(z)))
        );
    }
}

/// What the material mobilised at each output time (of the particle
/// frames and the tractions), beside the code's `K` and `μ`.
fn mobilised_table(md: &mut String, run: &DesignRun) -> Result<(), OutputError> {
    let (silo, loads) = (&run.silo, &run.loads);
    let _ = writeln!(
        md,
        "What the material mobilised: σ_h/σ_v of the particles within {} m of the vertical walls (particle-weighted mean over {} depth bins, least–largest bin) and τ/σ_n at the vertical walls' nodes (mean, least–largest), beside the code's K = {} and μ = {}:\n",
        four(silo.band),
        crate::design_view::DEPTH_BINS,
        four(loads.max_normal.k),
        four(loads.max_normal.mu)
    );
    let _ = writeln!(
        md,
        "| t (s) | σ_h/σ_v | least–largest | τ/σ_n | least–largest |\n|---|---|---|---|---|"
    );
    let mut times: Vec<f64> = run.frames.iter().map(|f| f.0).collect();
    for s in &run.tractions.snapshots {
        if !times.iter().any(|&t| same_time(t, s.t)) {
            times.push(s.t);
        }
    }
    times.sort_by(f64::total_cmp);
    let fmt = |v: Option<(f64, f64, f64)>| match v {
        Some((m, lo, hi)) => (format!("{m:.3}"), format!("{lo:.3}–{hi:.3}")),
        None => ("—".into(), "—".into()),
    };
    for t in times {
        let friction = run
            .tractions
            .snapshots
            .iter()
            .find(|s| same_time(s.t, t))
            .and_then(|s| summary_of(mobilised_friction(silo, s).into_iter().map(|(_, r)| (r, 1))));
        let (l, f) = (fmt(lateral_at(run, t)?), fmt(friction));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            four(t),
            l.0,
            l.1,
            f.0,
            f.1
        );
    }
    md.push('\n');
    Ok(())
}

/// The mobilised `σ_h/σ_v` near the walls (mean, least, largest) of the
/// particle frame at `t`; `None` without one.
fn lateral_at(run: &DesignRun, t: f64) -> Result<Option<(f64, f64, f64)>, OutputError> {
    let Some((_, p)) = run.frames.iter().find(|f| same_time(f.0, t)) else {
        return Ok(None);
    };
    let frame = read_particles_vtu(p)?;
    let pos: Vec<(f64, f64)> = frame.positions.iter().map(|v| (v.x, v.y)).collect();
    let stress: Vec<[f64; 2]> = frame.stress.iter().map(|s| [s.xx, s.yy]).collect();
    Ok(summary_of(
        mobilised_lateral(&run.silo, &pos, &stress)
            .into_iter()
            .map(|b| (b.ratio, b.particles)),
    ))
}

/// When the discharge of the run in `run_dir` starts: as the gate opens,
/// or without one with the first mass discharged (for the switch pressure
/// at a hopper's transition).
fn discharge_start(run_dir: &Path) -> Result<Option<f64>, OutputError> {
    let layout = RunLayout::new(run_dir);
    let gate = if layout.geometry_json().is_file() {
        crate::output::read_geometry(&layout.geometry_json())?
            .walls
            .into_iter()
            .find(|w| w.name == crate::gate::GATE)
            .and_then(|w| w.open_at)
    } else {
        None
    };
    let series = layout.series_csv();
    let discharged = if gate.is_none() && series.is_file() {
        crate::output::read_series_column(&series, "mass_discharged")?
    } else {
        None
    };
    Ok(gate.or_else(|| discharged.and_then(|r| r.into_iter().find(|r| r.1 > 0.0).map(|r| r.0))))
}
