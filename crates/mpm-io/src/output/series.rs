//! CSV tables of time series (`series.csv`, the single-element driver's
//! `element.csv`): a fixed header, one row of `f64` per
//! sample, values printed so that they read back bit for bit.

use std::io::Write;
use std::path::Path;

use super::atomic::write_atomic;
use super::number::format_f64;
use super::OutputError;

/// A table with fixed, named columns, held in memory and written whole.
#[derive(Clone, Debug)]
pub struct Series {
    columns: Vec<String>,
    /// Row-major values, `columns.len()` per row.
    values: Vec<f64>,
}

impl Series {
    /// An empty table. Column names must be non-empty and free of commas,
    /// quotes and line breaks (they are chosen by the code, not the user).
    #[track_caller]
    pub fn new(columns: &[&str]) -> Self {
        assert!(!columns.is_empty(), "Series needs at least one column");
        for c in columns {
            assert!(
                !c.is_empty() && !c.contains([',', '"', '\n', '\r']),
                "Series column name {c:?} must be non-empty without commas, quotes or line breaks"
            );
        }
        Series {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            values: Vec::new(),
        }
    }

    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.values.len() / self.columns.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Append one row; panics unless it has one value per column.
    #[track_caller]
    pub fn push_row(&mut self, row: &[f64]) {
        assert_eq!(
            row.len(),
            self.columns.len(),
            "Series row has {} values for columns {:?}",
            row.len(),
            self.columns
        );
        self.values.extend_from_slice(row);
    }

    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.columns.len())
    }

    /// All values of the column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows().map(|r| r[j]).collect())
    }

    /// Write the table as CSV (header line, then one line per row),
    /// atomically.
    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        write_atomic(path, |w| {
            writeln!(w, "{}", self.columns.join(","))?;
            let mut line = String::new();
            for row in self.rows() {
                line.clear();
                for (j, v) in row.iter().enumerate() {
                    if j > 0 {
                        line.push(',');
                    }
                    line.push_str(&format_f64(*v));
                }
                line.push('\n');
                w.write_all(line.as_bytes())?;
            }
            Ok(())
        })
        .map_err(|e| OutputError::write(path, e))
    }
}

/// The header of the CSV text `text` (of the file `path`) and its lines
/// after it, numbered from 1 and trimmed; blank lines are skipped. A text
/// without a header is an error.
pub(crate) fn header_and_lines<'t>(
    path: &Path,
    text: &'t str,
) -> Result<(&'t str, impl Iterator<Item = (usize, &'t str)> + 't), OutputError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| OutputError::parse(path, 1, "empty file, expected a header line"))?;
    Ok((header, lines))
}

/// Read a CSV file of numbers with one header line, as [`Series::write`]
/// writes it: returns the column names and the rows. Blank lines are
/// skipped; a row with the wrong number of fields or a field that is not a
/// number is an error naming the line.
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::read(path, e))?;
    let (header, lines) = header_and_lines(path, &text)?;
    let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (line_no, line) in lines {
        let row = line
            .split(',')
            .map(|f| {
                let f = f.trim();
                f.parse::<f64>().map_err(|_| {
                    OutputError::parse(path, line_no, format!("{f:?} is not a number"))
                })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        if row.len() != columns.len() {
            return Err(OutputError::parse(
                path,
                line_no,
                format!("{} fields, the header has {}", row.len(), columns.len()),
            ));
        }
        rows.push(row);
    }
    Ok((columns, rows))
}

/// The columns `t` and `name` of a CSV table such as `series.csv`, row by
/// row (`None` if the file lacks either column).
pub fn read_series_column(path: &Path, name: &str) -> Result<Option<Vec<(f64, f64)>>, OutputError> {
    let (columns, rows) = read_csv(path)?;
    let (Some(jt), Some(jv)) = (
        columns.iter().position(|c| c == "t"),
        columns.iter().position(|c| c == name),
    ) else {
        return Ok(None);
    };
    Ok(Some(rows.iter().map(|r| (r[jt], r[jv])).collect()))
}

/// The columns and rows so far (a checkpoint).
impl mpm_checkpoint::Record for Series {
    fn write(&self, w: &mut mpm_checkpoint::Writer) {
        w.put(&self.columns);
        w.put(&self.values);
    }
    fn read(r: &mut mpm_checkpoint::Reader) -> Result<Series, mpm_checkpoint::DecodeError> {
        let columns: Vec<String> = r.get()?;
        let values: Vec<f64> = r.get()?;
        if columns.is_empty() || !values.len().is_multiple_of(columns.len()) {
            return Err(mpm_checkpoint::DecodeError::Mismatch(format!(
                "a series of {} values in {} columns",
                values.len(),
                columns.len()
            )));
        }
        Ok(Series { columns, values })
    }
}
