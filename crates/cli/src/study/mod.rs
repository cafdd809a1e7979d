//! `spurdyn study`: a whole study in one command. A study file (`paper` is
//! built in: the reference paper's Figures 4-17 and claims) lists units
//! (scenario + edits), sweeps, variants, figures and claims; every unit runs
//! over the same gear sets (error seeds) on the batch engine (parallel,
//! resumable, shardable, `spurdyn merge`), and the claims are decided on the
//! paired seeds by the rules the file gives. `DIR/REPORT.md` and
//! `DIR/report.json` hold the verdicts and every number behind them,
//! `DIR/figures/` the figures and the CSV behind each.
//!
//! Nothing in the report depends on the machine, the thread count or the
//! shard split: a sharded and merged study is byte-identical to one run.

pub mod claims;
mod figures;
pub mod file;
mod optimizations;
mod report;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use clap::Args;

use crate::batch::manifest::{Case, Kind, Manifest, Own, Shard};
use crate::batch::rows::Row;
use crate::batch::{self, Execution};
use crate::run::{Integrator, Write};
use file::{FigureKind, StudyFile, TestSpec, sweep_unit};

/// The built-in study of the reference paper.
const PAPER: &str = include_str!("paper.toml");

/// Arguments of `spurdyn study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// `paper` (the built-in study of the reference paper) or a study TOML file.
    study: String,
    /// Print the study file (to edit a copy) and exit.
    #[arg(long)]
    print: bool,
    /// Output directory (created if missing).
    #[arg(long, required_unless_present = "print")]
    out: Option<PathBuf>,
    /// The study's quick version: fewer units, shorter runs, fewer seeds.
    #[arg(long)]
    quick: bool,
    /// Gear sets (error seeds from the study's seed0), instead of the study's.
    #[arg(long)]
    seeds: Option<usize>,
    /// Integrator of the dynamic units.
    #[arg(long, value_enum, default_value = "fast")]
    integrator: Integrator,
    /// Rerun with the reference integrator the units of the K claim tests
    /// whose verdicts come closest to changing, and report both.
    #[arg(long, value_name = "K", default_value_t = 0)]
    verify_reference: usize,
    /// Run only the I-th of N slices of the runs; `spurdyn merge` joins them
    /// and writes the report.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Keep the runs already in --out and run only the missing ones.
    #[arg(long)]
    resume: bool,
    /// Delete the files of another batch or study in --out first.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Stop after this many runs, as an interruption would (for tests).
    #[arg(long, hide = true)]
    stop_after: Option<usize>,
}

/// One unit: a scenario with edits, run over every seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// `baseline`, `amplitude[0.2]`, `baseline@torque`.
    pub id: String,
    /// Legend text.
    pub label: String,
    /// Preset or file.
    pub scenario: String,
    /// Its edits, in order.
    pub sets: Vec<String>,
    /// Static TE.
    pub static_te: bool,
}

/// A study expanded into units and seeds.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The study as run (`--quick` and `--seeds` applied).
    pub study: StudyFile,
    /// Every unit, base units first.
    pub units: Vec<Unit>,
    /// The error seeds.
    pub seeds: Vec<u64>,
}

/// The case id of `unit` at `seed`.
pub fn case_of(unit: &str, seed: u64) -> String {
    format!("{unit}.s{seed}")
}

/// The id of `unit` under `variant`.
pub fn variant_unit(unit: &str, variant: &str) -> String {
    format!("{unit}@{variant}")
}

impl Plan {
    /// Expands `study`.
    pub fn new(study: StudyFile) -> Self {
        let t_end = format!("run.t_end_s={}", study.t_end_s);
        let mut units: Vec<Unit> = Vec::new();
        for c in &study.cases {
            units.push(Unit {
                id: c.id.clone(),
                label: c.label.clone(),
                scenario: c.scenario.clone(),
                sets: std::iter::once(t_end.clone())
                    .chain(c.set.iter().cloned())
                    .collect(),
                static_te: c.static_te,
            });
        }
        for s in &study.sweeps {
            for v in &s.values {
                let sets = std::iter::once(t_end.clone())
                    .chain(s.set.iter().cloned())
                    .chain(std::iter::once(format!("{}={v}", s.key)))
                    .collect();
                units.push(Unit {
                    id: sweep_unit(&s.id, *v),
                    label: format!("{} = {v}", s.key),
                    scenario: s.scenario.clone(),
                    sets,
                    static_te: s.static_te,
                });
            }
        }
        let base_count = units.len();
        for v in &study.variants {
            let wanted = variant_bases(&study, v);
            for i in 0..base_count {
                let u = units[i].clone();
                if (u.static_te && !v.static_te) || !wanted.contains(&u.id) {
                    continue;
                }
                units.push(Unit {
                    id: variant_unit(&u.id, &v.id),
                    label: format!("{} ({})", u.label, v.label),
                    sets: u.sets.iter().chain(&v.set).cloned().collect(),
                    ..u
                });
            }
        }
        let seeds = (0..study.seeds as u64).map(|k| study.seed0 + k).collect();
        Self {
            study,
            units,
            seeds,
        }
    }

