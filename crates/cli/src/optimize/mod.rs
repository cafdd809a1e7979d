//! `spurdyn optimize`: a design robust over gear sets, verified out of
//! sample. Candidates (values of the `--vary` keys) are judged by a metric's
//! mean, 95th percentile or worst case over the same error seeds (common
//! random numbers); the search (`search.rs`: enumeration of the discrete
//! keys, argmin's Nelder-Mead over the continuous ones) stays inside the
//! bounds and the evaluation budget. Every evaluation is appended to
//! `history.csv` as it finishes, which is also what `--resume` reads: the
//! search is deterministic, so a resumed run asks for the same candidates
//! and finds the finished ones there. The optimum is then re-evaluated on
//! gear sets the search never saw (`--verify-seeds`) and with the reference
//! integrator: picking the best of many noisy candidates also picks their
//! noise, and the out-of-sample figure shows how much.

mod evaluate;
mod outputs;
pub mod search;

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use serde::{Deserialize, Serialize};

use crate::ScenarioArgs;
use crate::run::{self, DynamicArgs, Mode};
pub use evaluate::Robust;
use evaluate::{Constraint, Evaluation, Problem, Tradeoff};
pub use outputs::{Estimate, Report};
use search::{Budgeted, Domain, Point, Variable};

/// Arguments of `spurdyn optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// A varied key: `KEY=LO:HI` (continuous) or `KEY=V1,V2,...` (discrete),
    /// e.g. --vary load.torque.amplitude_nm=0:0.4 --vary pair2.grade=4,5,6 (repeatable).
    #[arg(long = "vary", value_name = "KEY=RANGE", required = true)]
    vary: Vec<String>,
    /// The metric minimised (a column of sweep.csv).
    #[arg(long, default_value = "lte_pp_rad")]
    objective: String,
    /// How the objective is taken over the seeds.
    #[arg(long, value_enum, default_value = "mean")]
    robust: Robust,
    /// The gear sets of the search, `FIRST:LAST` or a list.
    #[arg(long, default_value = "1:16")]
    seeds: String,
    /// Distinct candidates evaluated at most.
    #[arg(long, default_value_t = 60)]
    budget: usize,
    /// Gear sets the search never sees, for the out-of-sample check.
    #[arg(long, default_value = "101:132")]
    verify_seeds: String,
    /// A bound on another metric's robust statistic, `METRIC<=X` or `METRIC>=X` (repeatable).
    #[arg(long = "constraint", value_name = "METRIC<=X")]
    constraints: Vec<String>,
    /// A second objective, a metric or a varied key read as a cost (e.g.
    /// pair2.grade): the candidates that no other beats in both are written
    /// as the trade-off (pareto.csv, pareto.png).
    #[arg(long, value_name = "METRIC2|KEY")]
    pareto: Option<String>,
    /// Which values of the second objective are cheaper: `low` (a peak
    /// torque, a mesh force) or `high` (an ISO accuracy grade: 6 is coarser,
    /// so cheaper, than 4).
    #[arg(long, value_enum, default_value = "low", requires = "pareto")]
    pareto_prefer: Prefer,
    #[command(flatten)]
    dynamic: DynamicArgs,
    /// Optimise the static TE instead of a time integration.
    #[arg(long = "static")]
    static_te: bool,
    /// Skip the reference integrator's check of the optimum.
    #[arg(long)]
    skip_reference: bool,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Continue an interrupted run in --out (the same options).
    #[arg(long)]
    resume: bool,
    /// Delete what spurdyn wrote in --out (another optimization, a study, a
    /// batch or a comparison) first.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress lines.
    #[arg(long)]
    quiet: bool,
    /// Stop after this many new evaluations, as an interruption would (for tests).
    #[arg(long, hide = true)]
    stop_after: Option<usize>,
}

/// The cheaper direction of `--pareto`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Prefer {
    /// Lower values are cheaper.
    Low,
    /// Higher values are cheaper.
    High,
}

/// What `--resume` must find unchanged: everything that decides the history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Setup {
    scenario: String,
    sets: Vec<String>,
    vary: Vec<String>,
    objective: String,
    robust: String,
    seeds: Vec<u64>,
    budget: usize,
    constraints: Vec<String>,
    pareto: Option<String>,
    mode: String,
    t_end: Option<f64>,
}

