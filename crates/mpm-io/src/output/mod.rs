//! Writers and readers for the files a run writes (docs/architecture.md
//! §Files a run writes), whose names [`RunLayout`] holds. Every writer
//! goes through [`write_atomic`]: the contents are written to a hidden
//! temporary file beside the target, synced, and renamed over it, so an
//! interrupted run never leaves a half-written file behind. The readers
//! serve the figures and the report, which are redrawn from a run folder.
//!
//! | file | writer | reader | contents |
//! |---|---|---|---|
//! | `scenario.ron` | [`write_atomic_bytes`] | | a copy of the scenario that ran |
//! | `summary.json` | [`write_json`] | [`read_summary`] | figures, timings, counts of apex/plastic events |
//! | `geometry.json` | [`write_json`] of [`crate::build::Geometry`] | [`read_geometry`] | walls, gates, the outlet box, the axis labels |
//! | `series.csv`, `element.csv` | [`Series::write`] | [`read_csv`], [`read_series_column`] | time series, one header line, full-precision values |
//! | `wall_tractions.csv` | [`write_atomic_bytes`] | [`read_tractions`] | per output time and wall node, `t,wall,s,x,y,sigma_n,tau` |
//! | `particles_NNNN.vtu` | [`write_particles_vtu`] | [`read_particles_vtu`] | one particle frame: position, velocity, stress tensor, `p`, `q`, material and layer ids, particle id, mass and volume |
//! | `particles.pvd` | [`PvdCollection`] | [`read_pvd`] | the frames and their times, for ParaView; rewritten after every frame |
//! | `mesh.vtu` | [`write_mesh_vtu`] | [`read_mesh_vtu`] | the triangle mesh |
//! | `design_loads.json`, `design_loads.csv` | [`write_design`] | [`read_design`] | a silo's EN 1991-4 pressures: the silo as the code reads it (or why not), the pressures along the bin's walls (docs/design-loads.md) |
//! | `*.png` | `draw_line_chart`, `draw_two_panel` (feature `figures`) | | flow rate against time with the Beverloo line, wall tractions, driver curves |
//!
//! Before a run writes anything it claims its folder ([`claim`]): it takes
//! the folder's lock (`.mpm-run.lock`, [`RunLock`]) and refuses a folder
//! with another run's files unless told to replace them.
//!
//! The `.vtu` files are VTK XML with zlib-compressed raw appended data
//! (see [`vtu`]), which ParaView and VTK read directly.

pub mod atomic;
mod design_file;
pub mod design_loads;
mod error;
pub mod folder;
pub mod geometry_read;
pub mod layout;
pub mod number;
#[cfg(feature = "figures")]
pub mod plot;
pub mod pvd;
pub mod series;
pub mod summary;
pub mod summary_read;
pub mod tractions_read;
pub mod vtu;
pub mod vtu_read;

pub use atomic::{write_atomic, write_atomic_bytes};
pub use design_loads::{design_csv, read_design, write_design, DesignFile, DesignSilo};
pub use error::OutputError;
pub use folder::{claim, FolderError, RunLock};
pub use geometry_read::{read_geometry, GeometryFile, Point, WallPath};
pub use layout::RunLayout;
#[cfg(feature = "figures")]
pub use plot::{draw_line_chart, draw_two_panel, LineChart, LineStyle, Series2};
pub use pvd::{read_pvd, PvdCollection, PvdEntry};
pub use series::{read_csv, read_series_column, Series};
pub use summary::write_json;
pub use summary_read::{read_summary, MassFiguresFile, ReferenceFile, SummaryFile, TractionMaxRow};
pub use tractions_read::{
    read_tractions, same_time, TractionRow, TractionSnapshot, TractionTable, TRACTION_COLUMNS,
};
pub use vtu::{write_mesh_vtu, write_particles_vtu, ParticleFrame};
pub use vtu_read::{
    read_mesh_vtu, read_particles_vtu, read_vtu, OwnedParticleFrame, VtuArray, VtuData, VtuValues,
};
