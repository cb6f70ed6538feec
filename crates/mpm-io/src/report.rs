//! `report.md`: a run compared with its reference figures, in Markdown,
//! from the run folder's `summary.json` (and the PNGs beside it): the run's
//! state and cost, its mass balance, its mean flow rate against Beverloo's
//! and the reference's, and its largest wall tractions against the
//! reference's at the reference's times (each matched to the nearest output
//! time), and with a silo the design view (EN 1991-4's pressures beside
//! the tractions, [`crate::design_report`]). Fields missing from the
//! summary show as "—". Drawing the PNGs
//! is not the report's part: it lists those it finds, so it needs no
//! `figures` feature.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::output::number::{pa_text, tick_label};
use crate::output::{
    read_summary, write_atomic_bytes, MassFiguresFile, OutputError, ReferenceFile, RunLayout,
    SummaryFile, TractionMaxRow,
};

/// What can go wrong writing a report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("no summary.json in {}: is it a run folder?", .0.display())]
    NoSummary(PathBuf),
    #[error(transparent)]
    Read(#[from] OutputError),
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// A number for a table: four significant digits, "—" when absent.
fn num(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => tick_label(v),
        Some(v) => format!("{v}"),
        None => "—".into(),
    }
}

/// Pascals: whole numbers from 100 Pa up.
fn pa(v: Option<f64>) -> String {
    v.map_or("—".into(), pa_text)
}

/// `a / b` to three decimals, "—" when either is missing or `b` is zero.
fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 && a.is_finite() && b.is_finite() => {
            format!("{:.3}", a / b)
        }
        _ => "—".into(),
    }
}

/// The output time nearest to `t` (also `mpm study`'s figures at the
/// reference's times).
pub fn nearest(rows: &[TractionMaxRow], t: f64) -> Option<&TractionMaxRow> {
    rows.iter()
        .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
}

/// The mass balance: of the model, and of the whole silo when the model is
/// part of it ([`crate::conventions`]);
/// then the run's warnings.
fn mass_balance(md: &mut String, s: &SummaryFile) {
    let f = s.factor();
    let (m, w) = (s.model_figures(), s.whole_figures());
    type Figure = fn(&MassFiguresFile) -> Option<f64>;
    let rows: [(&str, Figure); 4] = [
        ("initial", |x| x.mass_initial),
        ("final", |x| x.mass_final),
        ("discharged", |x| x.mass_discharged),
        ("removed (lost particles)", |x| x.mass_removed),
    ];
    // What the sources released, of the model and of the whole silo.
    let released = s.mass_balance.map_or(0.0, |b| b.released);
    let balance =
        |x: &MassFiguresFile, added: f64| match (x.mass_initial, x.mass_final, x.mass_discharged) {
            (Some(m0), Some(m1), Some(d)) => {
                Some(m0 + added - m1 - d - x.mass_removed.unwrap_or(0.0))
            }
            _ => None,
        };
    let share = |b: Option<f64>| match (b, m.mass_initial) {
        (Some(b), Some(m0)) if m0 != 0.0 => format!(" ({:.2e} of initial)", b / m0),
        _ => String::new(),
    };
    let _ = writeln!(md, "## Mass balance\n");
    let whole = f != 1.0;
    if whole {
        let _ = writeln!(
            md,
            "The model is part of the silo: its figures times {} (the outlet's symmetry factor) are the whole silo's.\n\n| | model (kg) | whole silo (kg) |\n|---|---|---|",
            tick_label(f)
        );
    } else {
        let _ = writeln!(md, "| | kg |\n|---|---|");
    }
    for (name, pick) in rows {
        let (a, b) = (pick(&m), pick(&w));
        if name.starts_with("removed") && a.is_none_or(|r| r == 0.0) {
            continue;
        }
        if whole {
            let _ = writeln!(md, "| {name} | {} | {} |", num(a), num(b));
        } else {
            let _ = writeln!(md, "| {name} | {} |", num(a));
        }
        if name == "initial" && released > 0.0 {
            if whole {
                let (a, b) = (Some(released), Some(f * released));
                let _ = writeln!(md, "| released by the sources | {} | {} |", num(a), num(b));
            } else {
                let _ = writeln!(md, "| released by the sources | {} |", num(Some(released)));
            }
        }
    }
    let (bm, bw) = (balance(&m, released), balance(&w, f * released));
    if bm.is_some() {
        let label = if released > 0.0 {
            "initial + released − final − discharged − removed"
        } else {
            "initial − final − discharged − removed"
        };
        if whole {
            let _ = writeln!(md, "| {label} | {}{} | {} |", num(bm), share(bm), num(bw));
        } else {
            let _ = writeln!(md, "| {label} | {}{} |", num(bm), share(bm));
        }
    }
    md.push('\n');
    for warning in &s.warnings {
        let _ = writeln!(md, "**Warning:** {warning}\n");
    }
}

