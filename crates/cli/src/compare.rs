//! `spurdyn compare`: two scenarios over the same gear sets (error seeds),
//! compared in distribution. The drive is chaotic at light load, so one run's
//! p-p is one sample; what answers "does B lower the LTE of A?" is the paired
//! difference over seeds with its confidence interval.
//!
//! Each side is a Monte Carlo batch over the seeds (`DIR/a`, `DIR/b`, each
//! resumable, shardable and mergeable like `spurdyn montecarlo`); when both
//! are complete, `DIR/compare.json` and `DIR/compare.csv` give per metric the
//! two means and standard deviations, the mean paired difference (absolute and
//! per cent of A's mean) with its 95 % Student-t interval, the correlation of
//! the pairs and a verdict; `DIR/compare.png` shows the paired differences
//! per seed, and `DIR/lte-seed-S.png`, `DIR/spectrum-seed-S.png` the first
//! seed's runs overlaid when their time series were written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, StudentsT};

use crate::batch::manifest::{Case, Kind, Manifest, Shard, case_id};
use crate::batch::rows::{METRICS, Row};
use crate::batch::{self, Execution};
use crate::outdir::Owner;
use crate::plot::{Curve, Figure, Panel, SIZE, Series, write_figure};
use crate::plot_cmd::PlotArgs;
use crate::run::{DynamicArgs, Write};

/// Arguments of `spurdyn compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Scenario A, then scenario B: presets or TOML files (give it twice).
    #[arg(
        long = "scenario",
        value_name = "SCENARIO",
        num_args = 1,
        required = true
    )]
    scenarios: Vec<String>,
    /// Override a scenario key on both sides, e.g. --set run.settle_s=0.5 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// The error seeds (gear sets), `FIRST:LAST` or a comma list.
    #[arg(long, default_value = "1:16")]
    seeds: String,
    #[command(flatten)]
    dynamic: DynamicArgs,
    /// Side A is the static TE of its scenario (STE against B's DTE, say).
    #[arg(long)]
    static_a: bool,
    /// Side B is the static TE of its scenario.
    #[arg(long)]
    static_b: bool,
    /// Which files each run writes (`data` keeps the time series the overlays need).
    #[arg(long, value_enum, default_value = "data")]
    write: Write,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Run only the I-th of N slices of each side's seeds; `spurdyn merge`
    /// joins each side's slices (DIR/a, DIR/b), and a `--resume` run on the
    /// merged directory writes the comparison.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Keep the rows already in --out and run only the missing cases.
    #[arg(long)]
    resume: bool,
    /// Delete the files of other batches in DIR/a and DIR/b before running.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Stop after this many runs, as an interruption would (for tests).
    #[arg(long, hide = true)]
    stop_after: Option<usize>,
}

/// Parses a seed list given to `option` (`--seeds`): `FIRST:LAST`
/// (inclusive) or `a,b,c`.
pub fn seeds(option: &str, text: &str) -> Result<Vec<u64>, String> {
    let bad =
        || format!("{option} {text}: expected FIRST:LAST (e.g. 1:16) or a comma list of seeds");
    let seeds: Vec<u64> = match text.split_once(':') {
        Some((a, b)) => {
            let (a, b): (u64, u64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            );
            if b < a || b - a >= 100_000 {
                return Err(format!(
                    "{option} {text}: LAST must be at least FIRST and at most 99999 seeds"
                ));
            }
            (a..=b).collect()
        }
        None => text
            .split(',')
            .map(|s| s.trim().parse().map_err(|_| bad()))
            .collect::<Result<_, _>>()?,
    };
    if let Some(s) = seeds.iter().find(|s| **s > i64::MAX as u64) {
        return Err(format!(
            "{option} {text}: seed {s} is beyond the largest error_seed, {} (a TOML integer)",
            i64::MAX
        ));
    }
    let mut unique = seeds.clone();
    unique.sort_unstable();
    unique.dedup();
    if unique.len() != seeds.len() {
        return Err(format!("{option} {text}: a seed is given twice"));
    }
    Ok(seeds)
}

