//! PNG line charts (flow rate against time with the Beverloo line, wall
//! tractions, the single-element driver's q/p and ε_vol curves), drawn
//! with plotters.
//!
//! Text uses DejaVu Sans compiled into the binary (`assets/DejaVuSans.ttf`,
//! licence in `assets/FONT-LICENSE.txt`) and registered with plotters'
//! `ab_glyph` font table, so no system font library is needed at run time
//! and figures look the same on every machine.
//!
//! The chart is rendered into an in-memory RGB buffer
//! (`BitMapBackend::with_buffer`) and encoded with the `png` crate inside
//! [`write_atomic`]. plotters' own `bitmap_encoder` would write the file
//! itself, not atomically, and pulls in the whole `image` crate for what is
//! one call to `png`.

use std::path::Path;
use std::sync::OnceLock;

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::atomic::write_atomic;
use super::number::tick_label;
use super::OutputError;

const FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
/// The family name the bundled font is registered under.
pub(crate) const FAMILY: &str = "sans-serif";

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    Solid,
    Dashed,
    /// Short dashes with short gaps (a second broken line beside
    /// `Dashed`).
    Dotted,
    /// Markers only, no line (measurements, scattered samples).
    Points,
}

/// One curve of a chart.
#[derive(Clone, Debug)]
pub struct Series2 {
    /// Legend text; an empty name leaves the series out of the legend.
    pub name: String,
    /// `(x, y)` samples in drawing order. Non-finite samples are skipped and
    /// break the line there.
    pub points: Vec<(f64, f64)>,
    pub style: LineStyle,
    /// Index into a fixed colour-blind-safe palette (Okabe & Ito 2008),
    /// taken modulo its length, so that the same quantity keeps its colour
    /// across figures.
    pub colour: usize,
}

impl Series2 {
    pub fn new(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: LineStyle,
        colour: usize,
    ) -> Self {
        Series2 {
            name: name.into(),
            points,
            style,
            colour,
        }
    }
}

/// A titled x–y chart.
#[derive(Clone, Debug, Default)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series2>,
}

/// Okabe–Ito colours without yellow (too pale on white), then grey.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

pub(crate) fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

fn register_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FAMILY, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "the bundled DejaVuSans.ttf is not a valid font".to_string())
        })
        .clone()
}

/// `[lo, hi]` of the finite values, widened by 5 % of the span on each
/// side (or by 5 % of the value, or 1, when all values are equal), so no
/// curve sits on the frame. `[0, 1]` when there is no finite value.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * lo.abs().max(hi.abs()) {
        0.05 * span
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

fn finite_points(s: &Series2) -> impl Iterator<Item = (f64, f64)> + '_ {
    s.points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
}

/// Runs of consecutive finite samples: a line is broken at a NaN, not drawn
/// across it.
fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    points
        .split(|(x, y)| !(x.is_finite() && y.is_finite()))
        .filter(|run| !run.is_empty())
        .map(<[_]>::to_vec)
        .collect()
}

fn x_range(charts: &[&LineChart]) -> (f64, f64) {
    padded_range(
        charts
            .iter()
            .flat_map(|c| c.series.iter())
            .flat_map(|s| finite_points(s).map(|(x, _)| x)),
    )
}

/// Draw `chart` into `area` with the x axis over `x`. `scale` multiplies
/// font sizes and margins (1 for an 800 × 500 panel).
fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    x: (f64, f64),
    x_label: &str,
    scale: f64,
) -> Result<(), String> {
    let y = padded_range(
        chart
            .series
            .iter()
            .flat_map(|s| finite_points(s).map(|(_, y)| y)),
    );
    let mut ctx = axes(area, chart, (x, y), x_label, scale)?;
    let pens = Pens::at(scale);
    let mut labelled = false;
    for s in &chart.series {
        labelled |= draw_series(&mut ctx, s, pens)?;
    }
    if labelled {
        draw_legend(&mut ctx, area, chart, (x, y), scale)?;
    }
    Ok(())
}

