//! The pictures of a run, redrawn from the files in its folder (so they can
//! be drawn again, or for a run that was interrupted, without running
//! anything): [`draw_all`].
//!
//! | file | shows | needs |
//! |---|---|---|
//! | `flow_rate.png` | the discharge rate against time, with Beverloo's rate, the reference's and the run's mean as labelled dashed lines ([`flow_rate`]) | `series.csv` with `flow_rate`, and an outlet (`geometry.json`) or a mean flow rate (`summary.json`) |
//! | `flow_pattern_panels.png` | up to six snapshots side by side, as `flow_pattern_NNNN.png` draws each: those nearest the reference's traction times when it has them (the seed's filling figure), else spread over the run ([`flow_pattern::panel_frames`]) | `particles.pvd` and at least two of its `.vtu` files |
//! | `compare_tractions.png` | only with `mpm plot RUN_DIR --compare OTHER_DIR`: the two runs' last tractions over each other against the arc length, σ_n thick, τ thin, this run solid, the other dashed ([`compare_tractions`]) | both folders' `wall_tractions.csv` |
//! | `wall_loads.png` | a silo with inserts or partitions: the material's vertical (solid) and horizontal (dashed) force on each against time, the filled and discharge peaks in the legend ([`wall_loads`]) | `series.csv` with the `{wall}_fy` columns, `summary.json`'s `wall_loads` |
//! | `flow_mode.png` | a silo the design view describes: the wall-to-axis ratio of the vertical velocity at the hopper's middle, the transition and the lower bin against time, the mass-flow threshold dashed, the simulated mode and the chart's in the title ([`flow_mode`]) | `flow_mode.csv`, `summary.json`'s `flow_mode` |
//! | `mass_balance.png` | a run with sources: the mass released against time, and where it is (in the mesh, discharged, removed) ([`mass_balance`]) | `series.csv` with the `_model` mass columns |
//! | `flow_pattern_NNNN.png` | snapshot `NNNN`: particles as dots coloured by layer, walls thick black, open gates and the outlet dashed grey, equal scale ([`flow_pattern`]) | `particles.pvd` and its `.vtu` files |
//! | `wall_tractions_NNNN.png` | the `NNNN`-th output time's `σ_n` (thick) and `τ` (thin) drawn along the walls, into the material, with a scale bar in Pa ([`wall_tractions`]) | `wall_tractions.csv` (walls from `geometry.json`, else from the nodes; sides from `mesh.vtu`) |
//! | `wall_tractions_profile_NNNN.png` | `σ_n` and `τ` against the arc length along each wall ([`traction_profile`]) | `wall_tractions.csv` |
//! | `design_loads_NNNN.png` | the computed `σ_n` and `|τ|` on the bin's walls against depth over EN 1991-4's filling (solid) and discharge (dotted) pressures and Janssen's (dashed) ([`design_loads`]) | `design_loads.json` (a silo the code describes), `wall_tractions.csv` |
//! | `mobilised_NNNN.png` | `σ_h/σ_v` near the walls and `τ/σ_n` on them against depth, with the code's `K` and `μ` ([`design_loads`]) | as above, and the particle snapshot at that time for `σ_h/σ_v` |
//!
//! A figure whose inputs are absent is skipped, not an error; a file that
//! is there but malformed is an error naming it. Snapshots are drawn in
//! parallel on rayon's pool. The axis titles come from `geometry.json`,
//! else from `summary.json`, else are `x (m)` and `y (m)`; the flow-rate
//! unit from `summary.json` (none when it has none).
//!
//! This module (and everything else that draws PNG) is compiled with the
//! crate's `figures` feature only, so that a library user of `mpm-io` who
//! reads and writes run files does not build plotters.

pub mod canvas;
pub mod compare_tractions;
pub mod design_loads;
pub mod error;
pub mod flow_mode;
pub mod flow_pattern;
pub mod flow_rate;
pub mod mass_balance;
pub(crate) mod title;
pub mod traction_profile;
pub(crate) mod view;
pub mod wall_loads;
pub mod wall_tractions;

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::output::{
    read_geometry, read_mesh_vtu, read_particles_vtu, read_pvd, read_series_column, read_summary,
    read_tractions, same_time, GeometryFile, OutputError, Point, PvdEntry, RunLayout, SummaryFile,
    TractionSnapshot, TractionTable, WallPath,
};
use canvas::{extent, pad};
use view::View;
use wall_tractions::{diagram_points, SidedWall, DIAGRAM_FRACTION};

