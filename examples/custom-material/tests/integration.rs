//! The crate's tests, one module per file of `tests/`, built as one test
//! binary (as the workspace's crates do: each binary is linked on its own).
//! Run one file's tests with, for example,
//! `cargo test --release -p custom-material --test integration kit::`.

mod kit;
mod outside;
mod restart;
mod scenario;