/// The loads on inserts and partitions: each component's largest in the
/// filled silo and in discharge ([`crate::wall_loads`]).
fn wall_loads(md: &mut String, s: &SummaryFile) {
    if s.wall_loads.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "## Loads on inserts and partitions\n\nThe material's force on each (y up, x to the right). Filled: the last row up to the gate's opening, or without a gate the mean over the rows before mass is discharged (dated at the last); discharge: the largest magnitude, with its sign, from the first mass discharged on:\n\n| wall | component | filled | at t (s) | discharge | at t (s) | discharge / filled |\n|---|---|---|---|---|---|---|"
    );
    for w in &s.wall_loads {
        let parts = [("vertical", Some(w.vertical)), ("horizontal", w.horizontal)];
        for (what, peaks) in parts {
            let Some(p) = peaks else {
                let _ = writeln!(
                    md,
                    "| {} | {what} | 0 by symmetry (a ring) | | | | |",
                    w.wall
                );
                continue;
            };
            let force = |x: Option<crate::wall_loads::Peak>| {
                x.map_or("—".into(), |x| {
                    format!("{} {}", num(Some(x.force)), w.unit)
                })
            };
            let _ = writeln!(
                md,
                "| {} | {what} | {} | {} | {} | {} | {} |",
                w.wall,
                force(p.filling),
                num(p.filling.map(|x| x.t)),
                force(p.discharge),
                num(p.discharge.map(|x| x.t)),
                p.ratio().map_or("—".into(), |r| format!("{r:.3}")),
            );
        }
    }
    md.push('\n');
}

/// The Markdown report of the run whose `summary.json` is `s`.
pub fn render(s: &SummaryFile, figures: &[String]) -> String {
    render_with(s, "", figures)
}

/// [`render`] with `design` (the design view's Markdown,
/// [`crate::design_report::design_section`]) before the figures.
pub fn render_with(s: &SummaryFile, design: &str, figures: &[String]) -> String {
    let mut md = String::new();
    status(&mut md, s);
    run_table(&mut md, s);
    mass_balance(&mut md, s);
    let reference = s.reference.clone().unwrap_or_default();
    flow_rate(&mut md, s, &reference);
    let _ = writeln!(md, "## Wall tractions\n");
    if !reference.tractions.is_empty() {
        reference_tractions(&mut md, s, &reference);
    }
    run_tractions(&mut md, s);
    wall_loads(&mut md, s);
    // The flow mode and the hopper on the chart (issue 36, item 2).
    if let Some(f) = &s.flow_mode {
        crate::flow_mode::report_section(&mut md, f);
    }
    md.push_str(design);
    figure_list(&mut md, figures);
    md
}

