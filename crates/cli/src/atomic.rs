//! Result files written whole or not at all: each is written to a temporary
//! name in its own directory and renamed into place only once complete, so a
//! full disk or an interruption leaves the old file or none, never a torn
//! one; the temporary is removed when the write fails.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// `what PATH: ERROR`, and for a full disk (ENOSPC, a quota) what to do:
/// the OS's own words ("No space left on device") do not say that the
/// work so far is kept.
pub fn io_error(what: &str, path: &Path, e: &std::io::Error) -> String {
    let hint = match e.kind() {
        std::io::ErrorKind::StorageFull | std::io::ErrorKind::QuotaExceeded => {
            " (ENOSPC: the disk holding it is full; free space, then run the same command with --resume)"
        }
        _ => "",
    };
    format!("{what} {}: {e}{hint}", path.display())
}

/// Whether an error text is a full disk's (as [`io_error`] or the OS words it).
pub fn is_disk_full(message: &str) -> bool {
    message.contains("ENOSPC")
        || message.contains("No space left on device")
        || message.contains("os error 28")
        || message.contains("os error 122")
}

/// A temporary name next to `path`, unique in this process, with `path`'s
/// extension (a figure's format follows it).
fn temporary(path: &Path) -> PathBuf {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(
        ".{name}.{}-{}.tmp{ext}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    ))
}

/// Writes `path` through `make`, which writes the file at the temporary path
/// it is given; renames it into place if `make` succeeds, removes it if not.
pub fn through(path: &Path, make: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), String> {
    let temporary = temporary(path);
    let result = make(&temporary).and_then(|()| {
        std::fs::rename(&temporary, path).map_err(|e| io_error("cannot write", path, &e))
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

/// Writes `path` with what `fill` writes (buffered).
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), String> {
    through(path, |temporary| {
        let written = || -> std::io::Result<()> {
            let mut out = BufWriter::new(std::fs::File::create(temporary)?);
            fill(&mut out)?;
            out.flush()
        };
        written().map_err(|e| io_error("cannot write", path, &e))
    })
}

/// Writes `bytes` as `path`.
pub fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), String> {
    write_with(path, |out| out.write_all(bytes.as_ref()))
}

/// The pid in a temporary's name `.NAME.PID-N.tmp[.EXT]`, if it is one.
fn writer_of(name: &str) -> Option<u32> {
    let stem = name.strip_prefix('.')?;
    let (head, _) = stem.rsplit_once(".tmp")?;
    let (_, id) = head.rsplit_once('.')?;
    let (pid, n) = id.split_once('-')?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Removes, under `dir`, the temporaries of writers that no longer run: a
/// process killed in the middle of a write (`kill -9`, a power cut) cannot
/// remove its own. A writer is known dead when `/proc` lists no such pid;
/// without `/proc` nothing is removed. Returns how many were.
pub fn remove_stale(dir: &Path) -> usize {
    let proc_fs = Path::new("/proc/self").exists();
    let mut removed = 0;
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if entry.file_type().is_ok_and(|t| t.is_dir()) {
            removed += remove_stale(&path);
        } else if let Some(pid) = writer_of(&entry.file_name().to_string_lossy())
            && proc_fs
            && pid != std::process::id()
            && !Path::new(&format!("/proc/{pid}")).exists()
            && std::fs::remove_file(&path).is_ok()
        {
            removed += 1;
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("spurdyn-atomic-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// Writes half a file, then fails as a full disk does.
    fn full_disk(out: &mut dyn Write) -> std::io::Result<()> {
        out.write_all(&[b'x'; 100_000])?;
        Err(std::io::Error::new(
            std::io::ErrorKind::StorageFull,
            "No space left on device",
        ))
    }

    #[test]
    fn a_failed_write_leaves_no_partial_file_and_no_temporary() {
        let dir = fresh("fail");
        let path = dir.join("timeseries.csv");
        let e = write_with(&path, full_disk).unwrap_err();
        assert!(
            e.contains("timeseries.csv") && e.contains("No space") && e.contains("ENOSPC"),
            "{e}"
        );
        assert!(is_disk_full(&e));
        // The OS's own error for ENOSPC gets the same hint.
        let os = io_error(
            "cannot append to",
            &path,
            &std::io::Error::from_raw_os_error(28),
        );
        assert!(os.contains("ENOSPC") && os.contains("--resume"), "{os}");
        assert!(!is_disk_full(
            "cannot write x: Permission denied (os error 13)"
        ));
        assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
        // Over an existing file: the old one is kept whole.
        write(&path, "old\n").unwrap();
        write_with(&path, full_disk).unwrap_err();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old\n");
        assert_eq!(listing(&dir), ["timeseries.csv"]);
        // A figure drawn at the temporary path, failing half-way.
        let e = through(&dir.join("lte.png"), |t| {
            assert_eq!(t.extension().unwrap(), "png");
            std::fs::write(t, b"\x89PNG half").unwrap();
            Err("cannot draw".into())
        })
        .unwrap_err();
        assert_eq!(e, "cannot draw");
        assert_eq!(listing(&dir), ["timeseries.csv"]);
    }

    #[test]
    fn temporaries_of_dead_writers_are_removed_and_others_kept() {
        let dir = fresh("stale");
        let cases = dir.join("cases").join("a");
        std::fs::create_dir_all(&cases).unwrap();
        // pid_max is at most 2^22 on Linux: this writer never ran.
        let dead = cases.join(".summary.json.4194999-3.tmp.json");
        std::fs::write(&dead, "{").unwrap();
        let mine = temporary(&cases.join("timeseries.csv"));
        std::fs::write(&mine, "t").unwrap();
        std::fs::write(cases.join("summary.json"), "{}").unwrap();
        std::fs::write(cases.join(".lock"), "").unwrap();
        assert_eq!(
            writer_of(".summary.json.4194999-3.tmp.json"),
            Some(4_194_999)
        );
        assert_eq!(writer_of(".lock"), None);
        assert_eq!(writer_of("summary.json"), None);
        assert_eq!(remove_stale(&dir), 1);
        let mut left = listing(&cases);
        left.sort();
        let mine = mine.file_name().unwrap().to_string_lossy().into_owned();
        let mut expected = vec![".lock".to_string(), mine, "summary.json".to_string()];
        expected.sort();
        assert_eq!(left, expected);
    }

    #[test]
    fn a_complete_write_replaces_the_file() {
        let dir = fresh("ok");
        let path = dir.join("summary.json");
        write(&path, "1").unwrap();
        write(&path, "2").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "2");
        assert_eq!(listing(&dir), ["summary.json"]);
    }
}
