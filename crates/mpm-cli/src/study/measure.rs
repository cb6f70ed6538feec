//! What `mpm study` reads of one finished run folder: the figures its
//! scenario produces (from `summary.json` and `series.csv`) and its cost.

use std::path::Path;

use anyhow::{Context, Result};
use mpm_io::output::{read_csv, read_summary, RunLayout, SummaryFile};

/// A figure of a run: its column name, value, and whether the value is an
/// error by itself (the energy drift) rather than a figure to compare
/// with the reference's.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub name: String,
    pub value: f64,
    pub is_error: bool,
}

/// One run's figures and cost.
#[derive(Debug, Clone, Default)]
pub struct Measured {
    /// `completed`, `failed: <why>`, `interrupted`, or `missing`.
    pub status: String,
    pub figures: Vec<Figure>,
    pub particles: Option<u64>,
    pub steps: Option<u64>,
    pub dt: Option<f64>,
    pub particle_steps: Option<f64>,
    pub wall_s: Option<f64>,
    pub peak_memory_bytes: Option<u64>,
    pub threads: Option<u64>,
}

/// The output times at which the largest wall tractions are figures: the
/// scenario's reference times if it names some, else the last output
/// time; none without walls.
pub fn traction_times(s: &SummaryFile) -> Vec<f64> {
    let reference: Vec<f64> = s
        .reference
        .iter()
        .flat_map(|r| r.tractions.iter().map(|t| t.0))
        .collect();
    if !reference.is_empty() {
        return reference;
    }
    s.traction_max.last().map(|r| vec![r.t]).unwrap_or_default()
}

/// `max_t |E(t) − E(0)| / max_t (kinetic + strain energy)` from a
/// `series.csv`: the total energy's drift as a share of the mechanical
/// energy in play (free of the potential energy's datum). `None` without
/// the columns or with no energy in play.
fn energy_drift(series: &Path) -> Option<f64> {
    let (columns, rows) = read_csv(series).ok()?;
    let col = |name: &str| columns.iter().position(|c| c == name);
    let (ke, se, te) = (
        col("kinetic_energy")?,
        col("strain_energy")?,
        col("total_energy")?,
    );
    let e0 = rows.first()?[te];
    let scale = rows.iter().map(|r| r[ke] + r[se]).fold(0.0, f64::max);
    let drift = rows.iter().map(|r| (r[te] - e0).abs()).fold(0.0, f64::max);
    (scale > 0.0).then_some(drift / scale)
}

/// The particle-steps of a run (from the rate and the stepping time in
/// summaries older than the `particle_steps` field).
pub fn particle_steps(s: &SummaryFile) -> Option<f64> {
    s.particle_steps
        .or_else(|| Some(s.particle_steps_per_s? * s.step_wall_s?))
}

/// The mean period of the centre of mass's oscillation from a
/// `series.csv`: along the axis its velocity swings most, the time between
/// its downward zero crossings (interpolated; a crossing counts once the
/// velocity has been above a tenth of its amplitude, so noise about zero
/// is none), averaged over all of them (the vibrating bar's period).
/// `None` with fewer than two crossings.
fn period(series: &Path) -> Option<f64> {
    let (columns, rows) = read_csv(series).ok()?;
    let col = |name: &str| columns.iter().position(|c| c == name);
    let t = col("t")?;
    let amplitude = |j: usize| rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
    let (vx, vy) = (col("vcom_x")?, col("vcom_y")?);
    let v = if amplitude(vx) >= amplitude(vy) {
        vx
    } else {
        vy
    };
    let armed_above = 0.1 * amplitude(v);
    let mut crossings = Vec::new();
    let mut armed = false;
    for pair in rows.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        armed |= a[v] > armed_above;
        if armed && a[v] > 0.0 && b[v] <= 0.0 {
            crossings.push(a[t] + (b[t] - a[t]) * a[v] / (a[v] - b[v]));
            armed = false;
        }
    }
    let n = crossings.len();
    (n >= 2).then(|| (crossings[n - 1] - crossings[0]) / (n - 1) as f64)
}

/// The mean vertical stress σ_yy of the last particle snapshot over the
/// particles that started within a twentieth of the body's height of its
/// mid-height (matched by id to the first snapshot): the self-weight
/// column's figure, `−ρ g H / 2` at rest (the check of
/// `crates/mpm-io/tests/verification.rs`). `None` without two snapshots
/// with ids, or with no stress there.
fn sigma_yy_mid(files: &RunLayout) -> Option<f64> {
    let last = (1..)
        .take_while(|&k| files.particles_vtu(k).is_file())
        .last()?;
    let first = mpm_io::output::read_particles_vtu(&files.particles_vtu(0)).ok()?;
    let end = mpm_io::output::read_particles_vtu(&files.particles_vtu(last)).ok()?;
    let ys = first.positions.iter().map(|p| p.y);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let (mid, band) = (0.5 * (lo + hi), 0.05 * (hi - lo));
    let start: std::collections::HashMap<u32, f64> = first
        .id
        .iter()
        .zip(&first.positions)
        .map(|(&i, p)| (i, p.y))
        .collect();
    let picked: Vec<f64> = (0..end.id.len())
        .filter(|&i| {
            start
                .get(&end.id[i])
                .is_some_and(|y| (y - mid).abs() < band)
        })
        .map(|i| end.stress[i].yy)
        .collect();
    let mean = picked.iter().sum::<f64>() / picked.len() as f64;
    (!picked.is_empty() && mean != 0.0).then_some(mean)
}

