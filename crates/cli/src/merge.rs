//! `spurdyn merge`: joins the directories of a sharded sweep or Monte Carlo
//! (`--shard 1/N` ... `--shard N/N`) into exactly the files one unsharded run
//! writes: the same `batch.json`, rows file, charts and statistics, and every
//! case's directory.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::batch::manifest::{Kind, Manifest};
use crate::batch::rows::{RowFile, select};
use crate::outdir::Owner;

/// Arguments of `spurdyn merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard directories (each written with --shard I/N).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
}

fn copy_tree(from: &Path, to: &Path) -> Result<(), String> {
    std::fs::create_dir_all(to).map_err(|e| crate::atomic::io_error("cannot create", to, &e))?;
    let entries =
        std::fs::read_dir(from).map_err(|e| format!("cannot read {}: {e}", from.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| e.to_string())?.path();
        let target = to.join(path.file_name().unwrap_or_default());
        if path.is_dir() {
            copy_tree(&path, &target)?;
        } else {
            crate::atomic::through(&target, |temporary| {
                std::fs::copy(&path, temporary).map(|_| ()).map_err(|e| {
                    format!(
                        "cannot copy {} to {}: {e}",
                        path.display(),
                        target.display()
                    )
                })
            })?;
        }
    }
    Ok(())
}

/// Runs `spurdyn merge`.
pub fn run(args: &MergeArgs) -> Result<String, String> {
    let manifests: Vec<Manifest> = args
        .shards
        .iter()
        .map(|d| Manifest::read(d))
        .collect::<Result<_, _>>()?;
    let whole = manifests[0].whole();
    let count = match manifests[0].shard {
        Some(s) => s.count,
        None => {
            return Err(format!(
                "{}: not a shard (written without --shard)",
                args.shards[0].display()
            ));
        }
    };
    let mut seen = vec![false; count];
    for (dir, m) in args.shards.iter().zip(&manifests) {
        if m.whole() != whole {
            return Err(format!(
                "{} belongs to another batch than {} (scenario, options or cases differ)",
                dir.display(),
                args.shards[0].display()
            ));
        }
        match m.shard {
            Some(s) if s.count == count && !seen[s.index - 1] => seen[s.index - 1] = true,
            Some(s) => {
                return Err(format!(
                    "{}: shard {}/{} given twice or from another split",
                    dir.display(),
                    s.index,
                    s.count
                ));
            }
            None => {
                return Err(format!(
                    "{}: not a shard (written without --shard)",
                    dir.display()
                ));
            }
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(format!("shard {}/{count} is missing", missing + 1));
    }
    // The merged directory is a batch directory like any other: locked for
    // the whole merge, and never another batch's.
    let _lock = crate::outdir::take(&args.out, Owner::Batch(whole.kind), false)?;
    crate::outdir::claim(&whole, &args.out, false).map_err(|_| {
        format!(
            "--out {}: holds another batch or other files; merge into an empty directory (or one holding this same merged batch)",
            args.out.display()
        )
    })?;
    let mut lines = Vec::new();
    for (dir, m) in args.shards.iter().zip(&manifests) {
        let path = dir.join(m.kind.rows_file());
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let rows = select(text.lines().skip(1), m);
        let expected = m.shard_cases().len();
        if rows.len() != expected {
            return Err(format!(
                "{} has {} of its {expected} cases: finish it (the same command with --resume) first",
                dir.display(),
                rows.len()
            ));
        }
        lines.extend(text.lines().skip(1).map(str::to_string));
        let cases = dir.join("cases");
        if cases.is_dir() {
            copy_tree(&cases, &args.out.join("cases"))?;
        }
    }
    let rows = select(lines.iter().map(String::as_str), &whole);
    whole.write(&args.out)?;
    RowFile::new(&args.out, &whole).rewrite_sorted(&rows)?;
    match whole.kind {
        Kind::Sweep => crate::sweep::finish(&whole, &rows, &args.out),
        Kind::Montecarlo => crate::montecarlo::finish(&whole, &rows, &args.out),
        Kind::Study => crate::study::finish(&whole, &rows, &args.out),
    }
}
