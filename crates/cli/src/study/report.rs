//! `REPORT.md` and `report.json`: the claims with their verdicts and every
//! number behind them, the variants, the sweeps, every unit's statistics
//! and the figures. Both are made from the rows and the study file only, so
//! they are the same for one run and for merged shards.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::claims::{self, Data, Outcome, Verdict};
use super::figures::Written;
use super::file::{ClaimSpec, TestSpec};
use super::{Plan, Results, Under, case_of, plan_of};
use crate::batch::manifest::{Case, Manifest};
use crate::batch::rows::Row;
use crate::batch::{self, Execution};
use crate::compare::mean_ci;

/// One test's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct TestReport {
    /// The rule, as the study file gives it.
    pub rule: TestSpec,
    /// Its outcome, or why the data could not decide it.
    pub outcome: Result<Outcome, String>,
}

impl TestReport {
    fn verdict(&self) -> Verdict {
        self.outcome
            .as_ref()
            .map_or(Verdict::NotResolved, |o| o.verdict)
    }

    fn finding(&self) -> String {
        shown(&self.outcome)
    }
}

/// A test's outcome as the report writes it: the verdict and what was found.
fn shown(outcome: &Result<Outcome, String>) -> String {
    match outcome {
        Ok(o) => format!("{} — {}", o.verdict.text(), o.finding),
        Err(e) => format!("not resolved — {e}"),
    }
}

/// A claim decided under one set of conditions.
#[derive(Debug, Clone, Serialize)]
pub struct Decided {
    /// The claim's verdict.
    pub verdict: Verdict,
    /// Its tests.
    pub tests: Vec<TestReport>,
}

fn decide(claim: &ClaimSpec, data: &dyn Data) -> Decided {
    let tests: Vec<TestReport> = claim
        .tests
        .iter()
        .map(|t| TestReport {
            rule: t.clone(),
            outcome: claims::decide(t, data),
        })
        .collect();
    let verdicts: Vec<Verdict> = tests.iter().map(TestReport::verdict).collect();
    Decided {
        verdict: Verdict::of_all(&verdicts),
        tests,
    }
}

/// A claim under a variant.
#[derive(Debug, Clone, Serialize)]
pub struct UnderVariant {
    /// The variant's id.
    pub variant: String,
    /// What it asks.
    pub group: String,
    /// What it changes.
    pub label: String,
    /// The claim under it.
    #[serde(flatten)]
    pub decided: Decided,
}

/// A claim in the report.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimReport {
    /// Its id.
    pub id: String,
    /// The paper's statement.
    pub statement: String,
    /// The figure's file.
    pub figure: String,
    /// The physical reason.
    pub reason: String,
    /// Under the paper's conditions.
    #[serde(flatten)]
    pub decided: Decided,
    /// Under each variant that applies.
    pub variants: Vec<UnderVariant>,
    /// `same under all N variants` or `depends on ...`.
    pub across_variants: String,
}

/// A metric's statistics over the seeds.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Stat {
    /// Successful runs.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// Half-width of the 95 % interval of the mean.
    pub ci95_half: f64,
}

/// None when no run succeeded or a value is not a number (the report then
/// shows no statistic rather than a NaN).
fn stat(values: claims::Values) -> Option<Stat> {
    let v: Vec<f64> = values.into_iter().flatten().collect();
    if v.iter().any(|x| !x.is_finite()) {
        return None;
    }
    mean_ci(&v).map(|(mean, std, ci95_half)| Stat {
        n: v.len(),
        mean,
        std,
        ci95_half,
    })
}

/// The columns of the units table.
const UNIT_METRICS: &[&str] = &[
    "lte_pp_rad",
    "lte_rms_rad",
    "lte_mean_rad",
    "pair1_drive_flank",
    "pair1_separated",
    "pair1_back_flank",
    "pair1_both_flanks",
    "pair2_drive_flank",
    "pair2_separated",
    "pair2_back_flank",
    "pair2_both_flanks",
    "pair1_contact_changes_per_s",
    "pair2_contact_changes_per_s",
];

