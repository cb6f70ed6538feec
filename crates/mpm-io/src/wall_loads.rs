//! Loads on inserts and partitions (docs/design-loads.md §Loads on
//! inserts and partitions): the columns of `series.csv` that hold them
//! (the force of the material on the wall, [`mpm_core::observers::WallLoads`]),
//! and their largest values in the filled silo and in discharge for the
//! summary and the report.
//!
//! Discharge is every row from the first with mass discharged. The filled
//! silo's load is, with a gate, that of the last row up to its opening
//! (the fill at rest behind it); without one, the mean over the rows with
//! a force before the discharge (the fill's initial state, its start-up
//! oscillation averaged out; dated at the last of them).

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

/// One component's load and when (the largest magnitude, with its sign;
/// a mean for a filled silo without a gate, module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// The row's time (s; for a mean, the last row's).
    pub t: f64,
    /// The force, in the [`WallLoad::unit`].
    pub force: f64,
}

/// One component's load filled and its largest in discharge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peaks {
    /// The filled silo's load (module docs); `None` when no row precedes
    /// the discharge.
    pub filling: Option<Peak>,
    /// The largest magnitude from the first discharge on; `None` without
    /// a discharge.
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
    /// The wall's name (`insert{k}`, `partition{k}`).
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
    rows.map(|(t, force)| Peak { t, force }).reduce(|a, b| {
        if b.force.abs() > a.force.abs() {
            b
        } else {
            a
        }
    })
}

/// The filled and discharge loads of one component (module docs): `t`
/// the series' times, `force` the component, `discharged` the mass
/// discharged so far, `t_open` the gate's opening (`0` with none).
fn peaks(t: &[f64], force: &[f64], discharged: &[f64], t_open: f64) -> Peaks {
    let started = discharged.iter().position(|&m| m > 0.0).unwrap_or(t.len());
    let filling = if t_open > 0.0 {
        (0..started).rev().find(|&k| t[k] <= t_open).map(|k| Peak {
            t: t[k],
            force: force[k],
        })
    } else {
        let rows: Vec<usize> = (0..started).filter(|&k| force[k] != 0.0).collect();
        rows.last().map(|&last| Peak {
            t: t[last],
            force: rows.iter().map(|&k| force[k]).sum::<f64>() / rows.len() as f64,
        })
    };
    Peaks {
        filling,
        discharge: largest((started..t.len()).map(|k| (t[k], force[k]))),
    }
}

/// The loads of `walls` (their names) from the series' `t`,
/// `mass_discharged` and the walls' columns ([`load_columns`]),
/// `column(name)` giving a column's values; `t_open` the gate's opening
/// (`0` with none).
pub fn wall_loads(
    walls: &[String],
    axisymmetric: bool,
    t_open: f64,
    column: impl Fn(&str) -> Option<Vec<f64>>,
) -> Vec<WallLoad> {
    let (Some(t), Some(discharged)) = (column("t"), column("mass_discharged")) else {
        return Vec::new();
    };
    let component = |name: String| column(&name).map(|f| peaks(&t, &f, &discharged, t_open));
    walls
        .iter()
        .filter_map(|wall| {
            Some(WallLoad {
                wall: wall.clone(),
                unit: if axisymmetric { "N" } else { "N/m" }.into(),
                vertical: component(format!("{wall}_fy"))?,
                horizontal: (!axisymmetric)
                    .then(|| component(format!("{wall}_fx")))
                    .flatten(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: [f64; 6] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
    const F: [f64; 6] = [0.0, -5.0, -7.0, -12.0, -3.0, -4.0];

    #[test]
    fn without_a_gate_the_filled_load_is_the_mean_before_the_discharge() {
        // Mass leaves from t = 0.3 s: filled is the mean over 0.1–0.2 s.
        let discharged = [0.0, 0.0, 0.0, 0.5, 1.0, 2.0];
        let p = peaks(&T, &F, &discharged, 0.0);
        assert_eq!(
            p.filling,
            Some(Peak {
                t: 0.2,
                force: -6.0
            })
        );
        assert_eq!(
            p.discharge,
            Some(Peak {
                t: 0.3,
                force: -12.0
            })
        );
        assert_eq!(p.ratio(), Some(2.0));
    }

    #[test]
    fn with_a_gate_the_filled_load_is_the_last_before_it_opens() {
        let discharged = [0.0, 0.0, 0.0, 0.0, 1.0, 2.0];
        let p = peaks(&T, &F, &discharged, 0.25);
        assert_eq!(
            p.filling,
            Some(Peak {
                t: 0.2,
                force: -7.0
            })
        );
        assert_eq!(
            p.discharge,
            Some(Peak {
                t: 0.5,
                force: -4.0
            })
        );
        // A gate that never opens: the last row, no discharge.
        let p = peaks(&T, &F, &[0.0; 6], 100.0);
        assert_eq!(
            p.filling,
            Some(Peak {
                t: 0.5,
                force: -4.0
            })
        );
        assert_eq!(p.discharge, None);
    }

    #[test]
    fn axisymmetric_loads_have_no_horizontal_part() {
        let col = |name: &str| match name {
            "t" => Some(vec![0.0, 0.1]),
            "mass_discharged" => Some(vec![0.0, 0.0]),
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
