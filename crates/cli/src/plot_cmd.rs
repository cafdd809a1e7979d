//! `spurdyn plot`: one column of several runs' CSV files overlaid in one
//! chart: the dynamic against the static TE, a run before and after a change.
//! `--sweep DIR` takes the runs from a sweep directory, one per case, labelled
//! with the case's values; `--spectrum` overlays the column's amplitude
//! spectra instead, each over its run's analysis window, with the first
//! run's characteristic frequencies marked as on the run figures.
//!
//! The columns of `timeseries.csv` are labelled from the channel table
//! (`spurdyn_model::channels`); other columns by their name, with the unit
//! that the name's suffix gives (`_rad` rad, `_m` m, `_n` N, `_n_per_m` N/m,
//! `_s` s, `_nm` N m, ...). The LTE (`lte_rad`) is shown in
//! arcsec unless `--unit rad` is given, as in the run figures; other angle
//! columns (shaft angles of many radians) stay in rad unless `--unit arcsec`.
//! The CSV files are simple numeric tables with a header line, as spurdyn
//! writes them; no quoting.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use clap::Args;
use serde::Deserialize;
use spurdyn_model::channels;

use crate::batch::manifest::{self, Manifest};
use crate::batch::rows::RowFile;
use crate::figures::{AngleUnit, spectrum_limit_hz, spectrum_panel, spectrum_points};
use crate::plot::{Curve, Figure, Panel, SIZE, Scale, Series, format_of, write_figure};

/// Arguments of `spurdyn plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A CSV file with a header line, e.g. a run's timeseries.csv; repeat for
    /// more curves.
    #[arg(
        long = "csv",
        value_name = "FILE",
        required_unless_present = "sweep",
        conflicts_with = "sweep"
    )]
    csv: Vec<PathBuf>,
    /// A sweep directory (spurdyn sweep --out): one curve per case with a
    /// timeseries.csv, labelled KEY = VALUE from its batch.json; failed and
    /// unfinished cases are skipped with a note.
    #[arg(long, value_name = "DIR")]
    sweep: Option<PathBuf>,
    /// Column on the y axis (with --spectrum: the column whose spectra are
    /// overlaid).
    #[arg(long, value_name = "COLUMN", default_value = "lte_rad")]
    y: String,
    /// Column on the x axis (with --spectrum: the time column).
    #[arg(long, value_name = "COLUMN", default_value = "t_s")]
    x: String,
    /// Overlay the amplitude spectra of --y instead, each over its run's
    /// analysis window (from the summary.json beside its CSV, else the whole
    /// record), with the first run's characteristic frequencies marked.
    #[arg(long)]
    spectrum: bool,
    /// Amplitude axis of --spectrum.
    #[arg(long, value_enum, default_value = "log", requires = "spectrum")]
    spectrum_scale: Scale,
    /// Legend labels, comma-separated, one per --csv (default: the shortest
    /// path endings that tell the files apart).
    #[arg(
        long,
        value_name = "A,B,...",
        value_delimiter = ',',
        conflicts_with = "sweep"
    )]
    labels: Option<Vec<String>>,
    /// Unit of an angle column (*_rad) on the y axis [default: arcsec for
    /// lte_rad, rad for the others].
    #[arg(long, value_enum)]
    unit: Option<AngleUnit>,
    /// Chart title (default: the column and the labels or the swept keys).
    #[arg(long)]
    title: Option<String>,
    /// Output file, .png or .svg.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

impl PlotArgs {
    /// The LTE (or its spectrum) of the runs `csv` overlaid with `labels`,
    /// as `spurdyn plot --csv ... --labels ... [--spectrum]` draws it.
    pub fn overlay(
        csv: Vec<PathBuf>,
        labels: Vec<String>,
        spectrum: bool,
        title: String,
        out: PathBuf,
    ) -> Self {
        Self {
            csv,
            sweep: None,
            y: "lte_rad".into(),
            x: "t_s".into(),
            spectrum,
            spectrum_scale: Scale::Log,
            labels: Some(labels),
            unit: None,
            title: Some(title),
            out,
        }
    }
}

/// Angle columns shown in arcsec unless `--unit rad`: transmission errors,
/// small angles that specifications give in arcsec.
const ARCSEC_COLUMNS: [&str; 1] = ["lte_rad"];