/// One unit's statistics.
#[derive(Debug, Clone, Serialize)]
pub struct UnitReport {
    /// Its id.
    pub id: String,
    /// Its label.
    pub label: String,
    /// Static TE.
    pub static_te: bool,
    /// Per metric.
    pub metrics: BTreeMap<String, Stat>,
}

/// One sweep point.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// The swept value.
    pub value: f64,
    /// LTE p-p over the seeds.
    pub lte_pp_rad: Option<Stat>,
}

/// One sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport {
    /// Its id.
    pub id: String,
    /// What is swept.
    pub label: String,
    /// The key.
    pub key: String,
    /// Its points.
    pub points: Vec<SweepPoint>,
    /// The value with the lowest mean LTE p-p, and that mean.
    pub best: Option<(f64, f64)>,
    /// The value with the highest, and that mean.
    pub worst: Option<(f64, f64)>,
    /// The mean over the values of the mean LTE p-p.
    pub mean_over_values: Option<f64>,
}

/// A run that failed.
#[derive(Debug, Clone, Serialize)]
pub struct Failed {
    /// Its case id.
    pub case: String,
    /// Why.
    pub error: String,
}

/// An optimization's answer, beside the claim it answers.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizationReport {
    /// Its id.
    pub id: String,
    /// The design space.
    pub label: String,
    /// The claim it answers.
    pub claim: String,
    /// Where its files are, relative to the study's directory.
    pub dir: String,
    /// What `optimize.json` holds.
    pub result: crate::optimize::Report,
}

/// `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The study's title.
    pub title: String,
    /// The error seeds.
    pub seeds: Vec<u64>,
    /// Simulated time per run (s).
    pub t_end_s: f64,
    /// Integrator of the dynamic units.
    pub integrator: String,
    /// A `--quick` run: fewer gear sets, shorter runs, fewer units; its
    /// verdicts are indicative.
    pub quick: bool,
    /// Runs made.
    pub runs: usize,
    /// Runs that failed.
    pub failed: Vec<Failed>,
    /// The claims.
    pub claims: Vec<ClaimReport>,
    /// The sweeps.
    pub sweeps: Vec<SweepReport>,
    /// Every unit.
    pub units: Vec<UnitReport>,
    /// The figures.
    pub figures: Vec<Written>,
    /// The optimizations.
    pub optimizations: Vec<OptimizationReport>,
}

fn claims_of(results: &Results) -> Vec<ClaimReport> {
    let study = &results.plan.study;
    study
        .claims
        .iter()
        .map(|claim| {
            let decided = decide(claim, results);
            let variants: Vec<UnderVariant> = study
                .variants
                .iter()
                .filter(|v| v.claims.is_empty() || v.claims.contains(&claim.id))
                .filter(|v| {
                    claim
                        .tests
                        .iter()
                        .flat_map(|t| super::test_units(study, t))
                        .any(|u| results.plan.unit(&super::variant_unit(&u, &v.id)).is_some())
                })
                .map(|v| UnderVariant {
                    variant: v.id.clone(),
                    group: v.group.clone(),
                    label: v.label.clone(),
                    decided: decide(
                        claim,
                        &Under {
                            results,
                            variant: &v.id,
                        },
                    ),
                })
                .collect();
            let differ: Vec<String> = variants
                .iter()
                .filter(|v| v.decided.verdict != decided.verdict)
                .map(|v| format!("{}: {}", v.variant, v.decided.verdict.text()))
                .collect();
            let across_variants = if variants.is_empty() {
                "no variant".to_string()
            } else if differ.is_empty() && variants.len() == 1 {
                format!("the same under {}", variants[0].variant)
            } else if differ.is_empty() {
                format!("the same under all {} variants", variants.len())
            } else {
                let mut groups: Vec<&str> = variants
                    .iter()
                    .filter(|v| v.decided.verdict != decided.verdict)
                    .map(|v| v.group.as_str())
                    .collect();
                groups.dedup();
                format!("depends on {} ({})", groups.join(", "), differ.join(", "))
            };
            let figure = study
                .figures
                .iter()
                .find(|f| f.id == claim.figure)
                .map_or(claim.figure.clone(), |f| {
                    format!("figures/{}-{}.png", f.id, f.name)
                });
            ClaimReport {
                id: claim.id.clone(),
                statement: claim.statement.clone(),
                figure,
                reason: claim.reason.clone(),
                decided,
                variants,
                across_variants,
            }
        })
        .collect()
}

