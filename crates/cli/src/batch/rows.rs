//! The rows file of a batch (`sweep.csv`, `montecarlo.csv`): one row per case
//! with the case's defining values, its status and metrics or its error.
//! Rows are appended as cases finish, so an interrupted batch keeps them; the
//! file is rewritten sorted by case at the end. Numbers are written in Rust's
//! shortest round-trip form, so the file is the same on every machine and
//! reads back exactly.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use spurdyn_model::metrics::Metrics;
use spurdyn_model::params::CharacteristicFrequencies;

use super::manifest::{Case, Manifest};

/// Reads one scalar of a run's [`Metrics`].
type Scalar = fn(&Metrics) -> f64;

/// How a metric column is read from a run's [`Metrics`].
#[derive(Debug, Clone, Copy)]
enum Reading {
    /// A scalar of the metrics.
    Scalar(Scalar),
    /// The amplitude at the named characteristic frequency (NaN if the
    /// metrics lack it; `metrics()` always lists every one).
    Peak(&'static str),
}

/// One metric column of the rows file.
#[derive(Debug, Clone)]
pub struct Metric {
    /// The column's name.
    pub name: String,
    reading: Reading,
}

impl Metric {
    fn read(&self, m: &Metrics) -> f64 {
        match self.reading {
            Reading::Scalar(f) => f(m),
            Reading::Peak(name) => m.peak(name).unwrap_or(f64::NAN),
        }
    }
}

/// The scalar metric columns, in order; the first five are the columns of
/// the files written before the others were added, which keep their place.
const SCALARS: &[(&str, Scalar)] = &[
    ("lte_pp_rad", |m| m.lte_pp_rad),
    ("lte_pp_arcsec", |m| m.lte_pp_arcsec),
    ("lte_rms_rad", |m| m.lte_rms_rad),
    ("max_abs_f1_n", |m| m.max_abs_mesh_force_n[0]),
    ("max_abs_f2_n", |m| m.max_abs_mesh_force_n[1]),
    ("lte_mean_rad", |m| m.lte_mean_rad),
    ("lte_fluctuations", |m| m.lte_fluctuations as f64),
    ("window_output_revolutions", |m| m.window_output_revolutions),
    ("pair1_drive_flank", |m| m.pair1_drive_flank),
    ("pair1_separated", |m| m.pair1_separated),
    ("pair1_back_flank", |m| m.pair1_back_flank),
    ("pair1_both_flanks", |m| m.pair1_both_flanks),
    ("pair1_contact_changes_per_s", |m| {
        m.pair1_contact_changes_per_s
    }),
    ("pair2_drive_flank", |m| m.pair2_drive_flank),
    ("pair2_separated", |m| m.pair2_separated),
    ("pair2_back_flank", |m| m.pair2_back_flank),
    ("pair2_both_flanks", |m| m.pair2_both_flanks),
    ("pair2_contact_changes_per_s", |m| {
        m.pair2_contact_changes_per_s
    }),
    ("pair1_binding_share", |m| m.pair1_binding_share),
    ("pair1_max_binding_force_n", |m| m.pair1_max_binding_force_n),
    ("pair1_max_interference_m", |m| m.pair1_max_interference_m),
    ("pair2_binding_share", |m| m.pair2_binding_share),
    ("pair2_max_binding_force_n", |m| m.pair2_max_binding_force_n),
    ("pair2_max_interference_m", |m| m.pair2_max_interference_m),
    ("pair1_raw_contact_changes_per_s", |m| {
        m.pair1_raw_contact_changes_per_s
    }),
    ("pair1_sampled_contact_changes_per_s", |m| {
        m.pair1_sampled_contact_changes_per_s
    }),
    ("pair2_raw_contact_changes_per_s", |m| {
        m.pair2_raw_contact_changes_per_s
    }),
    ("pair2_sampled_contact_changes_per_s", |m| {
        m.pair2_sampled_contact_changes_per_s
    }),
];

/// The metric columns, in order: [`SCALARS`], then `peak_<name>_rad` for
/// every characteristic frequency (f_in, f_mid, ..., 3f_mesh2).
pub static METRICS: LazyLock<Vec<Metric>> = LazyLock::new(|| {
    let scalars = SCALARS.iter().map(|(name, f)| Metric {
        name: name.to_string(),
        reading: Reading::Scalar(*f),
    });
    let peaks = CharacteristicFrequencies::names().map(|name| Metric {
        name: format!("peak_{name}_rad"),
        reading: Reading::Peak(name),
    });
    scalars.chain(peaks).collect()
});

/// The value of metric column `name` in `m` (None for an unknown name).
pub fn metric_of(m: &Metrics, name: &str) -> Option<f64> {
    METRICS.iter().find(|c| c.name == name).map(|c| c.read(m))
}

/// Whether `name` is a metric column.
pub fn is_metric(name: &str) -> bool {
    METRICS.iter().any(|m| m.name == name)
}

/// One finished case.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Case id.
    pub case: String,
    /// The case's defining values.
    pub values: Vec<String>,
    /// The metrics in [`METRICS`] order, or why the case failed.
    pub outcome: Result<Vec<f64>, String>,
}

