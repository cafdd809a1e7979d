//! The study file: what `spurdyn study` runs and how it judges the results.
//!
//! A study lists *units* (a scenario with edits, run over every seed: the
//! `[[case]]` tables, and one unit per value of each `[[sweep]]`), the
//! `[[variant]]`s that rerun some units under other conditions, the
//! `[[figure]]`s and the `[[claim]]`s, each decided by its `[[claim.test]]`
//! rules over paired seeds. `paper.toml` beside this file is the built-in
//! study of the reference paper, in this format.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::batch::rows::is_metric;

/// A whole study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// One line naming the study.
    pub title: String,
    /// What it is for (Markdown, shown at the top of the report).
    #[serde(default)]
    pub description: String,
    /// Gear sets: error_seed = seed0, seed0 + 1, ... (`--seeds` overrides).
    pub seeds: usize,
    /// The first error seed.
    #[serde(default = "one")]
    pub seed0: u64,
    /// Simulated time of every run (s), `run.t_end_s` (a variant may change it).
    pub t_end_s: f64,
    /// What `--quick` changes.
    pub quick: Quick,
    /// Set by `--quick` on the study as run (never by a file), so that its
    /// report says its verdicts are indicative.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub quick_run: bool,
    /// Single units.
    #[serde(default, rename = "case")]
    pub cases: Vec<CaseSpec>,
    /// One unit per value of a key.
    #[serde(default, rename = "sweep")]
    pub sweeps: Vec<SweepSpec>,
    /// Other conditions for the units of some claims.
    #[serde(default, rename = "variant")]
    pub variants: Vec<VariantSpec>,
    /// Figures.
    #[serde(default, rename = "figure")]
    pub figures: Vec<FigureSpec>,
    /// Claims and the rules that decide them.
    #[serde(default, rename = "claim")]
    pub claims: Vec<ClaimSpec>,
    /// Optimizations whose answers the report sets beside a claim.
    #[serde(default, rename = "optimization")]
    pub optimizations: Vec<OptimizationSpec>,
}

fn one() -> u64 {
    1
}

fn yes() -> bool {
    true
}

fn baseline() -> String {
    "paper-baseline".into()
}

/// The quick version of a study: fewer seeds, shorter runs, only the units,
/// sweep values and variants marked for it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quick {
    /// Gear sets.
    pub seeds: usize,
    /// Simulated time of every run (s).
    pub t_end_s: f64,
}

/// A unit of its own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Its id (letters, digits, `-`, `_`).
    pub id: String,
    /// Legend and table text.
    pub label: String,
    /// Preset or scenario file.
    #[serde(default = "baseline")]
    pub scenario: String,
    /// `KEY=VALUE` edits, as `--set` takes them.
    #[serde(default)]
    pub set: Vec<String>,
    /// The static TE instead of a time integration.
    #[serde(default, rename = "static")]
    pub static_te: bool,
    /// Part of `--quick`.
    #[serde(default = "yes")]
    pub quick: bool,
}

/// One unit per value of `key`; unit ids are `ID[VALUE]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Its id.
    pub id: String,
    /// What is swept, for titles.
    pub label: String,
    /// Preset or scenario file.
    #[serde(default = "baseline")]
    pub scenario: String,
    /// Edits before the swept key's.
    #[serde(default)]
    pub set: Vec<String>,
    /// The swept key.
    pub key: String,
    /// Its values (numbers: the figures plot against them).
    pub values: Vec<f64>,
    /// The values `--quick` runs (absent: all).
    #[serde(default)]
    pub quick_values: Option<Vec<f64>>,
    /// The static TE instead of a time integration.
    #[serde(default, rename = "static")]
    pub static_te: bool,
    /// Part of `--quick`.
    #[serde(default = "yes")]
    pub quick: bool,
}

/// Other conditions: the dynamic units of `claims` (and the static ones if
/// `static`) rerun with `set` added (ids `UNIT@VARIANT`) and the claims
/// decided again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    /// Its id.
    pub id: String,
    /// What changes, for the report.
    pub label: String,
    /// What the sensitivity asks (groups variants in the report).
    pub group: String,
    /// The edits.
    pub set: Vec<String>,
    /// The claims it applies to (empty: every claim with a dynamic unit).
    #[serde(default)]
    pub claims: Vec<String>,
    /// Rerun the static units too (a window changes them, a drive does not).
    #[serde(default, rename = "static")]
    pub static_te: bool,
    /// Part of `--quick`.
    #[serde(default)]
    pub quick: bool,
}

