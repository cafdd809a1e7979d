//! What a batch computes: the scenario, the overrides common to all cases, the
//! run options and the list of cases, written as `DIR/batch.json`. Shards of
//! one batch have equal manifests but for `shard`; `--resume` and `merge`
//! refuse directories whose manifests do not match.

use std::path::Path;

use serde::{Deserialize, Serialize};
use spurdyn_scenario::Edit;

use crate::run::{DynamicArgs, Integrator, Mode, Write};

/// The batch kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// `spurdyn sweep`.
    Sweep,
    /// `spurdyn montecarlo`.
    Montecarlo,
    /// `spurdyn study`: cases of different scenarios and integrators.
    Study,
}

impl Kind {
    /// The rows file in the batch directory.
    pub fn rows_file(self) -> &'static str {
        match self {
            Kind::Sweep => "sweep.csv",
            Kind::Montecarlo => "montecarlo.csv",
            Kind::Study => "study.csv",
        }
    }
}

/// One case: its id (the directory under `cases/`) and the values of the
/// batch's defining columns.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Case {
    /// `case-0000`, ...
    pub id: String,
    /// One value per `Manifest::columns`, as scenario TOML values.
    pub values: Vec<String>,
    /// What this case does differently from the manifest (a study's cases
    /// each have their own scenario); `None` in sweeps and Monte Carlo.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub own: Option<Own>,
}

/// A case's own scenario, edits, integrator and files.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Own {
    /// Its scenario (preset or file) in place of the manifest's.
    pub scenario: String,
    /// Its `--set`s, applied after the manifest's and before the columns.
    pub sets: Vec<String>,
    /// `fast`, `reference` or `static`, in place of the manifest's.
    pub integrator: String,
    /// Its files, in place of the manifest's.
    pub write: Write,
}

impl Case {
    /// A case of the manifest's scenario and options.
    pub fn new(id: String, values: Vec<String>) -> Self {
        Self {
            id,
            values,
            own: None,
        }
    }

    /// The edits of this case: the batch's `--set`s, the case's own, then
    /// `column=value`. The manifest keeps them as the user wrote them (its
    /// values are the rows' text too), so they are parsed here, like `--set`.
    pub fn edits(&self, manifest: &Manifest) -> Result<Vec<Edit>, String> {
        let columns = manifest
            .columns
            .iter()
            .zip(&self.values)
            .map(|(k, v)| format!("{k}={v}"));
        let own = self.own.iter().flat_map(|o| o.sets.iter().cloned());
        let sets: Vec<String> = manifest
            .sets
            .iter()
            .cloned()
            .chain(own)
            .chain(columns)
            .collect();
        Edit::parse_all(&sets).map_err(|e| e.to_string())
    }

    /// The scenario this case starts from.
    pub fn scenario<'a>(&'a self, manifest: &'a Manifest) -> &'a str {
        self.own
            .as_ref()
            .map_or(&manifest.scenario, |o| o.scenario.as_str())
    }

    /// What this case computes.
    pub fn mode(&self, manifest: &Manifest) -> Result<Mode, String> {
        let integrator = self
            .own
            .as_ref()
            .map_or(&manifest.integrator, |o| &o.integrator);
        manifest.mode_of(integrator)
    }

    /// Which files this case writes.
    pub fn write(&self, manifest: &Manifest) -> Write {
        self.own.as_ref().map_or(manifest.write, |o| o.write)
    }
}

/// The `I`-th of `N` slices of a batch (1-based), from `--shard I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// I, from 1.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` (`--shard`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || format!("--shard {text}: expected I/N with 1 <= I <= N, e.g. --shard 2/8");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

/// A batch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Sweep or Monte Carlo.
    pub kind: Kind,
    /// `--scenario`.
    pub scenario: String,
    /// `--set` overrides common to all cases.
    pub sets: Vec<String>,
    /// `--t-end`.
    pub t_end: Option<f64>,
    /// `fast`, `reference` or `static`.
    pub integrator: String,
    /// `--tolerance-scale`.
    pub tolerance_scale: f64,
    /// The scenario keys that define a case.
    pub columns: Vec<String>,
    /// Every case of the batch, in order.
    pub cases: Vec<Case>,
    /// The metric a sweep's chart shows.
    pub metric: String,
    /// Which files each case writes.
    #[serde(default)]
    pub write: Write,
    /// A study's definition (its TOML as run, `--quick` applied), from which
    /// its report is made; `None` for other batches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study: Option<String>,
    /// The slice this directory holds (`None`: all of it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
}

