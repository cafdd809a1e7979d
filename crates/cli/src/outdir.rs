//! Whose an `--out` directory is. Every command that fills a directory with
//! results (a sweep, a Monte Carlo, a study, an optimization, a comparison)
//! takes it locked for its whole run, from the first file to its report,
//! and only when it is empty or already holds results of the same kind:
//! files of two kinds in one directory would read as one result. `--force`
//! deletes what spurdyn wrote there first; files of the user's own are
//! never deleted.

use std::path::Path;

use crate::batch::Execution;
use crate::batch::lock::{self, DirLock};
use crate::batch::manifest::{self, Kind, Manifest};

/// An optimization's first file, what `--resume` must find unchanged.
pub const OPTIMIZATION_SETUP: &str = "optimize-setup.json";
/// An optimization's report, what a study reads back.
pub const OPTIMIZATION_REPORT: &str = "optimize.json";

/// The kinds of result directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Owner {
    /// `sweep`, `montecarlo` or `study` (its `batch.json` says which).
    Batch(Kind),
    /// `optimize` (its `optimize-setup.json`).
    Optimization,
    /// `compare` (its sides `a/` and `b/`, its `compare.json`).
    Comparison,
}

impl Owner {
    /// As messages name it.
    pub fn name(self) -> &'static str {
        match self {
            Owner::Batch(Kind::Sweep) => "a sweep",
            Owner::Batch(Kind::Montecarlo) => "a Monte Carlo batch",
            Owner::Batch(Kind::Study) => "a study",
            Owner::Optimization => "an optimization",
            Owner::Comparison => "a comparison",
        }
    }

    /// The kind of results `dir` holds, from the file each kind writes first.
    pub fn of(dir: &Path) -> Option<Owner> {
        if let Ok(m) = Manifest::read(dir) {
            return Some(Owner::Batch(m.kind));
        }
        if dir.join(manifest::FILE).exists() {
            // An unreadable manifest is still a batch's.
            return Some(Owner::Batch(Kind::Sweep));
        }
        if dir.join(OPTIMIZATION_SETUP).exists() {
            return Some(Owner::Optimization);
        }
        let side = |s: &str| dir.join(s).join(manifest::FILE).exists();
        if side("a") || side("b") || dir.join("compare.json").exists() {
            return Some(Owner::Comparison);
        }
        None
    }
}

/// What spurdyn's commands write at the top of an `--out` (besides the
/// lock): what `--force` deletes.
const WRITTEN: &[&str] = &[
    // Batches.
    manifest::FILE,
    "sweep.csv",
    "montecarlo.csv",
    "cases",
    "sweep.png",
    "histogram.png",
    "statistics.json",
    // Studies.
    "study.csv",
    "REPORT.md",
    "report.json",
    "figures",
    "verify",
    "verify-reference.md",
    "verify-reference.json",
    "optimize",
    // Optimizations.
    OPTIMIZATION_SETUP,
    OPTIMIZATION_REPORT,
    "history.csv",
    "optimum.toml",
    "convergence.png",
    "pareto.csv",
    "pareto.png",
    "baseline",
    "optimum",
    "lte.png",
    "spectrum.png",
    // Comparisons (and their overlays, `lte-seed-S.png`, `spectrum-seed-S.png`).
    "a",
    "b",
    "compare.json",
    "compare.csv",
    "compare.png",
];

/// Whether `name` is one of the files [`WRITTEN`] lists.
fn written(name: &str) -> bool {
    WRITTEN.contains(&name)
        || ((name.starts_with("lte-seed-") || name.starts_with("spectrum-seed-"))
            && name.ends_with(".png"))
}

/// The entries of `dir` but its lock, sorted.
fn entries(dir: &Path) -> Result<Vec<String>, String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .and_then(|entries| {
            entries
                .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
                .collect()
        })
        .map_err(|e| crate::atomic::io_error("cannot read --out", dir, &e))?;
    names.retain(|n| n != lock::FILE);
    names.sort();
    Ok(names)
}

