//! `mass_balance.png`, for a run that releases material (sources): the mass
//! released so far against time, with where it is — in the mesh (the silo
//! and the portions still falling), discharged through an outlet, removed
//! where it left the mesh elsewhere — all of the model (`series.csv`'s
//! `_model` columns). The released mass is their sum, the balance
//! docs/architecture.md states (`mass + mass_removed + mass_discharged`
//! is what was supplied), so the figure shows the bookkeeping itself.

use std::path::Path;

use super::error::FigureError;
use crate::output::{draw_line_chart, read_series_column, LineChart, LineStyle, Series2};

/// The size of `mass_balance.png`.
pub const MASS_BALANCE_SIZE: (u32, u32) = (900, 560);

/// The series of a mass balance: `(t, kg)` samples of each part.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MassSeries {
    pub in_mesh: Vec<(f64, f64)>,
    pub discharged: Vec<(f64, f64)>,
    pub removed: Vec<(f64, f64)>,
}

impl MassSeries {
    /// The model's masses from `series.csv` at `path` (`None` when it lacks
    /// the `_model` columns: a file older than them).
    pub fn read(path: &Path) -> Result<Option<MassSeries>, FigureError> {
        let column = |name: &str| read_series_column(path, name);
        let (Some(in_mesh), Some(discharged), Some(removed)) = (
            column("mass_model")?,
            column("mass_discharged_model")?,
            column("mass_removed_model")?,
        ) else {
            return Ok(None);
        };
        Ok(Some(MassSeries {
            in_mesh,
            discharged,
            removed,
        }))
    }

    /// The mass released (supplied) so far at each sample: the sum of
    /// the three parts.
    pub fn released(&self) -> Vec<(f64, f64)> {
        self.in_mesh
            .iter()
            .zip(&self.discharged)
            .zip(&self.removed)
            .map(|((m, d), r)| (m.0, m.1 + d.1 + r.1))
            .collect()
    }

    /// Whether material was released during the run (the supplied mass
    /// grew), i.e. whether the figure has something to show.
    pub fn has_releases(&self) -> bool {
        let released = self.released();
        let first = released.first().map_or(0.0, |p| p.1);
        let most = released.iter().map(|p| p.1).fold(first, f64::max);
        most > first * (1.0 + 1e-9) && most > 0.0
    }
}

/// Draw `masses` to `path`; `unit` is the mass unit (`kg/m` in plane
/// strain, `kg` in axisymmetry).
pub fn draw_mass_balance(
    path: &Path,
    masses: &MassSeries,
    unit: &str,
    name: &str,
) -> Result<(), FigureError> {
    let mut series = vec![
        Series2::new(
            "released (the sum of the others)",
            masses.released(),
            LineStyle::Solid,
            6,
        ),
        Series2::new(
            "in the mesh (the silo and the portions falling)",
            masses.in_mesh.clone(),
            LineStyle::Dashed,
            0,
        ),
    ];
    let nonzero = |s: &[(f64, f64)]| s.iter().any(|p| p.1 != 0.0);
    if nonzero(&masses.discharged) {
        series.push(Series2::new(
            "discharged",
            masses.discharged.clone(),
            LineStyle::Solid,
            1,
        ));
    }
    if nonzero(&masses.removed) {
        series.push(Series2::new(
            "removed (left the mesh elsewhere)",
            masses.removed.clone(),
            LineStyle::Dotted,
            3,
        ));
    }
    let chart = LineChart {
        title: super::title::title(name, "mass released and where it is"),
        x_label: "time t (s)".into(),
        y_label: format!("mass ({unit})"),
        series,
    };
    draw_line_chart(path, &chart, MASS_BALANCE_SIZE)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn released_is_the_sum_and_growth_is_detected() {
        let m = MassSeries {
            in_mesh: vec![(0.0, 0.0), (1.0, 20.0), (2.0, 30.0)],
            discharged: vec![(0.0, 0.0), (1.0, 0.0), (2.0, 9.0)],
            removed: vec![(0.0, 0.0), (1.0, 0.0), (2.0, 1.0)],
        };
        assert_eq!(m.released(), vec![(0.0, 0.0), (1.0, 20.0), (2.0, 40.0)]);
        assert!(m.has_releases());
        // A discharge: the supplied mass stays what the silo held.
        let d = MassSeries {
            in_mesh: vec![(0.0, 50.0), (1.0, 40.0)],
            discharged: vec![(0.0, 0.0), (1.0, 10.0)],
            removed: vec![(0.0, 0.0), (1.0, 0.0)],
        };
        assert!(!d.has_releases());
    }
}