    /// The units whose first-seed time series the figures show.
    fn shown(&self) -> BTreeSet<&str> {
        self.study
            .figures
            .iter()
            .filter(|f| {
                matches!(
                    f.kind,
                    FigureKind::Time | FigureKind::Spectrum | FigureKind::TimeSpectrum
                )
            })
            .flat_map(|f| f.units.iter().map(String::as_str))
            .collect()
    }

    /// The batch cases: every unit at every seed.
    fn cases(&self, integrator: &str) -> Vec<Case> {
        let shown = self.shown();
        let mut cases = Vec::new();
        for u in &self.units {
            for (k, seed) in self.seeds.iter().enumerate() {
                let write = if k == 0 && shown.contains(u.id.as_str()) {
                    Write::Data
                } else {
                    Write::Summary
                };
                cases.push(Case {
                    id: case_of(&u.id, *seed),
                    values: vec![seed.to_string()],
                    own: Some(Own {
                        scenario: u.scenario.clone(),
                        sets: u.sets.clone(),
                        integrator: if u.static_te {
                            "static".into()
                        } else {
                            integrator.into()
                        },
                        write,
                    }),
                });
            }
        }
        cases
    }

    /// The sweep's units and values.
    pub fn sweep(&self, sweep: &str) -> Vec<(String, f64)> {
        self.study
            .sweeps
            .iter()
            .filter(|s| s.id == sweep)
            .flat_map(|s| s.values.iter().map(|v| (sweep_unit(&s.id, *v), *v)))
            .collect()
    }

    /// A unit by id.
    pub fn unit(&self, id: &str) -> Option<&Unit> {
        self.units.iter().find(|u| u.id == id)
    }
}

/// The units a test reads.
fn test_units(study: &StudyFile, test: &TestSpec) -> Vec<String> {
    match test {
        TestSpec::Paired { a, b, .. }
        | TestSpec::Ratio { a, b, .. }
        | TestSpec::LargestReduction { a, b, .. } => vec![a.clone(), b.clone()],
        TestSpec::Argmin { sweep, .. } => study
            .sweeps
            .iter()
            .filter(|s| &s.id == sweep)
            .flat_map(|s| s.values.iter().map(|v| sweep_unit(&s.id, *v)))
            .collect(),
    }
}

/// The claims a variant applies to.
fn variant_claims<'a>(
    study: &'a StudyFile,
    v: &'a file::VariantSpec,
) -> impl Iterator<Item = &'a file::ClaimSpec> {
    study
        .claims
        .iter()
        .filter(|c| v.claims.is_empty() || v.claims.contains(&c.id))
}

/// The base units a variant reruns: those its claims' tests read.
fn variant_bases(study: &StudyFile, v: &file::VariantSpec) -> BTreeSet<String> {
    variant_claims(study, v)
        .flat_map(|c| c.tests.iter().flat_map(|t| test_units(study, t)))
        .collect()
}

/// Loads `paper` or a file.
fn load(source: &str) -> Result<(String, StudyFile), String> {
    if source == "paper" {
        return Ok((
            PAPER.to_string(),
            StudyFile::parse(PAPER, "the built-in study paper")?,
        ));
    }
    let text = std::fs::read_to_string(source).map_err(|e| {
        format!("study {source}: cannot read it ({e}); give `paper` or a study TOML file")
    })?;
    let study = StudyFile::parse(&text, source)?;
    Ok((text, study))
}