pub use crate::outdir::{OPTIMIZATION_REPORT as REPORT, OPTIMIZATION_SETUP as SETUP};
const HISTORY: &str = "history.csv";

/// Parses one `--vary`.
fn variable(text: &str) -> Result<Variable, String> {
    let bad = || {
        format!(
            "--vary {text}: expected KEY=LO:HI (e.g. load.torque.amplitude_nm=0:0.4) or KEY=V1,V2,... (e.g. pair2.grade=4,5,6)"
        )
    };
    let (key, range) = text.split_once('=').ok_or_else(bad)?;
    let key = key.trim().to_string();
    if key.is_empty() {
        return Err(bad());
    }
    if let Some((lo, hi)) = range.split_once(':') {
        let parse = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        let (lo, hi) = (parse(lo).ok_or_else(bad)?, parse(hi).ok_or_else(bad)?);
        if lo >= hi {
            return Err(format!("--vary {text}: LO must be below HI"));
        }
        return Ok(Variable {
            key,
            domain: Domain::Continuous { lo, hi },
        });
    }
    let values: Vec<(f64, String)> = range
        .split(',')
        .map(str::trim)
        .enumerate()
        .map(|(i, v)| (v.parse::<f64>().unwrap_or(i as f64), v.to_string()))
        .collect();
    if values.iter().any(|(_, t)| t.is_empty()) {
        return Err(bad());
    }
    Ok(Variable {
        key,
        domain: Domain::Discrete(values),
    })
}

/// Parses `--pareto`: a metric column, or one of the varied keys whose values are numbers.
fn tradeoff(name: &str, prefer: Prefer, variables: &[Variable]) -> Result<Tradeoff, String> {
    let key = if crate::batch::rows::is_metric(name) {
        None
    } else {
        let k = variables.iter().position(|v| v.key == name).ok_or_else(|| {
            format!("--pareto {name}: neither a metric column (see sweep.csv's header) nor a --vary key")
        })?;
        if let Domain::Discrete(values) = &variables[k].domain
            && let Some((_, v)) = values.iter().find(|(_, t)| t.parse::<f64>().is_err())
        {
            return Err(format!(
                "--pareto {name}: the value {v} is not a number, so it cannot be a cost"
            ));
        }
        Some(k)
    };
    Ok(Tradeoff {
        name: name.to_string(),
        key,
        prefer_high: prefer == Prefer::High,
    })
}

/// Most distinct candidates one optimization evaluates (`--budget`): each
/// is a line of history.csv, read whole on `--resume`.
const MAX_BUDGET: usize = 100_000;

/// Checks that every bound and listed value, with `--t-end` and at the
/// first and last gear set, builds a valid scenario and design, so that a
/// run the search asks for fails only for what the run itself finds.
fn check_variables(request: &Request, variables: &[Variable]) -> Result<(), String> {
    let seeds = [&request.seeds, &request.verify];
    let extremes: Vec<u64> = seeds
        .iter()
        .flat_map(|s| [s.iter().min(), s.iter().max()])
        .flatten()
        .copied()
        .collect();
    let mut designs: Vec<(String, Vec<String>)> = vec![("the baseline".into(), vec![])];
    for v in variables {
        let values: Vec<String> = match &v.domain {
            Domain::Continuous { lo, hi } => vec![search::text(*lo), search::text(*hi)],
            Domain::Discrete(values) => values.iter().map(|(_, t)| t.clone()).collect(),
        };
        for value in values {
            let set = format!("{}={value}", v.key);
            designs.push((format!("--vary {set}"), vec![set]));
        }
    }
    for (what, extra) in designs {
        for (i, seed) in extremes.iter().enumerate() {
            let mut sets = request.sets.clone();
            sets.extend(extra.iter().cloned());
            sets.push(format!("error_seed={seed}"));
            let edits = spurdyn_scenario::Edit::parse_all(&sets).map_err(|e| e.to_string())?;
            let checked = if i == 0 {
                run::resolve(&request.scenario, &edits, request.t_end).map(|_| ())
            } else {
                run::load(&request.scenario, &edits, request.t_end).map(|_| ())
            };
            checked.map_err(|e| format!("{what} (gear set {seed}): {e}"))?;
        }
    }
    Ok(())
}

