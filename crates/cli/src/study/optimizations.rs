//! The study's `[[optimization]]`s: each runs as `spurdyn optimize` would,
//! over the study's gear sets with its integrator and window, in
//! `DIR/optimize/ID/`, and is verified on gear sets the search never saw.
//! A finished one with the same definition is read back, not rerun, so a
//! resumed study or a merge of shards costs nothing more.

use std::path::Path;

use spurdyn_model::IntegratorKind;

use super::Plan;
use super::file::OptimizationSpec;
use crate::batch::manifest::Manifest;
use crate::optimize::{self, Control, Report, Request, Robust};
use crate::run::Mode;

/// Where an optimization of the study writes.
pub fn dir_of(dir: &Path, id: &str) -> std::path::PathBuf {
    dir.join("optimize").join(id)
}

/// The request of each optimization of the study, as its units run.
fn requests(
    integrator: &str,
    tolerance_scale: f64,
    plan: &Plan,
) -> Vec<(OptimizationSpec, Request)> {
    let mode = match integrator {
        "reference" => Mode::Dynamic(IntegratorKind::Reference { tolerance_scale }),
        _ => Mode::Dynamic(IntegratorKind::Fast),
    };
    plan.study
        .optimizations
        .iter()
        .map(|spec| {
            let request = Request {
                scenario: spec.scenario.clone(),
                sets: spec.set.clone(),
                vary: spec.vary.clone(),
                objective: spec.objective.clone(),
                robust: Robust::Mean,
                seeds: plan.seeds.clone(),
                verify: spec.verify(),
                budget: spec.budget,
                constraints: vec![],
                pareto: None,
                mode,
                t_end: Some(plan.study.t_end_s),
                reference: true,
            };
            (spec.clone(), request)
        })
        .collect()
}

/// Checks every optimization of the study before its first run.
pub fn check(manifest: &Manifest, plan: &Plan) -> Result<(), String> {
    for (spec, request) in requests(&manifest.integrator, manifest.tolerance_scale, plan) {
        optimize::prepare(&request).map_err(|e| format!("[[optimization]] {}: {e}", spec.id))?;
    }
    Ok(())
}

/// Each optimization's report, run or read back.
pub fn run_all(
    manifest: &Manifest,
    plan: &Plan,
    dir: &Path,
) -> Result<Vec<(OptimizationSpec, Report)>, String> {
    let mut out = Vec::new();
    for (spec, request) in requests(&manifest.integrator, manifest.tolerance_scale, plan) {
        let at = dir_of(dir, &spec.id);
        let report = match optimize::finished(&request, &at) {
            Some(report) => report,
            None => {
                eprintln!(
                    "optimization {}: up to {} candidates over {} gear sets, progress in {}",
                    spec.id,
                    spec.budget,
                    plan.seeds.len(),
                    at.join("history.csv").display()
                );
                let control = Control {
                    resume: at.join(optimize::SETUP).is_file(),
                    force: false,
                    out: at.clone(),
                    quiet: true,
                    stop_after: None,
                };
                optimize::execute(&request, &control)
                    .map_err(|e| format!("[[optimization]] {}: {e}", spec.id))?;
                optimize::finished(&request, &at).ok_or_else(|| {
                    format!(
                        "[[optimization]] {}: {} is missing or unreadable after the run",
                        spec.id,
                        at.join(optimize::REPORT).display()
                    )
                })?
            }
        };
        out.push((spec, report));
    }
    Ok(out)
}