/// The manifest's file name.
pub const FILE: &str = "batch.json";

impl Manifest {
    /// The run options of a manifest from the command line.
    pub fn run_options(dynamic: &DynamicArgs, static_te: bool) -> Result<(String, f64), String> {
        dynamic.kind()?;
        let name = if static_te {
            "static"
        } else {
            match dynamic.integrator {
                Integrator::Fast => "fast",
                Integrator::Reference => "reference",
            }
        };
        Ok((name.to_string(), dynamic.tolerance_scale))
    }

    /// What a case of `integrator` (`fast`, `reference`, `static`) computes.
    pub fn mode_of(&self, integrator: &str) -> Result<Mode, String> {
        use spurdyn_model::IntegratorKind;
        match integrator {
            "fast" => Ok(Mode::Dynamic(IntegratorKind::Fast)),
            "reference" => Ok(Mode::Dynamic(IntegratorKind::Reference {
                tolerance_scale: self.tolerance_scale,
            })),
            "static" => Ok(Mode::Static),
            other => Err(format!("{FILE}: unknown integrator {other:?}")),
        }
    }

    /// The cases of this directory's shard.
    pub fn shard_cases(&self) -> Vec<&Case> {
        self.cases
            .iter()
            .enumerate()
            .filter(|(i, _)| self.shard.is_none_or(|s| i % s.count == s.index - 1))
            .map(|(_, c)| c)
            .collect()
    }

    /// Writes `dir/batch.json`.
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let text = crate::to_json(self)?;
        crate::atomic::write(&dir.join(FILE), text + "\n")
    }

    /// Reads `dir/batch.json`.
    pub fn read(dir: &Path) -> Result<Self, String> {
        let path = dir.join(FILE);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// `--resume` continues only the same batch.
    pub fn check_resumable(&self, dir: &Path) -> Result<(), String> {
        match Self::read(dir) {
            Ok(existing) if existing == *self => Ok(()),
            Ok(_) => Err(format!(
                "--resume: {} holds a different batch (other scenario, options or cases); use a new --out",
                dir.display()
            )),
            Err(e) => Err(format!("--resume: nothing to resume ({e})")),
        }
    }

    /// The manifest of the whole batch (shard removed).
    pub fn whole(&self) -> Self {
        Self {
            shard: None,
            ..self.clone()
        }
    }
}

/// Case ids `case-0000` ... wide enough for `count` cases.
pub fn case_id(index: usize, count: usize) -> String {
    let width = count.saturating_sub(1).to_string().len().max(4);
    format!("case-{index:0width$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition_the_cases() {
        assert_eq!(Shard::parse("2/8"), Ok(Shard { index: 2, count: 8 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            let e = Shard::parse(bad).unwrap_err();
            assert!(e.starts_with("--shard"), "{e}");
        }
        let mut m = Manifest {
            kind: Kind::Sweep,
            scenario: "paper-baseline".into(),
            sets: vec![],
            t_end: None,
            integrator: "static".into(),
            tolerance_scale: 1.0,
            columns: vec!["error_seed".into()],
            cases: (0..10)
                .map(|i| Case::new(case_id(i, 10), vec![i.to_string()]))
                .collect(),
            metric: "lte_pp_rad".into(),
            write: Write::All,
            study: None,
            shard: None,
        };
        let mut seen = Vec::new();
        for index in 1..=3 {
            m.shard = Some(Shard { index, count: 3 });
            seen.extend(m.shard_cases().iter().map(|c| c.id.clone()));
        }
        seen.sort();
        let all: Vec<String> = m.cases.iter().map(|c| c.id.clone()).collect();
        assert_eq!(seen, all, "every case in exactly one shard");
        assert_eq!(case_id(7, 10), "case-0007");
        assert_eq!(case_id(7, 123_456), "case-000007");
    }
}