pub use canvas::world_image_size as equal_scale_image_size;
pub use compare_tractions::{draw_compare_tractions, COMPARE_SIZE};
pub use design_loads::DESIGN_SIZE;
pub use error::FigureError;
pub use flow_rate::FLOW_RATE_SIZE;
pub use mass_balance::MASS_BALANCE_SIZE;
pub use traction_profile::PROFILE_SIZE;
pub use wall_tractions::TRACTION_FOOTER;

/// The axis titles a run's files give: `geometry.json`'s, else
/// `summary.json`'s, else `x (m)` and `y (m)` (older run folders have
/// neither).
fn axis_labels(geometry: Option<&GeometryFile>, summary: &SummaryFile) -> (String, String) {
    geometry
        .and_then(|g| g.axis_labels.clone())
        .or_else(|| summary.axis_labels.clone())
        .unwrap_or_else(|| ("x (m)".into(), "y (m)".into()))
}

/// Walls named in the tractions but missing from the geometry, with their
/// nodes (in the order of `s`) as the path.
fn walls_from_nodes(snapshots: &[TractionSnapshot], known: &[WallPath]) -> Vec<WallPath> {
    let mut out: Vec<WallPath> = Vec::new();
    for snap in snapshots {
        for name in snap.walls() {
            if known.iter().chain(&out).any(|w| w.name == name) {
                continue;
            }
            out.push(WallPath {
                name: name.to_string(),
                path: snap.rows_of(name).iter().map(|r| (r.x, r.y)).collect(),
                open_at: None,
            });
        }
    }
    out
}

/// `path` if the file is there.
fn input(path: PathBuf) -> Option<PathBuf> {
    path.is_file().then_some(path)
}

/// Redraw every figure of the run in `run_dir` from its files (see the
/// module documentation for which), overwriting earlier ones. Returns the
/// files written, sorted.
pub fn draw_all(run_dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let layout = RunLayout::new(run_dir);
    let Inputs {
        summary,
        geometry,
        pvd,
        tractions,
        name,
        axis_labels,
    } = Inputs::read(run_dir, &layout)?;
    let has_outlet =
        geometry.as_ref().is_some_and(|g| g.outlet.is_some()) || summary.flow_rate_mean.is_some();
    let mut written = draw_time_series(&layout, &summary, has_outlet, &name)?;
    // The particle frames there are, with their output numbers.
    let frames: Vec<Frame> = pvd
        .into_iter()
        .enumerate()
        .filter_map(|(i, e)| {
            let p = run_dir.join(&e.file);
            p.is_file().then_some((i, e, p))
        })
        .collect();
    let first: Option<Vec<Point>> = match frames.first() {
        Some((_, _, p)) => Some(
            read_particles_vtu(p)?
                .positions
                .iter()
                .map(|v| (v.x, v.y))
                .collect(),
        ),
        None => None,
    };
    let particles0 = first.as_deref().unwrap_or(&[]);
    let Some((view, centre)) = scene_view(geometry, &tractions, particles0, axis_labels) else {
        written.sort();
        return Ok(written);
    };
    let walls = WallFigures::new(&layout, &tractions, &view, particles0, centre)?;
    written.extend(draw_snapshots(
        &layout, &frames, &tractions, &view, &walls, &name,
    )?);
    if let Some(path) = draw_panels(&layout, &frames, &summary, &view, &name)? {
        written.push(path);
    }
    written.extend(draw_design(run_dir, &layout, &name)?);
    written.sort();
    Ok(written)
}

/// A particle frame of a run: its number among the outputs, its entry in
/// `particles.pvd`, its file.
type Frame = (usize, PvdEntry, PathBuf);

/// What the figures read of a run folder: each file if it is there.
struct Inputs {
    summary: SummaryFile,
    geometry: Option<GeometryFile>,
    pvd: Vec<PvdEntry>,
    tractions: TractionTable,
    /// The run's name for the titles: the summary's, else the folder's.
    name: String,
    axis_labels: (String, String),
}