/// One line of history.csv.
fn history_line(index: usize, e: &Evaluation) -> String {
    let mut fields = vec![index.to_string()];
    fields.extend(e.point.iter().flatten().cloned());
    fields.push(format!("{:?}", e.objective));
    fields.push(e.feasible.to_string());
    fields.push(format!("{:?}", e.cost()));
    for metric in &e.values {
        fields.extend(metric.iter().map(|v| format!("{v:?}")));
    }
    fields.push(
        e.error
            .clone()
            .unwrap_or_default()
            .replace([',', '\n', '\r'], " "),
    );
    fields.join(",") + "\n"
}

fn history_header(problem: &Problem, seeds: &[u64]) -> String {
    let mut fields = vec!["eval".to_string()];
    fields.extend(problem.keys.iter().cloned());
    fields.extend(["objective", "feasible", "cost"].map(String::from));
    for m in problem.metrics() {
        fields.extend(seeds.iter().map(|s| format!("{m}@s{s}")));
    }
    fields.push("error".into());
    fields.join(",") + "\n"
}

/// The finished evaluations of a history file, by point (a torn last line is dropped).
fn read_history(path: &Path, problem: &Problem, seeds: &[u64]) -> Result<Vec<Evaluation>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("--resume: cannot read {}: {e}", path.display()))?;
    let metrics = problem.metrics().len();
    let expected = 1 + problem.keys.len() + 3 + metrics * seeds.len() + 1;
    // A line without its newline was torn by the interruption.
    let complete = if text.ends_with('\n') {
        text.as_str()
    } else {
        text.rsplit_once('\n').map_or("", |(head, _)| head)
    };
    let mut out = Vec::new();
    for line in complete.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != expected {
            continue;
        }
        let k = problem.keys.len();
        let number = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
        let values = (0..metrics)
            .map(|m| {
                (0..seeds.len())
                    .map(|s| number(f[1 + k + 3 + m * seeds.len() + s]))
                    .collect()
            })
            .collect();
        out.push(Evaluation {
            point: Some(f[1..1 + k].iter().map(|s| s.to_string()).collect()),
            seeds: seeds.to_vec(),
            values,
            objective: number(f[1 + k]),
            feasible: f[1 + k + 1] == "true",
            error: Some(f[expected - 1].to_string()).filter(|e| !e.is_empty()),
        });
    }
    Ok(out)
}

/// An optimization as `spurdyn optimize` or a study asks for it: what is
/// searched and judged. [`execute`] checks it and runs it.
#[derive(Debug, Clone)]
pub struct Request {
    /// Preset or scenario file.
    pub scenario: String,
    /// `--set`s common to every candidate (and the baseline).
    pub sets: Vec<String>,
    /// The `--vary` texts.
    pub vary: Vec<String>,
    /// The metric minimised.
    pub objective: String,
    /// How it is taken over the seeds.
    pub robust: Robust,
    /// The search's gear sets.
    pub seeds: Vec<u64>,
    /// The out-of-sample gear sets.
    pub verify: Vec<u64>,
    /// Distinct candidates at most.
    pub budget: usize,
    /// The `--constraint` texts.
    pub constraints: Vec<String>,
    /// `--pareto` and its cheaper direction.
    pub pareto: Option<(String, Prefer)>,
    /// Each run's computation.
    pub mode: Mode,
    /// `--t-end`.
    pub t_end: Option<f64>,
    /// Check the optimum with the reference integrator (fast searches only).
    pub reference: bool,
}

/// Where and how a request runs.
#[derive(Debug, Clone)]
pub struct Control {
    /// The output directory.
    pub out: PathBuf,
    /// Continue the optimization in `out`.
    pub resume: bool,
    /// Delete what spurdyn wrote in `out` first.
    pub force: bool,
    /// No progress lines.
    pub quiet: bool,
    /// Stop after this many new evaluations (tests).
    pub stop_after: Option<usize>,
}

/// Runs `spurdyn optimize`.
pub fn run(args: &OptimizeArgs) -> Result<String, String> {
    if args.threads == Some(0) {
        return Err("--threads 0: at least one thread".into());
    }
    let request = Request {
        scenario: args.scenario.scenario.clone(),
        sets: args.scenario.sets.clone(),
        vary: args.vary.clone(),
        objective: args.objective.clone(),
        robust: args.robust,
        seeds: crate::compare::seeds("--seeds", &args.seeds)?,
        verify: crate::compare::seeds("--verify-seeds", &args.verify_seeds)?,
        budget: args.budget,
        constraints: args.constraints.clone(),
        pareto: args.pareto.clone().map(|p| (p, args.pareto_prefer)),
        mode: if args.static_te {
            Mode::Static
        } else {
            Mode::Dynamic(args.dynamic.kind()?)
        },
        t_end: args.dynamic.t_end,
        reference: !args.skip_reference,
    };
    let control = Control {
        out: args.out.clone(),
        resume: args.resume,
        force: args.force,
        quiet: args.quiet,
        stop_after: args.stop_after,
    };
    crate::batch::on_threads(args.threads, || execute(&request, &control))?
}

