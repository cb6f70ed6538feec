//! `wall_tractions_NNNN.png`: the wall tractions at one output time drawn
//! along the walls, as the seed's Figs 7–10, 12, 13 and 18 draw them.
//!
//! From every wall node a **thick** light-blue segment of length `k σ_n`
//! and a **thin** vermillion one of length `k τ` are drawn perpendicular to
//! the wall, **into the material** (along `−n`, `n` the node normal
//! pointing from the material into the wall), and the segments' tips are
//! joined (σ_n: thick dark blue; τ: thin vermillion, drawn last so that it
//! shows inside the larger σ_n diagram), so each quantity reads as a
//! diagram standing on its wall. The tractions averaged over bands of the
//! wall (`sigma_n_band`, where the file has them) are the thin black
//! outline beside the `σ_n` diagram. A negative value
//! (tension, or `τ` against the wall's tangent `t = (−n_y, n_x)`) points
//! out of the material instead, so the seed's change of direction of the
//! tangential traction near a corner shows as the thin diagram crossing the
//! wall. (`τ` is drawn perpendicular too, not along `t`: along `t` it would
//! lie on the wall line itself.) `k` is one scale for all output times of
//! the run — the largest `|σ_n|` or `|τ|` of the run is 15 % of the
//! picture's larger side — and the scale bar in the footer gives it in Pa.
//! The particles of the snapshot at that time, if there is one, are drawn
//! faint grey beneath.
//!
//! `wall_tractions.csv` does not hold the node normals, so they are derived
//! from the wall paths of `geometry.json` (or, for a wall missing there,
//! from the nodes themselves joined in the order of `s`): a node takes the
//! normal of the nearest segment of its wall's path; at a vertex where two
//! segments meet, a node the solver lists twice (a corner, one entry per
//! side, the edge arriving first when the boundary runs with the material
//! on its left) takes each segment's normal in turn, a node listed once the
//! normalised sum of both. A segment's normal points to the side where the
//! material is: the side of the mesh (`mesh.vtu`: where the third corner of
//! the triangles with an edge on the segment lies), else the side of the
//! particle of the first snapshot nearest to the segment (among those whose
//! projection falls on it), else the side of the bounding box's centre.

use std::path::Path;

use plotters::prelude::*;

use super::canvas::{draw_dots, draw_world, nice_below, time_text, WorldSpec};
use super::flow_pattern::draw_walls;
use super::view::View;
use crate::output::number::pa_text;
use crate::output::plot::FAMILY;
use crate::output::{OutputError, Point, TractionRow, TractionSnapshot, WallPath};

/// Thick segments and diagram: `σ_n`.
pub const SIGMA_COLOUR: RGBColor = RGBColor(0, 114, 178);
/// The thick `σ_n` segments from the wall to the outline.
pub const SIGMA_TINT: RGBColor = RGBColor(150, 195, 228);
/// Thin segments and diagram: `τ`.
pub const TAU_COLOUR: RGBColor = RGBColor(213, 94, 0);
const PARTICLE_GREY: RGBColor = RGBColor(215, 215, 215);
/// The footer strip: values, legend, scale bar.
pub const TRACTION_FOOTER: u32 = 64;
/// The largest traction of the run as a fraction of the picture's larger
/// side.
pub const DIAGRAM_FRACTION: f64 = 0.15;

/// A wall's path and the unit normal into the material of each segment.
#[derive(Clone, Debug)]
pub struct SidedWall {
    pub name: String,
    pub path: Vec<Point>,
    pub normals: Vec<Point>,
}

fn sub(a: Point, b: Point) -> Point {
    (a.0 - b.0, a.1 - b.1)
}

fn dot(a: Point, b: Point) -> f64 {
    a.0 * b.0 + a.1 * b.1
}

fn unit(a: Point) -> Option<Point> {
    let l = a.0.hypot(a.1);
    (l > 0.0 && l.is_finite()).then(|| (a.0 / l, a.1 / l))
}