fn sweeps_of(results: &Results) -> Vec<SweepReport> {
    results
        .plan
        .study
        .sweeps
        .iter()
        .map(|s| {
            let points: Vec<SweepPoint> = results
                .sweep(&s.id)
                .iter()
                .map(|(unit, value)| SweepPoint {
                    value: *value,
                    lte_pp_rad: stat(results.values(unit, "lte_pp_rad")),
                })
                .collect();
            let means: Vec<(f64, f64)> = points
                .iter()
                .filter_map(|p| Some((p.value, p.lte_pp_rad?.mean)))
                .collect();
            let best = means.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
            let worst = means.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
            let mean_over_values = (!means.is_empty())
                .then(|| means.iter().map(|m| m.1).sum::<f64>() / means.len() as f64);
            SweepReport {
                id: s.id.clone(),
                label: s.label.clone(),
                key: s.key.clone(),
                points,
                best,
                worst,
                mean_over_values,
            }
        })
        .collect()
}

fn units_of(results: &Results) -> Vec<UnitReport> {
    results
        .plan
        .units
        .iter()
        .map(|u| UnitReport {
            id: u.id.clone(),
            label: u.label.clone(),
            static_te: u.static_te,
            metrics: UNIT_METRICS
                .iter()
                .filter_map(|m| Some((m.to_string(), stat(results.values(&u.id, m))?)))
                .collect(),
        })
        .collect()
}

/// Writes REPORT.md and report.json; returns the claim table's summary.
pub fn write(
    manifest: &Manifest,
    results: &Results,
    figures: &[Written],
    optimizations: Vec<OptimizationReport>,
    dir: &Path,
) -> Result<String, String> {
    let plan = results.plan;
    let failed: Vec<Failed> = results
        .rows
        .values()
        .filter_map(|r| {
            r.outcome.as_ref().err().map(|e| Failed {
                case: r.case.clone(),
                error: e.clone(),
            })
        })
        .collect();
    let report = Report {
        title: plan.study.title.clone(),
        seeds: plan.seeds.clone(),
        t_end_s: plan.study.t_end_s,
        integrator: manifest.integrator.clone(),
        quick: plan.study.quick_run,
        runs: results.rows.len(),
        failed,
        claims: claims_of(results),
        sweeps: sweeps_of(results),
        units: units_of(results),
        figures: figures.to_vec(),
        optimizations,
    };
    crate::atomic::write(&dir.join("report.json"), crate::to_json(&report)? + "\n")?;
    crate::atomic::write(&dir.join("REPORT.md"), markdown(&report, plan))?;
    let counts = [
        Verdict::Reproduced,
        Verdict::NotReproduced,
        Verdict::Opposite,
        Verdict::NotResolved,
    ]
    .map(|v| {
        let n = report
            .claims
            .iter()
            .filter(|c| c.decided.verdict == v)
            .count();
        format!("{n} {}", v.text())
    });
    Ok(format!(
        "{} claims: {}; wrote REPORT.md, report.json and {} figures in {}",
        report.claims.len(),
        counts.join(", "),
        figures.len(),
        dir.display()
    ))
}

fn urad(v: f64) -> String {
    format!("{:.2}", v * 1e6)
}

fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

