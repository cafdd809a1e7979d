//! Batches of runs, the engine under `sweep` and `montecarlo`: a manifest of
//! cases, run in parallel (rayon), each writing its own outputs under
//! `DIR/cases/<id>/` and one CSV row that is appended the moment it finishes
//! (an interrupted batch keeps what it finished; `--resume` skips it), then
//! the rows sorted by case and the batch's summary files.
//!
//! Shards: `--shard I/N` runs the cases whose index is `I-1` modulo `N` and
//! writes only their rows; `spurdyn merge` joins shard directories into the
//! files one unsharded run writes. Cases are fully determined by the manifest
//! (scenario, overrides, seeds), so results do not depend on the thread count,
//! the shard split or the machine.

pub mod lock;
pub mod manifest;
pub mod rows;

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use rayon::prelude::*;

use crate::progress::Progress;
use crate::run;
use lock::DirLock;
use manifest::{Case, Manifest};
use rows::{Row, RowFile};

/// How a batch is run (not part of what it computes).
#[derive(Debug, Clone, Copy)]
pub struct Execution {
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Skip cases whose rows the directory already holds.
    pub resume: bool,
    /// Delete the files of another batch in the directory first.
    pub force: bool,
    /// No progress bar.
    pub quiet: bool,
    /// Stop after this many newly finished cases, as an interruption would
    /// (hidden option for the resume tests).
    pub stop_after: Option<usize>,
}

/// Set by Ctrl-C (SIGINT) during a batch: the workers take no new case.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Whether Ctrl-C stopped a batch (`main` then exits with status 130).
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Catches Ctrl-C for the rest of the process: the first stops the batch
/// after the cases being run, a second one ends the process at once.
pub fn catch_ctrl_c() -> Result<(), String> {
    static CAUGHT: OnceLock<Result<(), String>> = OnceLock::new();
    CAUGHT
        .get_or_init(|| {
            ctrlc::set_handler(|| {
                if INTERRUPTED.swap(true, Ordering::SeqCst) {
                    eprintln!("\ninterrupted again: stopping now");
                    std::process::exit(130);
                }
            })
            .map_err(|e| format!("cannot catch Ctrl-C: {e}"))
        })
        .clone()
}

/// Runs one case: its outputs under `dir/cases/<id>/` and its row.
fn run_case(manifest: &Manifest, case: &Case, dir: &Path) -> Row {
    let scenario = case.scenario(manifest);
    let result = case
        .edits(manifest)
        .and_then(|edits| run::resolve(scenario, &edits, manifest.t_end))
        .and_then(|p| {
            let mode = case.mode(manifest)?;
            let out = dir.join("cases").join(&case.id);
            let output = run::Output {
                dir: &out,
                scenario,
                figures: crate::figures::FigureOptions::default(),
                write: case.write(manifest),
            };
            Ok(run::execute(&p, mode, Some(&output), &|_| {})?.metrics)
        });
    Row::new(case, result)
}

/// Most cases one batch runs: `batch.json` lists every case (about 83 B
/// each, 8 MB at the bound) and the batch reads it whole; a larger study is
/// several batches (disjoint seeds, or shards of a smaller grid).
pub const MAX_CASES: usize = 100_000;

/// Refuses a batch of more than [`MAX_CASES`] cases before any is built;
/// `count` is the product of the case counts of the batch's dimensions
/// (None when it overflows), `option` what the user gave.
pub fn check_count(count: Option<usize>, option: &str) -> Result<(), String> {
    match count {
        Some(n) if n <= MAX_CASES => Ok(()),
        n => Err(format!(
            "{option}: {} runs, more than the {MAX_CASES} one batch holds (its batch.json lists every case); split it into several batches",
            n.map_or("more than 2^64".to_string(), |n| n.to_string())
        )),
    }
}