/// The chart's caption, axes and grid on `area`, over the ranges `x` and
/// `y`.
fn axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    chart: &LineChart,
    (x, y): ((f64, f64), (f64, f64)),
    x_label: &str,
    scale: f64,
) -> Result<Ctx<'a, DB>, String> {
    let px = |v: f64| (v * scale).round() as u32;
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, (FAMILY, 22.0 * scale))
        .margin(px(12.0))
        .x_label_area_size(px(if x_label.is_empty() { 30.0 } else { 50.0 }))
        .y_label_area_size(px(75.0))
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| e.to_string())?;
    ctx.configure_mesh()
        .x_desc(x_label)
        .y_desc(&chart.y_label)
        .label_style((FAMILY, 14.0 * scale))
        .axis_desc_style((FAMILY, 16.0 * scale))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(240, 240, 240))
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(ctx)
}

/// The sizes, in pixels, a chart drawn at a scale draws with.
#[derive(Clone, Copy)]
struct Pens {
    /// A line's width.
    width: u32,
    /// A dash and the gap after it.
    dash: i32,
    gap: i32,
    /// A point's radius.
    radius: i32,
    /// The length of a legend's sample line.
    sample: i32,
}

impl Pens {
    fn at(scale: f64) -> Pens {
        let px = |v: f64| (v * scale).round() as u32;
        Pens {
            width: px(2.0).max(1),
            dash: px(9.0).max(2) as i32,
            gap: px(6.0).max(2) as i32,
            radius: px(3.5).max(2) as i32,
            sample: px(24.0) as i32,
        }
    }
}

/// Draw series `s` into `ctx` and give it its legend entry if it is
/// named; whether it was.
fn draw_series<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Ctx<'a, DB>,
    s: &Series2,
    pens: Pens,
) -> Result<bool, String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let colour = palette(s.colour);
    let line = colour.stroke_width(pens.width);
    let (dash, gap) = (pens.dash, pens.gap);
    let annotation = match s.style {
        LineStyle::Points => ctx
            .draw_series(finite_points(s).map(|p| Circle::new(p, pens.radius, colour.filled())))
            .map_err(err)?,
        LineStyle::Solid | LineStyle::Dashed | LineStyle::Dotted => {
            let mut runs = finite_runs(&s.points);
            // Always draw at least one (possibly empty) run, so that the
            // series still has a legend entry.
            let last = runs.pop().unwrap_or_default();
            for run in runs {
                draw_run(ctx, run, s.style, line, dash, gap).map_err(err)?;
            }
            draw_run(ctx, last, s.style, line, dash, gap).map_err(err)?
        }
    };
    if s.name.is_empty() {
        return Ok(false);
    }
    let anno = annotation.label(s.name.as_str());
    let (sample, radius) = (pens.sample, pens.radius);
    match s.style {
        LineStyle::Solid => {
            anno.legend(move |(lx, ly)| PathElement::new(vec![(lx, ly), (lx + sample, ly)], line));
        }
        LineStyle::Dashed => {
            anno.legend(move |(lx, ly)| {
                EmptyElement::at((lx, ly))
                    + PathElement::new(vec![(0, 0), (sample * 2 / 5, 0)], line)
                    + PathElement::new(vec![(sample * 3 / 5, 0), (sample, 0)], line)
            });
        }
        LineStyle::Dotted => {
            anno.legend(move |(lx, ly)| {
                let dot = |k: i32| {
                    PathElement::new(vec![(k * sample / 7, 0), ((k + 1) * sample / 7, 0)], line)
                };
                EmptyElement::at((lx, ly)) + dot(0) + dot(2) + dot(4) + dot(6)
            });
        }
        LineStyle::Points => {
            anno.legend(move |(lx, ly)| {
                Circle::new((lx + sample / 2, ly), radius, colour.filled())
            });
        }
    }
    Ok(true)
}