/// What `column` is and its unit: the channel's label and unit for the
/// columns of `timeseries.csv`, else (other CSV files) the name without its
/// unit suffix and the suffix's unit.
fn describe(column: &str) -> (&str, Option<&'static str>) {
    match channels::by_name(column) {
        Some(c) => (c.label, c.unit),
        None => channels::split_unit(column),
    }
}

/// How one column is shown: axis label and the factor from file values.
#[derive(Debug, PartialEq)]
struct Axis {
    label: String,
    factor: f64,
}

/// The axis of `column`; `unit` (from `--unit`) applies to angle columns only.
fn axis(column: &str, unit: Option<AngleUnit>) -> Result<Axis, String> {
    let (what, column_unit) = describe(column);
    if column_unit != Some("rad") {
        if let Some(u) = unit {
            return Err(format!(
                "--unit {}: column {column} is not an angle (its name does not end in _rad)",
                u.symbol()
            ));
        }
        return Ok(Axis {
            label: column_unit.map_or_else(|| what.to_string(), |u| format!("{what} ({u})")),
            factor: 1.0,
        });
    }
    let angle = unit.unwrap_or(if ARCSEC_COLUMNS.contains(&column) {
        AngleUnit::Arcsec
    } else {
        AngleUnit::Rad
    });
    Ok(Axis {
        label: format!("{what} ({})", angle.symbol()),
        factor: angle.per_rad(),
    })
}

/// The (x, y) pairs of columns `x` and `y` of `source`'s CSV file.
/// Errors name the file as the source does and the option whose column is
/// missing.
fn read_points(source: &Source, x: &str, y: &str) -> Result<Vec<(f64, f64)>, String> {
    let (path, file) = (&source.csv, &source.name);
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read it: {e}"))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| format!("{file}: the file is empty"))?;
    let names: Vec<&str> = header
        .trim_start_matches('\u{feff}')
        .split(',')
        .map(str::trim)
        .collect();
    let index = |column: &str, option: &str| {
        names.iter().position(|n| *n == column).ok_or_else(|| {
            format!(
                "{option} {column}: no such column in {}; available: {}",
                path.display(),
                names.join(", ")
            )
        })
    };
    let (ix, iy) = (index(x, "--x")?, index(y, "--y")?);
    let mut points = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        // A row longer or shorter than the header is a torn or mixed file,
        // whose columns cannot be trusted to line up.
        if fields.len() != names.len() {
            return Err(format!(
                "{file} line {}: {} fields where the header has {}",
                n + 1,
                fields.len(),
                names.len()
            ));
        }
        let value = |i: usize, column: &str| -> Result<f64, String> {
            // In range: the row has as many fields as the header.
            let field = fields[i];
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{file} line {}: {column} = '{field}' is not a finite number",
                        n + 1
                    )
                })
        };
        points.push((value(ix, x)?, value(iy, y)?));
    }
    if points.is_empty() {
        return Err(format!("{file}: no data rows under the header"));
    }
    Ok(points)
}

/// The shortest path endings (last component, last two, ...) that tell the
/// files apart: runs all write `timeseries.csv`, their directories differ.
fn default_labels(paths: &[PathBuf]) -> Vec<String> {
    let ending = |p: &Path, k: usize| -> String {
        let parts: Vec<_> = p.components().collect();
        let tail: PathBuf = parts[parts.len().saturating_sub(k)..].iter().collect();
        tail.display().to_string()
    };
    let depth = paths
        .iter()
        .map(|p| p.components().count())
        .max()
        .unwrap_or(1);
    (1..=depth)
        .map(|k| paths.iter().map(|p| ending(p, k)).collect::<Vec<_>>())
        .find(|labels| {
            let mut sorted = labels.clone();
            sorted.sort();
            sorted.dedup();
            sorted.len() == labels.len()
        })
        .unwrap_or_else(|| paths.iter().map(|p| p.display().to_string()).collect())
}

/// One run to overlay.
#[derive(Debug, Clone, PartialEq)]
struct Source {
    /// Its CSV file.
    csv: PathBuf,
    /// How errors name it: `--csv FILE`, or `--sweep DIR` and the case's file.
    name: String,
    /// Its legend text.
    label: String,
}

/// The runs of an overlay, what they are (for the default title) and the
/// notes on runs left out.
#[derive(Debug, Clone, PartialEq)]
struct Sources {
    runs: Vec<Source>,
    what: String,
    notes: Vec<String>,
}