/// A request checked: what the search needs.
pub struct Prepared {
    problem: Problem,
    variables: Vec<Variable>,
    setup: Setup,
}

/// Checks `request` before any run (every error names its option).
pub fn prepare(request: &Request) -> Result<Prepared, String> {
    if request.budget == 0 || request.budget > MAX_BUDGET {
        return Err(format!(
            "--budget {}: 1 to {MAX_BUDGET} evaluations",
            request.budget
        ));
    }
    if !crate::batch::rows::is_metric(&request.objective) {
        return Err(format!(
            "--objective {}: not a metric column (see sweep.csv's header)",
            request.objective
        ));
    }
    let variables: Vec<Variable> = request
        .vary
        .iter()
        .map(|v| variable(v))
        .collect::<Result<_, _>>()?;
    if let Some((i, v)) = variables
        .iter()
        .enumerate()
        .find(|(i, v)| variables[..*i].iter().any(|w| w.key == v.key))
    {
        return Err(format!(
            "--vary {}: the key {} is varied twice (also by --vary {}); give it once",
            request.vary[i],
            v.key,
            request.vary[variables.iter().position(|w| w.key == v.key).unwrap_or(0)]
        ));
    }
    let combinations = search::combinations(&variables);
    if combinations.is_none_or(|n| n > request.budget) {
        return Err(format!(
            "--vary: the discrete keys' values make {} combinations, more than --budget {}, and each needs one evaluation at least: give fewer values or a larger budget",
            combinations.map_or("more than 2^64".to_string(), |n| n.to_string()),
            request.budget
        ));
    }
    let pareto = request
        .pareto
        .as_ref()
        .map(|(p, prefer)| tradeoff(p, *prefer, &variables))
        .transpose()?;
    let (seeds, verify) = (&request.seeds, &request.verify);
    if let Some(s) = verify.iter().find(|s| seeds.contains(s)) {
        return Err(format!(
            "--verify-seeds: seed {s} is also a search seed; out of sample means gear sets the search never saw"
        ));
    }
    if seeds.len() < 2 || verify.len() < 2 {
        return Err(
            "--seeds and --verify-seeds: at least two gear sets each, for an interval".into(),
        );
    }
    let constraints: Vec<Constraint> = request
        .constraints
        .iter()
        .map(|c| Constraint::parse(c))
        .collect::<Result<_, _>>()?;
    check_variables(request, &variables)?;
    let problem = Problem {
        scenario: request.scenario.clone(),
        sets: request.sets.clone(),
        keys: variables.iter().map(|v| v.key.clone()).collect(),
        mode: request.mode,
        t_end: request.t_end,
        objective: request.objective.clone(),
        robust: request.robust,
        constraints,
        pareto,
    };
    Ok(Prepared {
        problem,
        variables,
        setup: setup_of(request),
    })
}

/// Checks `request` and runs it in `control.out`.
pub fn execute(request: &Request, control: &Control) -> Result<String, String> {
    let prepared = prepare(request)?;
    optimize(request, control, &prepared)
}

/// An error when a candidate's runs failed: the search's optimum is then
/// the best of the candidates that happened to run, which is no result.
fn failed_candidates(evaluations: &[Evaluation], history: &Path) -> Result<(), String> {
    let failed: Vec<(usize, &Evaluation)> = evaluations
        .iter()
        .enumerate()
        .filter(|(_, e)| e.error.is_some())
        .collect();
    let Some((i, first)) = failed.first() else {
        return Ok(());
    };
    let error = first.error.as_deref().unwrap_or_default();
    let disk = if crate::atomic::is_disk_full(error) {
        " The disk is full (ENOSPC): free space first."
    } else {
        ""
    };
    Err(format!(
        "{} of {} candidates had failed runs, so no optimum is reported; the first, evaluation {} ({}): {error}.{disk} {} keeps every evaluation: the same command with --resume runs the failed ones again.",
        failed.len(),
        evaluations.len(),
        i + 1,
        first.point.as_ref().map_or(String::new(), |p| p.join(", ")),
        history.display()
    ))
}

