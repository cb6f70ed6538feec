//! The crate's integration tests, one module per file of `tests/`, built
//! as one test binary rather than one per file: each binary is linked on
//! its own, and the workspace's release test build took 344 s with a
//! binary per file against 228 s with one per crate (this machine, the
//! dependencies built). Run one file's tests with, for example,
//! `cargo test --release -p mpm-io --test integration bad_input::`.

mod bad_input;
mod builder;
mod catch_region;
mod common;
mod consistent_mass;
mod conventions;
mod design_loads;
mod empty_silo;
mod error_kinds;
mod extremes;
#[cfg(feature = "figures")]
mod figures;
mod fingerprints;
mod flow_mode;
mod fuzz_scenarios;
mod gate_schedule;
mod geometry_file;
mod geometry_refusals;
mod gmsh_mesh;
mod import_graph;
mod initial_state;
mod message_words;
mod outlets;
mod output_files;
#[cfg(feature = "figures")]
mod output_plot;
mod output_vtu;
mod registry;
mod rest;
mod restart;
mod run_lifecycle;
mod saved_state;
mod shipped_scenarios;
mod silo_mesh;
mod silo_options;
mod solver_defaults;
mod sources;
mod traction_band;
mod transfer;
mod value_refusals;
mod verification;
mod wall_ends;
mod wall_law_identity;
mod wall_loads;
mod walls;