/// The comparison of one metric over the paired seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Paired {
    /// Seeds where both runs succeeded.
    pub n: usize,
    /// Mean over A's runs.
    pub mean_a: f64,
    /// Sample standard deviation over A's runs.
    pub std_a: f64,
    /// Mean over B's runs.
    pub mean_b: f64,
    /// Sample standard deviation over B's runs.
    pub std_b: f64,
    /// Mean paired difference B - A.
    pub diff: f64,
    /// Sample standard deviation of the paired differences.
    pub diff_std: f64,
    /// `diff` in per cent of |A's mean|, so that a fall reads negative
    /// whatever the sign of the metric (the LTE's mean is negative).
    pub diff_pct: f64,
    /// B's mean over A's (the DTE/STE p-p ratio when A is static); not the
    /// geometric mean of per-seed ratios a study's `ratio` rule decides on.
    pub ratio_of_means: f64,
    /// 95 % confidence interval of the mean difference (Student t, n - 1
    /// degrees of freedom).
    pub ci95: [f64; 2],
    /// The interval in per cent of |A's mean|.
    pub ci95_pct: [f64; 2],
    /// Pearson correlation of A's and B's values over the seeds (NaN when
    /// either does not vary).
    pub correlation: f64,
    /// `lower` or `higher` when the interval excludes zero, else
    /// `not significant`.
    pub verdict: &'static str,
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = if x.len() > 1 {
        x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

/// Mean, sample standard deviation and the half-width of the mean's 95 %
/// Student-t interval (NaN for one value); None when empty.
pub fn mean_ci(values: &[f64]) -> Option<(f64, f64, f64)> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let (mean, sd) = mean_std(values);
    let half = if n > 1 {
        t95(n - 1) * sd / (n as f64).sqrt()
    } else {
        f64::NAN
    };
    Some((mean, sd, half))
}

/// The two-sided 95 % quantile of Student's t with `df` degrees of freedom.
pub fn t95(df: usize) -> f64 {
    StudentsT::new(0.0, 1.0, df as f64).map_or(f64::NAN, |t| t.inverse_cdf(0.975))
}

/// The paired comparison of `a` and `b` (same seeds, same order); `None` for
/// fewer than two pairs, which leave no interval.
pub fn paired(a: &[f64], b: &[f64]) -> Option<Paired> {
    let n = a.len().min(b.len());
    if n < 2 {
        return None;
    }
    let (a, b) = (&a[..n], &b[..n]);
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    let ((mean_a, std_a), (mean_b, std_b), (diff, diff_std)) =
        (mean_std(a), mean_std(b), mean_std(&d));
    let half = t95(n - 1) * diff_std / (n as f64).sqrt();
    let ci95 = [diff - half, diff + half];
    let pct = |x: f64| 100.0 * x / mean_a.abs();
    let covariance = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - mean_a) * (y - mean_b))
        .sum::<f64>()
        / (n as f64 - 1.0);
    let verdict = if ci95[1] < 0.0 {
        "lower"
    } else if ci95[0] > 0.0 {
        "higher"
    } else {
        "not significant"
    };
    Some(Paired {
        n,
        mean_a,
        std_a,
        mean_b,
        std_b,
        diff,
        diff_std,
        diff_pct: pct(diff),
        ratio_of_means: mean_b / mean_a,
        ci95,
        ci95_pct: ci95.map(pct),
        correlation: covariance / (std_a * std_b),
        verdict,
    })
}

/// `compare.json`.
#[derive(Debug, Serialize)]
struct Report<'a> {
    scenario_a: &'a str,
    scenario_b: &'a str,
    sets: &'a [String],
    seeds: Vec<u64>,
    integrators: [&'a str; 2],
    t_end_s: Option<f64>,
    metrics: BTreeMap<&'a str, Paired>,
}

