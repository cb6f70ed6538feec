//! What `design_loads.json` holds: the silo as the design view reads it,
//! or why the code cannot read it. Plain data, below the design view
//! ([`crate::design_view`]) that computes from it and the writer
//! ([`super::design_loads`]) that writes it with the code's pressures.

use mpm_core::design_loads::{DesignLoads, SiloData};
use serde::{Deserialize, Serialize};

/// The silo as the design view reads it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignSilo {
    /// `Whole`, `Half` or `Axisymmetric`.
    pub model: String,
    pub half_width: f64,
    /// Half the outlet's width (of the outlets' span if several).
    pub outlet: f64,
    /// The outlets' outer edges `(x_left, x_right)` where they are not
    /// `(−outlet, outlet)`: an outlet off the axis, or several (the floor
    /// runs from them to the walls). `None` in files written before.
    #[serde(default)]
    pub outlet_edges: Option<(f64, f64)>,
    /// Height of the transition (hopper top; 0 for a flat bottom) (m).
    pub transition: f64,
    /// Height of the fill's level top, the equivalent surface (m).
    pub surface: f64,
    /// How far from a vertical wall a particle counts as near it (m; the
    /// mesh size).
    pub band: f64,
    /// The bin's walls, by name.
    pub walls: Vec<String>,
    pub data: SiloData,
}

/// What `design_loads.json` holds.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct DesignFile {
    /// Why the code's pressures are not given (the run is untouched).
    #[serde(default)]
    pub refused: Option<String>,
    #[serde(default)]
    pub silo: Option<DesignSilo>,
    /// The factors and pressures the silo led to, for a reader; not read
    /// back (recomputed from `silo.data`).
    #[serde(default, skip_deserializing)]
    pub loads: Option<DesignLoads>,
}