/// What a figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureKind {
    /// Each gear's profile error over its active profile (first seed).
    ProfileErrors,
    /// Each gear's index error over a revolution (first seed).
    IndexErrors,
    /// The LTE of the units' first-seed runs against time.
    Time,
    /// Its amplitude spectrum over the analysis window.
    Spectrum,
    /// Both, time above spectrum.
    TimeSpectrum,
    /// A metric's mean and 95 % interval against a sweep's values.
    Sweep,
    /// A metric's mean and 95 % interval for each unit.
    Units,
}

/// One figure, written as `figures/ID-NAME.png` with the CSV behind it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureSpec {
    /// `fig04`, ...
    pub id: String,
    /// File name part.
    pub name: String,
    /// Title.
    pub title: String,
    /// What it shows.
    pub kind: FigureKind,
    /// The units it shows (time, spectrum, units).
    #[serde(default)]
    pub units: Vec<String>,
    /// The sweeps it shows (sweep: one curve each).
    #[serde(default)]
    pub sweeps: Vec<String>,
    /// The metric (sweep, units).
    #[serde(default)]
    pub metric: Option<String>,
    /// Sweep values on a log axis (sweep).
    #[serde(default)]
    pub log_x: bool,
}

/// A claim of the paper and the tests that decide it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimSpec {
    /// Its id.
    pub id: String,
    /// The paper's statement.
    pub statement: String,
    /// The figure that shows it.
    pub figure: String,
    /// The physical reason behind what spurdyn finds.
    pub reason: String,
    /// Every test must pass for `reproduced`.
    #[serde(rename = "test")]
    pub tests: Vec<TestSpec>,
}

/// How B is expected to compare with A.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expect {
    /// B's mean above A's: the 95 % interval of B - A above `margin_pct` of A.
    Higher,
    /// B's mean below A's: the interval below `-margin_pct`.
    Lower,
    /// Equivalent: the interval inside +-`margin_pct`.
    Same,
}

/// A rule over the paired seeds. Each reads a claim's words as a region of
/// the paired 95 % interval: inside it, `reproduced`; beyond the claim's
/// boundary, `not reproduced` (or `opposite` on the contrary's side); across
/// the boundary, `not resolved` ([`crate::study::claims`]). `words` quotes
/// the paper's phrase the rule's threshold reads, for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TestSpec {
    /// B - A over the seeds against `margin_pct` of |A's mean| in the
    /// direction `expect` says; the contrary is the other side of zero.
    Paired {
        /// Unit A.
        a: String,
        /// Unit B.
        b: String,
        /// A's metric (and B's, unless `metric_b`).
        metric: String,
        /// B's metric, to compare two metrics of one unit.
        #[serde(default)]
        metric_b: Option<String>,
        /// The expected direction.
        expect: Expect,
        /// Per cent of A's mean the interval must clear (or stay inside).
        #[serde(default)]
        margin_pct: f64,
        /// The paper's words the rule reads.
        #[serde(default)]
        words: Option<String>,
    },
    /// B / A over the seeds (geometric mean of the ratios) against
    /// `at_least`; the contrary is a ratio below 1.
    Ratio {
        /// Unit A.
        a: String,
        /// Unit B.
        b: String,
        /// The metric.
        metric: String,
        /// The ratio claimed.
        at_least: f64,
        /// The paper's words the rule reads.
        #[serde(default)]
        words: Option<String>,
    },
    /// The sweep's metric is lowest at `at`: every other value significantly
    /// higher (paired); one significantly lower fails it.
    Argmin {
        /// The sweep.
        sweep: String,
        /// The metric.
        metric: String,
        /// The value claimed best.
        at: f64,
        /// The paper's words the rule reads.
        #[serde(default)]
        words: Option<String>,
    },
    /// Of `metrics`, B lowers `expected` most relative to A: it falls
    /// significantly, and significantly more than each other (paired
    /// changes in per cent of A's means).
    LargestReduction {
        /// Unit A.
        a: String,
        /// Unit B.
        b: String,
        /// The candidates.
        metrics: Vec<String>,
        /// The one claimed to fall most.
        expected: String,
        /// The paper's words the rule reads.
        #[serde(default)]
        words: Option<String>,
    },
}

impl TestSpec {
    /// The paper's words the rule reads, if the study file gives them.
    pub fn words(&self) -> Option<&str> {
        match self {
            TestSpec::Paired { words, .. }
            | TestSpec::Ratio { words, .. }
            | TestSpec::Argmin { words, .. }
            | TestSpec::LargestReduction { words, .. } => words.as_deref(),
        }
    }
}