/// The title and whether the run completed.
fn status(md: &mut String, s: &SummaryFile) {
    let name = s
        .name
        .as_deref()
        .filter(|n| !n.is_empty())
        .unwrap_or("(unnamed scenario)");
    let _ = writeln!(md, "# Run report: {name}\n");
    match (s.completed, &s.error) {
        (Some(true), _) => {
            let _ = writeln!(md, "**Completed** at t = {} s.\n", num(s.t_end));
        }
        (_, Some(e)) => {
            let _ = writeln!(md, "**Stopped early** at t = {} s: {e}\n", num(s.t_end));
        }
        (Some(false), None) => {
            let _ = writeln!(md, "**Stopped early** at t = {} s.\n", num(s.t_end));
        }
        (None, None) => {
            let _ = writeln!(md, "Completion unknown (not in summary.json).\n");
        }
    }
}

/// The run's size, time and cost.
fn run_table(md: &mut String, s: &SummaryFile) {
    let _ = writeln!(md, "## Run\n\n| | |\n|---|---|");
    let u = |v: Option<u64>| v.map_or("—".to_string(), |v| v.to_string());
    let _ = writeln!(
        md,
        "| kinematics | {} |",
        s.kinematics.as_deref().unwrap_or("—")
    );
    let _ = writeln!(
        md,
        "| particles | {} (at the end: {}) |",
        u(s.particles),
        u(s.particles_final)
    );
    let _ = writeln!(md, "| steps | {} (Δt = {} s) |", u(s.steps), num(s.dt));
    let _ = writeln!(md, "| time reached | {} s |", num(s.t_end));
    let _ = writeln!(
        md,
        "| wall time | {} s (stepping: {} s) |",
        num(s.wall_s),
        num(s.step_wall_s)
    );
    let _ = writeln!(md, "| particle-steps/s | {} |", num(s.particle_steps_per_s));
    let _ = writeln!(md, "| threads | {} |", u(s.threads));
    if let Some(i) = &s.initial_state {
        let _ = writeln!(md, "| initial state | {} |", i.describe());
    }
    let _ = writeln!(md);
}

/// What the reference is called in the tables.
fn source_of(reference: &ReferenceFile) -> &str {
    reference.source.as_deref().unwrap_or("reference")
}

/// The mean flow rate against Beverloo's and the reference's.
fn flow_rate(md: &mut String, s: &SummaryFile, reference: &ReferenceFile) {
    let unit = s.unit().unwrap_or("—").to_string();
    let source = source_of(reference);
    let _ = writeln!(md, "## Flow rate\n");
    if s.flow_rate_mean.is_none() && s.beverloo.is_none() && reference.flow_rate.is_none() {
        let _ = writeln!(md, "No outlet: no flow rate.\n");
        return;
    }
    let _ = writeln!(
        md,
        "| | {unit} | run / this |\n|---|---|---|\n| run (mean) | {} | |",
        num(s.flow_rate_mean)
    );
    let _ = writeln!(
        md,
        "| Beverloo | {} | {} |",
        num(s.beverloo),
        ratio(s.flow_rate_mean, s.beverloo)
    );
    if reference.flow_rate.is_some() {
        let _ = writeln!(
            md,
            "| {source} | {} | {} |",
            num(reference.flow_rate),
            ratio(s.flow_rate_mean, reference.flow_rate)
        );
    }
    md.push('\n');
}

/// Which of a row's tractions a table compares: σ_max and τ_max.
type Pick = fn(&TractionMaxRow) -> Option<f64>;

