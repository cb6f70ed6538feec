//! The outlets' part of `report.md` (docs/design-loads.md §Eccentric
//! outlet), for a silo with several outlets or one off the axis: each
//! outlet's place, eccentricity `e_o/d_c` and discharge; the action
//! assessment class the eccentricity asks for in EN 1991-4 (§2.5, Table
//! 2.1: Class 3 for a silo over 1000 t with `e_o/d_c > 0.25`); and, at
//! each output time, the largest normal traction on the wall nearest the
//! outlet and on the far one, against the code's symmetrical discharge
//! pressure there (the design view's ratio, [`crate::design_view::ratios`]).
//! Nothing for one central outlet.

use std::fmt::Write as _;
use std::path::Path;

use crate::design_run::{load, Design};
use crate::design_view::{ratios, Part};
use crate::output::number::{pa_text, tick_label};
use crate::output::{read_geometry, OutputError, RunLayout, SummaryFile};

/// The eccentricity above which EN 1991-4 Table 2.1 puts a silo of more
/// than 1000 t in Action Assessment Class 3.
pub const CLASS_3_ECCENTRICITY: f64 = 0.25;

/// The outlets' Markdown for the run in `run_dir` whose summary is `s`
/// (empty for one central outlet).
pub fn outlets_section(run_dir: &Path, s: &SummaryFile) -> Result<String, OutputError> {
    let mut md = String::new();
    let o = &s.outlets;
    if o.len() < 2 && o.iter().all(|o| o.centre == 0.0) {
        return Ok(md);
    }
    let layout = RunLayout::new(run_dir);
    // The bin's width: the mesh's, a whole model's bin spanning it.
    let geometry = layout.geometry_json();
    let d_c = match geometry.is_file() {
        true => read_geometry(&geometry)?
            .bounding_box
            .map(|((x0, _), (x1, _))| x1 - x0),
        false => None,
    };
    let unit = s.unit().unwrap_or("—");
    let total: f64 = o.iter().map(|o| o.mass_discharged).sum();
    let _ = writeln!(md, "## Outlets\n");
    let _ = writeln!(
        md,
        "| outlet | centre x (m) | half-width (m) | e_o/d_c | discharged (kg/m) | share | mean rate ({unit}) |\n|---|---|---|---|---|---|---|"
    );
    let eccentricity = |c: f64| d_c.map(|d| c.abs() / d);
    for (k, o) in o.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {k} | {} | {} | {} | {} | {} | {} |",
            tick_label(o.centre),
            tick_label(o.half_width),
            eccentricity(o.centre).map_or("—".into(), |e| format!("{e:.3}")),
            tick_label(o.mass_discharged),
            match total > 0.0 {
                true => format!("{:.1} %", 100.0 * o.mass_discharged / total),
                false => "—".into(),
            },
            o.flow_rate_mean.map_or("—".into(), tick_label),
        );
    }
    md.push('\n');
    let largest = o
        .iter()
        .filter_map(|o| eccentricity(o.centre))
        .fold(0.0f64, f64::max);
    let _ = writeln!(
        md,
        "EN 1991-4 §2.5, Table 2.1: a silo of more than 1000 t with an eccentric discharge of \
         e_o/d_c > {CLASS_3_ECCENTRICITY} is in Action Assessment Class 3 (one of more than \
         10 000 t is in any case). Here the largest e_o/d_c is {largest:.3}: {}\n",
        match largest > CLASS_3_ECCENTRICITY {
            true =>
                "Class 3 if the silo holds more than 1000 t (a plane model's capacity is \
                     per metre of its depth); its class by capacity alone otherwise.",
            false => "not above the limit; the class follows from the capacity alone.",
        }
    );
    near_and_far(&mut md, run_dir, o)?;
    Ok(md)
}

/// The largest `σ_n` on the vertical part of the wall nearest the outlet
/// and of the far one, at each output, with the design view's largest
/// ratio to the code's symmetrical discharge pressure.
fn near_and_far(
    md: &mut String,
    run_dir: &Path,
    o: &[crate::outlet_flow::OutletFlow],
) -> Result<(), OutputError> {
    let Design::Run(run) = load(run_dir)? else {
        return Ok(());
    };
    // The near wall is on the side of the outlets' mean centre.
    let centre = o.iter().map(|o| o.centre).sum::<f64>() / o.len() as f64;
    let (near, far) = match centre >= 0.0 {
        true => ("right", "left"),
        false => ("left", "right"),
    };
    if !(run.silo.walls.iter().any(|w| w == near) && run.silo.walls.iter().any(|w| w == far)) {
        return Ok(());
    }
    let _ = writeln!(
        md,
        "The vertical walls near the outlets (`{near}`) and far from them (`{far}`): the largest \
         σ_n at each output (above the transition, every node), and the largest ratio of σ_n to \
         EN 1991-4's symmetrical discharge pressure p_he on the wall (away from its ends, as in \
         the design view below):\n"
    );
    let _ = writeln!(
        md,
        "| t (s) | σ_n max near | σ_n max far | near / far | σ_n / p_he near | σ_n / p_he far |\n|---|---|---|---|---|---|"
    );
    let transition = run.silo.transition;
    for snap in &run.tractions.snapshots {
        let top = |wall: &str| {
            snap.rows_of(wall)
                .into_iter()
                .filter(|r| r.y > transition)
                .map(|r| r.sigma_n)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let on_wall = ratios(&run.silo, &run.loads, snap);
        let ratio = |wall: &str| {
            on_wall
                .iter()
                .find(|r| r.wall == wall && r.part == Part::Wall)
                .and_then(|r| r.sigma_discharge)
                .map_or("—".into(), |l| format!("{:.3}", l.ratio))
        };
        let (a, b) = (top(near), top(far));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            tick_label(snap.t),
            pa_text(a),
            pa_text(b),
            match b > 0.0 {
                true => format!("{:.3}", a / b),
                false => "—".into(),
            },
            ratio(near),
            ratio(far),
        );
    }
    md.push('\n');
    Ok(())
}
