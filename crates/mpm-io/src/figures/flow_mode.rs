//! `flow_mode.png`: the flow mode over time — at each of the flow mode's
//! levels (one colour each), the wall band's vertical velocity over the
//! axis band's against time (`flow_mode.csv`; where the axis moves), with the mass-flow
//! threshold dashed and the simulated mode and the chart's in the title
//! (`summary.json`'s `flow_mode`).

use std::path::Path;

use super::error::FigureError;
use crate::flow_mode::FlowModeSummary;
use crate::output::{draw_line_chart, LineChart, LineStyle, OutputError, Series2};

/// The size of `flow_mode.png`.
pub const FLOW_MODE_SIZE: (u32, u32) = (900, 560);

/// The share of a level's fastest axis velocity below which a sample's
/// ratio is left out (at rest behind the gate, or emptied, the ratio of
/// two small velocities is noise).
pub const AXIS_FLOOR: f64 = 0.05;

/// Per level (in `flow`'s order), `(t, wall / axis)` read from
/// `flow_mode.csv` at `csv`, where the axis band moves down at least
/// [`AXIS_FLOOR`] of its fastest at that level.
pub fn ratios_over_time(
    csv: &Path,
    flow: &FlowModeSummary,
) -> Result<Vec<Vec<(f64, f64)>>, OutputError> {
    let text = std::fs::read_to_string(csv).map_err(|e| OutputError::read(csv, e))?;
    let mut out = vec![Vec::new(); flow.levels.len()];
    // Per level, (t, axis v, wall v) of the samples with both bands filled.
    let mut rows = vec![Vec::new(); flow.levels.len()];
    // (t, level, axis v, axis n, wall v, wall n).
    let mut row: Option<(f64, usize, f64, usize, f64, usize)> = None;
    let bad = |line: usize| {
        OutputError::parse(
            csv,
            line,
            "expected t,level,y,radius,band,r_over_R,v_y,particles (a level of the summary)",
        )
    };
    let mut finish = |r: Option<(f64, usize, f64, usize, f64, usize)>| {
        if let Some((t, k, va, na, vw, nw)) = r {
            if na > 0 && nw > 0 {
                rows[k].push((t, va, vw));
            }
        }
    };
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 8 {
            return Err(bad(i + 1));
        }
        let num = |s: &str| s.parse::<f64>().map_err(|_| bad(i + 1));
        let t = num(f[0])?;
        let Some(k) = flow.levels.iter().position(|l| l.name == f[1]) else {
            return Err(bad(i + 1));
        };
        let band: usize = f[4].parse().map_err(|_| bad(i + 1))?;
        let (v, n) = (num(f[6])?, f[7].parse::<usize>().map_err(|_| bad(i + 1))?);
        if band == 0 {
            finish(row.take());
            row = Some((t, k, v, n, 0.0, 0));
        } else if let Some(r) = row.as_mut() {
            // The last band read is the wall's.
            r.4 = v;
            r.5 = n;
        }
    }
    finish(row);
    for (level, rows) in out.iter_mut().zip(rows) {
        let fastest = rows.iter().fold(0.0f64, |m, r| m.max(-r.1));
        *level = rows
            .into_iter()
            .filter(|r| -r.1 >= AXIS_FLOOR * fastest && r.1 < 0.0)
            .map(|(t, va, vw)| (t, vw / va))
            .collect();
    }
    Ok(out)
}

/// Draw `flow_mode.png` into `path` from `flow_mode.csv` at `csv`.
pub fn draw_flow_mode(
    path: &Path,
    csv: &Path,
    flow: &FlowModeSummary,
    name: &str,
) -> Result<(), FigureError> {
    let ratios = ratios_over_time(csv, flow)?;
    let mut series: Vec<Series2> = flow
        .levels
        .iter()
        .zip(ratios)
        .enumerate()
        .map(|(i, (l, r))| {
            Series2::new(
                format!("{} (y = {:.2} m)", l.name, l.y),
                r,
                LineStyle::Solid,
                i,
            )
        })
        .collect();
    let t_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold(0.0f64, f64::max);
    series.push(Series2::new(
        format!("mass-flow threshold {}", flow.threshold),
        vec![(0.0, flow.threshold), (t_max, flow.threshold)],
        LineStyle::Dashed,
        6,
    ));
    let mode = flow.mode.map_or("no flow", |m| m.name());
    let chart = flow
        .chart
        .map(|c| format!("; the chart: {}", c.pattern.name()))
        .unwrap_or_default();
    let chart = LineChart {
        title: super::title::title(name, &format!("flow mode: {mode}{chart}")),
        x_label: "time t (s)".into(),
        y_label: "v_y at the wall / v_y on the axis".into(),
        series,
    };
    draw_line_chart(path, &chart, FLOW_MODE_SIZE)?;
    Ok(())
}
