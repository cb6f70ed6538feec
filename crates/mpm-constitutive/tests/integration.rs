//! The crate's integration tests, one module per file of `tests/`, built
//! as one test binary rather than one per file: each binary is linked on
//! its own, and the workspace's release test build took 344 s with a
//! binary per file against 228 s with one per crate (this machine, the
//! dependencies built). Run one file's tests with, for example,
//! `cargo test --release -p mpm-constitutive --test integration extremes::`.

mod extremes;
mod jaumann;
mod kit;
mod mu_i;
mod params;
mod properties;
mod verification;
mod wolffersdorff;
