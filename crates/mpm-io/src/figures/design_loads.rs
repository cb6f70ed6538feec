//! `design_loads_NNNN.png` and `mobilised_NNNN.png`: the design view of
//! one output time (docs/design-loads.md).
//!
//! `design_loads_NNNN.png`: against the depth `z` below the fill's initial
//! level top, the computed `σ_n` (top panel) and `|τ|` (bottom) at the
//! nodes of the bin's vertical walls and hopper, as points, one colour per
//! wall, with their means over bands of the wall as a line in the wall's
//! colour (where `wall_tractions.csv` has them), over the code's filling
//! (solid), discharge (dotted) and Janssen's (dashed, same `K` and `μ`)
//! pressures. The floor is in the report's
//! table only (all its nodes are at `z = h_c`).
//!
//! `mobilised_NNNN.png`: against depth, `σ_h/σ_v` of the particles near
//! the vertical walls in depth bins (top; only with a particle snapshot
//! at that time) and `τ/σ_n` at the vertical walls' nodes (bottom), as
//! points, beside the `K` and `μ` the code used (solid lines).

use std::path::Path;

use super::canvas::time_text;
use crate::design_run::DesignRun;
use crate::design_view::{
    code_at, mobilised_friction, mobilised_lateral, wall_samples, Code, Part,
};
use crate::output::{
    draw_two_panel, LineChart, LineStyle, OutputError, Point, Series2, TractionSnapshot,
};

/// The size of both figures.
pub const DESIGN_SIZE: (u32, u32) = (900, 900);

/// The black of the palette: the code's curves.
const CODE: usize = 6;
/// Janssen's curves: reddish purple.
const JANSSEN: usize = 3;

pub(crate) fn draw_design_loads(
    path: &Path,
    run: &DesignRun,
    snap: &TractionSnapshot,
    name: &str,
) -> Result<(), OutputError> {
    let (mut top, mut bottom) = computed(run, snap);
    let (code_top, code_bottom) = code_series(&code_curve(run));
    top.extend(code_top);
    bottom.extend(code_bottom);
    let title = format!("EN 1991-4 pressures, t = {} s", time_text(snap.t));
    draw_against_depth(
        path,
        super::title::title(name, &title),
        ("normal: σ_n, p_h (Pa)", top),
        ("frictional: |τ|, p_w (Pa)", bottom),
    )
}

/// Two panels against the depth below the fill's initial level top, the
/// top one titled `title`, each with its y label and series.
fn draw_against_depth(
    path: &Path,
    title: String,
    (top_label, top): (&str, Vec<Series2>),
    (bottom_label, bottom): (&str, Vec<Series2>),
) -> Result<(), OutputError> {
    let x_label = "depth z below the fill's initial level top (m)".to_string();
    let top = LineChart {
        title,
        x_label: x_label.clone(),
        y_label: top_label.into(),
        series: top,
    };
    let bottom = LineChart {
        title: String::new(),
        x_label,
        y_label: bottom_label.into(),
        series: bottom,
    };
    draw_two_panel(path, &top, &bottom, DESIGN_SIZE)
}

/// The code's values along the first bin wall (all are alike) against
/// depth, floor left out, shallowest first.
fn code_curve(run: &DesignRun) -> Vec<(f64, Code)> {
    let (silo, loads) = (&run.silo, &run.loads);
    let mut curve: Vec<(f64, Code)> = wall_samples(silo)
        .into_iter()
        .filter(|(w, _, _)| Some(w) == silo.walls.first())
        .filter_map(|(_, x, y)| code_at(silo, loads, (x, y)).map(|c| (silo.surface - y, c)))
        .filter(|(_, c)| c.part != Part::Floor)
        .collect();
    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    curve
}

/// The code's filling, discharge and Janssen's curves of `curve`: normal
/// (top panel) and frictional (bottom).
fn code_series(curve: &[(f64, Code)]) -> ([Series2; 3], [Series2; 3]) {
    let line = |f: fn(&Code) -> Option<f64>| -> Vec<(f64, f64)> {
        curve
            .iter()
            .map(|(z, c)| (*z, f(c).unwrap_or(f64::NAN)))
            .collect()
    };
    let three = |filling: fn(&Code) -> Option<f64>,
                 discharge: fn(&Code) -> Option<f64>,
                 janssen: fn(&Code) -> Option<f64>| {
        [
            Series2::new("code, filling", line(filling), LineStyle::Solid, CODE),
            Series2::new("code, discharge", line(discharge), LineStyle::Dotted, CODE),
            Series2::new("Janssen", line(janssen), LineStyle::Dashed, JANSSEN),
        ]
    };
    (
        three(
            |c| Some(c.n_filling),
            |c| Some(c.n_discharge),
            |c| c.n_janssen,
        ),
        three(|c| c.t_filling, |c| c.t_discharge, |c| c.t_janssen),
    )
}

