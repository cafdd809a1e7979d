//! `spurdyn plot`: one column of several runs' CSV files overlaid in one
//! chart: the dynamic against the static TE, a run before and after a change.
//!
//! The columns of `timeseries.csv` are labelled from the channel table
//! (`spurdyn_model::channels`); other columns by their name, with the unit
//! that the name's suffix gives (`_rad` rad, `_m` m, `_n` N, `_n_per_m` N/m,
//! `_s` s, `_nm` N m, ...). The LTE (`lte_rad`) is shown in
//! arcsec unless `--unit rad` is given, as in the run figures; other angle
//! columns (shaft angles of many radians) stay in rad unless `--unit arcsec`.
//! The CSV files are simple numeric tables with a header line, as spurdyn
//! writes them; no quoting.

use std::path::{Path, PathBuf};

use clap::Args;
use spurdyn_model::channels;

use crate::figures::AngleUnit;
use crate::plot::{Curve, Figure, Panel, SIZE, Series, format_of, write_figure};

/// Arguments of `spurdyn plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A CSV file with a header line, e.g. a run's timeseries.csv; repeat for
    /// more curves.
    #[arg(long = "csv", value_name = "FILE", required = true)]
    csv: Vec<PathBuf>,
    /// Column on the y axis, e.g. lte_rad.
    #[arg(long, value_name = "COLUMN")]
    y: String,
    /// Column on the x axis.
    #[arg(long, value_name = "COLUMN", default_value = "t_s")]
    x: String,
    /// Legend labels, comma-separated, one per --csv (default: the shortest
    /// path endings that tell the files apart).
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    labels: Option<Vec<String>>,
    /// Unit of an angle column (*_rad) on the y axis [default: arcsec for
    /// lte_rad, rad for the others].
    #[arg(long, value_enum)]
    unit: Option<AngleUnit>,
    /// Chart title (default: the column and the labels).
    #[arg(long)]
    title: Option<String>,
    /// Output file, .png or .svg.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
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

/// The (x, y) pairs of columns `x` and `y` of the CSV file at `path`.
/// Errors name the file and the option whose column is missing.
fn read_points(path: &Path, x: &str, y: &str) -> Result<Vec<(f64, f64)>, String> {
    let file = path.display();
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("--csv {file}: cannot read it: {e}"))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| format!("--csv {file}: the file is empty"))?;
    let names: Vec<&str> = header
        .trim_start_matches('\u{feff}')
        .split(',')
        .map(str::trim)
        .collect();
    let index = |column: &str, option: &str| {
        names.iter().position(|n| *n == column).ok_or_else(|| {
            format!(
                "{option} {column}: no such column in {file}; available: {}",
                names.join(", ")
            )
        })
    };
    let (ix, iy) = (index(x, "--x")?, index(y, "--y")?);
    let mut points = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let value = |i: usize, column: &str| -> Result<f64, String> {
            let field = fields.get(i).ok_or_else(|| {
                format!(
                    "--csv {file} line {}: {} fields, no value for {column}",
                    n + 1,
                    fields.len()
                )
            })?;
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!(
                        "--csv {file} line {}: {column} = '{field}' is not a finite number",
                        n + 1
                    )
                })
        };
        points.push((value(ix, x)?, value(iy, y)?));
    }
    if points.is_empty() {
        return Err(format!("--csv {file}: no data rows under the header"));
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

/// Runs `spurdyn plot`.
pub fn run(args: &PlotArgs) -> Result<String, String> {
    let labels = labels(args)?;
    format_of(&args.out, "--out")?;
    let x_axis = axis(&args.x, None)?;
    let y_axis = axis(&args.y, args.unit)?;
    let mut curves = Vec::with_capacity(args.csv.len());
    for (i, (path, label)) in args.csv.iter().zip(&labels).enumerate() {
        let points = read_points(path, &args.x, &args.y)?
            .into_iter()
            .map(|(x, y)| (x * x_axis.factor, y * y_axis.factor))
            .collect();
        curves.push(Curve::new(
            Series {
                label: label.clone(),
                points,
            },
            i,
        ));
    }
    let title = args
        .title
        .clone()
        .unwrap_or_else(|| format!("{}: {}", args.y, labels.join(" vs ")));
    let figure = Figure {
        title,
        size: SIZE,
        panels: vec![Panel {
            x_label: x_axis.label,
            y_label: y_axis.label.clone(),
            curves,
            ..Panel::default()
        }],
    };
    write_figure(&args.out, &figure, "--out")?;
    Ok(format!(
        "wrote {}: {} from {} file(s), y axis {}",
        args.out.display(),
        args.y,
        args.csv.len(),
        y_axis.label
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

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
            "contact of pair 1 (1 drive, 0 open, -1 back)"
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
