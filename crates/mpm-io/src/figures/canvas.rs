//! Pictures of the model plane at equal scale (x and y drawn alike): axes in
//! metres around a plotting area whose world ranges are widened so one
//! metre is as many pixels across as up, an optional footer strip below
//! for a legend and a scale bar, and particles drawn as small squares of
//! pixels straight into the bitmap (one plotters element per particle would
//! cost far more than the pixels themselves).

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::output::number::tick_label;
use crate::output::plot::{render_png, FAMILY};
use crate::output::OutputError;

pub(crate) type Root<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
pub(crate) type WorldChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Margins around the chart and the sizes of its label areas (pixels).
const MARGIN: u32 = 12;
const X_LABEL_AREA: u32 = 45;
const Y_LABEL_AREA: u32 = 70;
/// Room the caption takes (22 px text and its padding).
const CAPTION: u32 = 36;
/// The longer side of the plotting area.
const LONG_SIDE: f64 = 720.0;
/// The narrowest image: room for the title.
const MIN_WIDTH: u32 = 560;
const MIN_HEIGHT: u32 = 360;

/// What an equal-scale picture shows.
pub(crate) struct WorldSpec<'s> {
    pub title: &'s str,
    pub x_label: &'s str,
    pub y_label: &'s str,
    /// World ranges to show (widened to equal scale).
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Height of the strip below the chart (pixels), 0 for none.
    pub footer: u32,
}

/// The world box a picture shows, and its scale.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub px_per_m: f64,
}

/// The image size for showing `x × y` (world ranges) at equal scale with
/// a `footer`-pixel strip below: the plotting area's longer side is 720
/// pixels, the image at least 560 × 360.
pub fn world_image_size(x: (f64, f64), y: (f64, f64), footer: u32) -> (u32, u32) {
    let (w, h) = ((x.1 - x.0).abs(), (y.1 - y.0).abs());
    let (pw, ph) = if !(w > 0.0 && h > 0.0) {
        (LONG_SIDE, LONG_SIDE)
    } else if w >= h {
        (LONG_SIDE, LONG_SIDE * h / w)
    } else {
        (LONG_SIDE * w / h, LONG_SIDE)
    };
    let width = (pw.round() as u32 + 2 * MARGIN + Y_LABEL_AREA).max(MIN_WIDTH);
    let height = (ph.round() as u32 + 2 * MARGIN + X_LABEL_AREA + CAPTION).max(MIN_HEIGHT) + footer;
    (width, height)
}

/// The size of one panel of a row of equal-scale pictures of `x × y`
/// (world ranges): as [`world_image_size`], without its minimum width
/// (a row of tall panels would be mostly margin), at least 240 pixels wide.
pub fn panel_image_size(x: (f64, f64), y: (f64, f64)) -> (u32, u32) {
    let (w, h) = world_image_size(x, y, 0);
    let (dx, dy) = ((x.1 - x.0).abs(), (y.1 - y.0).abs());
    let plot_w = if dx > 0.0 && dy > 0.0 && dx < dy {
        (LONG_SIDE * dx / dy).round() as u32
    } else {
        w.saturating_sub(2 * MARGIN + Y_LABEL_AREA)
    };
    ((plot_w + 2 * MARGIN + Y_LABEL_AREA).max(240), h)
}

/// `r` widened about its centre to `len`.
fn widen(r: (f64, f64), len: f64) -> (f64, f64) {
    let c = 0.5 * (r.0 + r.1);
    (c - 0.5 * len, c + 0.5 * len)
}

/// The ranges widened so that a plotting area of `w × h` pixels shows
/// both at the same metres per pixel.
fn equal_scale(x: (f64, f64), y: (f64, f64), w: u32, h: u32) -> Frame {
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let (dx, dy) = ((x.1 - x.0).max(1e-9), (y.1 - y.0).max(1e-9));
    let px_per_m = (w / dx).min(h / dy);
    Frame {
        x: widen(x, w / px_per_m),
        y: widen(y, h / px_per_m),
        px_per_m,
    }
}

fn chart_builder<'a, 'b>(
    area: &'a Root<'b>,
    title: &str,
) -> ChartBuilder<'a, 'static, BitMapBackend<'b>> {
    let mut b = ChartBuilder::on(area);
    b.caption(title, (FAMILY, 22.0))
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    b
}

/// Render an equal-scale picture into a `size` PNG at `path`: axes, then
/// `draw(root, chart, frame, footer)` for the contents (`footer` is the
/// strip below the chart, `None` without one).
pub(crate) fn draw_world(
    path: &Path,
    size: (u32, u32),
    spec: &WorldSpec<'_>,
    draw: impl FnOnce(
        &Root<'_>,
        &mut WorldChart<'_, '_>,
        Frame,
        Option<&Root<'_>>,
    ) -> Result<(), String>,
) -> Result<(), OutputError> {
    render_png(path, size, |root| draw_world_in(root, root, spec, draw))
}