impl Inputs {
    fn read(run_dir: &Path, layout: &RunLayout) -> Result<Inputs, FigureError> {
        let summary = input(layout.summary_json())
            .map(|p| read_summary(&p))
            .transpose()?
            .unwrap_or_default();
        let geometry = input(layout.geometry_json())
            .map(|p| read_geometry(&p))
            .transpose()?;
        let pvd = input(layout.particles_pvd())
            .map(|p| read_pvd(&p))
            .transpose()?
            .unwrap_or_default();
        let tractions = input(layout.wall_tractions_csv())
            .map(|p| read_tractions(&p))
            .transpose()?
            .unwrap_or_default();
        let name = summary
            .name
            .clone()
            .filter(|n| !n.is_empty())
            .or_else(|| {
                run_dir
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
            })
            .unwrap_or_else(|| "run".into());
        let axis_labels = axis_labels(geometry.as_ref(), &summary);
        Ok(Inputs {
            summary,
            geometry,
            pvd,
            tractions,
            name,
            axis_labels,
        })
    }
}

/// The figures of the time series: the flow rate (with an outlet), the
/// loads on inserts and partitions, the flow mode, the mass balance of a
/// run with sources.
fn draw_time_series(
    layout: &RunLayout,
    summary: &SummaryFile,
    has_outlet: bool,
    name: &str,
) -> Result<Vec<PathBuf>, FigureError> {
    let mut written = Vec::new();
    let series = input(layout.series_csv());
    if let (true, Some(series)) = (has_outlet, &series) {
        if let Some(rate) = read_series_column(series, "flow_rate")? {
            let path = layout.flow_rate_png();
            let mut outlets = Vec::new();
            for k in 0..summary.outlets.len() {
                let [_, column] = crate::outlet_flow::columns(k);
                outlets.extend(read_series_column(series, &column)?);
            }
            flow_rate::draw_flow_rate(&path, &rate, &outlets, summary, name)?;
            written.push(path);
        }
    }
    if let Some(series) = &series {
        let path = layout.wall_loads_png();
        if !summary.wall_loads.is_empty()
            && wall_loads::draw_wall_loads(&path, series, &summary.wall_loads, name)?
        {
            written.push(path);
        }
    }
    if let (Some(csv), Some(flow)) = (input(layout.flow_mode_csv()), &summary.flow_mode) {
        let path = layout.flow_mode_png();
        flow_mode::draw_flow_mode(&path, &csv, flow, name)?;
        written.push(path);
    }
    if let Some(series) = &series {
        if let Some(masses) = mass_balance::MassSeries::read(series)? {
            if masses.has_releases() {
                let unit = match summary.kinematics.as_deref() {
                    Some(k) if k.to_ascii_lowercase().contains("axi") => "kg",
                    _ => "kg/m",
                };
                let path = layout.mass_balance_png();
                mass_balance::draw_mass_balance(&path, &masses, unit, name)?;
                written.push(path);
            }
        }
    }
    Ok(written)
}

/// The view of the scene: the walls (the geometry's, completed from the
/// tractions' nodes), the box shown (the geometry's, else the first
/// frame's particles and the walls), the particle spacing; and the box's
/// centre. `None`: nothing to show.
fn scene_view(
    geometry: Option<GeometryFile>,
    tractions: &TractionTable,
    particles0: &[Point],
    axis_labels: (String, String),
) -> Option<(View, Point)> {
    let mut geometry = geometry.unwrap_or_default();
    let extra = walls_from_nodes(&tractions.snapshots, &geometry.walls);
    geometry.walls.extend(extra);
    let ((x0, x1), (y0, y1)) = geometry
        .bounding_box
        .map(|(a, b)| ((a.0, b.0), (a.1, b.1)))
        .or_else(|| {
            extent(
                particles0
                    .iter()
                    .copied()
                    .chain(geometry.walls.iter().flat_map(|w| w.path.iter().copied())),
            )
        })?;
    let scene_pts = [(x0, y0), (x1, y1)]
        .into_iter()
        .chain(geometry.walls.iter().flat_map(|w| w.path.iter().copied()))
        .chain(
            geometry
                .outlet_boxes()
                .into_iter()
                .flat_map(|(a, b)| [a, b]),
        );
    let (bx, by) = extent(scene_pts).expect("the scene has corners");
    let (vx, vy) = pad(bx, by, 0.03);
    let spacing = match extent(particles0.iter().copied()) {
        Some((px, py)) if particles0.len() > 1 => {
            let area = (px.1 - px.0).max(0.0) * (py.1 - py.0).max(0.0);
            (area / particles0.len() as f64).sqrt()
        }
        _ => 0.0,
    };
    let spacing = if spacing > 0.0 {
        spacing
    } else {
        (vx.1 - vx.0).max(vy.1 - vy.0) / 200.0
    };
    let view = View {
        geometry,
        axis_labels,
        x: vx,
        y: vy,
        spacing,
    };
    Some((view, (0.5 * (x0 + x1), 0.5 * (y0 + y1))))
}