impl Row {
    /// The row of `case` from its result.
    pub fn new(case: &Case, result: Result<Metrics, String>) -> Self {
        Self {
            case: case.id.clone(),
            values: case.values.clone(),
            outcome: result.map(|m| METRICS.iter().map(|c| c.read(&m)).collect()),
        }
    }

    /// The value of metric `name` (None for a failed case or an unknown name).
    pub fn metric(&self, name: &str) -> Option<f64> {
        let i = METRICS.iter().position(|m| m.name == name)?;
        self.outcome.as_ref().ok().map(|v| v[i])
    }

    fn line(&self) -> String {
        let mut fields = vec![self.case.clone()];
        fields.extend(self.values.iter().cloned());
        match &self.outcome {
            Ok(metrics) => {
                fields.push("ok".into());
                fields.extend(metrics.iter().map(|v| v.to_string()));
                fields.push(String::new());
            }
            Err(e) => {
                fields.push("error".into());
                fields.extend(METRICS.iter().map(|_| String::new()));
                fields.push(e.replace(['\n', '\r'], " "));
            }
        }
        fields
            .iter()
            .map(|f| quote(f))
            .collect::<Vec<_>>()
            .join(",")
            + "\n"
    }

    /// Parses a line written by [`Row::line`] for a batch with `columns`
    /// defining values; None for a line that is not one (a torn last line).
    fn parse(line: &str, columns: usize) -> Option<Self> {
        let fields = split(line)?;
        if fields.len() != 1 + columns + 2 + METRICS.len() {
            return None;
        }
        let values = fields[1..1 + columns].to_vec();
        let status = &fields[1 + columns];
        let metrics = &fields[2 + columns..2 + columns + METRICS.len()];
        let outcome = match status.as_str() {
            "ok" => Ok(metrics
                .iter()
                .map(|m| m.parse().ok())
                .collect::<Option<_>>()?),
            "error" => Err(fields[fields.len() - 1].clone()),
            _ => return None,
        };
        Some(Self {
            case: fields[0].clone(),
            values,
            outcome,
        })
    }
}

/// A CSV field, quoted when it holds a comma, a quote or leading/trailing space.
fn quote(field: &str) -> String {
    if field.contains([',', '"']) || field.trim() != field {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

/// Splits a CSV line with quoted fields; None if a quote is left open.
fn split(line: &str) -> Option<Vec<String>> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => quoted = true,
            (false, ',') => fields.push(std::mem::take(&mut field)),
            (false, c) => field.push(c),
        }
    }
    if quoted {
        return None;
    }
    fields.push(field);
    Some(fields)
}

/// The rows file of a batch directory.
pub struct RowFile {
    path: PathBuf,
    header: String,
}