/// The computed `σ_n` (top panel) and `|τ|` (bottom) at each bin wall's
/// nodes off the floor, as points, with their banded means as a line
/// where `snap` has them; one colour per wall.
fn computed(run: &DesignRun, snap: &TractionSnapshot) -> (Vec<Series2>, Vec<Series2>) {
    let (silo, loads) = (&run.silo, &run.loads);
    let depth = |y: f64| silo.surface - y;
    let mut top = Vec::new();
    let mut bottom = Vec::new();
    for (i, wall) in silo.walls.iter().enumerate() {
        let rows: Vec<&crate::output::TractionRow> = snap
            .rows_of(wall)
            .into_iter()
            .filter(|r| code_at(silo, loads, (r.x, r.y)).is_some_and(|c| c.part != Part::Floor))
            .collect();
        let nodes: Vec<(f64, f64, f64)> = rows
            .iter()
            .map(|r| (depth(r.y), r.sigma_n, r.tau.abs()))
            .collect();
        let mut banded: Vec<(f64, f64, f64)> = rows
            .iter()
            .filter_map(|r| Some((depth(r.y), r.sigma_n_band?, r.tau_band?.abs())))
            .collect();
        banded.sort_by(|a, b| a.0.total_cmp(&b.0));
        let pair = |points: &[(f64, f64, f64)], what: &str, style: LineStyle| {
            (
                Series2::new(
                    format!("{wall}: σ_n {what}"),
                    points.iter().map(|n| (n.0, n.1)).collect(),
                    style,
                    i,
                ),
                Series2::new(
                    format!("{wall}: |τ| {what}"),
                    points.iter().map(|n| (n.0, n.2)).collect(),
                    style,
                    i,
                ),
            )
        };
        if !banded.is_empty() {
            let (t, b) = pair(&banded, "banded", LineStyle::Solid);
            top.push(t);
            bottom.push(b);
        }
        let (t, b) = pair(&nodes, "computed", LineStyle::Points);
        top.push(t);
        bottom.push(b);
    }
    (top, bottom)
}

pub(crate) fn draw_mobilised(
    path: &Path,
    run: &DesignRun,
    snap: &TractionSnapshot,
    particles: Option<(&[Point], &[[f64; 2]])>,
    name: &str,
) -> Result<(), OutputError> {
    let (silo, loads) = (&run.silo, &run.loads);
    let h_c = silo.data.h_c;
    let flat = |v: f64| vec![(0.0, v), (h_c, v)];
    let lateral: Vec<(f64, f64)> = particles
        .map(|(p, s)| {
            mobilised_lateral(silo, p, s)
                .into_iter()
                .map(|b| (b.depth, b.ratio))
                .collect()
        })
        .unwrap_or_default();
    let e = &loads.max_normal;
    let mut top = vec![Series2::new(
        if particles.is_some() {
            "σ_h/σ_v near the walls"
        } else {
            "σ_h/σ_v: no particle snapshot at this time"
        },
        lateral,
        LineStyle::Points,
        0,
    )];
    top.push(Series2::new(
        format!("code's K = {:.4}", e.k),
        flat(e.k),
        LineStyle::Solid,
        CODE,
    ));
    let bottom = vec![
        Series2::new(
            "τ/σ_n on the walls",
            mobilised_friction(silo, snap),
            LineStyle::Points,
            1,
        ),
        Series2::new(
            format!("code's μ = {:.4}", e.mu),
            flat(e.mu),
            LineStyle::Solid,
            CODE,
        ),
    ];
    let title = format!("mobilised K and μ, t = {} s", time_text(snap.t));
    draw_against_depth(
        path,
        super::title::title(name, &title),
        ("lateral ratio σ_h/σ_v", top),
        ("wall friction τ/σ_n", bottom),
    )
}