/// What the traction figures of every output time share: the walls with
/// their sides, one scale for the whole run, a box that holds every
/// diagram.
struct WallFigures {
    sided: Vec<SidedWall>,
    /// Metres of diagram per pascal.
    k: f64,
    /// The largest `|σ_n|` or `|τ|` of the run (Pa).
    run_max: f64,
    view: View,
}

impl WallFigures {
    fn new(
        layout: &RunLayout,
        tractions: &TractionTable,
        view: &View,
        particles0: &[Point],
        centre: Point,
    ) -> Result<WallFigures, FigureError> {
        let mesh = if view.geometry.walls.is_empty() {
            Vec::new()
        } else {
            input(layout.mesh_vtu())
                .map(|p| read_mesh_vtu(&p))
                .transpose()?
                .unwrap_or_default()
        };
        let sided: Vec<SidedWall> = view
            .geometry
            .walls
            .iter()
            .map(|w| SidedWall::new(w, &mesh, particles0, centre))
            .collect();
        let (vx, vy) = (view.x, view.y);
        let (smax, tmax) = tractions.max_abs();
        let run_max = smax.max(tmax);
        let k = if run_max > 0.0 {
            DIAGRAM_FRACTION * (vx.1 - vx.0).max(vy.1 - vy.0) / run_max
        } else {
            0.0
        };
        let tips = tractions.snapshots.iter().flat_map(|s| {
            diagram_points(s, &sided, k)
                .into_iter()
                .flatten()
                .flat_map(|(_, a, b, _)| [a, b])
        });
        let view = match extent(tips.chain([(vx.0, vy.0), (vx.1, vy.1)])) {
            Some((tx, ty)) => {
                let (tx, ty) = pad(tx, ty, 0.02);
                View {
                    x: tx,
                    y: ty,
                    ..view.clone()
                }
            }
            None => view.clone(),
        };
        Ok(WallFigures {
            sided,
            k,
            run_max,
            view,
        })
    }

    /// The tractions of output time `j` along the walls (over `particles`
    /// if given) and against the arc length.
    fn draw(
        &self,
        layout: &RunLayout,
        tractions: &TractionTable,
        j: usize,
        particles: Option<&[Point]>,
        name: &str,
    ) -> Result<Vec<PathBuf>, FigureError> {
        let snap = &tractions.snapshots[j];
        let diagram = layout.wall_tractions_png(j);
        wall_tractions::draw_wall_tractions(
            &diagram,
            snap,
            &self.sided,
            particles,
            &self.view,
            self.k,
            self.run_max,
            name,
        )?;
        let profile = layout.wall_tractions_profile_png(j);
        traction_profile::draw_traction_profile(&profile, snap, name)?;
        Ok(vec![diagram, profile])
    }
}

/// The figures of every output: each frame's flow pattern, and the
/// tractions at the same time over its particles; the tractions of the
/// output times without a frame alone. In parallel.
fn draw_snapshots(
    layout: &RunLayout,
    frames: &[Frame],
    tractions: &TractionTable,
    view: &View,
    walls: &WallFigures,
    name: &str,
) -> Result<Vec<PathBuf>, FigureError> {
    let matched: Vec<Option<usize>> = frames
        .iter()
        .map(|(_, e, _)| tractions.snapshots.iter().position(|s| same_time(s.t, e.t)))
        .collect();
    let per_frame: Vec<Result<Vec<PathBuf>, FigureError>> = frames
        .par_iter()
        .zip(matched.par_iter())
        .map(|((i, e, p), j)| {
            let frame = read_particles_vtu(p)?;
            let path = layout.flow_pattern_png(RunLayout::frame_number(&e.file).unwrap_or(*i));
            flow_pattern::draw_flow_pattern(&path, &frame, e.t, view, name)?;
            let mut out = vec![path];
            if let Some(j) = *j {
                let pts: Vec<Point> = frame.positions.iter().map(|v| (v.x, v.y)).collect();
                out.extend(walls.draw(layout, tractions, j, Some(&pts), name)?);
            }
            Ok(out)
        })
        .collect();
    let rest: Vec<usize> = (0..tractions.snapshots.len())
        .filter(|j| !matched.contains(&Some(*j)))
        .collect();
    let per_time: Vec<Result<Vec<PathBuf>, FigureError>> = rest
        .par_iter()
        .map(|&j| walls.draw(layout, tractions, j, None, name))
        .collect();
    let mut written = Vec::new();
    for r in per_frame.into_iter().chain(per_time) {
        written.extend(r?);
    }
    Ok(written)
}