impl RowFile {
    /// The rows file of `manifest`'s kind in `dir`.
    pub fn new(dir: &Path, manifest: &Manifest) -> Self {
        let mut fields = vec!["case".to_string()];
        fields.extend(manifest.columns.iter().cloned());
        fields.push("status".into());
        fields.extend(METRICS.iter().map(|m| m.name.clone()));
        fields.push("error".into());
        Self {
            path: dir.join(manifest.kind.rows_file()),
            header: fields
                .iter()
                .map(|f| quote(f))
                .collect::<Vec<_>>()
                .join(",")
                + "\n",
        }
    }

    fn fail(&self, e: std::io::Error) -> String {
        crate::atomic::io_error("cannot write", &self.path, &e)
    }

    /// Starts an empty file (header only).
    pub fn start(&self) -> Result<(), String> {
        crate::atomic::write(&self.path, &self.header)
    }

    /// Appends one row in a single write.
    pub fn append(&self, row: &Row) -> Result<(), String> {
        let mut file = std::fs::OpenOptions::new()
            .append(true)
            .open(&self.path)
            .map_err(|e| self.fail(e))?;
        file.write_all(row.line().as_bytes())
            .map_err(|e| self.fail(e))
    }

    /// The rows in the file that belong to cases of `manifest` (with the
    /// same defining values), one per case, sorted by case; a missing file
    /// has none.
    pub fn read_finished(&self, manifest: &Manifest) -> Result<Vec<Row>, String> {
        let text = match std::fs::read_to_string(&self.path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
            Err(e) => return Err(format!("cannot read {}: {e}", self.path.display())),
        };
        Ok(select(text.lines().skip(1), manifest))
    }

    /// Writes `rows` (sorted) as the whole file, through a temporary file so
    /// that an interruption or a full disk leaves either the old or the new file.
    pub fn rewrite_sorted(&self, rows: &[Row]) -> Result<(), String> {
        let mut text = self.header.clone();
        for row in rows {
            text.push_str(&row.line());
        }
        crate::atomic::write(&self.path, text)
    }
}