/// The labels: `--labels` if given (one per `--csv`), else [`default_labels`].
fn labels(args: &PlotArgs) -> Result<Vec<String>, String> {
    match &args.labels {
        None => Ok(default_labels(&args.csv)),
        Some(labels) if labels.len() == args.csv.len() => Ok(labels.clone()),
        Some(labels) => Err(format!(
            "--labels: {} labels ({}) for {} --csv files; give one label per file",
            labels.len(),
            labels.join(","),
            args.csv.len()
        )),
    }
}

/// The `--csv` files with their labels.
fn csv_sources(args: &PlotArgs) -> Result<Sources, String> {
    let labels = labels(args)?;
    Ok(Sources {
        runs: args
            .csv
            .iter()
            .zip(&labels)
            .map(|(csv, label)| Source {
                csv: csv.clone(),
                name: format!("--csv {}", csv.display()),
                label: label.clone(),
            })
            .collect(),
        what: labels.join(" vs "),
        notes: Vec::new(),
    })
}

/// The cases of the sweep directory `dir` (this shard's, in case order) that
/// finished and have a `timeseries.csv`, labelled `KEY = VALUE` (joined by
/// commas on a grid); the others are left out with a note each.
fn sweep_sources(dir: &Path) -> Result<Sources, String> {
    let option = format!("--sweep {}", dir.display());
    if !dir.is_dir() {
        return Err(format!("{option}: no such directory"));
    }
    if !dir.join(manifest::FILE).is_file() {
        return Err(format!(
            "{option}: no {} (not a directory written by spurdyn sweep)",
            manifest::FILE
        ));
    }
    let batch = Manifest::read(dir).map_err(|e| format!("{option}: {e}"))?;
    let rows = RowFile::new(dir, &batch)
        .read_finished(&batch)
        .map_err(|e| format!("{option}: {e}"))?;
    let (mut runs, mut notes) = (Vec::new(), Vec::new());
    for case in batch.shard_cases() {
        let label = batch
            .columns
            .iter()
            .zip(&case.values)
            .map(|(key, value)| format!("{key} = {value}"))
            .collect::<Vec<_>>()
            .join(", ");
        let file = Path::new("cases").join(&case.id).join("timeseries.csv");
        let csv = dir.join(&file);
        let skipped = match rows.iter().find(|r| r.case == case.id).map(|r| &r.outcome) {
            None => Some(format!(
                "not finished (no row in {})",
                batch.kind.rows_file()
            )),
            Some(Err(e)) => Some(format!("it failed: {e}")),
            Some(Ok(_)) if !csv.is_file() => Some(format!("no {}", file.display())),
            Some(Ok(_)) => None,
        };
        match skipped {
            Some(why) => notes.push(format!("skipped {} ({label}): {why}", case.id)),
            None => runs.push(Source {
                name: format!("{option}: {}", file.display()),
                csv,
                label,
            }),
        }
    }
    if runs.is_empty() {
        return Err(format!(
            "{option}: no case to plot; {}",
            if notes.is_empty() {
                "the batch has no cases".to_string()
            } else {
                notes.join("; ")
            }
        ));
    }
    Ok(Sources {
        runs,
        what: format!("sweep of {}", batch.columns.join(" x ")),
        notes,
    })
}

/// The runs named on the command line.
fn sources(args: &PlotArgs) -> Result<Sources, String> {
    match &args.sweep {
        Some(dir) => sweep_sources(dir),
        None => csv_sources(args),
    }
}

/// Column `y` against column `x` of each run, scaled to the axes' units.
fn time_curves(
    runs: &[Source],
    (x, x_axis): (&str, &Axis),
    (y, y_axis): (&str, &Axis),
) -> Result<Vec<Series>, String> {
    runs.iter()
        .map(|run| {
            let points = read_points(run, x, y)?
                .into_iter()
                .map(|(a, b)| (a * x_axis.factor, b * y_axis.factor))
                .collect();
            Ok(Series {
                label: run.label.clone(),
                points,
            })
        })
        .collect()
}

/// What a run's `summary.json` tells its spectrum.
#[derive(Debug, Clone, PartialEq, Deserialize)]
struct RunSummary {
    /// The analysis window [start, end] (s).
    window_s: [f64; 2],
    /// The characteristic frequencies by name (Hz).
    characteristic_frequencies_hz: BTreeMap<String, f64>,
}

