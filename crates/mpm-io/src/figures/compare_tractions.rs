//! `compare_tractions.png` (`mpm plot RUN_DIR --compare OTHER_DIR`): the
//! wall tractions of two runs of one silo drawn over each other against
//! the arc length along each wall — each run's last output, e.g. a
//! filling run's final state (solid) against the same state settled
//! quasi-statically by `mpm init --from` (dashed), the seed's Fig. 19.
//! `σ_n` thick and `τ` thin, one colour per wall; walls whose tractions
//! are zero in both runs (a smooth symmetry line) are left out.

use std::path::{Path, PathBuf};

use super::canvas::time_text;
use super::error::FigureError;
use crate::output::{
    draw_line_chart, read_summary, read_tractions, LineChart, LineStyle, OutputError, RunLayout,
    Series2, TractionSnapshot,
};

/// The size of `compare_tractions.png`.
pub const COMPARE_SIZE: (u32, u32) = (1000, 620);

/// A run's last traction output and its label (the summary's name, else
/// the folder's).
fn last_output(dir: &Path) -> Result<(TractionSnapshot, String), FigureError> {
    let layout = RunLayout::new(dir);
    let path = layout.wall_tractions_csv();
    if !path.is_file() {
        return Err(OutputError::read(
            &path,
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "a run compared needs its wall tractions",
            ),
        )
        .into());
    }
    let snap = read_tractions(&path)?.snapshots.pop().ok_or_else(|| {
        OutputError::read(
            &path,
            std::io::Error::new(std::io::ErrorKind::InvalidData, "no output time in it"),
        )
    })?;
    let summary = layout.summary_json();
    let name = summary
        .is_file()
        .then(|| read_summary(&summary).ok().and_then(|s| s.name))
        .flatten()
        .filter(|n| !n.is_empty())
        .unwrap_or_else(|| dir.display().to_string());
    Ok((snap, name))
}

/// Draw the last outputs of the runs in `run_dir` and `other_dir` over each
/// other into `run_dir/compare_tractions.png`; returns its path.
pub fn draw_compare_tractions(run_dir: &Path, other_dir: &Path) -> Result<PathBuf, FigureError> {
    let (a, name_a) = last_output(run_dir)?;
    let (b, name_b) = last_output(other_dir)?;
    let label_a = format!("{name_a}, t = {} s", time_text(a.t));
    let label_b = format!("{name_b}, t = {} s", time_text(b.t));
    let mut walls: Vec<&str> = a.walls();
    for w in b.walls() {
        if !walls.contains(&w) {
            walls.push(w);
        }
    }
    let loaded = |s: &TractionSnapshot, w: &str| {
        s.rows_of(w)
            .iter()
            .any(|r| r.sigma_n != 0.0 || r.tau != 0.0)
    };
    let mut series = Vec::new();
    let mut colour = 0;
    for w in walls {
        if !(loaded(&a, w) || loaded(&b, w)) {
            continue;
        }
        for (snap, style, label) in [
            (&a, LineStyle::Solid, &label_a),
            (&b, LineStyle::Dashed, &label_b),
        ] {
            let rows = snap.rows_of(w);
            if rows.is_empty() {
                continue;
            }
            series.push(Series2::new(
                format!("{w}: σ_n, {label}"),
                rows.iter().map(|r| (r.s, r.sigma_n)).collect(),
                style,
                colour,
            ));
            series.push(Series2::new(
                format!("{w}: τ, {label}"),
                rows.iter().map(|r| (r.s, r.tau)).collect(),
                if style == LineStyle::Solid {
                    LineStyle::Dotted
                } else {
                    LineStyle::Points
                },
                colour,
            ));
        }
        colour += 1;
    }
    let chart = LineChart {
        title: format!("wall tractions: {name_a} against {name_b}"),
        x_label: "arc length s along the wall (m)".into(),
        y_label: "traction (Pa), σ_n compression positive".into(),
        series,
    };
    let path = RunLayout::new(run_dir).compare_tractions_png();
    draw_line_chart(&path, &chart, COMPARE_SIZE)?;
    Ok(path)
}
