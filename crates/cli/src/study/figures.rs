//! The study's figures: `figures/ID-NAME.png` and the CSV of exactly what
//! each one draws (`figures/ID-NAME.csv`, long format: one row per point).
//! Error profiles come from the first gear set's geometry, time series and
//! spectra from the first seed's runs, sweeps and unit charts from every
//! seed (mean and 95 % interval).

use std::path::{Path, PathBuf};

use serde::Serialize;
use spurdyn_scenario::{Edit, Scenario};

use super::claims::Data as _;
use super::file::{FigureKind, FigureSpec};
use super::{Results, case_of, relative};
use crate::compare::mean_ci;
use crate::plot::{Curve, Figure, Panel, SIZE, Series, decimate, pale, palette, write_figure};
use crate::plot_cmd::{PlotArgs, figure_of};

/// A written figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Written {
    /// Its id (`fig04`).
    pub id: String,
    /// The picture, relative to the study directory.
    pub png: String,
    /// The data behind it.
    pub csv: String,
    /// Numbers the figure shows that the report quotes.
    pub notes: Vec<String>,
}

/// Writes every figure of the study.
pub fn write_all(results: &Results, dir: &Path) -> Result<Vec<Written>, String> {
    let folder = dir.join("figures");
    std::fs::create_dir_all(&folder)
        .map_err(|e| crate::atomic::io_error("cannot create", &folder, &e))?;
    results
        .plan
        .study
        .figures
        .iter()
        .map(|spec| {
            let stem = format!("{}-{}", spec.id, spec.name);
            let (png, csv) = (
                folder.join(format!("{stem}.png")),
                folder.join(format!("{stem}.csv")),
            );
            let (figure, notes) = draw(spec, results, dir)?;
            write_figure(&png, &figure, "--out")?;
            crate::atomic::write(&csv, data_of(&figure))?;
            Ok(Written {
                id: spec.id.clone(),
                png: relative(dir, &png),
                csv: relative(dir, &csv),
                notes,
            })
        })
        .collect()
}

/// The CSV of what a figure draws: panel, curve, x, y. Long curves (the
/// time series) are reduced as the picture reduces them, to each pixel
/// column's first, lowest, highest and last point: the same extremes, in
/// kilobytes instead of megabytes.
fn data_of(figure: &Figure) -> String {
    let mut text = String::from("panel,curve,x,y\n");
    for (p, panel) in figure.panels.iter().enumerate() {
        let xs = panel
            .curves
            .iter()
            .flat_map(|c| c.series.points.iter().map(|q| q.0));
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        let range = panel.x_range.clone().unwrap_or(lo..hi);
        for curve in &panel.curves {
            let points = decimate(&curve.series.points, &range, figure.size.0 as usize);
            let label = if curve.series.label.contains([',', '"']) {
                format!("\"{}\"", curve.series.label.replace('"', "\"\""))
            } else {
                curve.series.label.clone()
            };
            for (x, y) in &points {
                text.push_str(&format!("{},{label},{x},{y}\n", p + 1));
            }
        }
    }
    text
}

fn draw(spec: &FigureSpec, results: &Results, dir: &Path) -> Result<(Figure, Vec<String>), String> {
    let at = |e: String| format!("figure {}: {e}", spec.id);
    let mut notes = Vec::new();
    let panels = match spec.kind {
        FigureKind::ProfileErrors | FigureKind::IndexErrors => {
            vec![errors_panel(spec, results).map_err(at)?]
        }
        FigureKind::Time | FigureKind::Spectrum | FigureKind::TimeSpectrum => {
            let (runs, labels, missing) = first_runs(spec, results, dir);
            if runs.is_empty() {
                return Err(at("none of its units' first-seed runs succeeded".into()));
            }
            notes.extend(missing);
            let mut panels = Vec::new();
            for spectrum in match spec.kind {
                FigureKind::Time => vec![false],
                FigureKind::Spectrum => vec![true],
                _ => vec![false, true],
            } {
                let args = PlotArgs::overlay(
                    runs.clone(),
                    labels.clone(),
                    spectrum,
                    String::new(),
                    PathBuf::new(),
                );
                let figure = figure_of(&args).map_err(at)?;
                panels.extend(figure.panels);
            }
            if let [a, b] = &panels[0].curves[..]
                && spec.kind != FigureKind::Spectrum
            {
                notes.push(correlation_note(&a.series, &b.series));
            }
            panels
        }
        FigureKind::Sweep => vec![sweep_panel(spec, results)],
        FigureKind::Units => vec![units_panel(spec, results)],
    };
    let height = 600 + 300 * (panels.len() as u32 - 1);
    Ok((
        Figure {
            title: spec.title.clone(),
            size: (SIZE.0, height),
            panels,
        },
        notes,
    ))
}

