//! `spurdyn montecarlo`: N gear sets with independently drawn error phases
//! (error_seed = seed0, seed0 + 1, ...), the distribution of their metrics:
//! `DIR/montecarlo.csv`, `DIR/statistics.json` (mean, standard deviation,
//! percentiles), `DIR/histogram.png`, `DIR/batch.json` and each case's outputs.

use std::collections::BTreeMap;
use std::path::Path;

use clap::Args;
use serde::Serialize;

use crate::batch::manifest::{Case, Kind, Manifest, case_id};
use crate::batch::rows::{METRICS, Row};
use crate::batch::{self};
use crate::sweep::BatchArgs;

/// Arguments of `spurdyn montecarlo`.
#[derive(Debug, Args)]
pub struct MonteCarloArgs {
    #[command(flatten)]
    batch: BatchArgs,
    /// Number of gear sets (at most 100 000).
    #[arg(long)]
    samples: usize,
    /// Seed of the first gear set; set k uses seed0 + k.
    #[arg(long, default_value_t = 1)]
    seed0: u64,
}

/// Statistics of one metric over the successful cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Statistics {
    /// Cases counted.
    pub count: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1); 0 for one case.
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Percentiles by name (p5, p25, p50, p75, p95), linear interpolation
    /// between order statistics (the common "type 7" definition).
    pub percentiles: BTreeMap<String, f64>,
    /// Largest value.
    pub max: f64,
}

/// Percentile `q` (0..=1) of sorted `x` by linear interpolation.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    let h = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Statistics of `values` (None when empty).
pub fn statistics(values: &[f64]) -> Option<Statistics> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    Some(Statistics {
        count: n,
        mean,
        std: var.sqrt(),
        min: sorted[0],
        percentiles: [
            ("p5", 0.05),
            ("p25", 0.25),
            ("p50", 0.5),
            ("p75", 0.75),
            ("p95", 0.95),
        ]
        .iter()
        .map(|(k, q)| (k.to_string(), percentile(&sorted, *q)))
        .collect(),
        max: sorted[n - 1],
    })
}

/// Most gear sets one `montecarlo` runs: `batch.json` lists every case
/// (about 83 B each, 8 MB at the bound) and the batch reads it whole; a
/// larger study is several batches with disjoint `--seed0` ranges.
pub const MAX_SAMPLES: usize = batch::MAX_CASES;

/// Checks `--samples` and `--seed0`.
fn check_samples(samples: usize, seed0: u64) -> Result<(), String> {
    if samples == 0 {
        return Err("--samples 0: at least one gear set".into());
    }
    if samples > MAX_SAMPLES {
        return Err(format!(
            "--samples {samples}: at most {MAX_SAMPLES} gear sets a batch (its batch.json lists every case); run several batches with disjoint --seed0 ranges"
        ));
    }
    seed0
        .checked_add(samples as u64 - 1)
        .filter(|last| *last <= i64::MAX as u64)
        .map(|_| ())
        .ok_or_else(|| {
            format!(
                "--seed0 {seed0}: its {samples} gear sets run past the largest error_seed, {} (a TOML integer)",
                i64::MAX
            )
        })
}

/// Runs `spurdyn montecarlo`.
pub fn run(args: &MonteCarloArgs) -> Result<String, String> {
    check_samples(args.samples, args.seed0)?;
    let cases = (0..args.samples)
        .map(|k| {
            Case::new(
                case_id(k, args.samples),
                vec![(args.seed0 + k as u64).to_string()],
            )
        })
        .collect();
    let manifest = args.batch.manifest(
        Kind::Montecarlo,
        vec!["error_seed".into()],
        cases,
        "lte_pp_rad",
    )?;
    args.batch.run(&manifest, "--samples/--seed0", finish)
}

/// Writes the whole batch's statistics and histogram (not for a shard) and reports.
pub fn finish(manifest: &Manifest, rows: &[Row], dir: &Path) -> Result<String, String> {
    let mut report = batch::summary_line(manifest, rows, dir, "gear sets");
    if manifest.shard.is_some() {
        return Ok(report);
    }
    let by_metric: BTreeMap<&str, Statistics> = METRICS
        .iter()
        .filter_map(|m| {
            let v: Vec<f64> = rows.iter().filter_map(|r| r.metric(&m.name)).collect();
            statistics(&v).map(|s| (m.name.as_str(), s))
        })
        .collect();
    let path = dir.join("statistics.json");
    crate::atomic::write(&path, crate::to_json(&by_metric)? + "\n")?;
    if let Some(s) = by_metric.get("lte_pp_arcsec") {
        let values: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.metric("lte_pp_arcsec"))
            .collect();
        let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(1, 50);
        let title = format!(
            "LTE p-p over {} gear sets of {}: mean {:.2}, std {:.2} arcsec",
            s.count, manifest.scenario, s.mean, s.std
        );
        crate::batch_charts::histogram(
            &dir.join("histogram.png"),
            &title,
            "lte_pp_arcsec",
            &values,
            bins,
        )?;
        report.push_str(&format!(
            "\nLTE p-p mean {:.4e} rad, std {:.4e} rad, p95 {:.4e} rad; {} and histogram.png",
            by_metric["lte_pp_rad"].mean,
            by_metric["lte_pp_rad"].std,
            by_metric["lte_pp_rad"].percentiles["p95"],
            path.display()
        ));
    }
    batch::outcome(report, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_bounded_with_the_option_named() {
        assert_eq!(check_samples(MAX_SAMPLES, 1), Ok(()));
        let e = check_samples(MAX_SAMPLES + 1, 1).unwrap_err();
        assert!(e.starts_with("--samples 100001: at most 100000"), "{e}");
        assert!(check_samples(0, 1).unwrap_err().starts_with("--samples 0"));
        let e = check_samples(2, u64::MAX).unwrap_err();
        assert!(e.starts_with("--seed0 18446744073709551615"), "{e}");
    }

    #[test]
    fn statistics_of_a_known_sample() {
        // 1..=101: mean 51, sample std sqrt(n (n + 1) / 12) with n = 101
        // (the variance of consecutive integers, Bessel-corrected), exact
        // percentiles at the order statistics.
        let v: Vec<f64> = (1..=101).map(f64::from).collect();
        let s = statistics(&v).unwrap();
        assert_eq!(s.mean, 51.0);
        assert!((s.std - (101.0f64 * 102.0 / 12.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.percentiles["p5"], 6.0);
        assert_eq!(s.percentiles["p50"], 51.0);
        assert_eq!(s.percentiles["p95"], 96.0);
        assert_eq!((s.min, s.max), (1.0, 101.0));
        // Interpolation between order statistics.
        assert_eq!(percentile(&[0.0, 10.0], 0.25), 2.5);
        assert!(statistics(&[]).is_none());
        assert_eq!(statistics(&[3.0]).unwrap().std, 0.0);
    }
}