/// A case for messages: `error_seed = 5` (sweeps, Monte Carlo), or the
/// study unit and seed of its id.
fn describe(manifest: &Manifest, case: &Case) -> String {
    if case.own.is_some() {
        // A study's case: `UNIT.sSEED`.
        return match case.id.rsplit_once(".s") {
            Some((unit, seed)) => format!("unit {unit} at seed {seed}"),
            None => case.id.clone(),
        };
    }
    manifest
        .columns
        .iter()
        .zip(&case.values)
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Checks every case before the first run, so that no batch ends, hours
/// later, with runs that never could have run: each case's scenario is
/// loaded and validated (the keys and ranges of every value), and each
/// distinct design (the case's edits but the error seed, which moves only
/// the error phases) is resolved once (its stiffness tables and the design
/// checks that need them). The error names the first case that fails.
pub fn check(manifest: &Manifest) -> Result<(), String> {
    check_count(Some(manifest.cases.len()), "the batch")?;
    if manifest.cases.is_empty() {
        return Err("there are no cases".into());
    }
    let fail = |case: &Case, e: String| format!("{}: {e}", describe(manifest, case));
    let loaded: Vec<Result<String, String>> = manifest
        .cases
        .par_iter()
        .map(|case| {
            case.mode(manifest).map_err(|e| fail(case, e))?;
            let edits = case.edits(manifest).map_err(|e| fail(case, e))?;
            run::load(case.scenario(manifest), &edits, manifest.t_end)
                .map_err(|e| fail(case, e))?;
            Ok(design_of(manifest, case))
        })
        .collect();
    let mut designs = std::collections::BTreeMap::new();
    for (case, design) in manifest.cases.iter().zip(loaded) {
        designs.entry(design?).or_insert(case);
    }
    designs.into_par_iter().try_for_each(|(_, case)| {
        case.edits(manifest)
            .and_then(|edits| run::resolve(case.scenario(manifest), &edits, manifest.t_end))
            .map(|_| ())
            .map_err(|e| fail(case, e))
    })
}

/// What decides a case's design: its scenario and edits but the error seed.
fn design_of(manifest: &Manifest, case: &Case) -> String {
    let columns = manifest
        .columns
        .iter()
        .zip(&case.values)
        .filter(|(k, _)| k.as_str() != "error_seed")
        .map(|(k, v)| format!("{k}={v}"));
    let own = case.own.iter().flat_map(|o| o.sets.iter().cloned());
    std::iter::once(case.scenario(manifest).to_string())
        .chain(own.filter(|s| !s.starts_with("error_seed=")))
        .chain(columns)
        .collect::<Vec<_>>()
        .join("\n")
}

/// Runs `work` on a pool of `threads` workers (`--threads`), or on rayon's
/// global pool (all cores) when `None`.
pub fn on_threads<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> T + Send,
) -> Result<T, String> {
    match threads {
        None => Ok(work()),
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| format!("--threads {n}: {e}"))?
            .install(work)),
    }
}

/// This process's command line, quoted for a POSIX shell where needed.
pub fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-./:=,@%+".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The command that continues this interrupted one: its own command line,
/// with `--resume` added unless it has it.
pub fn continue_with(resuming: bool) -> String {
    let line = command_line();
    if resuming { line } else { line + " --resume" }
}

/// Runs `manifest` (this shard of it, checked with [`check`]) into the
/// directory `lock` holds (taken for it: `outdir::take_batch`); returns the rows of the shard's cases, sorted.
/// The rows file is complete and sorted afterwards. `--resume` keeps the
/// finished runs and runs the missing and the failed ones.
pub fn run(manifest: &Manifest, lock: &DirLock, execution: Execution) -> Result<Vec<Row>, String> {
    let dir = lock.dir();
    catch_ctrl_c()?;
    let mine = manifest.shard_cases();
    let file = RowFile::new(dir, manifest);
    let done = if execution.resume {
        manifest.check_resumable(dir)?;
        // What a killed run was writing when it died.
        crate::atomic::remove_stale(dir);
        // Failed runs are run again (a full disk since freed, say).
        let mut done = file.read_finished(manifest)?;
        done.retain(|r| r.outcome.is_ok());
        // Drop a row torn by the interruption, and the failed ones, before
        // appending after them.
        file.rewrite_sorted(&done)?;
        done
    } else {
        file.start()?;
        Vec::new()
    };
    manifest.write(dir)?;
    let todo: Vec<&Case> = mine
        .iter()
        .filter(|c| !done.iter().any(|r| r.case == c.id))
        .copied()
        .collect();
    let file = Mutex::new(file);
    let progress = Progress::cases(todo.len(), execution.quiet);
    let finished = AtomicUsize::new(0);
    let work = || {
        todo.par_iter().try_for_each(|case| {
            if interrupted()
                || execution
                    .stop_after
                    .is_some_and(|n| finished.load(Ordering::SeqCst) >= n)
            {
                return Err("stopped".to_string());
            }
            let row = run_case(manifest, case, dir);
            file.lock()
                .map_err(|_| "the rows file lock was poisoned".to_string())?
                .append(&row)?;
            finished.fetch_add(1, Ordering::SeqCst);
            progress.case_done();
            Ok(())
        })
    };
    let outcome = on_threads(execution.threads, work)?;
    progress.finish();
    let file = file
        .into_inner()
        .map_err(|_| "the rows file lock was poisoned".to_string())?;
    if let Err(e) = outcome {
        return Err(if e == "stopped" && interrupted() {
            format!(
                "interrupted: {} of {} cases are kept in {}; continue with: {}",
                done.len() + finished.into_inner(),
                mine.len(),
                dir.join(manifest.kind.rows_file()).display(),
                continue_with(execution.resume)
            )
        } else if e == "stopped" {
            format!(
                "stopped after {} cases as asked (--stop-after); --resume continues",
                finished.into_inner()
            )
        } else {
            e
        });
    }
    let rows = file.read_finished(manifest)?;
    file.rewrite_sorted(&rows)?;
    Ok(rows)
}

