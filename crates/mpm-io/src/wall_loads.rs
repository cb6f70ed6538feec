//! Loads on inserts and partitions (docs/design-loads.md §Loads on
//! inserts and partitions): the columns of `series.csv` that hold them
//! (the force of the material on the wall, [`mpm_core::observers::WallLoads`]),
//! and their largest values in the filled silo and in discharge for the
//! summary and the report.
//!
//! The filled state is the series up to the outlet's gate opening, or,
//! with no gate, its first row with forces (the initial state: the
//! quasi-static solve's at `t = 0`, else the mean over the first steps);
//! discharge is every row after.

use serde::{Deserialize, Serialize};

/// The `series.csv` columns of wall `name`'s load: `{name}_fx`, `{name}_fy`
/// in plane strain; `{name}_fy` alone in axisymmetry, where the ring's
/// horizontal resultant is zero.
pub fn load_columns(name: &str, axisymmetric: bool) -> Vec<String> {
    if axisymmetric {
        vec![format!("{name}_fy")]
    } else {
        vec![format!("{name}_fx"), format!("{name}_fy")]
    }
}

/// The largest magnitude of one component, with its sign, and when.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    pub t: f64,
    pub force: f64,
}

/// One component's largest load filled and in discharge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peaks {
    pub filling: Option<Peak>,
    pub discharge: Option<Peak>,
}

impl Peaks {
    /// `|discharge| / |filling|`, when both are there and filling is not 0.
    pub fn ratio(&self) -> Option<f64> {
        match (self.filling, self.discharge) {
            (Some(f), Some(d)) if f.force != 0.0 => Some(d.force.abs() / f.force.abs()),
            _ => None,
        }
    }
}

/// The loads on one insert or partition, as the summary gives them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallLoad {
    pub wall: String,
    /// `N/m` (per metre of depth, plane strain) or `N` (the whole ring).
    pub unit: String,
    /// The vertical force, `y` up (a fill pressing down gives `< 0`).
    pub vertical: Peaks,
    /// The horizontal force, `x` to the right; `None` in axisymmetry.
    pub horizontal: Option<Peaks>,
}

/// The largest `|value|` of `rows` `(t, value)`, with its sign.
fn largest(rows: impl Iterator<Item = (f64, f64)>) -> Option<Peak> {
    rows.map(|(t, force)| Peak { t, force })
        .reduce(|a, b| if b.force.abs() > a.force.abs() { b } else { a })
}

/// The peaks of a series `(t, value)` for a discharge from `t_open` (the
/// gate's opening; `0` with none; module docs).
fn peaks(column: &[(f64, f64)], t_open: f64) -> Peaks {
    // The rows of the filled silo: up to the opening, and at least the
    // first with a force.
    let first = column.iter().position(|r| r.1 != 0.0);
    let filled = column
        .iter()
        .rposition(|r| r.0 <= t_open)
        .max(first)
        .map_or(0, |k| k + 1);
    Peaks {
        filling: largest(column[..filled].iter().copied()),
        discharge: largest(column[filled..].iter().copied()),
    }
}

/// The loads of `walls` (their names) from the series' `t` and their
/// columns ([`load_columns`]), `column(name)` giving a column's values.
pub fn wall_loads(
    walls: &[String],
    axisymmetric: bool,
    t_open: f64,
    column: impl Fn(&str) -> Option<Vec<f64>>,
) -> Vec<WallLoad> {
    let Some(t) = column("t") else {
        return Vec::new();
    };
    let series = |name: &str| -> Option<Vec<(f64, f64)>> {
        column(name).map(|v| t.iter().copied().zip(v).collect())
    };
    walls
        .iter()
        .filter_map(|wall| {
            let fy = series(&format!("{wall}_fy"))?;
            let fx = (!axisymmetric)
                .then(|| series(&format!("{wall}_fx")))
                .flatten();
            Some(WallLoad {
                wall: wall.clone(),
                unit: if axisymmetric { "N" } else { "N/m" }.into(),
                vertical: peaks(&fy, t_open),
                horizontal: fx.map(|fx| peaks(&fx, t_open)),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filled_state_ends_at_the_gate_or_at_the_first_force() {
        let column = [(0.0, 0.0), (0.1, -5.0), (0.2, -7.0), (0.3, -12.0), (0.4, -3.0)];
        // No gate: the first row with a force is the filled state.
        let p = peaks(&column, 0.0);
        assert_eq!(p.filling, Some(Peak { t: 0.1, force: -5.0 }));
        assert_eq!(p.discharge, Some(Peak { t: 0.3, force: -12.0 }));
        assert_eq!(p.ratio(), Some(2.4));
        // A gate opening at 0.2 s.
        let p = peaks(&column, 0.2);
        assert_eq!(p.filling, Some(Peak { t: 0.2, force: -7.0 }));
        assert_eq!(p.discharge, Some(Peak { t: 0.3, force: -12.0 }));
    }

    #[test]
    fn axisymmetric_loads_have_no_horizontal_part() {
        let col = |name: &str| match name {
            "t" => Some(vec![0.0, 0.1]),
            "insert0_fy" => Some(vec![0.0, -4.0]),
            "insert0_fx" => Some(vec![0.0, 9.0]),
            _ => None,
        };
        let l = wall_loads(&["insert0".into()], true, 0.0, col);
        assert_eq!(l.len(), 1);
        assert_eq!((l[0].unit.as_str(), l[0].horizontal), ("N", None));
        assert_eq!(l[0].vertical.filling.unwrap().force, -4.0);
        let l = wall_loads(&["insert0".into()], false, 0.0, col);
        assert_eq!(l[0].horizontal.unwrap().filling.unwrap().force, 9.0);
    }
}
