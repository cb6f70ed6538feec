//! `design_loads.json` and `design_loads.csv`: the design view's input and
//! the code's pressures along the bin's walls, written beside a run with a
//! silo (docs/design-loads.md). The JSON holds the silo as the code reads
//! it (or why it cannot: `refused`) and, for a reader, the factors it led
//! to; readers recompute the pressures from `silo.data`. The CSV has one
//! row per sampled wall position: `wall, part` (`wall`, `floor` or
//! `hopper`), `x, y`, the depth `z` below the fill's surface, and the
//! code's filling and discharge normal (`p_n`) and frictional (`p_t`)
//! pressures with Janssen's for the same `K` and `μ` (Pa; empty where
//! the code gives none).

use std::fmt::Write as _;
use std::path::Path;

use mpm_core::design_loads::DesignLoads;

use super::{write_atomic_bytes, OutputError};
use crate::design_view::{code_at, wall_samples};

pub use super::design_file::{DesignFile, DesignSilo};

/// Read `design_loads.json`.
pub fn read_design(path: &Path) -> Result<DesignFile, OutputError> {
    super::summary::read_json(path)
}

fn cell(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v}"),
        _ => String::new(),
    }
}

/// The text of `design_loads.csv` for `silo` and its `loads`.
pub fn design_csv(silo: &DesignSilo, loads: &DesignLoads) -> String {
    let mut csv = String::from(
        "wall,part,x,y,z,p_n_filling,p_n_discharge,p_t_filling,p_t_discharge,p_n_janssen,p_t_janssen\n",
    );
    for (wall, x, y) in wall_samples(silo) {
        let Some(c) = code_at(silo, loads, (x, y)) else {
            continue;
        };
        let _ = writeln!(
            csv,
            "{wall},{},{x},{y},{},{},{},{},{},{},{}",
            c.part.name(),
            cell(c.depth),
            c.n_filling,
            c.n_discharge,
            cell(c.t_filling),
            cell(c.t_discharge),
            cell(c.n_janssen),
            cell(c.t_janssen),
        );
    }
    csv
}

/// Write `design_loads.json` (and `design_loads.csv` unless refused) at
/// `json` and `csv`.
pub fn write_design(json: &Path, csv: &Path, file: &DesignFile) -> Result<(), OutputError> {
    super::write_json(json, file)?;
    if let (Some(silo), Some(loads)) = (&file.silo, &file.loads) {
        write_atomic_bytes(csv, design_csv(silo, loads).as_bytes())
            .map_err(|e| OutputError::write(csv, e))?;
    }
    Ok(())
}