/// The first line of a batch's report: cases done, failed, where the rows are.
pub fn summary_line(manifest: &Manifest, rows: &[Row], dir: &Path, noun: &str) -> String {
    let failed = rows.iter().filter(|r| r.outcome.is_err()).count();
    format!(
        "{} of {} {noun} done ({failed} failed): {}",
        rows.len(),
        manifest.shard_cases().len(),
        dir.join(manifest.kind.rows_file()).display()
    )
}

/// `report` when every run of `rows` succeeded, else the failures (first)
/// and the report as the error.
pub fn outcome(report: String, rows: &[Row]) -> Result<String, String> {
    failures(rows)
        .map(|()| report.clone())
        .map_err(|e| format!("{e}\n{report}"))
}

/// `Ok` when every run of `rows` succeeded; else how many failed and why:
/// the first error of each kind (an error's text with its numbers taken
/// out, so that one cause over many cases is told once), and what to do.
/// A result with failed runs is never reported as a success: the rows are
/// kept, and `--resume` runs the failed ones again.
pub fn failures(rows: &[Row]) -> Result<(), String> {
    let errors: Vec<(&str, &str)> = rows
        .iter()
        .filter_map(|r| {
            r.outcome
                .as_ref()
                .err()
                .map(|e| (r.case.as_str(), e.as_str()))
        })
        .collect();
    if errors.is_empty() {
        return Ok(());
    }
    let mut kinds: Vec<(String, &str, &str, usize)> = Vec::new();
    for (case, error) in &errors {
        let kind: String = error
            .chars()
            .filter(|c| !c.is_ascii_digit())
            .collect::<String>();
        match kinds.iter_mut().find(|k| k.0 == kind) {
            Some(k) => k.3 += 1,
            None => kinds.push((kind, case, error, 1)),
        }
    }
    let listed: Vec<String> = kinds
        .iter()
        .map(|(_, case, error, n)| match n {
            1 => format!("{case}: {error}"),
            n => format!("{case} (and {} more like it): {error}", n - 1),
        })
        .collect();
    let disk = if errors.iter().any(|(_, e)| crate::atomic::is_disk_full(e)) {
        " The disk is full (ENOSPC): free space first."
    } else {
        ""
    };
    Err(format!(
        "{} of {} runs failed, so this is no result: {}.{disk} The finished runs are kept: the same command with --resume runs the failed ones again.",
        errors.len(),
        rows.len(),
        listed.join("; ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_resume_command_has_one_resume() {
        let line = command_line();
        assert_eq!(continue_with(true), line);
        assert_eq!(continue_with(false), format!("{line} --resume"));
    }

    #[test]
    fn failures_tell_each_kind_once_and_the_full_disk() {
        let row = |case: &str, outcome: Result<Vec<f64>, String>| Row {
            case: case.into(),
            values: vec![],
            outcome,
        };
        assert_eq!(failures(&[row("c0", Ok(vec![1.0]))]), Ok(()));
        let rows = [
            row("c0", Ok(vec![1.0])),
            row(
                "c1",
                Err("cannot write cases/c1/x.csv: No space left on device (os error 28)".into()),
            ),
            row(
                "c2",
                Err("cannot write cases/c2/x.csv: No space left on device (os error 28)".into()),
            ),
            row("c3", Err("diverged".into())),
        ];
        let e = failures(&rows).unwrap_err();
        assert!(e.starts_with("3 of 4 runs failed"), "{e}");
        assert!(
            e.contains("c1 (and 1 more like it)") && e.contains("c3: diverged"),
            "{e}"
        );
        assert!(!e.contains("c2:"), "{e}");
        assert!(e.contains("ENOSPC") && e.contains("--resume"), "{e}");
    }
}
