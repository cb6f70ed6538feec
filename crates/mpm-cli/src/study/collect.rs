//! Gathering a sweep's finished runs into one table: each run's figures,
//! their error against the reference, and the cost; written as
//! `study.csv` and `study.md` (and the figures, [`super::plot`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use mpm_io::output::number::{format_f64, tick_label};
use mpm_io::output::write_atomic_bytes;

use super::measure::{
    measure, particle_steps, reference_dir, summary_of, traction_times, Measured,
};
use super::sweep::{StudyDir, Sweep, Variant};

/// The run the errors are measured against.
#[derive(Debug, Clone)]
pub enum Reference {
    /// A run of the sweep (its index).
    Run(usize),
    /// A separate run folder.
    Dir(PathBuf),
}

/// The table of a sweep.
pub struct Table {
    pub sweep: Sweep,
    pub rows: Vec<(Variant, Measured)>,
    pub reference: Reference,
    pub reference_figures: Measured,
    /// [`Sweep::base_values`].
    pub base: Vec<String>,
    /// The figure columns, in order.
    pub columns: Vec<(String, bool)>,
}

/// The index of the finest of a key's values: the one whose runs took the
/// most particle-steps on average (`costs`, one per value: a finer mesh,
/// a smaller step, more particles per element all cost more), the later
/// one of equals; the last listed when the costs are within 10 % of each
/// other (a scheme, a law, a FLIP share: their costs differ only by what
/// the runs did) or not all known.
fn finest(costs: &[Option<f64>]) -> usize {
    let last = costs.len().saturating_sub(1);
    let Some(c) = costs.iter().copied().collect::<Option<Vec<f64>>>() else {
        return last;
    };
    let (lo, hi) = c
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    if hi <= 1.1 * lo {
        return last;
    }
    (0..c.len())
        .max_by(|&a, &b| c[a].total_cmp(&c[b]))
        .unwrap_or(last)
}

impl Sweep {
    /// The values the reference run has (or, with a separate reference,
    /// the values the error lines of [`super::plot`] go through): each
    /// key's finest ([`finest`], from the runs' `particle_steps`, one per
    /// variant) for `finest` and a separate run, or its last listed for
    /// `last`.
    pub fn base_values(&self, particle_steps: &[Option<f64>]) -> Vec<String> {
        self.vary
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let k = if self.reference == "last" {
                    v.values.len() - 1
                } else {
                    let mean_cost = |value: &String| {
                        let c: Option<Vec<f64>> = self
                            .variants
                            .iter()
                            .zip(particle_steps)
                            .filter(|(r, _)| &r.values[k] == value)
                            .map(|(_, c)| *c)
                            .collect();
                        c.map(|c| c.iter().sum::<f64>() / c.len().max(1) as f64)
                    };
                    finest(&v.values.iter().map(mean_cost).collect::<Vec<_>>())
                };
                v.values[k].clone()
            })
            .collect()
    }

    fn resolve_reference(&self, base: &[String]) -> Result<Reference> {
        if self.reference == "finest" || self.reference == "last" {
            let k = self
                .variants
                .iter()
                .position(|v| v.values == base)
                .context("the reference run is not among the sweep's runs")?;
            return Ok(Reference::Run(k));
        }
        Ok(Reference::Dir(
            reference_dir(Path::new(&self.reference))?.to_path_buf(),
        ))
    }
}

/// `|f − r| / |r|`, or `|f − r|` when `r` is zero.
fn relative(f: f64, r: f64) -> f64 {
    if r == 0.0 {
        (f - r).abs()
    } else {
        (f - r).abs() / r.abs()
    }
}

impl Table {
    /// Measure every run of `sweep` in `dir`.
    pub fn gather(sweep: Sweep, dir: &StudyDir) -> Result<Table> {
        // The sweep's reference is one of its runs: its σ/τ times first.
        let summaries: Vec<_> = sweep
            .variants
            .iter()
            .map(|v| summary_of(&dir.run(&v.slug)))
            .collect();
        let costs: Vec<Option<f64>> = summaries
            .iter()
            .map(|s| particle_steps(s.as_ref().filter(|s| s.completed == Some(true))?))
            .collect();
        let base = sweep.base_values(&costs);
        let reference = sweep.resolve_reference(&base)?;
        let reference_path = match &reference {
            Reference::Run(k) => dir.run(&sweep.variants[*k].slug),
            Reference::Dir(p) => p.clone(),
        };
        let times = summary_of(&reference_path)
            .map(|s| traction_times(&s))
            .unwrap_or_default();
        let reference_figures = measure(&reference_path, &times)?;
        let mut rows = Vec::new();
        for v in &sweep.variants {
            rows.push((v.clone(), measure(&dir.run(&v.slug), &times)?));
        }
        let mut columns: Vec<(String, bool)> = Vec::new();
        for f in rows
            .iter()
            .flat_map(|(_, m)| &m.figures)
            .chain(&reference_figures.figures)
        {
            if !columns.iter().any(|(n, _)| n == &f.name) {
                columns.push((f.name.clone(), f.is_error));
            }
        }
        Ok(Table {
            sweep,
            rows,
            reference,
            reference_figures,
            base,
            columns,
        })
    }

    /// The value of figure `name` in `m`.
    fn figure(m: &Measured, name: &str) -> Option<f64> {
        m.figures.iter().find(|f| f.name == name).map(|f| f.value)
    }

    /// The error of figure `name` (of `is_error` kind) of `m`.
    pub fn error(&self, m: &Measured, name: &str, is_error: bool) -> Option<f64> {
        let f = Self::figure(m, name)?;
        if is_error {
            return Some(f);
        }
        Some(relative(f, Self::figure(&self.reference_figures, name)?))
    }

