//! `spurdyn plot`: one column of several runs' CSV files overlaid in one
//! chart: the dynamic against the static TE, a run before and after a change.
//!
//! Axis units come from the column name's suffix (`_rad` rad, `_m` m, `_n` N,
//! `_n_per_m` N/m, `_s` s, `_nm` N m, ...). The LTE (`lte_rad`) is shown in
//! arcsec unless `--unit rad` is given, as in the run figures; other angle
//! columns (shaft angles of many radians) stay in rad unless `--unit arcsec`.
//! The CSV files are simple numeric tables with a header line, as spurdyn
//! writes them; no quoting.

use std::path::{Path, PathBuf};

use clap::Args;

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

/// Column suffixes and their units, the longer of two overlapping suffixes
/// first (`_n_per_m` before `_m`, `_rad_s` before `_s`).
const UNITS: [(&str, &str); 13] = [
    ("_n_s_per_m", "N s/m"),
    ("_n_per_m", "N/m"),
    ("_rad_s", "rad/s"),
    ("_rad", "rad"),
    ("_kg_m2", "kg m^2"),
    ("_nm", "N m"),
    ("_hz", "Hz"),
    ("_mm", "mm"),
    ("_um", "um"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_n", "N"),
    ("_s", "s"),
];

/// Angle columns shown in arcsec unless `--unit rad`: transmission errors,
/// small angles that specifications give in arcsec.
const ARCSEC_COLUMNS: [&str; 1] = ["lte_rad"];

/// What the columns of `timeseries.csv` are, by name without the unit
/// suffix, for axis labels; other columns are labelled with their name.
const DESCRIPTIONS: [(&str, &str); 18] = [
    ("t", "time t"),
    ("theta0", "motor angle theta0"),
    ("theta5", "load angle theta5"),
    ("omega0", "motor speed omega0"),
    ("omega5", "load speed omega5"),
    ("lte", "LTE theta5 - theta0/i"),
    ("te1", "TE of pair 1"),
    ("te2", "TE of pair 2"),
    ("f1", "mesh force of pair 1"),
    ("f2", "mesh force of pair 2"),
    ("k1", "mesh stiffness of pair 1"),
    ("k2", "mesh stiffness of pair 2"),
    ("e1", "composite error of pair 1"),
    ("e2", "composite error of pair 2"),
    ("contact1", "contact of pair 1 (1 drive, 0 open, -1 back)"),
    ("contact2", "contact of pair 2 (1 drive, 0 open, -1 back)"),
    ("m0", "motor torque"),
    ("m5", "load torque"),
];

fn describe(stem: &str) -> &str {
    DESCRIPTIONS
        .iter()
        .find(|(name, _)| *name == stem)
        .map_or(stem, |(_, text)| text)
}

/// A column's name without its unit suffix, and the unit.
fn split_unit(column: &str) -> (&str, Option<&'static str>) {
    UNITS
        .iter()
        .find_map(|(suffix, unit)| {
            column
                .strip_suffix(suffix)
                .filter(|stem| !stem.is_empty())
                .map(|stem| (stem, Some(*unit)))
        })
        .unwrap_or((column, None))
}

/// How one column is shown: axis label and the factor from file values.
#[derive(Debug, PartialEq)]
struct Axis {
    label: String,
    factor: f64,
}

/// The axis of `column`; `unit` (from `--unit`) applies to angle columns only.
fn axis(column: &str, unit: Option<AngleUnit>) -> Result<Axis, String> {
    let (stem, suffix_unit) = split_unit(column);
    if suffix_unit != Some("rad") {
        if let Some(u) = unit {
            return Err(format!(
                "--unit {}: column {column} is not an angle (its name does not end in _rad)",
                u.symbol()
            ));
        }
        return Ok(Axis {
            label: suffix_unit.map_or_else(
                || describe(column).to_string(),
                |u| format!("{} ({u})", describe(stem)),
            ),
            factor: 1.0,
        });
    }
    let angle = unit.unwrap_or(if ARCSEC_COLUMNS.contains(&column) {
        AngleUnit::Arcsec
    } else {
        AngleUnit::Rad
    });
    Ok(Axis {
        label: format!("{} ({})", describe(stem), angle.symbol()),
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
    fn units_come_from_the_suffix() {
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
