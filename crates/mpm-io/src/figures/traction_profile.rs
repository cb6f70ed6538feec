//! `wall_tractions_profile_NNNN.png`: `σ_n` (solid) and `τ` (dashed)
//! against the arc length `s` along each wall's path at one output time,
//! one colour per wall, and both averaged over bands of the wall (dotted,
//! where the file has them).

use std::path::Path;

use super::canvas::time_text;
use crate::output::{
    draw_line_chart, LineChart, LineStyle, OutputError, Series2, TractionRow, TractionSnapshot,
};

/// The size of `wall_tractions_profile_NNNN.png`.
pub const PROFILE_SIZE: (u32, u32) = (900, 560);

pub(crate) fn draw_traction_profile(
    path: &Path,
    snap: &TractionSnapshot,
    name: &str,
) -> Result<(), OutputError> {
    let mut series = Vec::new();
    for (i, wall) in snap.walls().into_iter().enumerate() {
        let rows = snap.rows_of(wall);
        series.push(Series2::new(
            format!("{wall}: σ_n"),
            rows.iter().map(|r| (r.s, r.sigma_n)).collect(),
            LineStyle::Solid,
            i,
        ));
        series.push(Series2::new(
            format!("{wall}: τ"),
            rows.iter().map(|r| (r.s, r.tau)).collect(),
            LineStyle::Dashed,
            i,
        ));
        for (what, pick) in [
            (
                "σ_n banded",
                (|r| r.sigma_n_band) as fn(&TractionRow) -> Option<f64>,
            ),
            ("τ banded", |r| r.tau_band),
        ] {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|r| pick(r).map(|v| (r.s, v)))
                .collect();
            if !points.is_empty() {
                series.push(Series2::new(
                    format!("{wall}: {what}"),
                    points,
                    LineStyle::Dotted,
                    i,
                ));
            }
        }
    }
    let chart = LineChart {
        title: super::title::title(
            name,
            &format!("wall tractions, t = {} s", time_text(snap.t)),
        ),
        x_label: "arc length s along the wall (m)".into(),
        y_label: "traction (Pa), σ_n compression positive".into(),
        series,
    };
    draw_line_chart(path, &chart, PROFILE_SIZE)
}
