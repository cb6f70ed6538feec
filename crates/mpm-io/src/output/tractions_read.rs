//! Reading `wall_tractions.csv` (`t,wall,s,x,y,sigma_n,tau`, then
//! `sigma_n_band,tau_band` in files written since the bands were) back for
//! the figures, grouped by output time.

use std::path::Path;

use super::series::header_and_lines;
use super::OutputError;

/// The columns of `wall_tractions.csv`: the nodal tractions (the first
/// seven, as they were first written), then the banded ones.
pub const TRACTION_COLUMNS: &[&str] = &[
    "t",
    "wall",
    "s",
    "x",
    "y",
    "sigma_n",
    "tau",
    "sigma_n_band",
    "tau_band",
];

/// Whether two output times are the same (to a relative 1e-9: times
/// written and read back, or summed step by step).
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// One row of `wall_tractions.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct TractionRow {
    pub wall: String,
    /// Arc length along the wall's path (m).
    pub s: f64,
    pub x: f64,
    pub y: f64,
    /// Normal traction, compression positive (Pa).
    pub sigma_n: f64,
    /// Tangential traction along `t = (−n_y, n_x)` (Pa).
    pub tau: f64,
    /// `σ_n` and `τ` averaged over the band of the wall centred here (Pa;
    /// `None` in files written before the bands were).
    pub sigma_n_band: Option<f64>,
    pub tau_band: Option<f64>,
}

/// `wall_tractions.csv` grouped by output time, in file order.
#[derive(Debug, Clone, Default)]
pub struct TractionTable {
    pub snapshots: Vec<TractionSnapshot>,
}

#[derive(Debug, Clone, Default)]
pub struct TractionSnapshot {
    pub t: f64,
    pub rows: Vec<TractionRow>,
}

impl TractionSnapshot {
    /// The wall names in order of first appearance.
    pub fn walls(&self) -> Vec<&str> {
        let mut names: Vec<&str> = Vec::new();
        for r in &self.rows {
            if !names.contains(&r.wall.as_str()) {
                names.push(&r.wall);
            }
        }
        names
    }

    /// The rows of wall `name`, sorted by arc length.
    pub fn rows_of(&self, name: &str) -> Vec<&TractionRow> {
        let mut rows: Vec<&TractionRow> = self.rows.iter().filter(|r| r.wall == name).collect();
        rows.sort_by(|a, b| a.s.total_cmp(&b.s));
        rows
    }
}

impl TractionTable {
    /// The largest `|σ_n|` and `|τ|` over every row of every time.
    pub fn max_abs(&self) -> (f64, f64) {
        self.snapshots
            .iter()
            .flat_map(|s| &s.rows)
            .fold((0.0f64, 0.0f64), |(s, t), r| {
                (s.max(r.sigma_n.abs()), t.max(r.tau.abs()))
            })
    }
}

/// Read `wall_tractions.csv`, with or without the banded columns. The
/// wall name is everything between the first field and the last five (or
/// seven), so a name with a comma still reads.
pub fn read_tractions(path: &Path) -> Result<TractionTable, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::read(path, e))?;
    let (header, lines) = header_and_lines(path, &text)?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let all = TRACTION_COLUMNS;
    let nodal = &all[..7];
    if columns != all && columns != nodal {
        return Err(OutputError::parse(
            path,
            1,
            format!(
                "header {header:?}, expected \"{}\" (or its first seven columns)",
                all.join(",")
            ),
        ));
    }
    // Fields after the wall's name.
    let after = columns.len() - 2;
    let mut table = TractionTable::default();
    for (line_no, line) in lines {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() < columns.len() {
            return Err(OutputError::parse(
                path,
                line_no,
                format!("{} fields, expected {}", fields.len(), columns.len()),
            ));
        }
        let num = |f: &str| {
            f.trim()
                .parse::<f64>()
                .map_err(|_| OutputError::parse(path, line_no, format!("{f:?} is not a number")))
        };
        let n = fields.len();
        let t = num(fields[0])?;
        let value = |k: usize| num(fields[n - after + k]);
        let banded = |k: usize| (after > 5).then(|| value(k)).transpose();
        let row = TractionRow {
            wall: fields[1..n - after].join(","),
            s: value(0)?,
            x: value(1)?,
            y: value(2)?,
            sigma_n: value(3)?,
            tau: value(4)?,
            sigma_n_band: banded(5)?,
            tau_band: banded(6)?,
        };
        match table.snapshots.last_mut() {
            Some(snap) if snap.t == t => snap.rows.push(row),
            _ => table
                .snapshots
                .push(TractionSnapshot { t, rows: vec![row] }),
        }
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tractions_group_by_time_and_keep_commas_in_names() {
        let dir = tempfile::tempdir().unwrap();
        let p = crate::output::RunLayout::new(dir.path()).wall_tractions_csv();
        std::fs::write(
            &p,
            "t,wall,s,x,y,sigma_n,tau\n0,floor,0,0,0,1,2\n0,floor,0.1,0.1,0,3,4\n0.5,a,b,0,0,0,5,6\n",
        )
        .unwrap();
        let t = read_tractions(&p).unwrap();
        assert_eq!(t.snapshots.len(), 2);
        assert_eq!(t.snapshots[0].rows.len(), 2);
        assert_eq!(t.snapshots[1].rows[0].wall, "a,b");
        assert_eq!(t.snapshots[1].rows[0].tau, 6.0);
        assert_eq!(t.max_abs(), (5.0, 6.0));
        assert_eq!(t.snapshots[0].rows[0].sigma_n_band, None);
    }

    #[test]
    fn the_banded_columns_read_beside_the_nodal_ones() {
        let dir = tempfile::tempdir().unwrap();
        let p = crate::output::RunLayout::new(dir.path()).wall_tractions_csv();
        std::fs::write(
            &p,
            "t,wall,s,x,y,sigma_n,tau,sigma_n_band,tau_band\n0,a,b,0,0,0,5,6,7,8\n",
        )
        .unwrap();
        let r = &read_tractions(&p).unwrap().snapshots[0].rows[0];
        assert_eq!((r.wall.as_str(), r.sigma_n, r.tau), ("a,b", 5.0, 6.0));
        assert_eq!((r.sigma_n_band, r.tau_band), (Some(7.0), Some(8.0)));
    }
}
