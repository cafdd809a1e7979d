//! `spurdyn sweep`: one scenario key (or a grid of two) over a list or range
//! of values, every case run in parallel; `DIR/sweep.csv`, `DIR/sweep.png`
//! (metric against the parameter, or a heat map for a grid), `DIR/batch.json`
//! and each case's own outputs under `DIR/cases/`.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::ScenarioArgs;
use crate::batch::manifest::{Case, Kind, Manifest, Shard, case_id};
use crate::batch::rows::{METRICS, Row, is_metric};
use crate::batch::{self, Execution};
use crate::run::{DynamicArgs, Write};

/// The batch options shared by `sweep` and `montecarlo`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub dynamic: DynamicArgs,
    /// Each case's static TE instead of a time integration.
    #[arg(long = "static")]
    pub static_te: bool,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Which files each case writes under cases/ (the rows file and the
    /// batch's own figure are always written).
    #[arg(long, value_enum, default_value = "all")]
    pub write: Write,
    /// Run only the I-th of N deterministic slices of the cases (e.g. 3/8);
    /// `spurdyn merge` joins the slices' directories.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Keep the rows already in --out and run only the missing cases.
    #[arg(long)]
    pub resume: bool,
    /// Delete the files of another batch in --out (batch.json, the rows
    /// file, cases/, the batch's figures) before running.
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Stop after this many cases, as an interruption would (for tests).
    #[arg(long, hide = true)]
    pub stop_after: Option<usize>,
}

impl BatchArgs {
    /// How to run.
    pub fn execution(&self) -> Result<Execution, String> {
        if self.threads == Some(0) {
            return Err("--threads 0: at least one thread".into());
        }
        Ok(Execution {
            threads: self.threads,
            resume: self.resume,
            force: self.force,
            quiet: self.quiet,
            stop_after: self.stop_after,
        })
    }

    /// Checks `manifest` (an error names `option`, what defines its cases),
    /// takes --out and runs it; `finish` writes the batch's own files and
    /// reports, with --out still held. Failed runs make it an error.
    pub fn run(
        &self,
        manifest: &Manifest,
        option: &str,
        finish: fn(&Manifest, &[Row], &Path) -> Result<String, String>,
    ) -> Result<String, String> {
        let execution = self.execution()?;
        batch::check(manifest).map_err(|e| format!("{option}: {e}"))?;
        let lock = crate::outdir::take_batch(manifest, &self.out, &execution)?;
        let rows = batch::run(manifest, &lock, execution)?;
        finish(manifest, &rows, &self.out)
    }

    /// The manifest of a batch of `kind` over `columns` and `cases`.
    pub fn manifest(
        &self,
        kind: Kind,
        columns: Vec<String>,
        cases: Vec<Case>,
        metric: &str,
    ) -> Result<Manifest, String> {
        let (integrator, tolerance_scale) = Manifest::run_options(&self.dynamic, self.static_te)?;
        Ok(Manifest {
            kind,
            scenario: self.scenario.scenario.clone(),
            sets: self.scenario.sets.clone(),
            t_end: self.dynamic.t_end,
            integrator,
            tolerance_scale,
            columns,
            cases,
            metric: metric.to_string(),
            write: self.write,
            study: None,
            shard: self.shard.as_deref().map(Shard::parse).transpose()?,
        })
    }
}

/// Arguments of `spurdyn sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    batch: BatchArgs,
    /// The scenario key to vary, e.g. pair1.normal_backlash_um.
    #[arg(long)]
    param: String,
    /// Its values, comma-separated (scenario syntax: 4, 0.5, "pem").
    #[arg(long, conflicts_with = "range")]
    values: Option<String>,
    /// Its values as a:b:n, n evenly spaced values from a to b.
    #[arg(long)]
    range: Option<String>,
    /// A second key, for a grid (heat map).
    #[arg(long, requires = "param")]
    param2: Option<String>,
    /// Values of --param2.
    #[arg(long, conflicts_with = "range2")]
    values2: Option<String>,
    /// Values of --param2 as a:b:n.
    #[arg(long)]
    range2: Option<String>,
    /// The metric sweep.png shows.
    #[arg(long, default_value = "lte_pp_rad")]
    metric: String,
}