/// The legend box of the chart's named series, in the corner of `area`
/// it covers least of (the ranges `x` and `y`).
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Ctx<'a, DB>,
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    (x, y): ((f64, f64), (f64, f64)),
    scale: f64,
) -> Result<(), String> {
    let px = |v: f64| (v * scale).round() as u32;
    let (w, h) = area.dim_in_pixel();
    let plot_w = (f64::from(w) - 75.0 * scale - 24.0 * scale).max(1.0);
    let plot_h = (f64::from(h) - 90.0 * scale).max(1.0);
    let named: Vec<&Series2> = chart.series.iter().filter(|s| !s.name.is_empty()).collect();
    let longest = named
        .iter()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    // Legend box: sample + text (≈0.6 em per character) + padding, one
    // ≈1.4 em row per entry; as fractions of the plotting area.
    let box_w = ((40.0 + 0.6 * 14.0 * longest as f64) * scale / plot_w).min(1.0);
    let box_h = ((16.0 + 20.0 * named.len() as f64) * scale / plot_h).min(1.0);
    ctx.configure_series_labels()
        .position(legend_corner(&chart.series, x, y, (box_w, box_h)))
        .margin(px(8.0))
        .label_font((FAMILY, 14.0 * scale))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(|e| e.to_string())
}

/// The corner of the plotting area where a legend box of `size` (fractions
/// of the area) covers the fewest samples, lines sampled every 1 % of the
/// area; upper right, upper left, lower right, lower left on a tie.
fn legend_corner(
    series: &[Series2],
    x: (f64, f64),
    y: (f64, f64),
    size: (f64, f64),
) -> SeriesLabelPosition {
    let to_unit = |(px, py): (f64, f64)| ((px - x.0) / (x.1 - x.0), (py - y.0) / (y.1 - y.0));
    let mut samples = Vec::new();
    for s in series {
        for run in finite_runs(&s.points) {
            let unit: Vec<(f64, f64)> = run.into_iter().map(to_unit).collect();
            samples.push(unit[0]);
            if s.style == LineStyle::Points {
                samples.extend_from_slice(&unit[1..]);
                continue;
            }
            for pair in unit.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                let len = (b.0 - a.0).hypot(b.1 - a.1);
                let steps = (len / 0.01).ceil().clamp(1.0, 1000.0) as usize;
                samples.extend((1..=steps).map(|k| {
                    let t = k as f64 / steps as f64;
                    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
                }));
            }
        }
    }
    let (bw, bh) = size;
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - bw, 1.0),
            (1.0 - bh, 1.0),
        ),
        (SeriesLabelPosition::UpperLeft, (0.0, bw), (1.0 - bh, 1.0)),
        (SeriesLabelPosition::LowerRight, (1.0 - bw, 1.0), (0.0, bh)),
        (SeriesLabelPosition::LowerLeft, (0.0, bw), (0.0, bh)),
    ];
    let covered = |(u0, u1): (f64, f64), (v0, v1): (f64, f64)| {
        samples
            .iter()
            .filter(|(u, v)| (u0..=u1).contains(u) && (v0..=v1).contains(v))
            .count()
    };
    let mut best = SeriesLabelPosition::UpperRight;
    let mut best_count = usize::MAX;
    for (pos, us, vs) in corners {
        let n = covered(us, vs);
        if n < best_count {
            best = pos;
            best_count = n;
        }
    }
    best
}

type Ctx<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_run<'a, 'b, DB: DrawingBackend + 'a>(
    ctx: &'b mut Ctx<'a, DB>,
    run: Vec<(f64, f64)>,
    style: LineStyle,
    line: ShapeStyle,
    dash: i32,
    gap: i32,
) -> Result<&'b mut SeriesAnno<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    if style == LineStyle::Dashed {
        ctx.draw_series(DashedLineSeries::new(run, dash, gap, line))
    } else if style == LineStyle::Dotted {
        let short = (dash / 3).max(2);
        ctx.draw_series(DashedLineSeries::new(run, short, short, line))
    } else {
        ctx.draw_series(LineSeries::new(run, line))
    }
}