    /// What the reference is, in words.
    pub fn reference_text(&self) -> String {
        match &self.reference {
            Reference::Run(k) => format!(
                "the run {} ({} value of each key)",
                self.sweep.variants[*k].slug,
                if self.sweep.reference == "last" {
                    "the last listed"
                } else {
                    "the finest"
                }
            ),
            Reference::Dir(p) => format!("the run in {}", p.display()),
        }
    }

    /// `study.csv`: one row per run, full-precision numbers, empty fields
    /// for what a run lacks.
    pub fn csv(&self) -> String {
        let quote = |s: &str| {
            if s.contains([',', '"', '\n']) {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s.to_string()
            }
        };
        let mut header: Vec<String> = vec!["run".into()];
        header.extend(self.sweep.vary.iter().map(|v| quote(&v.key)));
        header.push("status".into());
        for (name, is_error) in &self.columns {
            header.push(name.clone());
            if !is_error {
                header.push(format!("error_{name}"));
            }
        }
        header.extend(
            [
                "particles",
                "steps",
                "dt",
                "particle_steps",
                "wall_s",
                "peak_memory_bytes",
                "threads",
            ]
            .map(String::from),
        );
        let mut out = header.join(",") + "\n";
        let num = |v: Option<f64>| v.map(format_f64).unwrap_or_default();
        let int = |v: Option<u64>| v.map(|v| v.to_string()).unwrap_or_default();
        for (v, m) in &self.rows {
            let mut row: Vec<String> = vec![v.slug.clone()];
            row.extend(v.values.iter().map(|x| quote(x)));
            row.push(quote(&m.status));
            for (name, is_error) in &self.columns {
                row.push(num(Self::figure(m, name)));
                if !is_error {
                    row.push(num(self.error(m, name, false)));
                }
            }
            row.extend([
                int(m.particles),
                int(m.steps),
                num(m.dt),
                num(m.particle_steps),
                num(m.wall_s),
                int(m.peak_memory_bytes),
                int(m.threads),
            ]);
            out += &(row.join(",") + "\n");
        }
        out
    }

    /// `study.md`: the table for people, with the figures below it.
    pub fn markdown(&self, pngs: &[String]) -> String {
        let mut md = format!("# Study of {}\n\n", self.sweep.scenario.display());
        for v in &self.sweep.vary {
            let _ = writeln!(md, "- varied `{}`: {}", v.key, v.values.join(" · "));
        }
        let _ = writeln!(
            md,
            "- reference: {}\n- error: |figure − reference| / |reference| \
             (`energy_drift` = max |E(t) − E(0)| / max (kinetic + strain energy) is an error by itself)\n\
             - cost: particle-steps, wall time and the peak resident memory of the run's process\n",
            self.reference_text()
        );
        let num = |v: Option<f64>| v.map_or("—".into(), tick_label);
        let mut head = vec!["run".to_string()];
        head.extend(self.sweep.vary.iter().map(|v| format!("`{}`", v.key)));
        for (name, is_error) in &self.columns {
            head.push(name.clone());
            if !is_error {
                head.push("error".into());
            }
        }
        head.extend(["particle-steps", "wall (s)", "peak memory", "status"].map(String::from));
        let _ = writeln!(md, "| {} |", head.join(" | "));
        let _ = writeln!(md, "|{}", "---|".repeat(head.len()));
        for (k, (v, m)) in self.rows.iter().enumerate() {
            let is_ref = matches!(self.reference, Reference::Run(r) if r == k);
            let mut row = vec![format!("{}{}", k + 1, if is_ref { " (ref.)" } else { "" })];
            row.extend(v.values.iter().map(|x| format!("`{x}`")));
            for (name, is_error) in &self.columns {
                row.push(num(Self::figure(m, name)));
                if !is_error {
                    row.push(num(self.error(m, name, false)));
                }
            }
            row.push(num(m.particle_steps));
            row.push(num(m.wall_s));
            row.push(
                m.peak_memory_bytes
                    .map_or("—".into(), |b| mpm_io::cost::bytes(b as f64)),
            );
            row.push(m.status.clone());
            let _ = writeln!(md, "| {} |", row.join(" | "));
        }
        if !pngs.is_empty() {
            md.push('\n');
            for p in pngs {
                let _ = writeln!(md, "![{p}]({p})");
            }
        }
        md
    }
}

/// Gather the runs of the study in `dir` and write `study.csv`, `study.md`
/// and the figures; returns the table.
pub fn write_all(dir: &StudyDir) -> Result<Table> {
    let sweep = Sweep::load(dir)?;
    let table = Table::gather(sweep, dir)?;
    let pngs = super::plot::draw(&table, &dir.0)?;
    let write = |name: &str, text: String| -> Result<()> {
        let path = dir.0.join(name);
        write_atomic_bytes(&path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))
    };
    write("study.csv", table.csv())?;
    write("study.md", table.markdown(&pngs))?;
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_finest_value_is_the_costliest_or_the_last() {
        assert_eq!(finest(&[Some(1.0), Some(4.0), Some(2.0)]), 1);
        assert_eq!(finest(&[Some(4.0), Some(4.0), Some(2.0)]), 1);
        assert_eq!(finest(&[Some(3.0), Some(3.0)]), 1);
        assert_eq!(finest(&[Some(3.1), Some(3.0)]), 1);
        assert_eq!(finest(&[Some(3.0), None, Some(1.0)]), 2);
    }
}