fn markdown(r: &Report, plan: &Plan) -> String {
    let mut md = format!("# {}\n\n", r.title);
    if !plan.study.description.is_empty() {
        md.push_str(plan.study.description.trim());
        md.push_str("\n\n");
    }
    if r.quick {
        md.push_str(&format!(
            "**A quick study (`--quick`): {} gear sets, {} s runs and a subset of the units. Its verdicts are indicative only, not the evidence of the full study (the same command without `--quick`).**\n\n",
            r.seeds.len(),
            r.t_end_s
        ));
    }
    md.push_str(&format!(
        "{} runs: {} units over {} gear sets (error seeds {}-{}), {} s each, dynamic units with the {} integrator; {} failed. Every number below comes from these runs; intervals are 95 % Student-t intervals of the mean paired difference over the seeds. A claim is reproduced when its intervals lie where the paper's words (quoted after each finding) put them, not reproduced when they lie beyond that boundary, opposite when they show the contrary, and not resolved when they straddle it: the seeds cannot tell.\n\n",
        r.runs,
        plan.units.len(),
        r.seeds.len(),
        r.seeds.first().unwrap_or(&0),
        r.seeds.last().unwrap_or(&0),
        r.t_end_s,
        r.integrator,
        r.failed.len()
    ));
    md.push_str("## Claims\n\n| claim | the paper says | spurdyn finds | verdict | across variants | figure |\n|---|---|---|---|---|---|\n");
    for c in &r.claims {
        md.push_str(&format!(
            "| {} | {} | {} | **{}** | {} | [{}]({}) |\n",
            c.id,
            cell(&c.statement),
            cell(&findings_of(&c.decided)),
            c.decided.verdict.text(),
            cell(&c.across_variants),
            c.figure.rsplit('/').next().unwrap_or(""),
            c.figure
        ));
    }
    md.push_str(&optimizations_md(r));
    md.push_str("\n## Why\n\n");
    for c in &r.claims {
        md.push_str(&format!(
            "### {}: {}\n\nVerdict: **{}** ({}). {}\n\n",
            c.id,
            c.statement,
            c.decided.verdict.text(),
            c.across_variants,
            c.reason.trim()
        ));
        if !c.variants.is_empty() {
            md.push_str("| conditions | verdict | findings |\n|---|---|---|\n");
            md.push_str(&format!(
                "| the paper's | {} | {} |\n",
                c.decided.verdict.text(),
                cell(&findings_of(&c.decided))
            ));
            for v in &c.variants {
                md.push_str(&format!(
                    "| {} ({}) | {} | {} |\n",
                    v.label,
                    v.group,
                    v.decided.verdict.text(),
                    cell(&findings_of(&v.decided))
                ));
            }
            md.push('\n');
        }
    }
    md.push_str("## Sweeps (LTE p-p over the seeds)\n\n");
    for s in &r.sweeps {
        md.push_str(&format!(
            "### {} (`{}`)\n\n| value | mean (urad) | std (urad) | 95 % interval (urad) | seeds |\n|---|---|---|---|---|\n",
            s.label, s.key
        ));
        for p in &s.points {
            match p.lte_pp_rad {
                Some(st) => md.push_str(&format!(
                    "| {} | {} | {} | {} to {} | {} |\n",
                    p.value,
                    urad(st.mean),
                    urad(st.std),
                    urad(st.mean - st.ci95_half),
                    urad(st.mean + st.ci95_half),
                    st.n
                )),
                None => md.push_str(&format!("| {} | failed | | | 0 |\n", p.value)),
            }
        }
        if let (Some(b), Some(w), Some(m)) = (s.best, s.worst, s.mean_over_values) {
            md.push_str(&format!(
                "\nBest {} ({} urad), worst {} ({} urad), mean over the values {} urad.\n\n",
                b.0,
                urad(b.1),
                w.0,
                urad(w.1),
                urad(m)
            ));
        }
    }
    md.push_str("## Every unit (mean ± std over the seeds)\n\nLTE in urad; flank shares of the analysis window's samples (drive / separated / back / both flanks); contact changes per second as the integrator counts them. Static units are the kinematic floor: the same gear set held on its drive flanks.\n\n| unit | conditions | LTE p-p | LTE RMS | LTE mean | pair 1 flanks | pair 2 flanks | changes/s pair 1, 2 |\n|---|---|---|---|---|---|---|---|\n");
    for u in &r.units {
        let m = |k: &str| u.metrics.get(k);
        let pm = |k: &str| {
            m(k).map_or("failed".into(), |s| {
                format!("{} ± {}", urad(s.mean), urad(s.std))
            })
        };
        let shares = |p: &str| {
            ["drive_flank", "separated", "back_flank", "both_flanks"]
                .iter()
                .map(|f| m(&format!("{p}_{f}")).map_or("-".into(), |s| format!("{:.2}", s.mean)))
                .collect::<Vec<_>>()
                .join(" / ")
        };
        let changes = |p: &str| {
            m(&format!("{p}_contact_changes_per_s"))
                .map_or("-".into(), |s| format!("{:.0}", s.mean))
        };
        md.push_str(&format!(
            "| {} | {}{} | {} | {} | {} | {} | {} | {}, {} |\n",
            u.id,
            cell(&u.label),
            if u.static_te { " (static)" } else { "" },
            pm("lte_pp_rad"),
            pm("lte_rms_rad"),
            pm("lte_mean_rad"),
            shares("pair1"),
            shares("pair2"),
            changes("pair1"),
            changes("pair2")
        ));
    }
    md.push_str("\n## Figures\n\n");
    for f in &r.figures {
        md.push_str(&format!(
            "- [{}]({}) (data: [{}]({}))",
            f.id, f.png, f.csv, f.csv
        ));
        for n in &f.notes {
            md.push_str(&format!("; {n}"));
        }
        md.push('\n');
    }
    if !r.failed.is_empty() {
        md.push_str("\n## Failed runs\n\n");
        for f in &r.failed {
            md.push_str(&format!("- {}: {}\n", f.case, cell(&f.error)));
        }
    }
    md
}