/// Render with `draw` into a white `size` RGB image and write it as PNG,
/// atomically.
pub(crate) fn render_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<(), OutputError> {
    let plot_error = |message: String| OutputError::Plot {
        path: path.to_path_buf(),
        message,
    };
    assert!(
        size.0 > 0 && size.1 > 0,
        "PNG size {size:?} must be positive"
    );
    register_font().map_err(plot_error)?;
    let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(e.to_string()))?;
        draw(&root).map_err(plot_error)?;
        root.present().map_err(|e| plot_error(e.to_string()))?;
    }
    write_atomic(path, |w| {
        let mut enc = png::Encoder::new(w, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(&rgb)?;
        writer.finish()?;
        Ok(())
    })
    .map_err(|e| OutputError::write(path, e))
}

/// Font and margin scale for a panel of `w × h` pixels (1 at 800 × 500).
fn scale_for(w: u32, h: u32) -> f64 {
    (f64::from(w) / 800.0)
        .min(f64::from(h) / 500.0)
        .clamp(0.5, 4.0)
}

/// Draw `chart` as a `size = (width, height)` PNG at `path`, with a legend
/// (for the named series), axis labels, and ranges fitted to the finite
/// data with a 5 % margin.
pub fn draw_line_chart(
    path: &Path,
    chart: &LineChart,
    size: (u32, u32),
) -> Result<(), OutputError> {
    let x = x_range(&[chart]);
    render_png(path, size, |root| {
        draw_chart(root, chart, x, &chart.x_label, scale_for(size.0, size.1))
    })
}

/// Draw `top` above `bottom` in one `size` PNG, both over the same x range
/// (the union of their data). The top panel's x-axis label is left out
/// when it repeats the bottom one's.
pub fn draw_two_panel(
    path: &Path,
    top: &LineChart,
    bottom: &LineChart,
    size: (u32, u32),
) -> Result<(), OutputError> {
    let x = x_range(&[top, bottom]);
    let scale = scale_for(size.0, size.1 / 2);
    render_png(path, size, |root| {
        let panels = root.split_evenly((2, 1));
        let top_label = if top.x_label == bottom.x_label {
            ""
        } else {
            top.x_label.as_str()
        };
        draw_chart(&panels[0], top, x, top_label, scale)?;
        draw_chart(&panels[1], bottom, x, &bottom.x_label, scale)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_range_adds_five_percent_and_handles_degenerate_data() {
        let (lo, hi) = padded_range([1.0, 3.0, f64::NAN].into_iter());
        assert!((lo - 0.9).abs() < 1e-12 && (hi - 3.1).abs() < 1e-12);
        assert_eq!(padded_range([2.0, 2.0].into_iter()), (1.9, 2.1));
        assert_eq!(padded_range([0.0].into_iter()), (-1.0, 1.0));
        assert_eq!(padded_range(std::iter::empty()), (0.0, 1.0));
    }

    #[test]
    fn legend_goes_to_the_emptiest_corner() {
        // A rising line leaves the upper left and lower right empty; the
        // upper left comes first among those.
        let rising = Series2::new("a", vec![(0.0, 0.0), (1.0, 1.0)], LineStyle::Solid, 0);
        let corner = legend_corner(&[rising], (0.0, 1.0), (0.0, 1.0), (0.3, 0.2));
        assert!(matches!(corner, SeriesLabelPosition::UpperLeft));
        let top = Series2::new("b", vec![(0.0, 0.95), (1.0, 0.95)], LineStyle::Dashed, 0);
        let corner = legend_corner(&[top], (0.0, 1.0), (0.0, 1.0), (0.3, 0.2));
        assert!(matches!(corner, SeriesLabelPosition::LowerRight));
    }

    #[test]
    fn finite_runs_break_at_nan() {
        let runs = finite_runs(&[(0.0, 0.0), (1.0, f64::NAN), (2.0, 1.0), (3.0, 2.0)]);
        assert_eq!(runs, vec![vec![(0.0, 0.0)], vec![(2.0, 1.0), (3.0, 2.0)]]);
    }
}
