//! Writers (and, where a figure must be redrawn from a run folder, readers)
//! for the files a run writes (ARCHITECTURE.md §Files a run writes). All of
//! them go through [`write_atomic`]: the contents are written to a hidden
//! temporary file beside the target, synced, and renamed over it, so an
//! interrupted run never leaves a half-written file behind.
//!
//! | file | writer | contents |
//! |---|---|---|
//! | `scenario.ron` | [`write_atomic_bytes`] | a copy of the scenario that ran |
//! | `summary.json` | [`write_json`] | figures, timings, counts of apex/plastic events |
//! | `flow_rate.csv`, `wall_tractions.csv` | [`Series::write`] | time series, one header line, full-precision values; read back with [`read_csv`] |
//! | `particles_NNNN.vtu` | [`write_particles_vtu`] | one particle frame: position, velocity, stress tensor, `p`, `q`, material and layer ids; read back with [`read_particles_vtu`] |
//! | `particles.pvd` | [`PvdCollection`] | the frames and their times, for ParaView; rewritten after every frame |
//! | `mesh.vtu` | [`write_mesh_vtu`] | the triangle mesh |
//! | `*.png` | [`draw_line_chart`], [`draw_two_panel`] | flow rate against time with the Beverloo line, wall tractions, driver curves |
//! | `checkpoint.*` | (the checkpoint module) | restart state |
//!
//! The `.vtu` files are VTK XML with zlib-compressed raw appended data
//! (see [`vtu`]), which ParaView and VTK read directly.

pub mod atomic;
mod error;
mod number;
pub mod plot;
pub mod pvd;
pub mod series;
pub mod summary;
pub mod vtu;
pub mod vtu_read;

pub use atomic::{write_atomic, write_atomic_bytes};
pub use error::OutputError;
pub use plot::{draw_line_chart, draw_two_panel, LineChart, LineStyle, Series2};
pub use pvd::PvdCollection;
pub use series::{read_csv, Series};
pub use summary::write_json;
pub use vtu::{write_mesh_vtu, write_particles_vtu, ParticleFrame};
pub use vtu_read::{
    read_particles_vtu, read_vtu, OwnedParticleFrame, VtuArray, VtuData, VtuValues,
};
