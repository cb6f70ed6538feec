//! `flow_pattern_NNNN.png`: one particle snapshot as the seed's flow-pattern
//! figures show it — the particles as small dots, coloured by the layer
//! they started in (two contrasting colours alternating from layer to
//! layer), the walls as thick black lines (a gate that is open at the
//! snapshot's time dashed grey), the outlet box dashed grey, x and y at the
//! same scale, the time in the title.

use std::path::Path;

use plotters::prelude::*;

use super::canvas::{
    dot_side, draw_dots, draw_world, draw_world_in, panel_image_size, time_text, Frame, Root,
    WorldChart, WorldSpec,
};
use super::view::View;
use crate::output::plot::{render_png, FAMILY};
use crate::output::{GeometryFile, OutputError, OwnedParticleFrame};

/// The layer colours, alternating: a dark blue and an orange (Okabe–Ito),
/// apart in hue and in lightness, so neighbouring layers stay distinct in
/// grey-scale too.
pub const LAYER_COLOURS: [RGBColor; 2] = [RGBColor(0, 85, 160), RGBColor(240, 150, 0)];

/// Closed walls.
pub(crate) const WALL_WIDTH: u32 = 4;
pub(crate) const OPEN_GATE: RGBColor = RGBColor(150, 150, 150);

/// Draw the walls of `geometry` at time `t` (closed: thick black; open
/// gates: thin dashed grey) and the outlet box (dashed grey).
pub(crate) fn draw_walls(
    ctx: &mut super::canvas::WorldChart<'_, '_>,
    geometry: &GeometryFile,
    t: f64,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    for ((x0, y0), (x1, y1)) in geometry.outlet_boxes() {
        let outline = vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
        ctx.draw_series(DashedLineSeries::new(
            outline,
            6,
            5,
            OPEN_GATE.stroke_width(1),
        ))
        .map_err(err)?;
    }
    for w in &geometry.walls {
        if w.is_open(t) {
            ctx.draw_series(DashedLineSeries::new(
                w.path.clone(),
                8,
                6,
                OPEN_GATE.stroke_width(2),
            ))
            .map_err(err)?;
        } else {
            ctx.draw_series(LineSeries::new(
                w.path.clone(),
                BLACK.stroke_width(WALL_WIDTH),
            ))
            .map_err(err)?;
        }
    }
    Ok(())
}

/// Draw `frame` at time `t` into `path`.
pub(crate) fn draw_flow_pattern(
    path: &Path,
    frame: &OwnedParticleFrame,
    t: f64,
    view: &View,
    name: &str,
) -> Result<(), OutputError> {
    let title = super::title::title(name, &format!("flow pattern, t = {} s", time_text(t)));
    draw_world(
        path,
        view.size(0),
        &world_spec(&title, view),
        |root, ctx, f, _| draw_particles_and_walls(root, ctx, f, frame, t, view),
    )
}

/// The most panels `draw_flow_pattern_panels` draws.
pub const MOST_PANELS: usize = 6;

/// Height of the figure title's strip above the panels (pixels).
const PANEL_TITLE: u32 = 40;

/// Draw `frames` (`(t, frame)`, at most [`MOST_PANELS`]) side by side into
/// `path`, each panel as [`draw_flow_pattern`] draws one snapshot: the
/// seed's figures of a fill or a discharge at several times.
pub(crate) fn draw_flow_pattern_panels(
    path: &Path,
    frames: &[(f64, &OwnedParticleFrame)],
    view: &View,
    name: &str,
) -> Result<(), OutputError> {
    let panel = panel_image_size(view.x, view.y);
    let n = frames.len().clamp(1, MOST_PANELS);
    let size = (panel.0 * n as u32, panel.1 + PANEL_TITLE);
    let title = super::title::title(name, "flow pattern, coloured by layer");
    render_png(path, size, |root| {
        let body = root
            .titled(&title, (FAMILY, 24.0))
            .map_err(|e| e.to_string())?;
        for ((t, frame), area) in frames.iter().zip(body.split_evenly((1, n))) {
            let caption = format!("t = {} s", time_text(*t));
            draw_world_in(
                root,
                &area,
                &world_spec(&caption, view),
                |root, ctx, f, _| draw_particles_and_walls(root, ctx, f, frame, *t, view),
            )?;
        }
        Ok(())
    })
}

/// Which of the snapshots at `times` a panel figure shows: the one nearest
/// each of `wanted` (the reference's times, when it has them), within half
/// the snapshots' median spacing; else, or when fewer than two match,
/// [`MOST_PANELS`] spread evenly from the first to the last (all of them
/// when there are no more).
pub fn panel_frames(times: &[f64], wanted: &[f64]) -> Vec<usize> {
    let n = times.len();
    if n < 2 {
        return (0..n).collect();
    }
    let mut gaps: Vec<f64> = times.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    gaps.sort_by(f64::total_cmp);
    let reach = 0.5 * gaps[gaps.len() / 2];
    let mut picked: Vec<usize> = Vec::new();
    for &w in wanted {
        let nearest = (0..n).min_by(|&i, &j| (times[i] - w).abs().total_cmp(&(times[j] - w).abs()));
        if let Some(i) = nearest.filter(|&i| (times[i] - w).abs() <= reach) {
            if !picked.contains(&i) && picked.len() < MOST_PANELS {
                picked.push(i);
            }
        }
    }
    if picked.len() >= 2 {
        return picked;
    }
    if n <= MOST_PANELS {
        return (0..n).collect();
    }
    let mut even: Vec<usize> = (0..MOST_PANELS)
        .map(|k| (k * (n - 1) + (MOST_PANELS - 1) / 2) / (MOST_PANELS - 1))
        .collect();
    even.dedup();
    even
}

/// The axes of a flow-pattern picture titled `title`.
fn world_spec<'s>(title: &'s str, view: &'s View) -> WorldSpec<'s> {
    WorldSpec {
        title,
        x_label: &view.axis_labels.0,
        y_label: &view.axis_labels.1,
        x: view.x,
        y: view.y,
        footer: 0,
    }
}

/// The particles of `frame` as dots coloured by layer, and the walls at
/// time `t`.
fn draw_particles_and_walls(
    root: &Root<'_>,
    ctx: &mut WorldChart<'_, '_>,
    f: Frame,
    frame: &OwnedParticleFrame,
    t: f64,
    view: &View,
) -> Result<(), String> {
    let side = dot_side(view.spacing, &f);
    draw_dots(
        root,
        ctx,
        frame
            .positions
            .iter()
            .zip(&frame.layer_id)
            .map(|(p, &layer)| ((p.x, p.y), LAYER_COLOURS[layer as usize % 2])),
        side,
    )?;
    draw_walls(ctx, &view.geometry, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_at_the_wanted_times_else_spread_evenly() {
        let times: Vec<f64> = (0..10).map(|i| 5.0 * i as f64).collect();
        // The seed's filling times, one of them (30 s) not wanted here and
        // one (47 s) beyond the snapshots.
        assert_eq!(
            panel_frames(&times, &[5.0, 10.0, 15.0, 25.0, 35.0, 45.0]),
            vec![1, 2, 3, 5, 7, 9]
        );
        assert_eq!(panel_frames(&times, &[47.0, 60.0]), vec![0, 2, 4, 5, 7, 9]);
        assert_eq!(panel_frames(&times, &[]), vec![0, 2, 4, 5, 7, 9]);
        assert_eq!(panel_frames(&times[..4], &[]), vec![0, 1, 2, 3]);
        assert_eq!(panel_frames(&times[..1], &[5.0]), vec![0]);
    }
}