/// A search for the design `spurdyn optimize` would find, run over the
/// study's gear sets with the study's integrator and window, verified on
/// `verify_seeds` other gear sets, in `DIR/optimize/ID/`. Its baseline is the
/// scenario with `set` and without the varied values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizationSpec {
    /// Its id (the directory's name).
    pub id: String,
    /// The design space, for the report.
    pub label: String,
    /// The claim it answers (its finding is shown beside).
    pub claim: String,
    /// Preset or scenario file.
    #[serde(default = "baseline")]
    pub scenario: String,
    /// Edits common to every candidate and to the baseline.
    #[serde(default)]
    pub set: Vec<String>,
    /// The varied keys, as `--vary` takes them.
    pub vary: Vec<String>,
    /// The metric minimised.
    #[serde(default = "lte_pp")]
    pub objective: String,
    /// Distinct candidates at most.
    pub budget: usize,
    /// The budget `--quick` gives it.
    pub quick_budget: usize,
    /// Out-of-sample gear sets: verify_seed0, verify_seed0 + 1, ...
    pub verify_seeds: usize,
    /// The out-of-sample gear sets `--quick` uses.
    pub quick_verify_seeds: usize,
    /// The first out-of-sample seed (above the study's seeds).
    pub verify_seed0: u64,
}

fn lte_pp() -> String {
    "lte_pp_rad".into()
}

impl OptimizationSpec {
    /// The out-of-sample seeds.
    pub fn verify(&self) -> Vec<u64> {
        (0..self.verify_seeds as u64)
            .map(|i| self.verify_seed0 + i)
            .collect()
    }
}

/// The id of a sweep's unit at `value`.
pub fn sweep_unit(sweep: &str, value: f64) -> String {
    format!("{sweep}[{value}]")
}

impl StudyFile {
    /// Parses and checks a study file; errors name the table and key.
    pub fn parse(text: &str, origin: &str) -> Result<Self, String> {
        let study: Self = toml::from_str(text).map_err(|e| format!("{origin}: {e}"))?;
        if study.quick_run {
            return Err(format!(
                "{origin}: quick_run is set by --quick on the study as run, not by a study file"
            ));
        }
        study.check().map_err(|e| format!("{origin}: {e}"))?;
        study
            .quick()
            .check()
            .map_err(|e| format!("{origin}, as --quick runs it: {e}"))?;
        Ok(study)
    }

    /// Every unit id a full run has (cases, then sweep points), with whether it is static.
    pub fn unit_ids(&self) -> Vec<(String, bool)> {
        let cases = self.cases.iter().map(|c| (c.id.clone(), c.static_te));
        let sweeps = self.sweeps.iter().flat_map(|s| {
            s.values
                .iter()
                .map(|v| (sweep_unit(&s.id, *v), s.static_te))
        });
        cases.chain(sweeps).collect()
    }

    /// The same study as `--quick` runs it.
    pub fn quick(&self) -> Self {
        let sweeps = self
            .sweeps
            .iter()
            .filter(|s| s.quick)
            .map(|s| SweepSpec {
                values: s.quick_values.clone().unwrap_or_else(|| s.values.clone()),
                quick_values: None,
                ..s.clone()
            })
            .collect();
        Self {
            seeds: self.quick.seeds,
            t_end_s: self.quick.t_end_s,
            quick_run: true,
            cases: self.cases.iter().filter(|c| c.quick).cloned().collect(),
            sweeps,
            variants: self.variants.iter().filter(|v| v.quick).cloned().collect(),
            optimizations: self
                .optimizations
                .iter()
                .map(|o| OptimizationSpec {
                    budget: o.quick_budget,
                    verify_seeds: o.quick_verify_seeds,
                    ..o.clone()
                })
                .collect(),
            ..self.clone()
        }
    }

