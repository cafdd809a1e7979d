//! The charts of batches: a sweep's metric against its parameter (one curve
//! per value of the second parameter on a grid) and a Monte Carlo histogram.

use std::path::Path;

use crate::batch::manifest::Manifest;
use crate::batch::rows::Row;
use crate::plot::{LineChart, Series, write_line_chart};

/// A metric's axis label with its unit.
fn metric_label(metric: &str) -> String {
    let unit = if metric.ends_with("_arcsec") {
        "arcsec"
    } else if metric.ends_with("_rad") {
        "rad"
    } else if metric.ends_with("_n") {
        "N"
    } else {
        ""
    };
    if unit.is_empty() {
        metric.to_string()
    } else {
        format!("{metric} ({unit})")
    }
}

/// The numeric value of a case value (a number in scenario syntax), or its
/// position when the values are not numbers (model names, say).
fn abscissae(values: &[&str]) -> Vec<f64> {
    let numbers: Option<Vec<f64>> = values.iter().map(|v| v.trim().parse().ok()).collect();
    numbers.unwrap_or_else(|| (0..values.len()).map(|i| i as f64).collect())
}

/// `sweep.png`: the manifest's metric against the parameter, or a heat map
/// over a two-parameter grid.
pub fn sweep_chart(path: &Path, manifest: &Manifest, rows: &[Row]) -> Result<(), String> {
    if manifest.columns.len() == 2 {
        return grid_chart(path, manifest, rows);
    }
    let mut groups: Vec<(String, Vec<&Row>)> = Vec::new();
    for row in rows {
        let key = row.values.get(1).cloned().unwrap_or_default();
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, members)) => members.push(row),
            None => groups.push((key, vec![row])),
        }
    }
    let series: Vec<Series> = groups
        .iter()
        .map(|(key, members)| {
            let firsts: Vec<&str> = members.iter().map(|r| r.values[0].as_str()).collect();
            let points = abscissae(&firsts)
                .into_iter()
                .zip(members)
                .filter_map(|(x, r)| r.metric(&manifest.metric).map(|y| (x, y)))
                .collect();
            Series {
                label: if key.is_empty() {
                    manifest.metric.clone()
                } else {
                    key.clone()
                },
                points,
            }
        })
        .collect();
    let title = format!(
        "{} of {} against {}",
        manifest.metric, manifest.scenario, manifest.columns[0]
    );
    write_line_chart(
        path,
        &LineChart {
            title: &title,
            x_label: &manifest.columns[0],
            y_label: &metric_label(&manifest.metric),
            series: &series,
        },
        "--out",
    )
}

/// The distinct values of column `c` over the cases, in case order.
fn distinct(manifest: &Manifest, c: usize) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for case in &manifest.cases {
        if !out.contains(&case.values[c]) {
            out.push(case.values[c].clone());
        }
    }
    out
}

/// The heat map of a grid sweep.
fn grid_chart(path: &Path, manifest: &Manifest, rows: &[Row]) -> Result<(), String> {
    let (xs, ys) = (distinct(manifest, 0), distinct(manifest, 1));
    let mut z = vec![vec![None; ys.len()]; xs.len()];
    for row in rows {
        let i = xs.iter().position(|x| *x == row.values[0]);
        let j = ys.iter().position(|y| *y == row.values[1]);
        if let (Some(i), Some(j)) = (i, j) {
            z[i][j] = row.metric(&manifest.metric);
        }
    }
    let title = format!("{} of {}", manifest.metric, manifest.scenario);
    crate::heat_map::write_heat_map(
        path,
        &crate::heat_map::HeatMap {
            title: &title,
            x_label: &manifest.columns[0],
            x_values: &xs,
            y_label: &manifest.columns[1],
            y_values: &ys,
            z: &z,
            z_label: &metric_label(&manifest.metric),
        },
        "--out",
    )
}

/// A histogram of `values` as a step curve over `bins` equal bins.
pub fn histogram(
    path: &Path,
    title: &str,
    metric: &str,
    values: &[f64],
    bins: usize,
) -> Result<(), String> {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if !(lo.is_finite() && hi.is_finite()) || bins == 0 {
        return Err("histogram: no finite values".into());
    }
    let width = if hi > lo {
        (hi - lo) / bins as f64
    } else {
        1.0
    };
    let mut counts = vec![0usize; bins];
    for v in values {
        let k = (((v - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let mut points = vec![(lo, 0.0)];
    for (k, c) in counts.iter().enumerate() {
        let (a, b) = (lo + k as f64 * width, lo + (k + 1) as f64 * width);
        points.extend([(a, *c as f64), (b, *c as f64)]);
    }
    points.push((lo + bins as f64 * width, 0.0));
    write_line_chart(
        path,
        &LineChart {
            title,
            x_label: &metric_label(metric),
            y_label: "cases",
            series: &[Series {
                label: format!("{} cases", values.len()),
                points,
            }],
        },
        "--out",
    )
}