/// Draw an equal-scale picture into `area`, a part of the image `root`
/// (a panel of a figure of several; `root` itself for one picture);
/// `draw` gets the whole image `root`, whose pixel coordinates the
/// chart's `backend_coord` gives.
pub(crate) fn draw_world_in(
    root: &Root<'_>,
    area: &Root<'_>,
    spec: &WorldSpec<'_>,
    draw: impl FnOnce(
        &Root<'_>,
        &mut WorldChart<'_, '_>,
        Frame,
        Option<&Root<'_>>,
    ) -> Result<(), String>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let height = area.dim_in_pixel().1;
    let (chart_area, footer) = if spec.footer > 0 && spec.footer < height {
        let (a, b) = area.split_vertically(height - spec.footer);
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    // First pass: where the plotting area lands; then widen the ranges
    // to equal scale and draw for real.
    let (w, h) = {
        let probe = chart_builder(&chart_area, spec.title)
            .build_cartesian_2d(spec.x.0..spec.x.1, spec.y.0..spec.y.1)
            .map_err(err)?;
        probe.plotting_area().dim_in_pixel()
    };
    let frame = equal_scale(spec.x, spec.y, w, h);
    area.fill(&WHITE).map_err(err)?;
    let mut ctx = chart_builder(&chart_area, spec.title)
        .build_cartesian_2d(frame.x.0..frame.x.1, frame.y.0..frame.y.1)
        .map_err(err)?;
    ctx.configure_mesh()
        .x_desc(spec.x_label)
        .y_desc(spec.y_label)
        .label_style((FAMILY, 14.0))
        .axis_desc_style((FAMILY, 16.0))
        .bold_line_style(RGBColor(228, 228, 228))
        .light_line_style(WHITE)
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(err)?;
    draw(root, &mut ctx, frame, footer.as_ref())
}

/// Draw each `(point, colour)` as a `side × side` square of pixels centred
/// on the point, clipped to the plotting area.
pub(crate) fn draw_dots(
    root: &Root<'_>,
    ctx: &WorldChart<'_, '_>,
    points: impl Iterator<Item = ((f64, f64), RGBColor)>,
    side: i32,
) -> Result<(), String> {
    let (xr, yr) = ctx.plotting_area().get_pixel_range();
    let side = side.max(1);
    let lo = -(side - 1) / 2;
    for (p, colour) in points {
        if !(p.0.is_finite() && p.1.is_finite()) {
            continue;
        }
        let (cx, cy) = ctx.backend_coord(&p);
        for dy in lo..lo + side {
            let py = cy + dy;
            if !yr.contains(&py) {
                continue;
            }
            for dx in lo..lo + side {
                let px = cx + dx;
                if xr.contains(&px) {
                    root.draw_pixel((px, py), &colour)
                        .map_err(|e| e.to_string())?;
                }
            }
        }
    }
    Ok(())
}

/// Squares of `0.8 ×` the particle spacing, 1 to 5 pixels: dense enough to
/// read as material, sparse enough to see the layers' edges.
pub(crate) fn dot_side(spacing_m: f64, frame: &Frame) -> i32 {
    let px = 0.8 * spacing_m * frame.px_per_m;
    if px.is_finite() {
        px.round().clamp(1.0, 5.0) as i32
    } else {
        2
    }
}

/// A round number (1, 2 or 5 × 10^k) at most `v` (and `v` itself when it
/// is not positive).
pub(crate) fn nice_below(v: f64) -> f64 {
    if !(v > 0.0 && v.is_finite()) {
        return v;
    }
    let p = 10f64.powf(v.log10().floor());
    let m = v / p;
    let n = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    n * p
}

/// The time as a title shows it: up to four significant digits.
pub(crate) fn time_text(t: f64) -> String {
    tick_label(t)
}

/// `(min, max)` of the finite coordinates in `points`, or `None`.
pub(crate) fn extent(points: impl Iterator<Item = (f64, f64)>) -> Option<((f64, f64), (f64, f64))> {
    let mut b: Option<((f64, f64), (f64, f64))> = None;
    for (x, y) in points.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        b = Some(match b {
            None => ((x, x), (y, y)),
            Some(((x0, x1), (y0, y1))) => ((x0.min(x), x1.max(x)), (y0.min(y), y1.max(y))),
        });
    }
    b
}

/// `r` widened by `f` of the larger of the two spans on each side.
pub(crate) fn pad(x: (f64, f64), y: (f64, f64), f: f64) -> ((f64, f64), (f64, f64)) {
    let span = (x.1 - x.0).max(y.1 - y.0).max(1e-6);
    let d = f * span;
    ((x.0 - d, x.1 + d), (y.0 - d, y.1 + d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers_round_down_to_1_2_5() {
        assert_eq!(nice_below(7300.0), 5000.0);
        assert_eq!(nice_below(2500.0), 2000.0);
        assert_eq!(nice_below(1.0), 1.0);
        assert!((nice_below(0.0034) - 0.002).abs() < 1e-15);
    }

    #[test]
    fn equal_scale_keeps_the_box_and_matches_metres_per_pixel() {
        let f = equal_scale((0.0, 1.0), (0.0, 2.0), 400, 400);
        assert_eq!(f.px_per_m, 200.0);
        assert_eq!(f.y, (0.0, 2.0));
        assert_eq!(f.x, (-0.5, 1.5));
    }

    #[test]
    fn image_size_follows_the_aspect() {
        let (w, h) = world_image_size((0.0, 1.0), (0.0, 2.0), 0);
        assert_eq!(h, 720 + 24 + 45 + 36);
        assert_eq!(w, 560);
        let (w, _) = world_image_size((0.0, 2.0), (0.0, 1.0), 50);
        assert_eq!(w, 720 + 24 + 70);
    }
}