/// Runs `spurdyn study`.
pub fn run(args: &StudyArgs) -> Result<String, String> {
    let (text, study) = load(&args.study)?;
    if args.print {
        return Ok(text.trim_end().to_string());
    }
    let out = args.out.as_ref().ok_or("--out DIR is required")?;
    if args.threads == Some(0) {
        return Err("--threads 0: at least one thread".into());
    }
    let mut study = if args.quick { study.quick() } else { study };
    if let Some(n) = args.seeds {
        if !(2..=100_000).contains(&n) {
            return Err(format!(
                "--seeds {n}: 2 to 100000 gear sets (two at least, for an interval)"
            ));
        }
        study.seeds = n;
        study
            .check()
            .map_err(|e| format!("--seeds {n} with the study {}: {e}", args.study))?;
    }
    if args.verify_reference > 0 && args.shard.is_some() {
        return Err(
            "--verify-reference needs the whole study's results: run it after merging the shards (the same command with --resume on the merged directory)"
                .into(),
        );
    }
    let integrator = match args.integrator {
        Integrator::Fast => "fast",
        Integrator::Reference => "reference",
    };
    let plan = Plan::new(study.clone());
    batch::check_count(
        plan.units.len().checked_mul(plan.seeds.len()),
        &format!(
            "the study {} ({} units x {} gear sets)",
            args.study,
            plan.units.len(),
            plan.seeds.len()
        ),
    )?;
    let manifest = Manifest {
        kind: Kind::Study,
        scenario: args.study.clone(),
        sets: vec![],
        t_end: None,
        integrator: integrator.into(),
        tolerance_scale: 1.0,
        columns: vec!["error_seed".into()],
        cases: plan.cases(integrator),
        metric: "lte_pp_rad".into(),
        write: Write::Summary,
        study: Some(toml::to_string(&study).map_err(|e| format!("cannot store the study: {e}"))?),
        shard: args.shard.as_deref().map(Shard::parse).transpose()?,
    };
    batch::check(&manifest).map_err(|e| format!("the study {}: {e}", args.study))?;
    optimizations::check(&manifest, &plan)?;
    let execution = Execution {
        threads: args.threads,
        resume: args.resume,
        force: args.force,
        quiet: args.quiet,
        stop_after: args.stop_after,
    };
    // Held until the report is written: a second study on this --out is
    // refused until then, not only while the runs run.
    let lock = crate::outdir::take_batch(&manifest, out, &execution)?;
    let rows = batch::run(&manifest, &lock, execution)?;
    let mut report = finish(&manifest, &rows, out)?;
    if args.verify_reference > 0 {
        report.push('\n');
        report.push_str(&report::verify_reference(
            &manifest,
            &rows,
            out,
            args.verify_reference,
            execution,
        )?);
    }
    Ok(report)
}

/// The study of a manifest.
fn plan_of(manifest: &Manifest) -> Result<Plan, String> {
    let text = manifest
        .study
        .as_deref()
        .ok_or("batch.json: not a study (no study definition)")?;
    let study: StudyFile =
        toml::from_str(text).map_err(|e| format!("batch.json: the study definition: {e}"))?;
    Ok(Plan::new(study))
}

/// The rows of a finished study by case id.
pub struct Results<'a> {
    /// The plan.
    pub plan: &'a Plan,
    /// Rows by case id.
    pub rows: BTreeMap<&'a str, &'a Row>,
}

impl<'a> Results<'a> {
    fn new(plan: &'a Plan, rows: &'a [Row]) -> Self {
        Self {
            plan,
            rows: rows.iter().map(|r| (r.case.as_str(), r)).collect(),
        }
    }
}

impl claims::Data for Results<'_> {
    fn values(&self, unit: &str, metric: &str) -> claims::Values {
        self.plan
            .seeds
            .iter()
            .map(|s| {
                self.rows
                    .get(case_of(unit, *s).as_str())
                    .and_then(|r| r.metric(metric))
            })
            .collect()
    }

    fn sweep(&self, sweep: &str) -> Vec<(String, f64)> {
        self.plan.sweep(sweep)
    }
}

/// The data of the tests under a variant: a unit's variant where it has one.
pub struct Under<'a> {
    /// The base data.
    pub results: &'a Results<'a>,
    /// The variant's id.
    pub variant: &'a str,
}

impl Under<'_> {
    fn unit(&self, unit: &str) -> String {
        let v = variant_unit(unit, self.variant);
        if self.results.plan.unit(&v).is_some() {
            v
        } else {
            unit.to_string()
        }
    }
}

impl claims::Data for Under<'_> {
    fn values(&self, unit: &str, metric: &str) -> claims::Values {
        self.results.values(&self.unit(unit), metric)
    }

    fn sweep(&self, sweep: &str) -> Vec<(String, f64)> {
        self.results
            .sweep(sweep)
            .into_iter()
            .map(|(u, v)| (self.unit(&u), v))
            .collect()
    }
}

/// Writes the figures, REPORT.md and report.json of a whole study (not of a
/// shard) and reports.
pub fn finish(manifest: &Manifest, rows: &[Row], dir: &Path) -> Result<String, String> {
    let mut text = batch::summary_line(manifest, rows, dir, "runs");
    if manifest.shard.is_some() {
        return batch::outcome(text, rows);
    }
    let plan = plan_of(manifest)?;
    let results = Results::new(&plan, rows);
    let figures = figures::write_all(&results, dir)?;
    let optimizations = optimizations::run_all(manifest, &plan, dir)?
        .into_iter()
        .map(|(spec, result)| report::OptimizationReport {
            dir: relative(dir, &optimizations::dir_of(dir, &spec.id)),
            id: spec.id,
            label: spec.label,
            claim: spec.claim,
            result,
        })
        .collect();
    let summary = report::write(manifest, &results, &figures, optimizations, dir)?;
    text.push('\n');
    text.push_str(&summary);
    batch::outcome(text, rows)
}

/// Where a path sits under the study's directory, for the report's links.
fn relative(dir: &Path, path: &Path) -> String {
    path.strip_prefix(dir).unwrap_or(path).display().to_string()
}