/// Deletes what spurdyn wrote in `dir` (`--force`).
pub fn clear(dir: &Path) -> Result<(), String> {
    for name in entries(dir)?.iter().filter(|n| written(n)) {
        let path = dir.join(name);
        let removed = if path.is_dir() {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
        match removed {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(crate::atomic::io_error("--force: cannot delete", &path, &e));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Takes `dir` (created if missing, then locked) for results of `owner`:
/// an empty directory or one of the same kind is taken as it is (the
/// command then checks that it is the same run); another kind's results or
/// other files are refused unless `force`, which deletes spurdyn's files.
pub fn take(dir: &Path, owner: Owner, force: bool) -> Result<DirLock, String> {
    let lock = DirLock::create(dir)?;
    let names = entries(dir)?;
    if names.is_empty() {
        return Ok(lock);
    }
    let found = Owner::of(dir);
    if found == Some(owner) {
        return Ok(lock);
    }
    if force {
        clear(dir)?;
        return Ok(lock);
    }
    let what = match found {
        Some(other) => format!("the results of {}", other.name()),
        None => format!(
            "other files ({})",
            names
                .iter()
                .take(3)
                .map(String::as_str)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    Err(format!(
        "--out {} already holds {what}, not {}'s: give a new --out, or --force to delete the files spurdyn wrote there first",
        dir.display(),
        owner.name()
    ))
}

/// Takes `dir` for the batch `manifest` ([`take`]) and, unless resuming,
/// makes it this batch's ([`claim`]).
pub fn take_batch(
    manifest: &Manifest,
    dir: &Path,
    execution: &Execution,
) -> Result<DirLock, String> {
    let lock = take(dir, Owner::Batch(manifest.kind), execution.force)?;
    if !execution.resume {
        claim(manifest, dir, execution.force)?;
    }
    Ok(lock)
}

/// Makes `dir` (taken with [`take`]) the batch `manifest`'s: an empty
/// directory or one of the same batch is used as it is; another batch of
/// its kind is refused unless `force`, which deletes spurdyn's files first.
pub fn claim(manifest: &Manifest, dir: &Path, force: bool) -> Result<(), String> {
    let empty = entries(dir)?.is_empty();
    if empty || Manifest::read(dir).is_ok_and(|m| m == *manifest) {
        return Ok(());
    }
    if force {
        return clear(dir);
    }
    Err(format!(
        "--out {} already holds another batch (its {} differs): use --resume to continue the same batch, --force to delete the old batch's files first, or a new --out",
        dir.display(),
        manifest::FILE,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh(name: &str) -> std::path::PathBuf {
        let dir =
            std::env::temp_dir().join(format!("spurdyn-outdir-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn each_kind_is_told_by_its_first_file_and_another_kind_is_refused() {
        let dir = fresh("kinds");
        assert_eq!(Owner::of(&dir), None);
        std::fs::create_dir_all(dir.join("a")).unwrap();
        std::fs::write(dir.join("a").join(manifest::FILE), "{").unwrap();
        assert_eq!(Owner::of(&dir), Some(Owner::Comparison));
        drop(take(&dir, Owner::Comparison, false).unwrap());
        let e = take(&dir, Owner::Optimization, false).unwrap_err();
        assert!(
            e.contains("a comparison") && e.contains("an optimization") && e.contains("--force"),
            "{e}"
        );
        // The user's own file survives --force; spurdyn's do not.
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        std::fs::write(dir.join("lte-seed-3.png"), "png").unwrap();
        drop(take(&dir, Owner::Optimization, true).unwrap());
        let left: Vec<String> = entries(&dir).unwrap();
        assert_eq!(left, ["notes.txt"]);
        // Files of nobody's are refused by name.
        let e = take(&dir, Owner::Batch(Kind::Sweep), false).unwrap_err();
        assert!(e.contains("notes.txt"), "{e}");
        std::fs::write(dir.join(OPTIMIZATION_SETUP), "{}").unwrap();
        assert_eq!(Owner::of(&dir), Some(Owner::Optimization));
    }
}
