//! `flow_rate.png`: the discharge rate (the moving-window rate of
//! `series.csv`) against time, with Beverloo's rate and the run's mean as
//! dashed horizontal lines and the reference's rate as a dotted one, each
//! labelled with its value: a reference at Beverloo's rate, drawn over it,
//! leaves it showing between its dots (it hid it, dashed alike). With
//! several outlets, each one's rate is drawn beside the total (thin, with
//! its centre and mean in the legend).

use std::path::Path;

use super::error::FigureError;
use crate::output::number::tick_label;
use crate::output::{draw_line_chart, LineChart, LineStyle, Series2, SummaryFile};

/// The size of `flow_rate.png`.
pub const FLOW_RATE_SIZE: (u32, u32) = (900, 560);

/// A horizontal line across the time span of `rate`.
fn level(rate: &[(f64, f64)], v: f64) -> Vec<(f64, f64)> {
    let t0 = rate.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let t1 = rate.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    if t0 <= t1 {
        vec![(t0, v), (t1, v)]
    } else {
        Vec::new()
    }
}

/// `"{value} {unit}"`, or the value alone when the run gave no unit.
fn with_unit(v: f64, unit: Option<&str>) -> String {
    match unit {
        Some(u) => format!("{} {u}", tick_label(v)),
        None => tick_label(v),
    }
}

/// Draw the flow rate `rate` (`(t, W)` samples) to `path`, with each
/// outlet's `outlets[k]` when there are several (the summary's
/// `outlets[k]` for their legend); the unit is the summary's (none on the
/// figure when the summary has none).
pub fn draw_flow_rate(
    path: &Path,
    rate: &[(f64, f64)],
    outlets: &[Vec<(f64, f64)>],
    summary: &SummaryFile,
    name: &str,
) -> Result<(), FigureError> {
    let unit = summary.unit();
    let mut series = vec![Series2::new(
        match outlets.len() {
            0 | 1 => "flow rate (moving window)",
            _ => "flow rate, all outlets (moving window)",
        },
        rate.to_vec(),
        LineStyle::Solid,
        0,
    )];
    if outlets.len() > 1 {
        for (k, (w, o)) in outlets.iter().zip(&summary.outlets).enumerate() {
            let mean = o.flow_rate_mean.map_or("—".into(), |m| with_unit(m, unit));
            series.push(Series2::new(
                format!("outlet {k} at x = {} m: mean {mean}", tick_label(o.centre)),
                w.clone(),
                LineStyle::Solid,
                3 + k,
            ));
        }
    }
    if let Some(b) = summary.beverloo.filter(|b| b.is_finite()) {
        series.push(Series2::new(
            format!("Beverloo: {}", with_unit(b, unit)),
            level(rate, b),
            LineStyle::Dashed,
            6,
        ));
    }
    if let Some(r) = &summary.reference {
        if let Some(w) = r.flow_rate.filter(|w| w.is_finite()) {
            let source = r.source.as_deref().unwrap_or("reference");
            series.push(Series2::new(
                format!("{source}: {}", with_unit(w, unit)),
                level(rate, w),
                LineStyle::Dotted,
                1,
            ));
        }
    }
    if let Some(m) = summary.flow_rate_mean.filter(|m| m.is_finite()) {
        series.push(Series2::new(
            format!("run mean: {}", with_unit(m, unit)),
            level(rate, m),
            LineStyle::Dashed,
            2,
        ));
    }
    let chart = LineChart {
        title: super::title::title(name, "discharge flow rate"),
        x_label: "time t (s)".into(),
        y_label: match unit {
            Some(u) => format!("flow rate W ({u})"),
            None => "flow rate W".into(),
        },
        series,
    };
    draw_line_chart(path, &chart, FLOW_RATE_SIZE)?;
    Ok(())
}