/// The `summary.json` beside `run`'s CSV file, if there is one.
fn run_summary(run: &Source) -> Result<Option<RunSummary>, String> {
    let path = run.csv.with_file_name("summary.json");
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("{}: cannot read {}: {e}", run.name, path.display())),
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| format!("{}: {}: {e}", run.name, path.display()))
}

/// Fewest samples a spectrum is computed from (the signal module's minimum).
const MIN_SPECTRUM_SAMPLES: usize = 4;
/// How far a time step may stray from the mean step, relative to it, for the
/// record to count as uniformly sampled (CSV times are rounded decimals).
const STEP_TOLERANCE: f64 = 1e-3;

/// The overlaid spectra and what the first run marks on them.
#[derive(Debug, Clone)]
struct Spectra {
    /// One spectrum per run, in the runs' order.
    series: Vec<Series>,
    /// The highest frequency shown (Hz).
    f_max_hz: f64,
    /// The first run's characteristic frequencies (empty without its
    /// summary.json).
    frequencies: BTreeMap<String, f64>,
    /// The first run's bin spacing (Hz), which decides what it can resolve.
    resolution_hz: f64,
}

/// A run's column over its window, scaled by `factor`, and its sample rate.
fn windowed(
    run: &Source,
    (time, column): (&str, &str),
    factor: f64,
    window: Option<[f64; 2]>,
) -> Result<(Vec<f64>, f64), String> {
    let points = read_points(run, time, column)?;
    let [start, end] = window.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
    let (t, values): (Vec<f64>, Vec<f64>) = points
        .into_iter()
        .filter(|(t, _)| (start..=end).contains(t))
        .map(|(t, v)| (t, v * factor))
        .unzip();
    let span = match window {
        Some([a, b]) => format!("the analysis window {a}-{b} s of its summary.json"),
        None => "the record".to_string(),
    };
    if t.len() < MIN_SPECTRUM_SAMPLES {
        return Err(format!(
            "--spectrum needs a column with at least {MIN_SPECTRUM_SAMPLES} samples: {} has {} in {span}",
            run.name,
            t.len()
        ));
    }
    let steps = t.windows(2).map(|w| w[1] - w[0]);
    let (lo, hi) = steps.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
        (lo.min(d), hi.max(d))
    });
    let mean = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(mean > 0.0 && hi - lo <= STEP_TOLERANCE * mean) {
        return Err(format!(
            "--spectrum needs --x {time} to be uniformly sampled time: in {} its steps range from {lo} to {hi}",
            run.name
        ));
    }
    Ok((values, 1.0 / mean))
}

/// The amplitude spectra of `column` (scaled by `factor`) of the runs, each
/// over the analysis window of the `summary.json` beside its CSV or its whole
/// record. They reach a little above the highest characteristic frequency of
/// the runs with a summary ([`spectrum_limit_hz`]), or to the highest Nyquist
/// frequency if none has one.
fn spectra(runs: &[Source], (time, column): (&str, &str), factor: f64) -> Result<Spectra, String> {
    let mut inputs = Vec::with_capacity(runs.len());
    for run in runs {
        let summary = run_summary(run)?;
        let window = summary.as_ref().map(|s| s.window_s);
        let (values, rate) = windowed(run, (time, column), factor, window)?;
        inputs.push((run, values, rate, summary));
    }
    let summarised: Vec<f64> = inputs
        .iter()
        .filter_map(|(_, _, rate, summary)| {
            let s = summary.as_ref()?;
            Some(spectrum_limit_hz(
                &s.characteristic_frequencies_hz,
                rate / 2.0,
            ))
        })
        .collect();
    let f_max_hz = if summarised.is_empty() {
        inputs
            .iter()
            .map(|(_, _, rate, _)| rate / 2.0)
            .fold(0.0, f64::max)
    } else {
        summarised.into_iter().fold(0.0, f64::max)
    };
    let mut series = Vec::with_capacity(inputs.len());
    let mut resolutions = Vec::with_capacity(inputs.len());
    for (run, values, rate, _) in &inputs {
        let spectrum = spectrum_points(values, *rate, f_max_hz)
            .map_err(|e| format!("{}: the spectrum of {column}: {e}", run.name))?;
        resolutions.push(spectrum.resolution_hz);
        series.push(Series {
            label: run.label.clone(),
            points: spectrum.points,
        });
    }
    let first = inputs.into_iter().next().and_then(|(_, _, _, s)| s);
    Ok(Spectra {
        series,
        f_max_hz,
        frequencies: first
            .map(|s| s.characteristic_frequencies_hz)
            .unwrap_or_default(),
        resolution_hz: resolutions.first().copied().unwrap_or(f64::INFINITY),
    })
}