/// The values of `metric` for `seeds` in `rows`, where both sides have one.
fn pairs(metric: &str, seeds: &[u64], a: &[Row], b: &[Row]) -> (Vec<u64>, Vec<f64>, Vec<f64>) {
    let value = |rows: &[Row], seed: u64| {
        rows.iter()
            .find(|r| r.values.first().map(String::as_str) == Some(&seed.to_string()))
            .and_then(|r| r.metric(metric))
    };
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for &seed in seeds {
        if let (Some(x), Some(y)) = (value(a, seed), value(b, seed)) {
            out.0.push(seed);
            out.1.push(x);
            out.2.push(y);
        }
    }
    out
}

/// The paired differences of LTE p-p per seed, with their mean and interval.
fn differences_figure(seeds: &[u64], a: &[f64], b: &[f64], p: &Paired, title: String) -> Figure {
    let arcsec = spurdyn_model::metrics::ARCSEC_PER_RAD;
    let points: Vec<(f64, f64)> = seeds
        .iter()
        .zip(a.iter().zip(b))
        .map(|(s, (x, y))| (*s as f64, (y - x) * arcsec))
        .collect();
    let (first, last) = (
        seeds[0] as f64 - 0.5,
        *seeds.last().unwrap_or(&0) as f64 + 0.5,
    );
    let flat = |label: String, y: f64, index: usize| {
        Curve::new(
            Series {
                label,
                points: vec![(first, y), (last, y)],
            },
            index,
        )
    };
    let ci = p.ci95.map(|c| c * arcsec);
    let panel = Panel {
        x_label: "error seed (gear set)".into(),
        y_label: "LTE p-p, B - A (arcsec)".into(),
        curves: vec![
            Curve::new(
                Series {
                    label: "B - A per seed".into(),
                    points,
                },
                0,
            ),
            flat(
                format!("mean {:+.3} arcsec", p.diff * arcsec),
                p.diff * arcsec,
                1,
            ),
            flat(format!("95 % CI {:+.3}", ci[0]), ci[0], 2).width(1),
            flat(format!("95 % CI {:+.3}", ci[1]), ci[1], 2).width(1),
            flat(String::new(), 0.0, 7).width(1),
        ],
        ..Panel::default()
    };
    Figure {
        title,
        size: SIZE,
        panels: vec![panel],
    }
}

/// The manifest of one side.
fn side(
    args: &CompareArgs,
    scenario: &str,
    static_te: bool,
    cases: &[Case],
) -> Result<Manifest, String> {
    let (integrator, tolerance_scale) = Manifest::run_options(&args.dynamic, static_te)?;
    Ok(Manifest {
        kind: Kind::Montecarlo,
        scenario: scenario.to_string(),
        sets: args.sets.clone(),
        t_end: args.dynamic.t_end,
        integrator,
        tolerance_scale,
        columns: vec!["error_seed".into()],
        cases: cases.to_vec(),
        metric: "lte_pp_rad".into(),
        write: args.write,
        study: None,
        shard: args.shard.as_deref().map(Shard::parse).transpose()?,
    })
}

