//! The exclusive lock of a batch directory, held for the whole batch so that
//! two batches never write into one `--out` at once: an OS lock on
//! `DIR/.lock`, which holds the holder's pid and command line. The operating
//! system releases the lock when its process ends, however it ends (a killed
//! run included), so a lock is never stale; the file itself stays.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The lock file's name in a batch directory.
pub const FILE: &str = ".lock";

/// A held lock on a batch directory, released when dropped.
#[derive(Debug)]
pub struct DirLock {
    _file: File,
    dir: PathBuf,
}

impl DirLock {
    /// Creates `dir` if missing and takes its lock.
    pub fn create(dir: &Path) -> Result<Self, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| crate::atomic::io_error("cannot create --out", dir, &e))?;
        Self::acquire(dir)
    }

    /// The directory held.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Takes the lock of `dir` (which exists) or says who holds it.
    pub fn acquire(dir: &Path) -> Result<Self, String> {
        let path = dir.join(FILE);
        let fail = |e: std::io::Error| format!("cannot lock --out {}: {e}", path.display());
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(fail)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let holder = match holder.trim() {
                    "" => "a process that is just starting".to_string(),
                    h => h.to_string(),
                };
                return Err(format!(
                    "--out {} is in use by another batch ({holder}); wait for it to end or use another --out \
                     (the lock on {} is released by the system when that process ends)",
                    dir.display(),
                    path.display()
                ));
            }
            Err(TryLockError::Error(e)) => return Err(fail(e)),
        }
        file.set_len(0).map_err(fail)?;
        writeln!(
            file,
            "pid {}: {}",
            std::process::id(),
            super::command_line()
        )
        .map_err(fail)?;
        Ok(Self {
            _file: file,
            dir: dir.to_path_buf(),
        })
    }
}
