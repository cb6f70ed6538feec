//! Reading `wall_tractions.csv` (`t,wall,s,x,y,sigma_n,tau`) back for the
//! figures, grouped by output time.

use std::path::Path;

use super::series::header_and_lines;
use super::OutputError;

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

/// Read `wall_tractions.csv`. The wall name is everything between the
/// first and the last five fields, so a name with a comma still reads.
pub fn read_tractions(path: &Path) -> Result<TractionTable, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::read(path, e))?;
    let (header, lines) = header_and_lines(path, &text)?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    if columns != ["t", "wall", "s", "x", "y", "sigma_n", "tau"] {
        return Err(OutputError::parse(
            path,
            1,
            format!("header {header:?}, expected \"t,wall,s,x,y,sigma_n,tau\""),
        ));
    }
    let mut table = TractionTable::default();
    for (line_no, line) in lines {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() < 7 {
            return Err(OutputError::parse(
                path,
                line_no,
                format!("{} fields, expected 7", fields.len()),
            ));
        }
        let num = |f: &str| {
            f.trim()
                .parse::<f64>()
                .map_err(|_| OutputError::parse(path, line_no, format!("{f:?} is not a number")))
        };
        let n = fields.len();
        let t = num(fields[0])?;
        let row = TractionRow {
            wall: fields[1..n - 5].join(","),
            s: num(fields[n - 5])?,
            x: num(fields[n - 4])?,
            y: num(fields[n - 3])?,
            sigma_n: num(fields[n - 2])?,
            tau: num(fields[n - 1])?,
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
    }
}
