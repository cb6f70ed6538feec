//! `wall_loads.png`: the loads on a silo's inserts and partitions against
//! time (the material's force on each, `series.csv`'s `{wall}_fy`, solid,
//! and `{wall}_fx`, dashed, in plane strain), one colour per wall, with
//! the filled state's and discharge's largest vertical loads in the
//! legend (`summary.json`'s `wall_loads`).

use std::path::Path;

use super::error::FigureError;
use crate::output::number::tick_label;
use crate::output::{draw_line_chart, read_series_column, LineChart, LineStyle, Series2};
use crate::wall_loads::WallLoad;

/// The size of `wall_loads.png`.
pub const WALL_LOADS_SIZE: (u32, u32) = (900, 560);

/// Draw the loads of `walls` from the series at `series` into `path`;
/// `false` (nothing drawn) when the series has none of their columns.
pub fn draw_wall_loads(
    path: &Path,
    series: &Path,
    walls: &[WallLoad],
    name: &str,
) -> Result<bool, FigureError> {
    let mut lines = Vec::new();
    for (i, w) in walls.iter().enumerate() {
        let peak = |p: Option<crate::wall_loads::Peak>| {
            p.map_or("—".into(), |p| {
                format!("{} at {} s", tick_label(p.force), tick_label(p.t))
            })
        };
        if let Some(fy) = read_series_column(series, &format!("{}_fy", w.wall))? {
            lines.push(Series2::new(
                format!(
                    "{}: vertical (filled {}; discharge {})",
                    w.wall,
                    peak(w.vertical.filling),
                    peak(w.vertical.discharge)
                ),
                fy,
                LineStyle::Solid,
                i,
            ));
        }
        if let Some(fx) = read_series_column(series, &format!("{}_fx", w.wall))? {
            lines.push(Series2::new(
                format!("{}: horizontal", w.wall),
                fx,
                LineStyle::Dashed,
                i,
            ));
        }
    }
    if lines.is_empty() {
        return Ok(false);
    }
    let unit = walls.first().map_or("N/m", |w| w.unit.as_str());
    let chart = LineChart {
        title: super::title::title(name, "loads on inserts and partitions"),
        x_label: "time t (s)".into(),
        y_label: format!("force of the material on the wall ({unit}), y up"),
        series: lines,
    };
    draw_line_chart(path, &chart, WALL_LOADS_SIZE)?;
    Ok(true)
}
