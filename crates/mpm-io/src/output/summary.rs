//! JSON files of a run folder (`summary.json`: figures, timings and event
//! counts; `geometry.json`: the scene), written pretty; read back by
//! [`super::summary_read`] and [`super::geometry_read`].

use std::path::Path;

use serde::{Deserialize, Serialize};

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

/// Read the JSON file `path` as a `T`; a malformed file is a parse error
/// naming its line.
pub(crate) fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::read(path, e))?;
    serde_json::from_str(&text).map_err(|e| OutputError::parse(path, e.line(), e.to_string()))
}
