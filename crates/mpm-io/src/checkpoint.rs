//! `checkpoint.bin`: what a run needs to go on from one of its snapshots
//! (`mpm run SCENARIO --restart RUN_DIR`; docs/architecture.md §Checkpoint
//! and restart). The file is the [`mpm_checkpoint`] codec's byte string:
//!
//! 1. [`MAGIC`] and the format [`VERSION`] (`u32`);
//! 2. the scenario's text, so that a restart with another scenario is
//!    refused;
//! 3. the run loop's place and the writer's series, tractions, snapshot
//!    list and flow-rate history ([`crate::run`]);
//! 4. the simulation's state ([`mpm_core::checkpoint`]);
//! 5. an FNV-1a hash (`u64`) of all the bytes before it, so that a damaged
//!    file is refused rather than read as another state.
//!
//! A run rewrites it atomically ([`crate::output::write_atomic_bytes`])
//! at each snapshot, so it always holds the last complete one.

use std::path::{Path, PathBuf};

use mpm_checkpoint::{DecodeError, Reader, Writer};

use crate::output::write_atomic_bytes;

/// The file's first bytes.
pub const MAGIC: &[u8; 20] = b"silo-mpm checkpoint\n";
/// Raised whenever what the file holds changes.
pub const VERSION: u32 = 1;

/// A checkpoint that cannot be restarted from; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{}: no checkpoint to restart from ({source}); a run writes one at each of its snapshots (output.every)", path.display())]
    Missing {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: not a readable silo-mpm checkpoint: {reason}", path.display())]
    Corrupt { path: PathBuf, reason: String },
    #[error("{}: written by a run of another scenario (or of another version of this one): restart with the scenario the run started with (the run folder keeps a copy, scenario.ron), or start a new run", path.display())]
    OtherScenario { path: PathBuf },
    #[error("{}: the run reached its end time already (t = {t} s): nothing to continue", path.display())]
    Complete { path: PathBuf, t: f64 },
    #[error("{}: cannot write the checkpoint: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// FNV-1a over `bytes`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A checkpoint's bytes up to the hash: [`MAGIC`], [`VERSION`] and the
/// scenario's text written; the caller adds the run's state.
pub fn start(scenario_text: &str) -> Writer {
    let mut w = Writer::new();
    for &b in MAGIC {
        w.u8(b);
    }
    w.u32(VERSION);
    w.str(scenario_text);
    w
}

/// Add the hash to `w` and write it to `path` atomically.
pub fn write(path: &Path, w: Writer) -> Result<usize, CheckpointError> {
    let mut bytes = w.into_bytes();
    let hash = fnv1a(&bytes);
    bytes.extend_from_slice(&hash.to_le_bytes());
    write_atomic_bytes(path, &bytes).map_err(|source| CheckpointError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(bytes.len())
}

/// The checkpoint at `path`, checked (magic, version, hash) and for
/// `scenario_text`: its bytes after the scenario, for [`Reader::new`].
pub fn read(path: &Path, scenario_text: &str) -> Result<Vec<u8>, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Missing {
        path: path.to_path_buf(),
        source,
    })?;
    let corrupt = |reason: String| CheckpointError::Corrupt {
        path: path.to_path_buf(),
        reason,
    };
    if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(corrupt("it does not begin as one does".into()));
    }
    let (body, hash) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(hash.try_into().expect("8 bytes")) {
        return Err(corrupt(
            "its check sum does not match (the file is damaged or was cut short)".into(),
        ));
    }
    let mut r = Reader::new(&body[MAGIC.len()..]);
    let version = r.u32().map_err(|e| corrupt(e.to_string()))?;
    if version != VERSION {
        return Err(corrupt(format!(
            "it is of format {version}, this program reads format {VERSION}"
        )));
    }
    let text = r.str().map_err(|e| corrupt(e.to_string()))?;
    if text != scenario_text {
        return Err(CheckpointError::OtherScenario {
            path: path.to_path_buf(),
        });
    }
    let at = body.len() - r.remaining();
    Ok(body[at..].to_vec())
}

/// A decoding error of the state in the checkpoint at `path`.
pub fn corrupt(path: &Path, e: DecodeError) -> CheckpointError {
    CheckpointError::Corrupt {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}