/// Up to six frames side by side (those nearest the reference's traction
/// times, else spread over the run), if there are two or more.
fn draw_panels(
    layout: &RunLayout,
    frames: &[Frame],
    summary: &SummaryFile,
    view: &View,
    name: &str,
) -> Result<Option<PathBuf>, FigureError> {
    if frames.len() < 2 {
        return Ok(None);
    }
    let times: Vec<f64> = frames.iter().map(|(_, e, _)| e.t).collect();
    let wanted: Vec<f64> = summary
        .reference
        .as_ref()
        .map(|r| r.tractions.iter().map(|x| x.0).collect())
        .unwrap_or_default();
    let chosen = flow_pattern::panel_frames(&times, &wanted)
        .into_par_iter()
        .map(|i| Ok((frames[i].1.t, read_particles_vtu(&frames[i].2)?)))
        .collect::<Result<Vec<_>, OutputError>>()?;
    let panels: Vec<_> = chosen.iter().map(|(t, f)| (*t, f)).collect();
    let path = layout.flow_pattern_panels_png();
    flow_pattern::draw_flow_pattern_panels(&path, &panels, view, name)?;
    Ok(Some(path))
}

/// The design view's figures of every output time, if the run has a silo
/// the code describes ([`design_loads`]).
fn draw_design(
    run_dir: &Path,
    layout: &RunLayout,
    name: &str,
) -> Result<Vec<PathBuf>, FigureError> {
    let crate::design_run::Design::Run(run) = crate::design_run::load(run_dir)? else {
        return Ok(Vec::new());
    };
    let per_time: Vec<Result<Vec<PathBuf>, FigureError>> = (0..run.tractions.snapshots.len())
        .into_par_iter()
        .map(|j| {
            let snap = &run.tractions.snapshots[j];
            let loads = layout.design_loads_png(j);
            design_loads::draw_design_loads(&loads, &run, snap, name)?;
            let frame = run
                .frames
                .iter()
                .find(|f| same_time(f.0, snap.t))
                .map(|(_, p)| read_particles_vtu(p))
                .transpose()?;
            let particles = frame.as_ref().map(|f| {
                let pos: Vec<Point> = f.positions.iter().map(|v| (v.x, v.y)).collect();
                let stress: Vec<[f64; 2]> = f.stress.iter().map(|s| [s.xx, s.yy]).collect();
                (pos, stress)
            });
            let mobilised = layout.mobilised_png(j);
            design_loads::draw_mobilised(
                &mobilised,
                &run,
                snap,
                particles
                    .as_ref()
                    .map(|(p, s)| (p.as_slice(), s.as_slice())),
                name,
            )?;
            Ok(vec![loads, mobilised])
        })
        .collect();
    let mut out = Vec::new();
    for r in per_time {
        out.extend(r?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_labels_come_from_the_geometry_then_the_summary() {
        let labels = |x: &str| Some((x.to_string(), "y (m)".to_string()));
        let geometry = GeometryFile {
            axis_labels: labels("r (m)"),
            ..Default::default()
        };
        let summary = SummaryFile {
            axis_labels: labels("s (m)"),
            ..Default::default()
        };
        let first = |l: (String, String)| l.0;
        assert_eq!(first(axis_labels(Some(&geometry), &summary)), "r (m)");
        let old = GeometryFile::default();
        assert_eq!(first(axis_labels(Some(&old), &summary)), "s (m)");
        assert_eq!(first(axis_labels(None, &summary)), "s (m)");
        assert_eq!(
            axis_labels(None, &SummaryFile::default()),
            ("x (m)".to_string(), "y (m)".to_string())
        );
    }
}