/// Series as curves in palette order.
fn curves(series: Vec<Series>) -> Vec<Curve> {
    series
        .into_iter()
        .enumerate()
        .map(|(i, s)| Curve::new(s, i))
        .collect()
}

/// The figure of `args` over `sources`, and the y axis description.
fn figure(args: &PlotArgs, sources: &Sources) -> Result<(Figure, String), String> {
    let y_axis = axis(&args.y, args.unit)?;
    let (title, panel) = if args.spectrum {
        let spectra = spectra(&sources.runs, (&args.x, &args.y), y_axis.factor)?;
        let panel = spectrum_panel(
            curves(spectra.series),
            format!("amplitude of {}", y_axis.label),
            args.spectrum_scale,
            spectra.f_max_hz,
            &spectra.frequencies,
            spectra.resolution_hz,
        );
        let title = format!("{} amplitude spectra: {}", args.y, sources.what);
        (title, panel)
    } else {
        let x_axis = axis(&args.x, None)?;
        let series = time_curves(&sources.runs, (&args.x, &x_axis), (&args.y, &y_axis))?;
        let panel = Panel {
            x_label: x_axis.label,
            y_label: y_axis.label.clone(),
            curves: curves(series),
            ..Panel::default()
        };
        (format!("{}: {}", args.y, sources.what), panel)
    };
    let figure = Figure {
        title: args.title.clone().unwrap_or(title),
        size: SIZE,
        panels: vec![panel],
    };
    Ok((figure, y_axis.label))
}

/// The figure `spurdyn plot` draws for `args`, not written.
pub fn figure_of(args: &PlotArgs) -> Result<Figure, String> {
    let sources = sources(args)?;
    figure(args, &sources).map(|(f, _)| f)
}