/// The first seed's time series of the figure's units, their labels, and
/// notes on the units left out.
fn first_runs(
    spec: &FigureSpec,
    results: &Results,
    dir: &Path,
) -> (Vec<PathBuf>, Vec<String>, Vec<String>) {
    let seed = results.plan.seeds[0];
    let mut runs = Vec::new();
    let mut labels = Vec::new();
    let mut missing = Vec::new();
    for unit in &spec.units {
        let case = case_of(unit, seed);
        let csv = dir.join("cases").join(&case).join("timeseries.csv");
        let ok = results
            .rows
            .get(case.as_str())
            .is_some_and(|r| r.outcome.is_ok());
        if ok && csv.is_file() {
            runs.push(csv);
            labels.push(
                results
                    .plan
                    .unit(unit)
                    .map_or(unit.clone(), |u| u.label.clone()),
            );
        } else {
            missing.push(format!("{unit} seed {seed} failed: not drawn"));
        }
    }
    (runs, labels, missing)
}

/// Pearson correlation of two curves sampled at the same x (seed 1's pair).
fn correlation_note(a: &Series, b: &Series) -> String {
    let n = a.points.len().min(b.points.len());
    let (x, y): (Vec<f64>, Vec<f64>) = (0..n).map(|i| (a.points[i].1, b.points[i].1)).unzip();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (mx, my) = (mean(&x), mean(&y));
    let sxy: f64 = x.iter().zip(&y).map(|(p, q)| (p - mx) * (q - my)).sum();
    let sxx: f64 = x.iter().map(|p| (p - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|q| (q - my).powi(2)).sum();
    let pp = |v: &[f64]| {
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().copied().fold(f64::INFINITY, f64::min)
    };
    format!(
        "first seed: correlation of {} and {} over the whole record {:.3}; their p-p ratio {:.3}",
        b.label,
        a.label,
        sxy / (sxx * syy).sqrt(),
        pp(&y) / pp(&x)
    )
}

/// The four gears' profile or index errors of the figure's first unit at the first seed.
fn errors_panel(spec: &FigureSpec, results: &Results) -> Result<Panel, String> {
    let unit = results
        .plan
        .unit(&spec.units[0])
        .ok_or_else(|| format!("no unit {}", spec.units[0]))?;
    let seed = results.plan.seeds[0];
    let mut edits = Edit::parse_all(&unit.sets).map_err(|e| e.to_string())?;
    edits.push(Edit::new("error_seed", seed as i64).by("the study's first seed"));
    let geometry = Scenario::load(&unit.scenario, &edits)
        .and_then(|s| s.geometry())
        .map_err(|e| e.to_string())?;
    let mut curves = Vec::new();
    for (g, gear) in geometry.gears.iter().enumerate() {
        let e = &gear.errors;
        let points: Vec<(f64, f64)> = if spec.kind == FigureKind::ProfileErrors {
            (0..=200)
                .map(|k| {
                    let t = k as f64 / 200.0;
                    let roll = e.active_start + t * (e.active_end - e.active_start);
                    (t, e.profile_at(roll) * 1e6)
                })
                .collect()
        } else {
            let teeth = e.index_by_tooth.len();
            (0..=teeth)
                .map(|k| (360.0 * k as f64 / teeth as f64, e.index_at(k as u32) * 1e6))
                .collect()
        };
        let series = Series {
            label: format!("gear {}", g + 1),
            points,
        };
        let curve = Curve::new(series, g);
        curves.push(if spec.kind == FigureKind::IndexErrors {
            curve.steps()
        } else {
            curve
        });
    }
    let (x_label, y_label) = if spec.kind == FigureKind::ProfileErrors {
        (
            "position on the active profile (0 start, 1 tip)",
            "profile error (um)",
        )
    } else {
        ("angular position of the tooth (deg)", "index error (um)")
    };
    Ok(Panel {
        x_label: x_label.into(),
        y_label: y_label.into(),
        curves,
        ..Panel::default()
    })
}

/// y-axis text and factor of a metric.
fn metric_axis(metric: &str) -> (String, f64) {
    match metric.strip_suffix("_rad") {
        Some(name) => (format!("{name} (urad)"), 1e6),
        None => (metric.to_string(), 1.0),
    }
}

/// A curve of means and two pale curves of the 95 % interval.
fn mean_band(label: String, points: &[(f64, f64, f64)], index: usize) -> Vec<Curve> {
    let color = palette(index);
    let line = |label: String, pick: fn(&(f64, f64, f64)) -> f64| {
        Curve::new(
            Series {
                label,
                points: points.iter().map(|p| (p.0, pick(p))).collect(),
            },
            index,
        )
    };
    vec![
        line(label, |p| p.1),
        line(String::new(), |p| p.1 - p.2)
            .colored(pale(color, 0.4))
            .width(1),
        line(String::new(), |p| p.1 + p.2)
            .colored(pale(color, 0.4))
            .width(1),
    ]
}

fn sweep_panel(spec: &FigureSpec, results: &Results) -> Panel {
    let metric = spec.metric.as_deref().unwrap_or("lte_pp_rad");
    let (y_label, factor) = metric_axis(metric);
    let mut curves = Vec::new();
    let mut keys = Vec::new();
    for (i, sweep) in spec.sweeps.iter().enumerate() {
        if let Some(s) = results.plan.study.sweeps.iter().find(|s| &s.id == sweep)
            && !keys.contains(&s.key)
        {
            keys.push(s.key.clone());
        }
        let label = results
            .plan
            .study
            .sweeps
            .iter()
            .find(|s| &s.id == sweep)
            .map_or(sweep.clone(), |s| s.label.clone());
        let points: Vec<(f64, f64, f64)> = results
            .sweep(sweep)
            .iter()
            .filter_map(|(unit, value)| {
                let v: Vec<f64> = results.values(unit, metric).into_iter().flatten().collect();
                let (m, _, half) = mean_ci(&v)?;
                let x = if spec.log_x { value.log10() } else { *value };
                Some((x, m * factor, half * factor))
            })
            // No NaN drawn: a point needs a mean and an interval (two runs).
            .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
            .collect();
        curves.extend(mean_band(
            format!("{label}: mean and 95 % interval over the seeds"),
            &points,
            i,
        ));
    }
    Panel {
        x_label: if spec.log_x {
            format!("log10 of {}", keys.join(", "))
        } else {
            keys.join(", ")
        },
        y_label,
        curves,
        ..Panel::default()
    }
}

fn units_panel(spec: &FigureSpec, results: &Results) -> Panel {
    let metric = spec.metric.as_deref().unwrap_or("lte_pp_rad");
    let (y_label, factor) = metric_axis(metric);
    let mut curves = Vec::new();
    for (i, unit) in spec.units.iter().enumerate() {
        let v: Vec<f64> = results.values(unit, metric).into_iter().flatten().collect();
        let Some((m, _, half)) = mean_ci(&v) else {
            continue;
        };
        let x = (i + 1) as f64;
        let label = results
            .plan
            .unit(unit)
            .map_or(unit.clone(), |u| u.label.clone());
        let half = if half.is_finite() { half } else { 0.0 };
        curves.push(Curve::new(
            Series {
                label: format!("{i}: {label}", i = i + 1),
                points: vec![(x, (m - half) * factor), (x, (m + half) * factor)],
            },
            i,
        ));
        curves.push(Curve::new(
            Series {
                label: String::new(),
                points: vec![(x - 0.25, m * factor), (x + 0.25, m * factor)],
            },
            i,
        ));
    }
    Panel {
        x_label: "unit (legend number): mean and 95 % interval over the seeds".into(),
        y_label,
        x_range: Some(0.5..spec.units.len() as f64 + 0.5),
        curves,
        ..Panel::default()
    }
}