    /// Checks the study as a whole: its ids, ranges and cross-references,
    /// and its gear sets (after `--quick` and `--seeds`, which move them).
    pub fn check(&self) -> Result<(), String> {
        let name_ok = |id: &str| {
            !id.is_empty()
                && id
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        };
        // Adds `id` to `seen`, refusing a repeat or a malformed one.
        let unique = |at: &str, id: &str, seen: &mut BTreeSet<String>| {
            if name_ok(id) && seen.insert(id.to_string()) {
                Ok(())
            } else {
                Err(format!("{at}: ids must be unique words"))
            }
        };
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "{what} = {v}: must be a positive number of seconds"
                ))
            }
        };
        positive("t_end_s", self.t_end_s)?;
        positive("quick.t_end_s", self.quick.t_end_s)?;
        for (what, n) in [("seeds", self.seeds), ("quick.seeds", self.quick.seeds)] {
            if !(2..=100_000).contains(&n) {
                return Err(format!(
                    "{what} = {n}: 2 to 100000 gear sets (two at least, for an interval)"
                ));
            }
        }
        // A seed is a scenario's error_seed, a TOML integer.
        let last_seed = |first: u64, n: usize| {
            first
                .checked_add(n as u64 - 1)
                .filter(|last| *last <= i64::MAX as u64)
        };
        if last_seed(self.seed0, self.seeds).is_none() {
            return Err(format!(
                "seed0 = {}: its {} gear sets run past the largest error_seed, {}",
                self.seed0,
                self.seeds,
                i64::MAX
            ));
        }
        let mut ids = BTreeSet::new();
        for (table, id) in self
            .cases
            .iter()
            .map(|c| ("case", &c.id))
            .chain(self.sweeps.iter().map(|s| ("sweep", &s.id)))
        {
            if !name_ok(id) {
                return Err(format!(
                    "[[{table}]] id = {id:?}: use letters, digits, '-' and '_'"
                ));
            }
            if !ids.insert(id.clone()) {
                return Err(format!("[[{table}]] id = {id:?}: given twice"));
            }
        }
        for s in &self.sweeps {
            if s.values.is_empty() || s.values.iter().any(|v| !v.is_finite()) {
                return Err(format!(
                    "[[sweep]] {}: values must be a non-empty list of finite numbers",
                    s.id
                ));
            }
            if let Some(twice) = s
                .values
                .iter()
                .enumerate()
                .find(|(i, v)| s.values[..*i].contains(v))
            {
                return Err(format!(
                    "[[sweep]] {}: the value {} is given twice",
                    s.id, twice.1
                ));
            }
            if s.values.len() > crate::batch::MAX_CASES {
                return Err(format!(
                    "[[sweep]] {}: {} values, more than the {} runs one study holds",
                    s.id,
                    s.values.len(),
                    crate::batch::MAX_CASES
                ));
            }
            if let Some(q) = &s.quick_values
                && let Some(v) = q.iter().find(|v| !s.values.contains(v))
            {
                return Err(format!(
                    "[[sweep]] {}: quick_values holds {v}, which values lacks",
                    s.id
                ));
            }
        }
        let units: BTreeSet<String> = self.unit_ids().into_iter().map(|(u, _)| u).collect();
        let sweeps: BTreeSet<&str> = self.sweeps.iter().map(|s| s.id.as_str()).collect();
        let metric = |where_: &str, m: &str| {
            if is_metric(m) {
                Ok(())
            } else {
                Err(format!(
                    "{where_}: metric {m:?} is not a metric column (see sweep.csv's header)"
                ))
            }
        };
        let unit = |where_: &str, u: &str| {
            if units.contains(u) {
                Ok(())
            } else {
                Err(format!(
                    "{where_}: no unit {u:?} (a [[case]] id or SWEEP[VALUE] of a [[sweep]])"
                ))
            }
        };
        let mut figures = BTreeSet::new();
        for f in &self.figures {
            let at = format!("[[figure]] {}", f.id);
            if !name_ok(&f.id) || !name_ok(&f.name) || !figures.insert(f.id.clone()) {
                return Err(format!(
                    "{at}: id and name must be unique words of letters, digits, '-' and '_'"
                ));
            }
            for u in &f.units {
                unit(&at, u)?;
            }
            for s in &f.sweeps {
                if !sweeps.contains(s.as_str()) {
                    return Err(format!("{at}: no [[sweep]] {s:?}"));
                }
            }
            let needs_metric = matches!(f.kind, FigureKind::Sweep | FigureKind::Units);
            match (&f.metric, needs_metric) {
                (Some(m), true) => metric(&at, m)?,
                (None, true) => return Err(format!("{at}: kind {:?} needs metric", f.kind)),
                _ => {}
            }
            let needs = match f.kind {
                FigureKind::Sweep => f.sweeps.is_empty(),
                _ => f.units.is_empty(),
            };
            if needs {
                return Err(format!("{at}: give the units or sweeps it shows"));
            }
        }
        let mut claims = BTreeSet::new();
        for c in &self.claims {
            let at = format!("[[claim]] {}", c.id);
            unique(&at, &c.id, &mut claims)?;
            if !figures.contains(&c.figure) {
                return Err(format!(
                    "{at}: figure {:?} is not a [[figure]] id",
                    c.figure
                ));
            }
            if c.tests.is_empty() {
                return Err(format!("{at}: give at least one [[claim.test]]"));
            }
            for t in &c.tests {
                match t {
                    TestSpec::Paired {
                        a,
                        b,
                        metric: m,
                        metric_b,
                        margin_pct,
                        ..
                    } => {
                        unit(&at, a)?;
                        unit(&at, b)?;
                        metric(&at, m)?;
                        if let Some(mb) = metric_b {
                            metric(&at, mb)?;
                        }
                        if !(margin_pct.is_finite() && *margin_pct >= 0.0) {
                            return Err(format!("{at}: margin_pct must be >= 0 per cent"));
                        }
                    }
                    TestSpec::Ratio {
                        a,
                        b,
                        metric: m,
                        at_least,
                        ..
                    } => {
                        unit(&at, a)?;
                        unit(&at, b)?;
                        metric(&at, m)?;
                        if !(at_least.is_finite() && *at_least > 0.0) {
                            return Err(format!("{at}: at_least must be a positive ratio"));
                        }
                    }
                    TestSpec::Argmin {
                        sweep,
                        metric: m,
                        at: value,
                        ..
                    } => {
                        metric(&at, m)?;
                        let s = self.sweeps.iter().find(|s| &s.id == sweep);
                        match s {
                            None => return Err(format!("{at}: no [[sweep]] {sweep:?}")),
                            Some(s) if !s.values.contains(value) => {
                                return Err(format!(
                                    "{at}: sweep {sweep} has no value {value} (at)"
                                ));
                            }
                            Some(s) if s.values.len() < 2 => {
                                return Err(format!(
                                    "{at}: sweep {sweep} has one value, so nothing to be lowest against"
                                ));
                            }
                            _ => {}
                        }
                    }
                    TestSpec::LargestReduction {
                        a,
                        b,
                        metrics,
                        expected,
                        ..
                    } => {
                        unit(&at, a)?;
                        unit(&at, b)?;
                        for m in metrics {
                            metric(&at, m)?;
                        }
                        if !metrics.contains(expected) {
                            return Err(format!("{at}: expected {expected:?} is not in metrics"));
                        }
                    }
                }
            }
        }
        let mut variants = BTreeSet::new();
        for v in &self.variants {
            let at = format!("[[variant]] {}", v.id);
            unique(&at, &v.id, &mut variants)?;
            if let Some(c) = v.claims.iter().find(|c| !claims.contains(*c)) {
                return Err(format!(
                    "{at}: claims lists {c:?}, which is no [[claim]] id"
                ));
            }
        }
        let mut optimizations = BTreeSet::new();
        for o in &self.optimizations {
            let at = format!("[[optimization]] {}", o.id);
            unique(&at, &o.id, &mut optimizations)?;
            if !claims.contains(&o.claim) {
                return Err(format!("{at}: claim {:?} is no [[claim]] id", o.claim));
            }
            if o.vary.is_empty() {
                return Err(format!(
                    "{at}: vary needs at least one KEY=LO:HI or KEY=V1,V2,..."
                ));
            }
            metric(&at, &o.objective)?;
            if o.budget == 0 || o.quick_budget == 0 {
                return Err(format!(
                    "{at}: budget and quick_budget: at least one evaluation"
                ));
            }
            if o.verify_seeds < 2 || o.quick_verify_seeds < 2 {
                return Err(format!(
                    "{at}: verify_seeds and quick_verify_seeds: two gear sets at least, for an interval"
                ));
            }
            if last_seed(o.verify_seed0, o.verify_seeds.max(o.quick_verify_seeds)).is_none() {
                return Err(format!(
                    "{at}: verify_seed0 = {}: its gear sets run past the largest error_seed, {}",
                    o.verify_seed0,
                    i64::MAX
                ));
            }
            if o.verify_seed0 < self.seed0 + self.seeds as u64 {
                return Err(format!(
                    "{at}: verify_seed0 = {} overlaps the study's seeds {}..{}; out of sample means gear sets the search never saw",
                    o.verify_seed0,
                    self.seed0,
                    self.seed0 + self.seeds as u64 - 1
                ));
            }
        }
        Ok(())
    }
}