/// Runs `spurdyn compare`.
pub fn run(args: &CompareArgs) -> Result<String, String> {
    let [a, b] = &args.scenarios[..] else {
        return Err(format!(
            "--scenario: give exactly two (A, then B); {} given",
            args.scenarios.len()
        ));
    };
    if args.threads == Some(0) {
        return Err("--threads 0: at least one thread".into());
    }
    let seeds = seeds("--seeds", &args.seeds)?;
    if seeds.len() < 2 {
        return Err(format!(
            "--seeds {}: at least two seeds, for an interval",
            args.seeds
        ));
    }
    let cases: Vec<Case> = seeds
        .iter()
        .enumerate()
        .map(|(k, s)| Case::new(case_id(k, seeds.len()), vec![s.to_string()]))
        .collect();
    let sides = [("a", a, args.static_a), ("b", b, args.static_b)];
    let mut manifests = Vec::new();
    for (name, scenario, static_te) in sides {
        let manifest = side(args, scenario, static_te, &cases)?;
        batch::check(&manifest)
            .map_err(|e| format!("side {} (--scenario {scenario}): {e}", name.to_uppercase()))?;
        manifests.push(manifest);
    }
    // Held until the comparison is written: a second compare on this --out
    // is refused, not run beside this one.
    let _lock = crate::outdir::take(&args.out, Owner::Comparison, args.force)?;
    let mut rows = Vec::new();
    let mut report = String::new();
    let mut integrators = Vec::new();
    for ((name, scenario, _), manifest) in sides.into_iter().zip(&manifests) {
        integrators.push(manifest.integrator.clone());
        let dir = args.out.join(name);
        // A side not started when the comparison was interrupted starts now.
        let execution = Execution {
            threads: args.threads,
            resume: args.resume && dir.join(crate::batch::manifest::FILE).is_file(),
            force: args.force,
            quiet: args.quiet,
            stop_after: args.stop_after,
        };
        let lock = crate::outdir::take_batch(manifest, &dir, &execution)?;
        let side_rows = batch::run(manifest, &lock, execution)?;
        report.push_str(&format!(
            "{name} ({scenario}): {}\n",
            batch::summary_line(manifest, &side_rows, &dir, "gear sets")
        ));
        batch::failures(&side_rows).map_err(|e| {
            format!(
                "side {} (--scenario {scenario}): {e}\n{report}",
                name.to_uppercase()
            )
        })?;
        rows.push(side_rows);
    }
    if args.shard.is_some() {
        report.push_str("a shard: merge each side's shards, then --resume on the merged directory writes the comparison");
        return Ok(report);
    }
    // Every run succeeded (checked above); a metric that is not a number in
    // some run (a peak beyond the window's resolution) is left out rather
    // than averaged into NaN.
    let metrics: BTreeMap<&str, Paired> = METRICS
        .iter()
        .filter_map(|m| {
            let (_, x, y) = pairs(&m.name, &seeds, &rows[0], &rows[1]);
            let finite = x.len() == seeds.len() && x.iter().chain(&y).all(|v| v.is_finite());
            paired(&x, &y)
                .filter(|_| finite)
                .map(|p| (m.name.as_str(), p))
        })
        .collect();
    let json = Report {
        scenario_a: a,
        scenario_b: b,
        sets: &args.sets,
        seeds: seeds.clone(),
        integrators: [&integrators[0], &integrators[1]],
        t_end_s: args.dynamic.t_end,
        metrics: metrics.clone(),
    };
    let write = |file: &str, text: String| crate::atomic::write(&args.out.join(file), text);
    write("compare.json", crate::to_json(&json)? + "\n")?;
    let mut csv = String::from(
        "metric,n,mean_a,std_a,mean_b,std_b,diff,diff_pct,ratio_of_means,ci95_low,ci95_high,correlation,verdict\n",
    );
    for (m, p) in &metrics {
        csv.push_str(&format!(
            "{m},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            p.n,
            p.mean_a,
            p.std_a,
            p.mean_b,
            p.std_b,
            p.diff,
            p.diff_pct,
            p.ratio_of_means,
            p.ci95[0],
            p.ci95[1],
            // Undefined when a side does not vary: an empty field, not NaN.
            if p.correlation.is_finite() {
                p.correlation.to_string()
            } else {
                String::new()
            },
            p.verdict
        ));
    }
    write("compare.csv", csv)?;
    let mut written = vec!["compare.json", "compare.csv"];
    if let Some(p) = metrics.get("lte_pp_rad") {
        written.push("compare.png");
        let (paired_seeds, x, y) = pairs("lte_pp_rad", &seeds, &rows[0], &rows[1]);
        let title = format!(
            "LTE p-p of {b} - {a} over {} gear sets: {:+.2} % [{:+.2}, {:+.2}] ({})",
            p.n, p.diff_pct, p.ci95_pct[0], p.ci95_pct[1], p.verdict
        );
        write_figure(
            &args.out.join("compare.png"),
            &differences_figure(&paired_seeds, &x, &y, p, title),
            "--out",
        )?;
        report.push_str(&format!(
            "LTE p-p: A {:.4e} +- {:.2e} rad, B {:.4e} +- {:.2e} rad, B - A {:+.2} % (95 % CI {:+.2} to {:+.2} %): {}\n",
            p.mean_a, p.std_a, p.mean_b, p.std_b, p.diff_pct, p.ci95_pct[0], p.ci95_pct[1], p.verdict
        ));
    }
    report.push_str(&overlays(&args.out, &cases[0], seeds[0], a, b)?);
    report.push_str(&format!(
        "wrote {} in {}",
        written.join(", "),
        args.out.display()
    ));
    Ok(report)
}

