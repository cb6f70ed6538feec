//! Claiming a run folder before a run writes into it (docs/architecture.md
//! §Files a run writes): a lock, so that two runs never write into one
//! folder at once (the `.pvd` of one would name the snapshots of the
//! other), and a check for an earlier run's files, which a run replaces
//! only when asked to, removing then only the files [`RunLayout`] names.
//!
//! The lock is an advisory lock of the operating system on the file
//! `.mpm-run.lock` ([`RunLayout::lock_file`]), which holds the process id
//! of the run for the message a second run prints. The system drops the
//! lock when its process ends, however it ends, so a lock file left by a
//! run that was killed is free and taken over. A process that exits at
//! once (a second Ctrl-C) removes its lock files first with
//! [`abandon_locks`].

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use super::RunLayout;

/// The lock files this process holds.
static HELD: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn held() -> MutexGuard<'static, Vec<PathBuf>> {
    HELD.lock().unwrap_or_else(|e| e.into_inner())
}

/// Remove the lock files this process holds, for a process about to exit
/// without dropping its [`RunLock`]s (`std::process::exit` runs no
/// destructor); the system releases the locks themselves at the exit.
pub fn abandon_locks() {
    for p in held().drain(..) {
        let _ = fs::remove_file(p);
    }
}

/// Why a run may not write into a folder.
#[derive(Debug, thiserror::Error)]
pub enum FolderError {
    /// Another run holds the folder's lock.
    #[error("{} is in use by another run ({}): wait for it to end, or write elsewhere (--out)", dir.display(), holder_text(*.pid))]
    Busy { dir: PathBuf, pid: Option<u32> },
    /// The folder holds the files of an earlier run.
    #[error("{} holds the files of another run ({}): rerun with --overwrite to replace them (only a run's own files are removed), or write elsewhere (--out)", dir.display(), file_list(files))]
    EarlierRun { dir: PathBuf, files: Vec<String> },
    /// The folder to go on in (`--restart`) is not there.
    #[error("{}: no such folder: give the folder of the run to go on with (the one that holds its checkpoint.bin)", dir.display())]
    NoFolder { dir: PathBuf },
    /// The path is a file.
    #[error("{} is a file, not a folder: give the run a folder of its own (--out; it is created if missing)", dir.display())]
    NotAFolder { dir: PathBuf },
    /// The folder cannot be made or written to (permissions, a read-only
    /// file system).
    #[error("the run folder {} cannot be {doing} ({reason}): choose a folder you can write to (--out)", dir.display())]
    NotWritable {
        dir: PathBuf,
        doing: &'static str,
        reason: String,
    },
    #[error("cannot prepare the run folder {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
}

/// What [`folder_error`] says of a folder it could not create.
const CREATED: &str = "created";

/// What went wrong making or opening a file in the folder `dir` (`doing`:
/// [`CREATED`], "written to"), in the folder's words where the cause is the
/// folder's; `path` the file (or the folder) the error came from.
fn folder_error(dir: &Path, path: &Path, doing: &'static str, e: io::Error) -> FolderError {
    use io::ErrorKind::*;
    match e.kind() {
        NotFound if !dir.exists() && doing != CREATED => FolderError::NoFolder {
            dir: dir.to_path_buf(),
        },
        NotADirectory | AlreadyExists if dir.is_file() => FolderError::NotAFolder {
            dir: dir.to_path_buf(),
        },
        PermissionDenied | ReadOnlyFilesystem | NotFound => FolderError::NotWritable {
            dir: dir.to_path_buf(),
            doing,
            reason: e.to_string(),
        },
        _ => FolderError::Io {
            path: path.to_path_buf(),
            source: e,
        },
    }
}

fn holder_text(pid: Option<u32>) -> String {
    match pid {
        Some(pid) => format!("process {pid}"),
        None => "process unknown".into(),
    }
}

/// The first few names, and how many there are in all.
fn file_list(files: &[String]) -> String {
    const SHOWN: usize = 3;
    let mut s = files
        .iter()
        .take(SHOWN)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if files.len() > SHOWN {
        s.push_str(&format!(", … {} files in all", files.len()));
    }
    s
}

fn io_error(path: &Path) -> impl FnOnce(io::Error) -> FolderError + '_ {
    move |source| FolderError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The lock of a run folder, held until dropped (which removes the lock
/// file).
#[derive(Debug)]
pub struct RunLock {
    /// Held open: the lock is this open file's.
    _file: File,
    path: PathBuf,
}

impl RunLock {
    /// Take the lock of the folder `dir` (which must exist), or say which
    /// process holds it.
    pub fn acquire(dir: &Path) -> Result<RunLock, FolderError> {
        let path = RunLayout::new(dir).lock_file();
        let err = io_error(&path);
        let mut file = loop {
            let file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .map_err(|e| folder_error(dir, &path, "written to", e))?;
            // fs4's lock: std's `File::try_lock` is newer than the
            // workspace's rust-version.
            match fs4::FileExt::try_lock(&file) {
                Ok(()) => {}
                Err(fs4::TryLockError::WouldBlock) => {
                    let pid = fs::read_to_string(&path)
                        .ok()
                        .and_then(|t| t.trim().parse().ok());
                    return Err(FolderError::Busy {
                        dir: dir.to_path_buf(),
                        pid,
                    });
                }
                Err(fs4::TryLockError::Error(e)) => return Err(io_error(&path)(e)),
            }
            // The holder before us removes the file as it lets go: if it
            // did between our opening and locking, we hold a file no one
            // else finds, and start again on the name.
            if is_at(&file, &path) {
                break file;
            }
        };
        file.set_len(0).map_err(io_error(&path))?;
        writeln!(file, "{}", std::process::id())
            .and_then(|()| file.sync_all())
            .map_err(err)?;
        held().push(path.clone());
        Ok(RunLock { _file: file, path })
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        // Remove the name while still holding the lock; closing the file
        // (after this) releases it.
        let mut held = held();
        held.retain(|p| p != &self.path);
        let _ = fs::remove_file(&self.path);
    }
}

/// Whether `file` is (still) the file at `path`.
fn is_at(file: &File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        path.is_file()
    }
}

/// Make `dir` ready for a run: create it, take its lock, and look for an
/// earlier run's files: refuse them, or with `overwrite` remove them (the
/// files [`RunLayout::is_run_file`] names, nothing else).
pub fn claim(dir: &Path, overwrite: bool) -> Result<RunLock, FolderError> {
    if dir.is_file() {
        return Err(FolderError::NotAFolder {
            dir: dir.to_path_buf(),
        });
    }
    fs::create_dir_all(dir).map_err(|e| folder_error(dir, dir, CREATED, e))?;
    let lock = RunLock::acquire(dir)?;
    let files = RunLayout::new(dir).run_files().map_err(io_error(dir))?;
    if files.is_empty() {
        return Ok(lock);
    }
    if !overwrite {
        return Err(FolderError::EarlierRun {
            dir: dir.to_path_buf(),
            files: files
                .iter()
                .filter_map(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .collect(),
        });
    }
    for f in &files {
        fs::remove_file(f).map_err(io_error(f))?;
    }
    Ok(lock)
}