/// The rows among `lines` that belong to `manifest`'s cases, first one per
/// case, in case order.
pub fn select<'a>(lines: impl Iterator<Item = &'a str>, manifest: &Manifest) -> Vec<Row> {
    let mut found: Vec<Option<Row>> = vec![None; manifest.cases.len()];
    for row in lines.filter_map(|l| Row::parse(l, manifest.columns.len())) {
        if let Some(i) = manifest
            .cases
            .iter()
            .position(|c| c.id == row.case && c.values == row.values)
            && found[i].is_none()
        {
            found[i] = Some(row);
        }
    }
    found.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_back_exactly_including_awkward_text() {
        let ok = Row {
            case: "case-0001".into(),
            values: vec!["{ kind = \"sine\", a = [1, 2] }".into()],
            outcome: Ok((0..METRICS.len())
                .map(|i| {
                    [1.2345678901234567e-4, 25.5, 1e-300, 0.1, -3.0, 0.0][i % 6] * (i + 1) as f64
                })
                .collect()),
        };
        let failed = Row {
            case: "case-0002".into(),
            values: vec!["-3".into()],
            outcome: Err("pair1.x = -3 is out of range, \"allowed\" 0 to 1\nsecond line".into()),
        };
        assert_eq!(Row::parse(ok.line().trim_end(), 1), Some(ok.clone()));
        let back = Row::parse(failed.line().trim_end(), 1).unwrap();
        assert_eq!(
            back.outcome.unwrap_err(),
            "pair1.x = -3 is out of range, \"allowed\" 0 to 1 second line"
        );
        // A torn line (an interrupted write) is not a row.
        let torn = &ok.line()[..20];
        assert_eq!(Row::parse(torn, 1), None);
        // Nor is a row with the metric columns of an older file (5).
        let old = "case-0001,-3,ok,1,2,3,4,5,";
        assert_eq!(Row::parse(old, 1), None);
    }

    #[test]
    fn metric_columns_keep_the_old_ones_first_and_name_every_frequency() {
        let names: Vec<&str> = METRICS.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(
            names[..5],
            [
                "lte_pp_rad",
                "lte_pp_arcsec",
                "lte_rms_rad",
                "max_abs_f1_n",
                "max_abs_f2_n"
            ]
        );
        let peaks: Vec<String> = CharacteristicFrequencies::new(1.0, [18, 90, 18, 360])
            .named()
            .into_iter()
            .map(|(name, _)| format!("peak_{name}_rad"))
            .collect();
        assert_eq!(names[names.len() - 10..], peaks);
        assert!(names.contains(&"peak_2f_mid_rad") && names.contains(&"peak_f_mesh2_rad"));
        let mut unique = names.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), names.len());
    }

    #[test]
    fn each_metric_column_reads_its_summary_key() {
        // Metrics whose numbers all differ, so a column reading the wrong
        // field shows. Every scalar column is the summary.json key of the
        // same name, except the mesh forces (an array there).
        let named = CharacteristicFrequencies::new(1.0, [18, 90, 18, 360]).named();
        let m = Metrics {
            lte_pp_rad: 1.0,
            lte_pp_arcsec: 2.0,
            lte_rms_rad: 3.0,
            lte_mean_rad: 4.0,
            lte_fluctuations: 5,
            fluctuation_prominence_arcsec: 6.0,
            window_s: [7.0, 8.0],
            window_output_revolutions: 9.0,
            characteristic_frequencies_hz: named.iter().cloned().collect(),
            peaks: named
                .iter()
                .enumerate()
                .map(|(j, (name, f))| spurdyn_model::metrics::PeakRad {
                    name: name.clone(),
                    frequency_hz: *f,
                    amplitude_rad: 100.0 + j as f64,
                })
                .collect(),
            unresolved_frequencies: vec![],
            spectrum_resolution_hz: 10.0,
            max_abs_mesh_force_n: [11.0, 12.0],
            pair1_drive_flank: 13.0,
            pair1_separated: 14.0,
            pair1_back_flank: 15.0,
            pair1_both_flanks: 15.5,
            pair1_contact_changes_per_s: 16.0,
            pair1_raw_contact_changes_per_s: 116.0,
            pair1_sampled_contact_changes_per_s: 6.0,
            pair2_drive_flank: 17.0,
            pair2_separated: 18.0,
            pair2_back_flank: 19.0,
            pair2_both_flanks: 19.5,
            pair2_contact_changes_per_s: 20.0,
            pair2_raw_contact_changes_per_s: 120.0,
            pair2_sampled_contact_changes_per_s: 10.0,
            pair1_binding_share: 21.0,
            pair1_max_interference_m: 22.0,
            pair1_max_binding_force_n: 23.0,
            pair2_binding_share: 24.0,
            pair2_max_interference_m: 25.0,
            pair2_max_binding_force_n: 26.0,
        };
        let json = serde_json::to_value(&m).unwrap();
        let row = Row::new(&Case::new("case-1".into(), vec![]), Ok(m.clone()));
        for (i, column) in METRICS.iter().enumerate() {
            let value = row.metric(&column.name).unwrap();
            let expected = match column.name.as_str() {
                "max_abs_f1_n" => 11.0,
                "max_abs_f2_n" => 12.0,
                name => match name
                    .strip_prefix("peak_")
                    .and_then(|n| n.strip_suffix("_rad"))
                {
                    Some(frequency) => {
                        100.0 + named.iter().position(|(n, _)| n == frequency).unwrap() as f64
                    }
                    None => json[name]
                        .as_f64()
                        .unwrap_or_else(|| panic!("{name} not in summary")),
                },
            };
            assert_eq!(value, expected, "column {i} {}", column.name);
        }
    }
}
