//! The rows file of a batch (`sweep.csv`, `montecarlo.csv`): one row per case
//! with the case's defining values, its status and metrics or its error.
//! Rows are appended as cases finish, so an interrupted batch keeps them; the
//! file is rewritten sorted by case at the end. Numbers are written in Rust's
//! shortest round-trip form, so the file is the same on every machine and
//! reads back exactly.

use std::io::Write;
use std::path::{Path, PathBuf};

use spurdyn_model::metrics::Metrics;

use super::manifest::{Case, Manifest};

/// The metric columns, in order.
pub const METRICS: [&str; 5] = [
    "lte_pp_rad",
    "lte_pp_arcsec",
    "lte_rms_rad",
    "max_abs_f1_n",
    "max_abs_f2_n",
];

/// One finished case.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Case id.
    pub case: String,
    /// The case's defining values.
    pub values: Vec<String>,
    /// The metrics in [`METRICS`] order, or why the case failed.
    pub outcome: Result<[f64; 5], String>,
}

impl Row {
    /// The row of `case` from its result.
    pub fn new(case: &Case, result: Result<Metrics, String>) -> Self {
        Self {
            case: case.id.clone(),
            values: case.values.clone(),
            outcome: result.map(|m| {
                [
                    m.lte_pp_rad,
                    m.lte_pp_arcsec,
                    m.lte_rms_rad,
                    m.max_abs_mesh_force_n[0],
                    m.max_abs_mesh_force_n[1],
                ]
            }),
        }
    }

    /// The value of metric `name` (None for a failed case or an unknown name).
    pub fn metric(&self, name: &str) -> Option<f64> {
        let i = METRICS.iter().position(|m| *m == name)?;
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
            "ok" => {
                let v: Vec<f64> = metrics
                    .iter()
                    .map(|m| m.parse().ok())
                    .collect::<Option<_>>()?;
                Ok(v.try_into().ok()?)
            }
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
        fields.extend(METRICS.iter().map(|m| m.to_string()));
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
        format!("cannot write {}: {e}", self.path.display())
    }

    /// Starts an empty file (header only).
    pub fn start(&self) -> Result<(), String> {
        std::fs::write(&self.path, &self.header).map_err(|e| self.fail(e))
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
    /// that an interruption leaves either the old or the new file.
    pub fn rewrite_sorted(&self, rows: &[Row]) -> Result<(), String> {
        let mut text = self.header.clone();
        for row in rows {
            text.push_str(&row.line());
        }
        let temporary = self.path.with_extension("csv.tmp");
        std::fs::write(&temporary, text).map_err(|e| self.fail(e))?;
        std::fs::rename(&temporary, &self.path).map_err(|e| self.fail(e))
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
            outcome: Ok([1.2345678901234567e-4, 25.5, 1e-300, 0.1, 3.0]),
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
    }
}