/// The values of one swept key from `--values` or `--range`.
fn values(
    values: &Option<String>,
    range: &Option<String>,
    option: &str,
) -> Result<Vec<String>, String> {
    match (values, range) {
        (Some(list), None) => {
            let v: Vec<String> = split_values(list);
            if v.is_empty() || v.iter().any(|x| x.is_empty()) {
                return Err(format!(
                    "--values{option} {list:?}: expected a comma-separated list of values"
                ));
            }
            if let Some(twice) = v.iter().enumerate().find(|(i, x)| v[..*i].contains(x)) {
                return Err(format!(
                    "--values{option} {list:?}: the value {} is given twice",
                    twice.1
                ));
            }
            Ok(v)
        }
        (None, Some(r)) => {
            let bad = || {
                format!("--range{option} {r}: expected a:b:n with numbers a, b and a count n >= 1")
            };
            let parts: Vec<&str> = r.split(':').collect();
            let [a_text, b_text, n] = parts[..] else {
                return Err(bad());
            };
            let n: usize = n.trim().parse().map_err(|_| bad())?;
            if n == 0 {
                return Err(bad());
            }
            batch::check_count(Some(n), &format!("--range{option} {r}"))?;
            // Whole numbers stay whole (seeds, tooth counts) when the steps are.
            if let (Ok(a), Ok(b)) = (a_text.trim().parse::<i64>(), b_text.trim().parse::<i64>()) {
                let steps = n.saturating_sub(1).max(1) as i64;
                if n == 1 || (b - a) % steps == 0 {
                    return Ok((0..n as i64)
                        .map(|k| (a + (b - a) / steps * k).to_string())
                        .collect());
                }
            }
            let (a, b): (f64, f64) = (
                a_text.trim().parse().map_err(|_| bad())?,
                b_text.trim().parse().map_err(|_| bad())?,
            );
            if !a.is_finite() || !b.is_finite() {
                return Err(bad());
            }
            Ok((0..n)
                .map(|k| {
                    let x = if n == 1 {
                        a
                    } else {
                        a + (b - a) * k as f64 / (n - 1) as f64
                    };
                    format!("{x:?}")
                })
                .collect())
        }
        _ => Err(format!(
            "--param{option} needs --values{option} or --range{option}"
        )),
    }
}

/// Splits a value list at commas outside brackets, braces and quotes (so
/// inline tables and arrays stay whole).
fn split_values(list: &str) -> Vec<String> {
    let (mut out, mut current, mut depth, mut quoted) = (Vec::new(), String::new(), 0i32, false);
    for c in list.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                out.push(current.trim().to_string());
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    out.push(current.trim().to_string());
    out
}

/// Runs `spurdyn sweep`.
pub fn run(args: &SweepArgs) -> Result<String, String> {
    if !is_metric(&args.metric) {
        let names: Vec<&str> = METRICS.iter().map(|m| m.name.as_str()).collect();
        return Err(format!(
            "--metric {}: one of {}",
            args.metric,
            names.join(", ")
        ));
    }
    let first = values(&args.values, &args.range, "")?;
    let (columns, grid): (Vec<String>, Vec<Vec<String>>) = match &args.param2 {
        None => (
            vec![args.param.clone()],
            first.into_iter().map(|v| vec![v]).collect(),
        ),
        Some(p2) => {
            let second = values(&args.values2, &args.range2, "2")?;
            batch::check_count(
                first.len().checked_mul(second.len()),
                "--param and --param2",
            )?;
            (
                vec![args.param.clone(), p2.clone()],
                first
                    .iter()
                    .flat_map(|a| second.iter().map(move |b| vec![a.clone(), b.clone()]))
                    .collect(),
            )
        }
    };
    let n = grid.len();
    let cases = grid
        .into_iter()
        .enumerate()
        .map(|(i, values)| Case::new(case_id(i, n), values))
        .collect();
    let manifest = args
        .batch
        .manifest(Kind::Sweep, columns, cases, &args.metric)?;
    let option = match &args.param2 {
        None => format!("--param {}", args.param),
        Some(p2) => format!("--param {} / --param2 {p2}", args.param),
    };
    args.batch.run(&manifest, &option, finish)
}

/// Writes the whole sweep's chart (not for a shard) and reports.
pub fn finish(manifest: &Manifest, rows: &[Row], dir: &Path) -> Result<String, String> {
    let mut report = batch::summary_line(manifest, rows, dir, "cases");
    if manifest.shard.is_none() {
        let chart = dir.join("sweep.png");
        crate::batch_charts::sweep_chart(&chart, manifest, rows)?;
        report.push_str(&format!(" and {}", chart.display()));
    }
    batch::outcome(report, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_lists_and_ranges() {
        let v = values(
            &Some("1, 2.5,\"pem\",{ a = 1, b = [2, 3] }".into()),
            &None,
            "",
        )
        .unwrap();
        assert_eq!(v, ["1", "2.5", "\"pem\"", "{ a = 1, b = [2, 3] }"]);
        let r = values(&None, &Some("0:1:5".into()), "").unwrap();
        assert_eq!(r, ["0.0", "0.25", "0.5", "0.75", "1.0"]);
        assert_eq!(values(&None, &Some("3:4:1".into()), "").unwrap(), ["3"]);
        // Whole-number ranges with whole steps stay integers (seeds, teeth).
        assert_eq!(
            values(&None, &Some("1:9:5".into()), "").unwrap(),
            ["1", "3", "5", "7", "9"]
        );
        assert_eq!(
            values(&None, &Some("0:1:3".into()), "").unwrap(),
            ["0.0", "0.5", "1.0"]
        );
        for bad in ["0:1", "0:1:0", "a:1:3", "0:1:-2", "0:inf:3"] {
            let e = values(&None, &Some(bad.into()), "2").unwrap_err();
            assert!(e.starts_with("--range2"), "{e}");
        }
        assert!(
            values(&Some(",".into()), &None, "")
                .unwrap_err()
                .starts_with("--values")
        );
        assert!(
            values(&None, &None, "")
                .unwrap_err()
                .contains("needs --values")
        );
    }
}