/// The largest wall tractions at the reference's times against the
/// reference's: over every wall node, and away from corners and wall ends
/// where the summary has those.
fn reference_tractions(md: &mut String, s: &SummaryFile, reference: &ReferenceFile) {
    let source = source_of(reference);
    let _ = writeln!(
        md,
        "Largest wall tractions (Pa, σ compression positive) at the times of {source}, \
         each at the nearest output time of the run:\n"
    );
    let all: (Pick, Pick) = (|r| Some(r.sigma_max), |r| Some(r.tau_max));
    let interior: (Pick, Pick) = (|r| r.sigma_max_interior, |r| r.tau_max_interior);
    let has_interior = s
        .traction_max
        .iter()
        .any(|r| r.sigma_max_interior.is_some());
    // A reference time after the time the run reached is not compared.
    let missed: Vec<String> = reference
        .tractions
        .iter()
        .filter(|r| !s.reached(r.0))
        .map(|r| num(Some(r.0)))
        .collect();
    if !missed.is_empty() {
        let _ = writeln!(
            md,
            "The run reached t = {} s only: the reference's time{} {} s {} left out of the ratios.\n",
            num(s.t_end),
            if missed.len() > 1 { "s" } else { "" },
            missed.join(", "),
            if missed.len() > 1 { "are" } else { "is" },
        );
    }
    reference_table(md, s, reference, "every wall node", all);
    if has_interior {
        reference_table(
            md,
            s,
            reference,
            "the wall nodes away from corners and wall ends",
            interior,
        );
    }
}

/// One table of [`reference_tractions`]: over `title`, the run's
/// tractions picked by `sigma` and `tau_of`.
fn reference_table(
    md: &mut String,
    s: &SummaryFile,
    reference: &ReferenceFile,
    title: &str,
    (sigma, tau_of): (Pick, Pick),
) {
    let _ = writeln!(
        md,
        "Over {title}:\n\n| t ref (s) | t run (s) | σ_max run | σ_max ref | σ ratio | τ_max run | τ_max ref | τ ratio |\n|---|---|---|---|---|---|---|---|"
    );
    for &(t, sig, tau) in &reference.tractions {
        if !s.reached(t) {
            let _ = writeln!(
                md,
                "| {} | not reached | — | {} | — | — | {} | — |",
                num(Some(t)),
                pa(Some(sig)),
                pa(Some(tau)),
            );
            continue;
        }
        let run = nearest(&s.traction_max, t);
        let (rs, rt) = (run.and_then(sigma), run.and_then(tau_of));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            num(Some(t)),
            num(run.map(|r| r.t)),
            pa(rs),
            pa(Some(sig)),
            ratio(rs, Some(sig)),
            pa(rt),
            pa(Some(tau)),
            ratio(rt, Some(tau)),
        );
    }
    md.push('\n');
}

/// The run's largest wall tractions at each output (and banded, where
/// the summary has them).
fn run_tractions(md: &mut String, s: &SummaryFile) {
    if s.traction_max.is_empty() {
        let _ = writeln!(md, "No walls: no wall tractions.\n");
        return;
    }
    let banded = s.traction_max.iter().any(|r| r.sigma_max_band.is_some());
    let band = match s.traction_band {
        Some(b) if banded => format!(
            "; banded: averaged over {} m of wall, as a wall panel feels them",
            tick_label(b)
        ),
        _ => String::new(),
    };
    let _ = writeln!(
        md,
        "Largest wall tractions of the run at each output (Pa; interior: away from corners and wall ends{band}):\n\n| t (s) | σ_max | τ_max | σ_max interior | τ_max interior |{}\n|---|---|---|---|---|{}",
        if banded { " σ_max banded | τ_max banded |" } else { "" },
        if banded { "---|---|" } else { "" },
    );
    for r in &s.traction_max {
        let _ = write!(
            md,
            "| {} | {} | {} | {} | {} |",
            num(Some(r.t)),
            pa(Some(r.sigma_max)),
            pa(Some(r.tau_max)),
            pa(r.sigma_max_interior),
            pa(r.tau_max_interior)
        );
        if banded {
            let _ = write!(md, " {} | {} |", pa(r.sigma_max_band), pa(r.tau_max_band));
        }
        md.push('\n');
    }
    md.push('\n');
}

/// The PNGs of the run folder, as images.
fn figure_list(md: &mut String, figures: &[String]) {
    if figures.is_empty() {
        return;
    }
    let _ = writeln!(md, "## Figures\n");
    for f in figures {
        let _ = writeln!(md, "![{f}]({f})");
    }
    md.push('\n');
}