/// The first seed's LTE and spectra of both sides overlaid, when both wrote
/// their time series; the note of what was drawn.
fn overlays(dir: &Path, case: &Case, seed: u64, a: &str, b: &str) -> Result<String, String> {
    let csv = |side: &str| {
        dir.join(side)
            .join("cases")
            .join(&case.id)
            .join("timeseries.csv")
    };
    let files = vec![csv("a"), csv("b")];
    if !files.iter().all(|f| f.is_file()) {
        return Ok("no time series written (--write summary): no overlays\n".into());
    }
    let labels = vec![format!("A: {a}"), format!("B: {b}")];
    for (name, spectrum) in [("lte", false), ("spectrum", true)] {
        let out = dir.join(format!("{name}-seed-{seed}.png"));
        let title = format!("seed {seed}: {a} against {b}");
        crate::plot_cmd::run(&PlotArgs::overlay(
            files.clone(),
            labels.clone(),
            spectrum,
            title,
            out,
        ))?;
    }
    Ok(format!(
        "overlays of seed {seed}: lte-seed-{seed}.png, spectrum-seed-{seed}.png\n"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_are_the_tables() {
        // Two-sided 95 % points of Student's t (any statistics table).
        for (df, t) in [(1, 12.7062), (4, 2.7764), (15, 2.1314), (1000, 1.9623)] {
            assert!((t95(df) - t).abs() < 1e-4, "df {df}: {}", t95(df));
        }
    }

    #[test]
    fn a_known_paired_sample() {
        // Differences 1, 2, 3, 4, 5: mean 3, std sqrt(2.5), CI 3 +- 2.7764 sqrt(2.5/5).
        let a = [10.0, 10.0, 10.0, 10.0, 10.0];
        let b = [11.0, 12.0, 13.0, 14.0, 15.0];
        let p = paired(&a, &b).unwrap();
        assert_eq!((p.n, p.mean_a, p.mean_b, p.diff), (5, 10.0, 13.0, 3.0));
        assert!((p.diff_std - 2.5f64.sqrt()).abs() < 1e-12);
        let half = 2.776_445_105 * (0.5f64).sqrt();
        assert!((p.ci95[0] - (3.0 - half)).abs() < 1e-6);
        assert_eq!(p.verdict, "higher");
        assert!((p.diff_pct - 30.0).abs() < 1e-12);
        // Identical sides: exactly zero, and not significant.
        let same = paired(&b, &b).unwrap();
        assert_eq!((same.diff, same.ci95), (0.0, [0.0, 0.0]));
        assert_eq!(same.verdict, "not significant");
        assert!((same.correlation - 1.0).abs() < 1e-12);
        assert!(paired(&[1.0], &[2.0]).is_none());
    }

    #[test]
    fn seeds_parse_ranges_and_lists() {
        assert_eq!(seeds("--seeds", "1:4"), Ok(vec![1, 2, 3, 4]));
        assert_eq!(seeds("--seeds", "7, 3,9"), Ok(vec![7, 3, 9]));
        for bad in [
            "4:1",
            "a:b",
            "1,1",
            "",
            "1:200000",
            "9223372036854775807:9223372036854775808",
        ] {
            assert!(
                seeds("--seeds", bad).unwrap_err().starts_with("--seeds"),
                "{bad}"
            );
        }
    }
}
