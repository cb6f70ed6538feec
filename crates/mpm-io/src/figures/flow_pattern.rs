//! `flow_pattern_NNNN.png`: one particle snapshot as the seed's flow-pattern
//! figures show it — the particles as small dots, coloured by the layer
//! they started in (two contrasting colours alternating from layer to
//! layer), the walls as thick black lines (a gate that is open at the
//! snapshot's time dashed grey), the outlet box dashed grey, x and y at the
//! same scale, the time in the title.

use std::path::Path;

use plotters::prelude::*;

use super::canvas::{dot_side, draw_dots, draw_world, time_text, WorldSpec};
use super::View;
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
    if let Some(((x0, y0), (x1, y1))) = geometry.outlet {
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
    let title = super::title(name, &format!("flow pattern, t = {} s", time_text(t)));
    let spec = WorldSpec {
        title: &title,
        x_label: &view.axis_labels.0,
        y_label: &view.axis_labels.1,
        x: view.x,
        y: view.y,
        footer: 0,
    };
    draw_world(path, view.size(0), &spec, |root, ctx, f, _| {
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
    })
}