/// The figures and cost of the run in `dir`, `σ_max`/`τ_max` at `times`
/// (each at the nearest output time, if the run got there). A folder
/// without a summary is `missing`.
pub fn measure(dir: &Path, times: &[f64]) -> Result<Measured> {
    let files = RunLayout::new(dir);
    let path = files.summary_json();
    if !path.is_file() {
        return Ok(Measured {
            status: "missing".into(),
            ..Default::default()
        });
    }
    let s = read_summary(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let status = match (s.completed, s.interrupted, &s.error) {
        (Some(true), ..) => "completed".to_string(),
        (_, Some(true), _) => "interrupted".into(),
        (_, _, Some(e)) => format!("failed: {e}"),
        _ => "stopped".into(),
    };
    let mut figures = Vec::new();
    let mut push = |name: String, value: Option<f64>, is_error: bool| {
        if let Some(value) = value.filter(|v| v.is_finite()) {
            figures.push(Figure {
                name,
                value,
                is_error,
            });
        }
    };
    push("flow_rate".into(), s.flow_rate_mean, false);
    for &t in times.iter().filter(|&&t| s.reached(t)) {
        let row = mpm_io::report::nearest(&s.traction_max, t);
        let label = mpm_io::output::number::tick_label(t);
        push(
            format!("sigma_max@{label}"),
            row.map(|r| r.sigma_max),
            false,
        );
        push(format!("tau_max@{label}"), row.map(|r| r.tau_max), false);
    }
    // Only while the mass stays (no outlet, no source, no lost particle):
    // otherwise the energy leaves or enters with it.
    let kept = matches!((s.mass_initial, s.mass_final), (Some(a), Some(b)) if (a - b).abs() <= 1e-9 * a.abs());
    if kept {
        push("period".into(), period(&files.series_csv()), false);
        push(
            "energy_drift".into(),
            energy_drift(&files.series_csv()),
            true,
        );
        push("sigma_yy_mid".into(), sigma_yy_mid(&files), false);
    }
    Ok(Measured {
        status,
        figures,
        particles: s.particles,
        steps: s.steps,
        dt: s.dt,
        particle_steps: particle_steps(&s),
        wall_s: s.wall_s,
        peak_memory_bytes: s.peak_memory_bytes,
        threads: s.threads,
    })
}

/// The reference's summary for [`traction_times`] and its [`Measured`]:
/// `path` is a run folder or its `summary.json`.
pub fn reference_dir(path: &Path) -> Result<&Path> {
    let dir = if path.is_file() {
        path.parent().unwrap_or(Path::new("."))
    } else {
        path
    };
    anyhow::ensure!(
        RunLayout::new(dir).summary_json().is_file(),
        "--reference {}: no summary.json there (give a run folder or its summary.json)",
        path.display()
    );
    Ok(dir)
}

/// The summary of the run in `dir`, if it has one.
pub fn summary_of(dir: &Path) -> Option<SummaryFile> {
    read_summary(&RunLayout::new(dir).summary_json()).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigma_yy_mid_averages_the_band_by_initial_height() {
        use mpm_constitutive::Sym3;
        use mpm_core::Vec2;
        use mpm_io::output::{write_particles_vtu, ParticleFrame};
        let dir = std::env::temp_dir().join(format!("mpm-study-syy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files = RunLayout::new(&dir);
        // Eleven particles at y = 0, 0.2, …, 2 (mid-height 1, band ±0.1);
        // by the last frame they have moved and are listed in reverse, so
        // only the ids say which started at mid-height.
        let write = |k: usize, ys: &[f64], ids: &[u32], syy: &[f64]| {
            let n = ys.len();
            let positions: Vec<Vec2> = ys.iter().map(|&y| Vec2::new(0.0, y)).collect();
            let stress: Vec<Sym3> = syy.iter().map(|&s| Sym3::new(0.0, s, 0.0, 0.0)).collect();
            let (zero, ones) = (vec![Vec2::new(0.0, 0.0); n], vec![1.0; n]);
            let frame = ParticleFrame {
                positions: &positions,
                velocities: &zero,
                stress: &stress,
                material_id: &vec![0; n],
                layer_id: &vec![0; n],
                id: ids,
                mass: &ones,
                volume: &ones,
            };
            write_particles_vtu(&files.particles_vtu(k), &frame).unwrap();
        };
        let ids: Vec<u32> = (0..11).collect();
        let ys: Vec<f64> = (0..11).map(|i| 0.2 * i as f64).collect();
        write(0, &ys, &ids, &[0.0; 11]);
        let rev_ids: Vec<u32> = ids.iter().rev().copied().collect();
        let moved: Vec<f64> = ys.iter().rev().map(|y| y - 0.3).collect();
        let syy: Vec<f64> = rev_ids.iter().map(|&i| -100.0 * i as f64).collect();
        write(1, &moved, &rev_ids, &syy);
        // Particle 5 (y = 1 at the start) alone lies in the band.
        assert_eq!(sigma_yy_mid(&files), Some(-500.0));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_period_from_the_crossings_past_noise() {
        let dir = std::env::temp_dir().join(format!("mpm-study-period-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("series.csv");
        let mut text = String::from("t,vcom_x,vcom_y\n");
        for k in 0..=400 {
            let t = k as f64 * 0.05;
            // Period 4 s along x, noise about zero along y.
            let vx = (std::f64::consts::TAU * t / 4.0).cos();
            let vy = 1e-3 * if k % 2 == 0 { 1.0 } else { -1.0 };
            text += &format!("{t},{vx},{vy}\n");
        }
        std::fs::write(&path, text).unwrap();
        let p = period(&path).unwrap();
        assert!((p - 4.0).abs() < 1e-3, "period {p}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
