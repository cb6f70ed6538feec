//! The study's figures: for each figure of the runs, its error against the
//! cost (particle-steps), both as log10, one line per varied key through
//! the runs that differ from the reference's values in that key alone.

use std::path::Path;

use anyhow::{Context, Result};
use mpm_io::output::{draw_line_chart, LineChart, LineStyle, Series2};

use super::collect::Table;

/// A figure's name as a file name.
fn file_name(figure: &str) -> String {
    format!("error_{}.png", super::sweep::safe(figure))
}

/// Draw the figures into `dir`; returns their file names.
pub fn draw(table: &Table, dir: &Path) -> Result<Vec<String>> {
    let base = &table.base;
    let mut files = Vec::new();
    for (name, is_error) in &table.columns {
        let mut series = Vec::new();
        for (k, v) in table.sweep.vary.iter().enumerate() {
            if v.values.len() < 2 {
                continue;
            }
            // The runs at the base values but for key k.
            let mut points: Vec<(f64, f64)> = table
                .rows
                .iter()
                .filter(|(r, _)| (0..base.len()).all(|j| j == k || r.values[j] == base[j]))
                .filter_map(|(_, m)| {
                    let e = table.error(m, name, *is_error)?;
                    let c = m.particle_steps?;
                    (e > 0.0 && c > 0.0).then(|| (c.log10(), e.log10()))
                })
                .collect();
            if points.is_empty() {
                continue;
            }
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            series.push(Series2::new(&v.key, points.clone(), LineStyle::Solid, k));
            series.push(Series2::new("", points, LineStyle::Points, k));
        }
        if series.is_empty() {
            continue;
        }
        let chart = LineChart {
            title: format!("{name}: error against cost"),
            x_label: "log10 particle-steps".into(),
            y_label: if *is_error {
                format!("log10 {name}")
            } else {
                format!("log10 relative error of {name}")
            },
            series,
        };
        let file = file_name(name);
        let path = dir.join(&file);
        draw_line_chart(&path, &chart, (800, 500))
            .with_context(|| format!("cannot draw {}", path.display()))?;
        files.push(file);
    }
    Ok(files)
}
