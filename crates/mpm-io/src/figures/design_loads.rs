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
use crate::design_view::{code_at, mobilised_friction, mobilised_lateral, wall_samples, Part};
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
    let (silo, loads) = (&run.silo, &run.loads);
    let depth = |y: f64| silo.surface - y;
    // The code's curves along the first bin wall (all are alike).
    let mut curve: Vec<(f64, crate::design_view::Code)> = wall_samples(silo)
        .into_iter()
        .filter(|(w, _, _)| Some(w) == silo.walls.first())
        .filter_map(|(_, x, y)| code_at(silo, loads, (x, y)).map(|c| (depth(y), c)))
        .filter(|(_, c)| c.part != Part::Floor)
        .collect();
    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    let line = |f: fn(&crate::design_view::Code) -> Option<f64>| -> Vec<(f64, f64)> {
        curve
            .iter()
            .map(|(z, c)| (*z, f(c).unwrap_or(f64::NAN)))
            .collect()
    };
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
        if !banded.is_empty() {
            top.push(Series2::new(
                format!("{wall}: σ_n banded"),
                banded.iter().map(|n| (n.0, n.1)).collect(),
                LineStyle::Solid,
                i,
            ));
            bottom.push(Series2::new(
                format!("{wall}: |τ| banded"),
                banded.iter().map(|n| (n.0, n.2)).collect(),
                LineStyle::Solid,
                i,
            ));
        }
        top.push(Series2::new(
            format!("{wall}: σ_n computed"),
            nodes.iter().map(|n| (n.0, n.1)).collect(),
            LineStyle::Points,
            i,
        ));
        bottom.push(Series2::new(
            format!("{wall}: |τ| computed"),
            nodes.iter().map(|n| (n.0, n.2)).collect(),
            LineStyle::Points,
            i,
        ));
    }
    top.push(Series2::new(
        "code, filling",
        line(|c| Some(c.n_filling)),
        LineStyle::Solid,
        CODE,
    ));
    top.push(Series2::new(
        "code, discharge",
        line(|c| Some(c.n_discharge)),
        LineStyle::Dotted,
        CODE,
    ));
    top.push(Series2::new(
        "Janssen",
        line(|c| c.n_janssen),
        LineStyle::Dashed,
        JANSSEN,
    ));
    bottom.push(Series2::new(
        "code, filling",
        line(|c| c.t_filling),
        LineStyle::Solid,
        CODE,
    ));
    bottom.push(Series2::new(
        "code, discharge",
        line(|c| c.t_discharge),
        LineStyle::Dotted,
        CODE,
    ));
    bottom.push(Series2::new(
        "Janssen",
        line(|c| c.t_janssen),
        LineStyle::Dashed,
        JANSSEN,
    ));
    let x_label = "depth z below the fill's initial level top (m)".to_string();
    let top = LineChart {
        title: super::title::title(
            name,
            &format!("EN 1991-4 pressures, t = {} s", time_text(snap.t)),
        ),
        x_label: x_label.clone(),
        y_label: "normal: σ_n, p_h (Pa)".into(),
        series: top,
    };
    let bottom = LineChart {
        title: String::new(),
        x_label,
        y_label: "frictional: |τ|, p_w (Pa)".into(),
        series: bottom,
    };
    draw_two_panel(path, &top, &bottom, DESIGN_SIZE)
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
    let x_label = "depth z below the fill's initial level top (m)".to_string();
    let top = LineChart {
        title: super::title::title(
            name,
            &format!("mobilised K and μ, t = {} s", time_text(snap.t)),
        ),
        x_label: x_label.clone(),
        y_label: "lateral ratio σ_h/σ_v".into(),
        series: top,
    };
    let bottom = LineChart {
        title: String::new(),
        x_label,
        y_label: "wall friction τ/σ_n".into(),
        series: bottom,
    };
    draw_two_panel(path, &top, &bottom, DESIGN_SIZE)
}
