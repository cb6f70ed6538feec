//! A run folder's design view read back: the silo as the code reads it,
//! its pressures, the wall tractions and the particle frames, for the
//! report ([`crate::design_report`]), the switch pressure and the figures.

use std::path::{Path, PathBuf};

use mpm_core::design_loads::DesignLoads;

use crate::output::{
    read_design, read_pvd, read_tractions, DesignSilo, OutputError, RunLayout, TractionTable,
};

/// A run folder's design view: the silo, its code pressures, the
/// tractions, and the particle frames `(t, file)`.
pub struct DesignRun {
    pub silo: DesignSilo,
    pub loads: DesignLoads,
    pub tractions: TractionTable,
    pub frames: Vec<(f64, PathBuf)>,
}

/// What a run folder holds of the design view.
pub enum Design {
    /// No `design_loads.json`: no silo.
    None,
    /// The code's pressures could not be given, and why.
    Refused(String),
    Run(Box<DesignRun>),
}

/// Read the design view of the run in `run_dir`.
pub fn load(run_dir: &Path) -> Result<Design, OutputError> {
    let layout = RunLayout::new(run_dir);
    let json = layout.design_loads_json();
    if !json.is_file() {
        return Ok(Design::None);
    }
    let file = read_design(&json)?;
    let silo = match (file.refused, file.silo) {
        (Some(why), _) => return Ok(Design::Refused(why)),
        (None, Some(silo)) => silo,
        (None, None) => return Ok(Design::Refused("design_loads.json holds no silo".into())),
    };
    let loads = match DesignLoads::new(silo.data) {
        Ok(l) => l,
        Err(e) => return Ok(Design::Refused(e.to_string())),
    };
    let csv = layout.wall_tractions_csv();
    let tractions = if csv.is_file() {
        read_tractions(&csv)?
    } else {
        TractionTable::default()
    };
    let pvd = layout.particles_pvd();
    let frames = if pvd.is_file() {
        read_pvd(&pvd)?
            .into_iter()
            .map(|e| (e.t, run_dir.join(&e.file)))
            .filter(|(_, p)| p.is_file())
            .collect()
    } else {
        Vec::new()
    };
    Ok(Design::Run(Box::new(DesignRun {
        silo,
        loads,
        tractions,
        frames,
    })))
}