/// Write `report.md` into `run_dir` (atomically) and return its text.
pub fn report(run_dir: &Path) -> Result<String, ReportError> {
    let layout = RunLayout::new(run_dir);
    let path = layout.summary_json();
    if !path.is_file() {
        return Err(ReportError::NoSummary(run_dir.to_path_buf()));
    }
    let summary = read_summary(&path)?;
    let mut figures: Vec<String> = std::fs::read_dir(run_dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".png") && !n.starts_with('.'))
                .collect()
        })
        .unwrap_or_default();
    figures.sort();
    // A silo's sections: its outlets (if several or off the axis), then
    // the design view.
    let design = crate::outlets_report::outlets_section(run_dir, &summary)?
        + &crate::design_report::design_section(run_dir)?;
    let md = render_with(&summary, &design, &figures);
    let out = layout.report_md();
    write_atomic_bytes(&out, md.as_bytes()).map_err(|source| ReportError::Write {
        path: out.clone(),
        source,
    })?;
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_fields_show_as_dashes_and_ratios_use_the_nearest_time() {
        let s = SummaryFile {
            name: Some("silo".into()),
            completed: Some(true),
            traction_max: vec![
                TractionMaxRow {
                    t: 0.0,
                    sigma_max: 100.0,
                    tau_max: 10.0,
                    sigma_max_interior: None,
                    tau_max_interior: None,
                    sigma_max_band: None,
                    tau_max_band: None,
                },
                TractionMaxRow {
                    t: 0.49,
                    sigma_max: 200.0,
                    tau_max: 30.0,
                    sigma_max_interior: Some(150.0),
                    tau_max_interior: Some(15.0),
                    sigma_max_band: Some(120.0),
                    tau_max_band: Some(12.0),
                },
            ],
            traction_band: Some(0.04),
            reference: Some(ReferenceFile {
                source: Some("seed".into()),
                flow_rate: Some(1000.0),
                tractions: vec![(0.5, 400.0, 60.0)],
            }),
            ..Default::default()
        };
        let md = render(&s, &[]);
        assert!(
            md.contains("| 0.5 | 0.49 | 200 | 400 | 0.500 | 30 | 60 | 0.500 |"),
            "{md}"
        );
        assert!(
            md.contains("| 0.5 | 0.49 | 150 | 400 | 0.375 | 15 | 60 | 0.250 |"),
            "{md}"
        );
        assert!(md.contains("| 0 | 100 | 10 | — | — | — | — |"), "{md}");
        assert!(
            md.contains("| 0.49 | 200 | 30 | 150 | 15 | 120 | 12 |"),
            "{md}"
        );
        assert!(md.contains("banded: averaged over 0.04 m of wall"), "{md}");
        assert!(md.contains("| run (mean) | — | |"), "{md}");
        assert!(md.contains("| seed | 1000 | — |"), "{md}");
        assert!(md.contains("| particles | — (at the end: —) |"), "{md}");
    }

    #[test]
    fn reference_times_the_run_never_reached_are_said_and_left_out_of_the_ratios() {
        let row = |t: f64, sigma_max: f64| TractionMaxRow {
            t,
            sigma_max,
            tau_max: 0.1 * sigma_max,
            sigma_max_interior: None,
            tau_max_interior: None,
            sigma_max_band: None,
            tau_max_band: None,
        };
        let s = SummaryFile {
            completed: Some(false),
            error: Some("interrupted at step 40, t = 0.600000 s".into()),
            t_end: Some(0.6),
            traction_max: vec![row(0.0, 100.0), row(0.5, 200.0), row(0.6, 210.0)],
            reference: Some(ReferenceFile {
                source: Some("seed".into()),
                flow_rate: None,
                tractions: vec![(0.5, 400.0, 40.0), (1.5, 800.0, 80.0), (2.0, 900.0, 90.0)],
            }),
            ..Default::default()
        };
        let md = render(&s, &[]);
        assert!(
            md.contains("The run reached t = 0.6 s only: the reference's times 1.5, 2 s are left out of the ratios."),
            "{md}"
        );
        assert!(md.contains("| 0.5 | 0.5 | 200 | 400 | 0.500 |"), "{md}");
        // Not compared with the last output (0.6 s), as before.
        assert!(
            md.contains("| 1.5 | not reached | — | 800 | — | — | 80 | — |"),
            "{md}"
        );
        assert!(md.contains("| 2 | not reached | — | 900 |"), "{md}");
        assert!(!md.contains("| 1.5 | 0.6 |"), "{md}");
    }

    #[test]
    fn a_half_models_balance_is_given_in_both_conventions_and_closes_in_each() {
        let model = MassFiguresFile {
            mass_initial: Some(100.0),
            mass_final: Some(60.0),
            mass_removed: Some(0.0),
            mass_discharged: Some(40.0),
            flow_rate_mean: Some(5.0),
        };
        let whole = MassFiguresFile {
            mass_initial: Some(200.0),
            mass_final: Some(120.0),
            mass_removed: Some(0.0),
            mass_discharged: Some(80.0),
            flow_rate_mean: Some(10.0),
        };
        let s = SummaryFile {
            symmetry_factor: Some(2.0),
            mass_initial: Some(100.0),
            mass_final: Some(60.0),
            mass_removed: Some(0.0),
            mass_discharged: Some(80.0),
            model: Some(model),
            whole: Some(whole),
            warnings: vec!["something left".into()],
            ..Default::default()
        };
        let md = render(&s, &[]);
        assert!(md.contains("| | model (kg) | whole silo (kg) |"), "{md}");
        assert!(md.contains("| initial | 100 | 200 |"), "{md}");
        assert!(md.contains("| discharged | 40 | 80 |"), "{md}");
        assert!(
            md.contains("| initial − final − discharged − removed | 0 (0.00e0 of initial) | 0 |"),
            "{md}"
        );
        assert!(md.contains("**Warning:** something left"), "{md}");
        // An older summary (no `model`, `whole`): the same table from its
        // fields.
        let old = SummaryFile {
            model: None,
            whole: None,
            ..s
        };
        assert_eq!(render(&old, &[]), md);
    }

    /// A filling run: nothing at first, 4 200 kg released, all of it in
    /// the silo at the end. The balance counts what the sources released
    /// (it read −4 200 kg before).
    #[test]
    fn released_mass_enters_the_balance() {
        let s = SummaryFile {
            mass_initial: Some(0.0),
            mass_final: Some(4200.0),
            mass_removed: Some(0.0),
            mass_discharged: Some(0.0),
            mass_balance: Some(crate::output::summary_read::MassBalanceFile { released: 4200.0 }),
            ..Default::default()
        };
        let md = render(&s, &[]);
        assert!(md.contains("| released by the sources | 4200 |"), "{md}");
        assert!(
            md.contains("| initial + released − final − discharged − removed | 0 |"),
            "{md}"
        );
    }

    #[test]
    fn the_loads_on_inserts_are_tabled_filled_against_discharge() {
        use crate::wall_loads::{Peak, Peaks, WallLoad};
        let s = SummaryFile {
            wall_loads: vec![WallLoad {
                wall: "insert0".into(),
                unit: "N".into(),
                vertical: Peaks {
                    filling: Some(Peak {
                        t: 0.005,
                        force: -100.0,
                    }),
                    discharge: Some(Peak {
                        t: 1.6,
                        force: -150.0,
                    }),
                },
                horizontal: None,
            }],
            ..Default::default()
        };
        let md = render(&s, &[]);
        assert!(md.contains("## Loads on inserts and partitions"), "{md}");
        assert!(
            md.contains("| insert0 | vertical | -100 N | 0.005 | -150 N | 1.6 | 1.500 |"),
            "{md}"
        );
        assert!(
            md.contains("| insert0 | horizontal | 0 by symmetry"),
            "{md}"
        );
        assert!(!render(&SummaryFile::default(), &[]).contains("Loads on inserts"));
    }
}