/// Distance from `p` to segment `a b` and the parameter of the foot.
fn to_segment(p: Point, a: Point, b: Point) -> (f64, f64) {
    let d = sub(b, a);
    let len2 = dot(d, d);
    let s = if len2 > 0.0 {
        (dot(sub(p, a), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let foot = (a.0 + s * d.0, a.1 + s * d.1);
    let q = sub(p, foot);
    (q.0.hypot(q.1), s)
}

impl SidedWall {
    /// Orient each segment's normal toward the material (see the module
    /// documentation): `mesh` the triangles of `mesh.vtu` (may be empty),
    /// `particles` from the first snapshot, `centre` the bounding box's.
    pub fn new(wall: &WallPath, mesh: &[[Point; 3]], particles: &[Point], centre: Point) -> Self {
        let normals = wall
            .path
            .windows(2)
            .map(|ab| {
                let (a, b) = (ab[0], ab[1]);
                let Some(u) = unit(sub(b, a)) else {
                    return (0.0, 0.0);
                };
                let left = (-u.1, u.0);
                let len = dot(sub(b, a), u);
                let to_left = mesh_side(a, u, len, mesh)
                    .or_else(|| particle_side(a, u, len, particles))
                    .unwrap_or_else(|| dot(sub(centre, a), left) >= 0.0);
                if to_left {
                    left
                } else {
                    (-left.0, -left.1)
                }
            })
            .collect();
        SidedWall {
            name: wall.name.clone(),
            path: wall.path.clone(),
            normals,
        }
    }

    fn tolerance(&self) -> f64 {
        let length: f64 = self
            .path
            .windows(2)
            .map(|ab| sub(ab[1], ab[0]).0.hypot(sub(ab[1], ab[0]).1))
            .sum();
        1e-6 * length.max(1e-12)
    }

    /// At an inner vertex of the path: the normals of the segment before
    /// and of the segment after it.
    fn vertex_normals(&self, p: Point) -> Option<(Point, Point)> {
        let eps = self.tolerance();
        (1..self.path.len().saturating_sub(1))
            .find(|&k| {
                let d = sub(p, self.path[k]);
                d.0.hypot(d.1) <= eps
            })
            .map(|k| (self.normals[k - 1], self.normals[k]))
    }

    /// The normal into the material at `p` (a node of this wall).
    pub fn normal_at(&self, p: Point) -> Point {
        if self.normals.is_empty() {
            return (0.0, 0.0);
        }
        // At an inner vertex both segments' normals count.
        if let Some((a, b)) = self.vertex_normals(p) {
            return unit((a.0 + b.0, a.1 + b.1)).unwrap_or(b);
        }
        let mut best = (f64::INFINITY, 0);
        for (k, ab) in self.path.windows(2).enumerate() {
            let (d, _) = to_segment(p, ab[0], ab[1]);
            if d < best.0 {
                best = (d, k);
            }
        }
        self.normals[best.1]
    }

    /// The normals of the two entries the solver writes for a corner node
    /// at `p`, in its order: the edge arriving at the corner first when the
    /// boundary is run with the material on the left (counter-clockwise
    /// round the material), then the edge leaving it.
    pub fn corner_normals(&self, p: Point) -> Option<(Point, Point)> {
        let k = (1..self.path.len().saturating_sub(1)).find(|&k| {
            let d = sub(p, self.path[k]);
            d.0.hypot(d.1) <= self.tolerance()
        })?;
        let (before, after) = (self.normals[k - 1], self.normals[k]);
        // Along the boundary with the material on the left: d = (m_y, −m_x).
        let d_before = (before.1, -before.0);
        let arrives = dot(d_before, sub(self.path[k], self.path[k - 1])) > 0.0;
        Some(if arrives {
            (before, after)
        } else {
            (after, before)
        })
    }
}

/// Which side of the segment `a + s u`, `0 ≤ s ≤ len`, the mesh is on:
/// `Some(true)` for the left, by a vote of the triangles with an edge on
/// the segment (where their third corner lies); `None` without a vote or
/// on a tie (a partition has mesh on both sides).
fn mesh_side(a: Point, u: Point, len: f64, mesh: &[[Point; 3]]) -> Option<bool> {
    let tol = 1e-6 * len.max(1e-12);
    let left = (-u.1, u.0);
    let on = |p: Point| {
        let q = sub(p, a);
        let along = dot(q, u);
        dot(q, left).abs() <= tol && (-tol..=len + tol).contains(&along)
    };
    let (mut l, mut r) = (0usize, 0usize);
    for tri in mesh {
        let flags = tri.map(on);
        if flags.iter().filter(|f| **f).count() != 2 {
            continue;
        }
        let third = tri[flags.iter().position(|f| !f).expect("one corner off")];
        if dot(sub(third, a), left) > 0.0 {
            l += 1;
        } else {
            r += 1;
        }
    }
    (l != r).then_some(l > r)
}

/// Which side of the segment the nearest particle over it is on.
fn particle_side(a: Point, u: Point, len: f64, particles: &[Point]) -> Option<bool> {
    let left = (-u.1, u.0);
    let (mut near_left, mut near_right) = (f64::INFINITY, f64::INFINITY);
    for &p in particles {
        let q = sub(p, a);
        if !(0.0..=len).contains(&dot(q, u)) {
            continue;
        }
        let across = dot(q, left);
        if across > 0.0 {
            near_left = near_left.min(across);
        } else if across < 0.0 {
            near_right = near_right.min(-across);
        }
    }
    (near_left != near_right).then_some(near_left < near_right)
}

/// A node's diagram points: its base, the tips of its `σ_n` and `τ`
/// segments, and of its banded `σ_n` where the file has it.
pub(crate) type DiagramNode = (Point, Point, Point, Option<Point>);

/// The [`DiagramNode`]s of every row of `snap`, per wall in `s` order.
pub(crate) fn diagram_points(
    snap: &TractionSnapshot,
    walls: &[SidedWall],
    k: f64,
) -> Vec<Vec<DiagramNode>> {
    let mut out = Vec::new();
    for name in snap.walls() {
        let Some(wall) = walls.iter().find(|w| w.name == name) else {
            continue;
        };
        let rows = snap.rows_of(name);
        let mut nodes = Vec::with_capacity(rows.len());
        let mut i = 0;
        while i < rows.len() {
            let base = (rows[i].x, rows[i].y);
            let tip = |v: f64, m: Point| (base.0 + k * v * m.0, base.1 + k * v * m.1);
            // A corner node comes twice, one entry per side.
            let pair = rows
                .get(i + 1)
                .filter(|next| (next.x, next.y) == base)
                .and_then(|_| wall.corner_normals(base));
            let point = |r: &TractionRow, m: Point| {
                let band = r.sigma_n_band.map(|v| tip(v, m));
                (base, tip(r.sigma_n, m), tip(r.tau, m), band)
            };
            if let Some((first, second)) = pair {
                for (r, m) in [(rows[i], first), (rows[i + 1], second)] {
                    nodes.push(point(r, m));
                }
                i += 2;
            } else {
                nodes.push(point(rows[i], wall.normal_at(base)));
                i += 1;
            }
        }
        out.push(nodes);
    }
    out
}

/// Draw the tractions of `snap` along the walls into `path`.
/// `particles` are the snapshot's at that time (faint background), `k`
/// the run's scale in metres per pascal.
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw_wall_tractions(
    path: &Path,
    snap: &TractionSnapshot,
    walls: &[SidedWall],
    particles: Option<&[Point]>,
    view: &View,
    k: f64,
    run_max: f64,
    name: &str,
) -> Result<(), OutputError> {
    let title = super::title::title(
        name,
        &format!("wall tractions, t = {} s", time_text(snap.t)),
    );
    let spec = WorldSpec {
        title: &title,
        x_label: &view.axis_labels.0,
        y_label: &view.axis_labels.1,
        x: view.x,
        y: view.y,
        footer: TRACTION_FOOTER,
    };
    let diagrams = diagram_points(snap, walls, k);
    let (smax, tmax) = snap.rows.iter().fold((0.0f64, 0.0f64), |(s, t), r| {
        (s.max(r.sigma_n), t.max(r.tau.abs()))
    });
    let smax_band = snap
        .rows
        .iter()
        .filter_map(|r| r.sigma_n_band)
        .reduce(f64::max);
    draw_world(
        path,
        view.size(TRACTION_FOOTER),
        &spec,
        |root, ctx, frame, footer| {
            let err = |e: DrawingAreaErrorKind<_>| e.to_string();
            if let Some(ps) = particles {
                draw_dots(
                    root,
                    ctx,
                    ps.iter().map(|&p| (p, PARTICLE_GREY)),
                    super::canvas::dot_side(view.spacing, &frame),
                )?;
            }
            for nodes in &diagrams {
                let (sigma, tau): (Vec<_>, Vec<_>) =
                    nodes.iter().map(|&(_, s, t, _)| (s, t)).unzip();
                let band: Vec<Point> = nodes.iter().filter_map(|n| n.3).collect();
                // σ beneath: thick segments in a light tint (dense nodes
                // make them a band), its outline thick; then τ thin on top,
                // so the smaller diagram stays visible inside the larger.
                ctx.draw_series(
                    nodes.iter().map(|&(b, s, ..)| {
                        PathElement::new(vec![b, s], SIGMA_TINT.stroke_width(3))
                    }),
                )
                .map_err(err)?;
                ctx.draw_series(LineSeries::new(sigma, SIGMA_COLOUR.stroke_width(3)))
                    .map_err(err)?;
                ctx.draw_series(LineSeries::new(band, BLACK.stroke_width(1)))
                    .map_err(err)?;
                ctx.draw_series(
                    nodes.iter().map(|&(b, _, t, _)| {
                        PathElement::new(vec![b, t], TAU_COLOUR.stroke_width(1))
                    }),
                )
                .map_err(err)?;
                ctx.draw_series(LineSeries::new(tau, TAU_COLOUR.stroke_width(2)))
                    .map_err(err)?;
            }
            draw_walls(ctx, &view.geometry, snap.t)?;
            if let Some(footer) = footer {
                draw_footer(footer, (smax, tmax, smax_band), k * frame.px_per_m, run_max)?;
            }
            Ok(())
        },
    )
}

/// Values at this time, the legend and a scale bar of a round number of
/// pascals (`px_per_pa` pixels per pascal).
fn draw_footer(
    footer: &super::canvas::Root<'_>,
    (smax, tmax, smax_band): (f64, f64, Option<f64>),
    px_per_pa: f64,
    run_max: f64,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let style = TextStyle::from((FAMILY, 15.0).into_font()).color(&BLACK);
    let x0 = 16;
    footer
        .draw_text(
            &format!(
                "σ_max = {} Pa,  τ_max = {} Pa{}",
                pa_text(smax),
                pa_text(tmax),
                smax_band.map_or(String::new(), |b| format!(
                    ",  σ_max banded = {} Pa (thin black outline)",
                    pa_text(b)
                ))
            ),
            &style,
            (x0, 6),
        )
        .map_err(err)?;
    // Legend: a thick and a thin sample.
    let y = 44;
    footer
        .draw(&PathElement::new(
            vec![(x0, y), (x0 + 28, y)],
            SIGMA_COLOUR.stroke_width(3),
        ))
        .map_err(err)?;
    footer
        .draw_text("σ_n (compression)", &style, (x0 + 34, y - 9))
        .map_err(err)?;
    let x1 = x0 + 190;
    footer
        .draw(&PathElement::new(
            vec![(x1, y), (x1 + 28, y)],
            TAU_COLOUR.stroke_width(2),
        ))
        .map_err(err)?;
    footer
        .draw_text("τ, drawn into the material", &style, (x1 + 34, y - 9))
        .map_err(err)?;
    // Scale bar at the right.
    let (w, _) = footer.dim_in_pixel();
    if run_max > 0.0 && px_per_pa > 0.0 {
        let value = nice_below(0.5 * run_max);
        let len = (value * px_per_pa).round() as i32;
        let right = w as i32 - 24;
        let left = right - len;
        let yb = 44;
        let bar = BLACK.stroke_width(2);
        footer
            .draw(&PathElement::new(vec![(left, yb), (right, yb)], bar))
            .map_err(err)?;
        for x in [left, right] {
            footer
                .draw(&PathElement::new(vec![(x, yb - 5), (x, yb + 5)], bar))
                .map_err(err)?;
        }
        let label = format!("{} Pa", pa_text(value));
        let (tw, _) = footer.estimate_text_size(&label, &style).map_err(err)?;
        footer
            .draw_text(
                &label,
                &style,
                ((left + right) / 2 - tw as i32 / 2, yb - 26),
            )
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall(path: Vec<Point>) -> WallPath {
        WallPath {
            name: "w".into(),
            path,
            open_at: None,
        }
    }

    #[test]
    fn floor_normal_points_up_to_the_particles() {
        let w = SidedWall::new(
            &wall(vec![(0.0, 0.0), (1.0, 0.0)]),
            &[],
            &[(0.5, 0.7)],
            (0.5, -3.0),
        );
        assert_eq!(w.normal_at((0.3, 0.0)), (0.0, 1.0));
        // Without particles: toward the box centre.
        let w = SidedWall::new(&wall(vec![(1.0, 0.0), (0.0, 0.0)]), &[], &[], (0.5, -3.0));
        assert_eq!(w.normal_at((0.3, 0.0)), (0.0, -1.0));
    }

    #[test]
    fn corner_normal_bisects_and_the_nearer_material_wins() {
        // An L: vertical wall down, then the floor; material inside the
        // corner, more material far beyond the floor (across a gap).
        let w = SidedWall::new(
            &wall(vec![(1.0, 1.0), (1.0, 0.0), (0.0, 0.0)]),
            &[],
            &[(0.9, 0.5), (0.5, 0.05), (0.5, -0.9)],
            (0.0, 0.0),
        );
        assert_eq!(w.normal_at((1.0, 0.5)), (-1.0, 0.0));
        assert_eq!(w.normal_at((0.5, 0.0)), (0.0, 1.0));
        let c = w.normal_at((1.0, 0.0));
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((c.0 + h).abs() < 1e-12 && (c.1 - h).abs() < 1e-12, "{c:?}");
        // Counter-clockwise round the material the floor (0,0)→(1,0)
        // arrives at the corner before the wall going up.
        assert_eq!(
            w.corner_normals((1.0, 0.0)),
            Some(((0.0, 1.0), (-1.0, 0.0)))
        );
    }

    #[test]
    fn the_mesh_decides_the_side() {
        // Triangles below the floor only: the mesh is below, whatever the
        // particles say.
        let mesh = [
            [(0.0, 0.0), (0.5, 0.0), (0.2, -0.3)],
            [(0.5, 0.0), (1.0, 0.0), (0.7, -0.3)],
            [(0.0, 2.0), (1.0, 2.0), (0.5, 3.0)],
        ];
        let w = SidedWall::new(
            &wall(vec![(0.0, 0.0), (1.0, 0.0)]),
            &mesh,
            &[(0.5, 0.7)],
            (0.5, 1.0),
        );
        assert_eq!(w.normal_at((0.3, 0.0)), (-0.0, -1.0));
    }
}
