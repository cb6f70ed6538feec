//! `summary.json`: figures, timings and event counts of a run, as pretty
//! JSON.

use std::path::Path;

use serde::Serialize;

use super::atomic::write_atomic_bytes;
use super::OutputError;

/// Write `value` as pretty-printed JSON (with a final newline), atomically.
/// Non-finite floats become `null`, as serde_json prints them.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<(), OutputError> {
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    bytes.push(b'\n');
    write_atomic_bytes(path, &bytes).map_err(|e| OutputError::write(path, e))
}