/// What decides the history of `request`.
fn setup_of(request: &Request) -> Setup {
    Setup {
        scenario: request.scenario.clone(),
        sets: request.sets.clone(),
        vary: request.vary.clone(),
        objective: request.objective.clone(),
        robust: format!("{:?}", request.robust),
        seeds: request.seeds.clone(),
        budget: request.budget,
        constraints: request.constraints.clone(),
        pareto: request.pareto.as_ref().map(|(p, _)| p.clone()),
        mode: request.mode.name().into(),
        t_end: request.t_end,
    }
}

/// The report of `request` if `dir` holds its finished optimization.
pub fn finished(request: &Request, dir: &Path) -> Option<Report> {
    let setup: Setup =
        serde_json::from_str(&std::fs::read_to_string(dir.join(SETUP)).ok()?).ok()?;
    if setup != setup_of(request) {
        return None;
    }
    let report: Report =
        serde_json::from_str(&std::fs::read_to_string(dir.join(REPORT)).ok()?).ok()?;
    (report.verify_seeds() == request.verify.as_slice()).then_some(report)
}

/// Runs the search in `control.out` (held for the whole of it, the
/// verification included), then writes the outputs.
fn optimize(request: &Request, control: &Control, prepared: &Prepared) -> Result<String, String> {
    let Prepared {
        problem,
        variables,
        setup,
    } = prepared;
    let dir = &control.out;
    let _lock = crate::outdir::take(dir, crate::outdir::Owner::Optimization, control.force)?;
    if control.force {
        crate::outdir::clear(dir)?;
    }
    crate::batch::catch_ctrl_c()?;
    let seeds = &setup.seeds;
    let history = dir.join(HISTORY);
    let mut done: BTreeMap<Point, Evaluation> = BTreeMap::new();
    if control.resume {
        let text = std::fs::read_to_string(dir.join(SETUP))
            .map_err(|e| format!("--resume: nothing to resume in {} ({e})", dir.display()))?;
        let old: Setup = serde_json::from_str(&text).map_err(|e| format!("{SETUP}: {e}"))?;
        if old != *setup {
            return Err(format!(
                "--resume: {} holds another optimization (other scenario, keys, seeds or options); use a new --out",
                dir.display()
            ));
        }
        // Failed evaluations are run again (a full disk since freed, say).
        let mut kept = read_history(&history, problem, seeds)?;
        kept.retain(|e| e.error.is_none());
        // Rewrite without a torn last line before appending.
        let mut text = history_header(problem, seeds);
        for (i, e) in kept.iter().enumerate() {
            text.push_str(&history_line(i + 1, e));
        }
        crate::atomic::write(&history, text)?;
        done = kept
            .into_iter()
            .filter_map(|e| Some((e.point.clone()?, e)))
            .collect();
    } else {
        if dir.join(SETUP).exists() || history.exists() {
            return Err(format!(
                "--out {} already holds an optimization: --resume continues it, --force deletes it first, or give a new --out",
                dir.display()
            ));
        }
        crate::atomic::write(&dir.join(SETUP), crate::to_json(setup)? + "\n")?;
        crate::atomic::write(&history, history_header(problem, seeds))?;
    }
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(&history)
        .map_err(|e| format!("cannot open {}: {e}", history.display()))?;
    let mut evaluations: Vec<Evaluation> = Vec::new();
    let mut new = 0usize;
    let quiet = control.quiet;
    let mut budgeted = Budgeted::new(
        |point: &Point| -> Result<f64, String> {
            let e = match done.get(point) {
                Some(e) => e.clone(),
                None => {
                    if crate::batch::interrupted() {
                        return Err("interrupted".into());
                    }
                    if control.stop_after.is_some_and(|n| new >= n) {
                        return Err("stopped".into());
                    }
                    let e = problem.evaluate(Some(point), seeds, problem.mode);
                    file.write_all(history_line(evaluations.len() + 1, &e).as_bytes())
                        .and_then(|_| file.flush())
                        .map_err(|err| {
                            crate::atomic::io_error("cannot append to", &history, &err)
                        })?;
                    new += 1;
                    e
                }
            };
            if !quiet {
                eprintln!(
                    "evaluation {}: {} -> {} {:.6e}{}",
                    evaluations.len() + 1,
                    point.join(", "),
                    problem.objective,
                    e.objective,
                    if e.feasible { "" } else { " (infeasible)" }
                );
            }
            let cost = e.cost();
            evaluations.push(e);
            Ok(cost)
        },
        request.budget,
    );
    let searched = search::minimize(variables, request.budget, &mut |p| budgeted.call(p));
    drop(budgeted);
    match searched {
        Err(e) if e == "interrupted" => {
            return Err(format!(
                "interrupted: {} evaluations are kept in {}; continue with: {}",
                evaluations.len(),
                history.display(),
                crate::batch::continue_with(control.resume)
            ));
        }
        Err(e) if e == "stopped" => {
            return Err(format!(
                "stopped after {new} new evaluations as asked (--stop-after); --resume continues"
            ));
        }
        Err(e) => return Err(e),
        Ok(()) => {}
    }
    // The history in the search's order, whatever was resumed or retried.
    let mut text = history_header(problem, seeds);
    for (i, e) in evaluations.iter().enumerate() {
        text.push_str(&history_line(i + 1, e));
    }
    crate::atomic::write(&history, text)?;
    failed_candidates(&evaluations, &history)?;
    outputs::finish(request, problem, &evaluations, dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vary_parses_ranges_and_lists_and_names_itself_in_errors() {
        assert_eq!(
            variable("load.torque.amplitude_nm=0:0.4").unwrap().domain,
            Domain::Continuous { lo: 0.0, hi: 0.4 }
        );
        assert_eq!(
            variable("pair2.grade=4,5, 6").unwrap().domain,
            Domain::Discrete(vec![
                (4.0, "4".into()),
                (5.0, "5".into()),
                (6.0, "6".into())
            ])
        );
        for bad in ["x", "=1:2", "k=1:1", "k=a:2", "k=1,,2"] {
            assert!(variable(bad).unwrap_err().starts_with("--vary"), "{bad}");
        }
        // Combinations are counted, not built: 10^30 overflows to None.
        let ten = |k: usize| variable(&format!("k{k}=0,1,2,3,4,5,6,7,8,9")).unwrap();
        let vars: Vec<Variable> = (0..8).map(ten).collect();
        assert_eq!(search::combinations(&vars), Some(100_000_000));
        let vars: Vec<Variable> = (0..30).map(ten).collect();
        assert_eq!(search::combinations(&vars), None);
    }

    #[test]
    fn failed_candidates_are_no_result_and_say_how_to_retry() {
        let evaluation = |x: &str, error: Option<&str>| Evaluation {
            point: Some(vec![x.to_string()]),
            seeds: vec![1, 2],
            values: vec![vec![1.0, 2.0]],
            objective: 1.5,
            feasible: error.is_none(),
            error: error.map(String::from),
        };
        let history = Path::new("out/history.csv");
        let good = [evaluation("0.1", None), evaluation("0.2", None)];
        assert_eq!(failed_candidates(&good, history), Ok(()));
        let full = "cannot write out/x.csv: No space left on device (os error 28)";
        let bad = [
            evaluation("0.1", None),
            evaluation("0.2", Some(full)),
            evaluation("0.3", Some("other")),
        ];
        let e = failed_candidates(&bad, history).unwrap_err();
        for part in [
            "2 of 3 candidates",
            "evaluation 2 (0.2)",
            "ENOSPC",
            "--resume",
            "out/history.csv",
        ] {
            assert!(e.contains(part), "{part}: {e}");
        }
    }

    #[test]
    fn pareto_takes_a_metric_or_a_numeric_varied_key() {
        let vars = [
            variable("pair2.grade=4,5,6").unwrap(),
            variable("integrator.kind=fast,reference").unwrap(),
        ];
        let metric = tradeoff("max_abs_f2_n", Prefer::Low, &vars).unwrap();
        assert_eq!(metric.key, None);
        let grade = tradeoff("pair2.grade", Prefer::High, &vars).unwrap();
        assert_eq!((grade.key, grade.prefer_high), (Some(0), true));
        let e = tradeoff("integrator.kind", Prefer::Low, &vars).unwrap_err();
        assert!(
            e.contains("--pareto integrator.kind") && e.contains("fast"),
            "{e}"
        );
        let e = tradeoff("pair1.grade", Prefer::Low, &vars).unwrap_err();
        assert!(e.contains("nor a --vary key"), "{e}");
    }
}