/// Runs `spurdyn plot`.
pub fn run(args: &PlotArgs) -> Result<String, String> {
    let sources = sources(args)?;
    format_of(&args.out, "--out")?;
    let (figure, y_label) = figure(args, &sources)?;
    write_figure(&args.out, &figure, "--out")?;
    let panel = &figure.panels[0];
    let mut report = if args.spectrum {
        let marked: Vec<&str> = panel.lines.iter().map(|l| l.label.as_str()).collect();
        format!(
            "wrote {}: amplitude spectra of {} from {} file(s) up to {:.1} Hz, amplitude axis {}, marked: {}",
            args.out.display(),
            args.y,
            panel.curves.len(),
            panel.x_range.as_ref().map_or(0.0, |r| r.end),
            y_label,
            if marked.is_empty() {
                "none (no summary.json beside the first file)".to_string()
            } else {
                marked.join(", ")
            }
        )
    } else {
        format!(
            "wrote {}: {} from {} file(s), y axis {}",
            args.out.display(),
            args.y,
            panel.curves.len(),
            y_label
        )
    };
    if args.sweep.is_some() {
        for curve in &panel.curves {
            report.push_str(&format!("\n  curve: {}", curve.series.label));
        }
    }
    for note in &sources.notes {
        report.push_str(&format!("\n  {note}"));
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use spurdyn_model::metrics::ARCSEC_PER_RAD;
    use std::f64::consts::TAU;

    /// `spurdyn plot` arguments from a command line.
    fn parse(line: &[&str]) -> PlotArgs {
        #[derive(Parser)]
        struct Cli {
            #[command(flatten)]
            plot: PlotArgs,
        }
        let all = std::iter::once("plot").chain(line.iter().copied());
        Cli::try_parse_from(all).expect("the arguments parse").plot
    }

    fn temp_dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("spurdyn-plot-cmd-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    const RATE_HZ: f64 = 1000.0;
    /// The two sines (Hz, rad), and a transient that only the settling part holds.
    const SINES: [(f64, f64); 2] = [(3.5, 1e-4), (18.0, 2e-5)];
    const TRANSIENT: (f64, f64) = (7.0, 5e-4);

    /// `dir/timeseries.csv`: the two sines over 0-3 s at 1 kHz, plus the
    /// transient before 1 s; with `summary` a summary.json beside it that
    /// puts the window at 1-3 s and names the sines' frequencies.
    fn two_sines(dir: &Path, summary: bool) -> PathBuf {
        std::fs::create_dir_all(dir).unwrap();
        let mut csv = String::from("t_s,lte_rad\n");
        for k in 0..=3000 {
            let t = k as f64 / RATE_HZ;
            let sine = |(f, a): (f64, f64)| a * (TAU * f * t).sin();
            let settling = if t < 1.0 { sine(TRANSIENT) } else { 0.0 };
            let lte = sine(SINES[0]) + sine(SINES[1]) + settling;
            csv.push_str(&format!("{t},{lte}\n"));
        }
        let path = dir.join("timeseries.csv");
        std::fs::write(&path, csv).unwrap();
        if summary {
            let json = r#"{"window_s": [1.0, 3.0], "lte_pp_rad": 1.0,
                "characteristic_frequencies_hz": {"f_mesh2": 3.5, "f_mesh1": 18.0, "f_out": 0.01}}"#;
            std::fs::write(dir.join("summary.json"), json).unwrap();
        }
        path
    }

    /// The highest point of `points` with a frequency in `band`.
    fn highest_in(points: &[(f64, f64)], band: std::ops::Range<f64>) -> (f64, f64) {
        points
            .iter()
            .copied()
            .filter(|p| band.contains(&p.0))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("points in the band")
    }

    #[test]
    fn spectra_of_two_sines_peak_at_their_frequencies_over_the_window() {
        let dir = temp_dir("sines");
        let windowed_csv = two_sines(&dir.join("a"), true);
        let whole_csv = two_sines(&dir.join("b"), false);
        let args = parse(&[
            "--spectrum",
            "--csv",
            windowed_csv.to_str().unwrap(),
            "--csv",
            whole_csv.to_str().unwrap(),
            "--out",
            "x.png",
        ]);
        let sources = sources(&args).unwrap();
        let factor = axis("lte_rad", None).unwrap().factor;
        let spectra = spectra(&sources.runs, ("t_s", "lte_rad"), factor).unwrap();
        // The first run's window 1-3 s holds 2001 samples, the second run's
        // whole record 3001.
        let bins = [RATE_HZ / 2001.0, RATE_HZ / 3001.0];
        assert!((spectra.resolution_hz - bins[0]).abs() < 1e-12);
        for (series, bin) in spectra.series.iter().zip(bins) {
            assert!((series.points[0].0 - bin).abs() < 1e-9, "no DC bin");
        }
        // Up to 1.1 times the highest named frequency of the run with a summary.
        assert!((spectra.f_max_hz - 1.1 * 18.0).abs() < 1e-9);
        assert!(
            spectra
                .series
                .iter()
                .all(|s| s.points.last().unwrap().0 <= spectra.f_max_hz)
        );
        // Each sine's peak lies within one bin of its frequency in both runs.
        for (series, bin) in spectra.series.iter().zip(bins) {
            for (f, _) in SINES {
                let (at, _) = highest_in(&series.points, f - 3.0..f + 3.0);
                assert!(
                    (at - f).abs() <= bin,
                    "{}: peak at {at} Hz for {f} Hz",
                    series.label
                );
            }
        }
        // Over the first run's window each peak has its sine's amplitude
        // (arcsec) within 2%. The sines sit under 0.02 bin off a bin centre
        // (3.5 Hz is bin 7.004, 18 Hz bin 36.02), where the Hann window's
        // scalloping loss is under 0.1% (0.849 at half a bin); the other
        // sine's leakage 29 bins away and the detrend's line fit add far
        // less. (The whole record is not checked so: there 3.5 Hz falls half
        // a bin off and the cut-off transient leaks into it.)
        for (f, a) in SINES {
            let (_, peak) = highest_in(&spectra.series[0].points, f - 3.0..f + 3.0);
            let expected = a * ARCSEC_PER_RAD;
            assert!(
                (peak / expected - 1.0).abs() < 0.02,
                "{peak} arcsec at {f} Hz, expected {expected}"
            );
        }
        // The transient before 1 s is outside the first run's window: nothing
        // at 7 Hz there; over the whole record of the second it shows (a
        // fifth of its amplitude: it lasts a third of the record, where the
        // Hann window is low).
        let transient =
            |s: &Series| highest_in(&s.points, 6.5..7.5).1 / (TRANSIENT.1 * ARCSEC_PER_RAD);
        assert!(
            transient(&spectra.series[0]) < 0.01,
            "{}",
            transient(&spectra.series[0])
        );
        assert!(
            transient(&spectra.series[1]) > 0.1,
            "{}",
            transient(&spectra.series[1])
        );
        // The first run's frequencies are marked; f_out is under two bins.
        let (figure, _) = figure(&args, &sources).unwrap();
        let panel = &figure.panels[0];
        let marked: Vec<&str> = panel.lines.iter().map(|l| l.label.as_str()).collect();
        assert_eq!(marked, ["f_mesh2", "f_mesh1"]);
        assert_eq!(panel.y_scale, Scale::Log);
        assert_eq!(panel.y_label, "amplitude of LTE theta5 - theta0/i (arcsec)");
        let labels: Vec<&str> = panel
            .curves
            .iter()
            .map(|c| c.series.label.as_str())
            .collect();
        assert_eq!(labels, ["a/timeseries.csv", "b/timeseries.csv"]);
    }

    #[test]
    fn a_spectrum_in_rad_on_a_linear_axis() {
        let dir = temp_dir("rad");
        let csv = two_sines(&dir, true);
        let args = parse(&[
            "--spectrum",
            "--spectrum-scale",
            "linear",
            "--unit",
            "rad",
            "--csv",
            csv.to_str().unwrap(),
            "--out",
            "x.png",
        ]);
        let (figure, y_label) = figure(&args, &sources(&args).unwrap()).unwrap();
        assert_eq!(y_label, "LTE theta5 - theta0/i (rad)");
        let panel = &figure.panels[0];
        assert_eq!(panel.y_scale, Scale::Linear);
        let (_, peak) = highest_in(&panel.curves[0].series.points, 0.0..10.0);
        assert!((peak / SINES[0].1 - 1.0).abs() < 0.02, "{peak} rad");
    }

    #[test]
    fn a_spectrum_needs_uniform_time_and_enough_samples() {
        let dir = temp_dir("uneven");
        let path = dir.join("uneven.csv");
        std::fs::write(&path, "t_s,lte_rad\n0,1\n0.1,2\n0.3,1\n0.4,0\n0.5,1\n").unwrap();
        let run = Source {
            csv: path.clone(),
            name: "--csv uneven.csv".into(),
            label: String::new(),
        };
        let e = spectra(std::slice::from_ref(&run), ("t_s", "lte_rad"), 1.0).unwrap_err();
        assert!(
            e.contains("--spectrum needs --x t_s") && e.contains("uneven.csv"),
            "{e}"
        );
        std::fs::write(&path, "t_s,lte_rad\n0,1\n0.1,2\n0.2,1\n").unwrap();
        let e = spectra(&[run], ("t_s", "lte_rad"), 1.0).unwrap_err();
        assert!(
            e.contains("at least 4 samples") && e.contains("has 3"),
            "{e}"
        );
    }

    #[test]
    fn a_sweep_gives_one_curve_per_case_with_a_time_series() {
        use crate::batch::manifest::{Case, Kind, case_id};
        let dir = temp_dir("sweep");
        let values = ["10", "-5", "20", "30"];
        let batch = Manifest {
            kind: Kind::Sweep,
            scenario: "paper-baseline".into(),
            sets: vec![],
            t_end: Some(1.5),
            integrator: "static".into(),
            tolerance_scale: 1.0,
            columns: vec!["pair1.normal_backlash_um".into()],
            cases: values
                .iter()
                .enumerate()
                .map(|(i, v)| Case::new(case_id(i, values.len()), vec![v.to_string()]))
                .collect(),
            metric: "lte_pp_rad".into(),
            write: crate::run::Write::All,
            study: None,
            shard: None,
        };
        let execution = crate::batch::Execution {
            threads: Some(1),
            resume: false,
            force: false,
            quiet: true,
            stop_after: None,
        };
        // Unchecked (batch::check would refuse -5 up front): its case fails.
        let lock = crate::batch::lock::DirLock::create(&dir).unwrap();
        crate::batch::run(&batch, &lock, execution).unwrap();
        // A case whose time series went missing is left out too.
        std::fs::remove_file(dir.join("cases/case-0003/timeseries.csv")).unwrap();
        let found = sweep_sources(&dir).unwrap();
        let labels: Vec<&str> = found.runs.iter().map(|r| r.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "pair1.normal_backlash_um = 10",
                "pair1.normal_backlash_um = 20"
            ]
        );
        assert_eq!(found.what, "sweep of pair1.normal_backlash_um");
        assert_eq!(found.notes.len(), 2, "{:?}", found.notes);
        assert!(
            found.notes[0]
                .starts_with("skipped case-0001 (pair1.normal_backlash_um = -5): it failed:")
                && found.notes[0].contains("out of range"),
            "{}",
            found.notes[0]
        );
        assert_eq!(
            found.notes[1],
            "skipped case-0003 (pair1.normal_backlash_um = 30): no cases/case-0003/timeseries.csv"
        );

        let out = dir.join("lte.png");
        let args = parse(&[
            "--sweep",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let (lte, _) = figure(&args, &found).unwrap();
        let curves = &lte.panels[0].curves;
        assert_eq!(curves.len(), 2);
        for (curve, run) in curves.iter().zip(&found.runs) {
            assert_eq!(curve.series.label, run.label);
            let expected = read_points(run, "t_s", "lte_rad").unwrap();
            assert_eq!(curve.series.points.len(), expected.len());
            let (t, lte) = expected[10];
            assert_eq!(curve.series.points[10], (t, lte * ARCSEC_PER_RAD));
        }
        assert_ne!(curves[0].color, curves[1].color);
        let report = run(&args).unwrap();
        assert!(
            report.contains("from 2 file(s)") && report.contains("skipped case-0001"),
            "{report}"
        );
        assert_eq!(&std::fs::read(&out).unwrap()[..4], b"\x89PNG");

        let args = parse(&[
            "--sweep",
            dir.to_str().unwrap(),
            "--spectrum",
            "--out",
            "x.png",
        ]);
        let (spectrum, _) = figure(&args, &found).unwrap();
        let curves = &spectrum.panels[0].curves;
        assert_eq!(curves.len(), 2);
        assert!(
            curves
                .iter()
                .all(|c| c.series.points.iter().all(|p| p.0 > 0.0))
        );
        assert!(
            !spectrum.panels[0].lines.is_empty(),
            "the first case's frequencies are marked"
        );
    }

    #[test]
    fn units_come_from_the_channel_table_or_the_suffix() {
        let label = |c: &str| axis(c, None).unwrap().label;
        assert_eq!(label("t_s"), "time t (s)");
        assert_eq!(label("te1_m"), "TE of pair 1 (m)");
        assert_eq!(label("f1_n"), "mesh force of pair 1 (N)");
        assert_eq!(label("k2_n_per_m"), "mesh stiffness of pair 2 (N/m)");
        assert_eq!(label("m0_nm"), "motor torque (N m)");
        assert_eq!(label("omega0_rad_s"), "motor speed omega0 (rad/s)");
        assert_eq!(label("theta0_rad"), "motor angle theta0 (rad)");
        assert_eq!(
            label("contact1"),
            "contact of pair 1 (1 drive, 0 open, -1 back, 2 both)"
        );
        // Columns of other files: the name without the suffix, and the unit.
        assert_eq!(label("damping_n_s_per_m"), "damping (N s/m)");
        assert_eq!(label("mesh_position_m"), "mesh_position (m)");
        assert_eq!(label("lte_pp_arcsec"), "lte_pp (arcsec)");
        assert_eq!(label("slot0"), "slot0");
    }

    #[test]
    fn the_lte_is_in_arcsec_unless_asked_otherwise() {
        let lte = axis("lte_rad", None).unwrap();
        assert_eq!(lte.label, "LTE theta5 - theta0/i (arcsec)");
        assert!((lte.factor - spurdyn_model::metrics::ARCSEC_PER_RAD).abs() < 1e-9);
        assert_eq!(axis("lte_rad", Some(AngleUnit::Rad)).unwrap().factor, 1.0);
        let theta = axis("theta5_rad", Some(AngleUnit::Arcsec)).unwrap();
        assert_eq!(theta.label, "load angle theta5 (arcsec)");
        let e = axis("f1_n", Some(AngleUnit::Arcsec)).unwrap_err();
        assert!(e.contains("--unit") && e.contains("f1_n"), "{e}");
    }

    #[test]
    fn default_labels_tell_runs_apart() {
        let paths = [
            PathBuf::from("/tmp/g/dyn/timeseries.csv"),
            PathBuf::from("/tmp/g/ste/timeseries.csv"),
        ];
        assert_eq!(
            default_labels(&paths),
            ["dyn/timeseries.csv", "ste/timeseries.csv"]
        );
        let paths = [PathBuf::from("a.csv"), PathBuf::from("b.csv")];
        assert_eq!(default_labels(&paths), ["a.csv", "b.csv"]);
    }
}