/// `-4.6 % [-7.1, -2.1]`.
fn change(e: &crate::optimize::Estimate) -> String {
    format!(
        "{:+.1} % [{:+.1}, {:+.1}]",
        e.change_pct, e.change_ci95_pct[0], e.change_ci95_pct[1]
    )
}

/// The optimizers' answers beside the claims they answer.
fn optimizations_md(r: &Report) -> String {
    if r.optimizations.is_empty() {
        return String::new();
    }
    let mut md = String::from("\n## The optimizer's answer\n\n");
    let mut claims: Vec<&str> = r.optimizations.iter().map(|o| o.claim.as_str()).collect();
    claims.dedup();
    for id in claims {
        if let Some(c) = r.claims.iter().find(|c| c.id == id) {
            md.push_str(&format!(
                "The paper: {}. spurdyn, on these gear sets: {}\n\n",
                c.statement.trim_end_matches('.'),
                findings_of(&c.decided)
            ));
        }
    }
    md.push_str("What `spurdyn optimize` finds instead: the mean objective over the study's gear sets (common to every candidate) minimised within the budget, then the optimum and the baseline (the scenario without the varied values) rerun on gear sets the search never saw, with the fast and the reference integrator. Changes are paired over the seeds, in per cent of the baseline, with 95 % intervals; the in-sample figure is biased low (the winner's curse), the out-of-sample one is not. A design space is the keys it varies, in their own terms: an accuracy grade means ISO 1328's tolerances at that grade, which need not contain the paper's tabulated design, measured above as the claim's own unit.\n\n| design space | objective | candidates | optimum | in sample | out of sample | out of sample, reference integrator | files |\n|---|---|---|---|---|---|---|---|\n");
    for o in &r.optimizations {
        let x = &o.result;
        let optimum: Vec<String> = x
            .optimum
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        md.push_str(&format!(
            "| {} | {} | {} of {} | {} | {} | {} ({} gear sets) | {} | [{}]({}/optimize.json), [convergence]({}/convergence.png), [LTE]({}/lte.png) |\n",
            cell(&o.label),
            x.objective,
            x.evaluations,
            x.budget,
            cell(&optimum.join(", ")),
            change(&x.in_sample),
            change(&x.out_of_sample),
            x.out_of_sample.seeds.len(),
            x.out_of_sample_reference.as_ref().map_or("-".to_string(), change),
            o.id,
            o.dir,
            o.dir,
            o.dir
        ));
    }
    md
}

