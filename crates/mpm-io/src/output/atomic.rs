//! Atomic file replacement: write to a temporary file in the target's
//! folder, flush and sync it, then rename it over the target. A reader (or
//! a run interrupted half-way) sees either the old file or the new one,
//! never a truncated one (docs/architecture.md §Files a run writes).
//!
//! The temporary file lives in the same folder because `rename` is atomic
//! only within one file system. Its name, `.NAME.tmp-PID-N`, is hidden,
//! names the target, and is unique per process and call so that two threads
//! writing the same target do not share a temporary file.
//!
//! A process that must end at once (a second Ctrl-C during `mpm run`)
//! calls [`abandon_temporaries`] first: every temporary file in flight is
//! removed and no new one is created or renamed from then on, so that not
//! even a write cut off half-way leaves a `.NAME.tmp-*` file behind. The
//! temporaries in flight are listed under one lock, taken only to create,
//! rename or remove one, never while the contents are written.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary files in flight, and whether the process has abandoned
/// them (see [`abandon_temporaries`]).
struct InFlight {
    paths: Vec<PathBuf>,
    abandoned: bool,
}

static IN_FLIGHT: Mutex<InFlight> = Mutex::new(InFlight {
    paths: Vec::new(),
    abandoned: false,
});

fn in_flight() -> MutexGuard<'static, InFlight> {
    // A panic while the lock is held leaves the list as it was: still valid.
    IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner())
}

impl InFlight {
    fn check(&self) -> io::Result<()> {
        if self.abandoned {
            return Err(io::Error::new(
                io::ErrorKind::Interrupted,
                "the process is ending: no file is written any more",
            ));
        }
        Ok(())
    }

    fn forget(&mut self, path: &Path) {
        self.paths.retain(|p| p != path);
    }
}

/// Remove every temporary file in flight and refuse to create or rename
/// any from now on; for a process about to exit without finishing its
/// writes (`std::process::exit` runs no destructor). The targets keep
/// their last complete contents. Returns how many temporaries it removed.
pub fn abandon_temporaries() -> usize {
    let mut f = in_flight();
    f.abandoned = true;
    let n = f.paths.len();
    for p in f.paths.drain(..) {
        let _ = fs::remove_file(p);
    }
    n
}

/// Removes the temporary file unless disarmed: covers both an error and a
/// panic inside the caller's closure.
struct TempGuard {
    path: Option<PathBuf>,
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.path.take() {
            let mut f = in_flight();
            f.forget(&p);
            let _ = fs::remove_file(p);
        }
    }
}

fn temp_path(path: &Path) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} has no file name", path.display()),
        )
    })?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp_name = format!(".{}.tmp-{}-{n}", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(tmp_name))
}

/// Write `path` atomically: `f` writes the contents into a buffered
/// temporary file, which is then flushed, synced to disk and renamed over
/// `path`. On any error (or a panic in `f`) the temporary file is removed
/// and `path` is left as it was.
pub fn write_atomic(
    path: &Path,
    f: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> io::Result<()> {
    let tmp = temp_path(path)?;
    let file = {
        let mut f = in_flight();
        f.check()?;
        let file = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)?;
        f.paths.push(tmp.clone());
        file
    };
    let mut guard = TempGuard {
        path: Some(tmp.clone()),
    };
    let mut w = BufWriter::new(file);
    f(&mut w)?;
    w.flush()?;
    let file = w.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()?;
    drop(file);
    {
        let mut f = in_flight();
        f.check()?;
        fs::rename(&tmp, path)?;
        f.forget(&tmp);
        guard.path = None;
    }
    sync_parent(path);
    Ok(())
}

/// [`write_atomic`] for contents already in memory.
pub fn write_atomic_bytes(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// Make the rename itself durable. Best effort: some file systems refuse to
/// sync a directory, and the file is already complete either way.
fn sync_parent(path: &Path) {
    #[cfg(unix)]
    {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    #[cfg(not(unix))]
    let _ = path;
}