fn findings_of(d: &Decided) -> String {
    d.tests
        .iter()
        .map(TestReport::finding)
        .collect::<Vec<_>>()
        .join("; ")
}

/// `--verify-reference K`: the units of the K tests closest to changing
/// their verdict rerun with the reference integrator (`DIR/verify`), the
/// tests decided again, both written to `DIR/verify-reference.md` and `.json`.
pub fn verify_reference(
    manifest: &Manifest,
    rows: &[Row],
    dir: &Path,
    k: usize,
    execution: Execution,
) -> Result<String, String> {
    let plan = plan_of(manifest)?;
    let results = Results::new(&plan, rows);
    let mut tests: Vec<(f64, &ClaimSpec, &TestSpec, Outcome)> = Vec::new();
    for claim in &plan.study.claims {
        for test in &claim.tests {
            if let Ok(o) = claims::decide(test, &results) {
                tests.push((o.margin, claim, test, o));
            }
        }
    }
    tests.sort_by(|a, b| a.0.total_cmp(&b.0));
    tests.truncate(k);
    let units: std::collections::BTreeSet<String> = tests
        .iter()
        .flat_map(|(_, _, t, _)| super::test_units(&plan.study, t))
        .filter(|u| plan.unit(u).is_some_and(|u| !u.static_te))
        .collect();
    let cases: Vec<Case> = manifest
        .cases
        .iter()
        .filter(|c| {
            units
                .iter()
                .any(|u| plan.seeds.iter().any(|s| c.id == case_of(u, *s)))
        })
        .cloned()
        .map(|mut c| {
            if let Some(own) = c.own.as_mut() {
                own.integrator = "reference".into();
                own.write = crate::run::Write::Summary;
            }
            c
        })
        .collect();
    let verify = Manifest {
        cases,
        integrator: "reference".into(),
        shard: None,
        ..manifest.clone()
    };
    let vdir = dir.join("verify");
    // A study finished without the check and resumed with it starts the
    // check afresh: there is nothing of it to resume yet.
    let execution = Execution {
        resume: execution.resume && vdir.join(crate::batch::manifest::FILE).is_file(),
        ..execution
    };
    let lock = crate::outdir::take_batch(&verify, &vdir, &execution)?;
    let vrows = batch::run(&verify, &lock, execution)?;
    batch::failures(&vrows).map_err(|e| format!("--verify-reference: {e}"))?;
    let reference = Results::new(&plan, &vrows);
    let mut md = String::from(
        "# Verdicts closest to changing, with the reference integrator\n\n| claim | test | fast | reference |\n|---|---|---|---|\n",
    );
    let mut json = Vec::new();
    for (_, claim, test, fast) in &tests {
        let again = claims::decide(test, &reference);
        md.push_str(&format!(
            "| {} | {} | {} — {} | {} |\n",
            claim.id,
            cell(&serde_json::to_string(test).unwrap_or_default()),
            fast.verdict.text(),
            cell(&fast.finding),
            cell(&shown(&again))
        ));
        json.push(serde_json::json!({
            "claim": claim.id, "rule": test, "fast": fast, "reference": again,
        }));
    }
    crate::atomic::write(&dir.join("verify-reference.md"), md)?;
    crate::atomic::write(
        &dir.join("verify-reference.json"),
        crate::to_json(&json)? + "\n",
    )?;
    Ok(format!(
        "verified {} tests with the reference integrator ({} runs in {}): verify-reference.md",
        tests.len(),
        vrows.len(),
        vdir.display()
    ))
}
