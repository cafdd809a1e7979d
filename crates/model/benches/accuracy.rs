//! The fast integrator's accuracy in distribution: `cargo xtask accuracy
//! [ARGS]` (that is `cargo bench -p spurdyn-model --bench accuracy -- ARGS`).
//!
//! What it measures: for each case (a preset plus edits) the fast integrator
//! (ROS2, `IntegratorKind::Fast`) and the reference (Dormand-Prince,
//! `IntegratorKind::REFERENCE`) each run the same N gear sets (error_seed =
//! 1..=N), and the two ensembles are compared quantity by quantity against
//! the targets of issue 29, each measured against the floor of two equally
//! accurate reference runs where one exists: the per-seed LTE RMS (against
//! the reference's own spread between tolerance scales 1 and 0.1 over the
//! same seeds), the mean LTE p-p and RMS (paired intervals), the
//! contact-state fractions of both pairs, the settled contact changes per
//! second (raw and sampled counts beside), the LTE amplitudes at the lines of
//! f_in, 2f_mid, f_mesh2 and f_mesh1 the window resolves, pointwise
//! agreement, and the CPU cost of each.
//!
//! Why in distribution: the lightly loaded drive rattles in its backlash and
//! is chaotic. Two equally accurate runs (the reference at tolerance scales 1
//! and 0.1) part after about 0.45 s; from then on one run's LTE history, its
//! p-p or its number of impacts is a sample, not a converged number, and a
//! single-seed comparison says as much about the sample as about the
//! integrator. What is reproducible is the statistics over perturbed runs,
//! so each integrator is judged by its ensemble. Pointwise agreement is
//! therefore measured only up to the time the reference's own tolerance
//! pair parts (for the first K seeds, the reference also runs at tolerance
//! scale 0.1), except for the stiff case, which never separates and is not
//! chaotic: there the fast run must follow the reference over the whole run.
//!
//! Options: `--seeds N` (16), `--t-end S` (the scenario's, 10 s),
//! `--cases a,b,...` (all), `--pointwise-seeds K` (4), `--out DIR`
//! (target/accuracy; a relative DIR is taken from the workspace root).
//! Prints a markdown table and writes `DIR/accuracy.md` (the table and each
//! case's details) and `DIR/accuracy.json` (every figure). A plain harness:
//! each run is a measurement, repetitions would only cost time.

mod common;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use cpu_time::ThreadTime;
use rayon::prelude::*;
use serde::Serialize;
use spurdyn_model::integrator::rosenbrock::Steps;
use spurdyn_model::metrics::{Metrics, metrics};
use spurdyn_model::system::integration::DRIVE_STEPS;
use spurdyn_model::{DriveParams, IntegratorKind, Simulation};
use spurdyn_scenario::{Edit, Scenario};
use statrs::statistics::Statistics;

const USAGE: &str = "usage: cargo xtask accuracy [OPTIONS]
  (cargo bench -p spurdyn-model --bench accuracy -- [OPTIONS])

The fast integrator against the reference over error seeds 1..=N per case.

options:
  --seeds N            error seeds per case, at least 2 (default 16)
  --t-end S            simulated seconds per run (default: the scenario's, 10 s)
  --cases a,b,...      cases to run (default all): paper-baseline, paper-optimized,
                       torque, torque-sine, sine-load, stiff
  --pointwise-seeds K  seeds whose reference also runs at tolerance scale 0.1: the
                       floor of the per-seed targets and the pointwise comparison,
                       at most N (default N: the floor over the same seeds)
  --fast-steps M,F,R   the fast integrator's step policy in us: largest step,
                       fine step, how long fine steps follow an impact
                       (default: the drive's, 100,5,100)
  --out DIR            where accuracy.md and accuracy.json go, a relative DIR from
                       the workspace root (default target/accuracy)
  --help               this text";

/// Per-seed LTE RMS |Δ|: its mean and its largest within this many times
/// the reference's own (the reference at tolerance scales 1 and 0.1 over the
/// same seeds): no run can be held closer to another than two equally
/// accurate runs agree.
const FLOOR_FACTOR: f64 = 1.5;
/// The floor is taken as at least this fraction (a case that never rattles
/// has a floor of round-off).
const FLOOR_MINIMUM: f64 = 0.002;
/// Ensemble means of LTE p-p and RMS: the paired 95 % interval of the
/// difference holds 0, or the difference is below this fraction.
const MEAN_TARGET: f64 = 0.01;
/// Contact-state fractions: largest difference of the ensemble means (points).
const CONTACT_TARGET_POINTS: f64 = 2.0;
/// Settled contact changes per second (a state that lasted 20 us): relative,
/// each pair.
const CHANGES_TARGET: f64 = 0.10;
/// LTE amplitudes at the lines the window resolves: within this fraction, or
/// within [`SPECTRUM_STANDARD_ERRORS`] of the paired difference.
const SPECTRUM_TARGET: f64 = 0.03;
const SPECTRUM_STANDARD_ERRORS: f64 = 2.0;
/// The stiff case's pointwise LTE difference over the whole run, of p-p.
const POINTWISE_TARGET: f64 = 2e-3;
/// The reference's tolerance pair has parted where its two LTE histories
/// differ by this fraction of the reference's LTE p-p.
const PARTING: f64 = 1e-3;
/// Tolerance scale of the reference's second run for the parting time.
const FINE_TOLERANCE: f64 = 0.1;
/// The LTE spectrum lines compared.
const LINES: [&str; 4] = ["f_in", "2f_mid", "f_mesh2", "f_mesh1"];
/// Contact states, in the order of [`contact_fractions`].
const STATES: [&str; 4] = ["drive flank", "separated", "back flank", "both flanks"];

/// A benchmark case: a preset and `--set`-style edits; the error seed is
/// applied after them.
struct Case {
    name: &'static str,
    preset: &'static str,
    edits: &'static [&'static str],
    about: &'static str,
    /// The pointwise target holds over the whole run (a case that never
    /// separates).
    pointwise_target: bool,
}

const CASES: [Case; 6] = [
    Case {
        name: "paper-baseline",
        preset: "paper-baseline",
        edits: &[],
        about: "the preset: speed servo at 1 rev/s, constant load 0.05 N m",
        pointwise_target: false,
    },
    Case {
        name: "paper-optimized",
        preset: "paper-optimized",
        edits: &[],
        about: "the preset: pair 2 at grade 5-h, load 0.05 + 0.2 sin(theta0) N m",
        pointwise_target: false,
    },
    Case {
        name: "torque",
        preset: "paper-baseline",
        edits: &["drive={kind=\"torque\",speed_rev_s=1.0}"],
        about: "torque drive at its default torque, the mean load over the ratio \
                (5e-4 N m), starting in steady state at 1 rev/s (`drive.kind = \"torque\"` \
                alone replaces the drive table, so the run would start at rest)",
        pointwise_target: false,
    },
    Case {
        name: "torque-sine",
        preset: "paper-baseline",
        edits: &[
            "drive={kind=\"torque\",speed_rev_s=1.0,shaping={kind=\"sine\",\
                  amplitude_nm=2.5e-4,frequency_cycles_per_rad=0.15915494309189535}}",
        ],
        about: "the torque drive plus an input-torque sine of half its torque (2.5e-4 N m) \
                once per input revolution (1/(2 pi) cycles/rad, f_in, the frequency of the \
                paper's load sine): the torque the meshes transmit swings +-50 % about its mean",
        pointwise_target: false,
    },
    Case {
        name: "sine-load",
        preset: "paper-baseline",
        edits: &["load.torque={kind=\"sine\",mean_nm=0.05,amplitude_nm=0.2,\
                  frequency_cycles_per_rad=0.15915494309189535}"],
        about: "paper-baseline's gears under the sine load 0.05 + 0.2 sin(theta0) N m \
                (once per input revolution; the load torque reverses)",
        pointwise_target: false,
    },
    Case {
        name: "stiff",
        preset: "paper-baseline",
        edits: &["load.torque={kind=\"constant\",torque_nm=50.0}"],
        about: "constant load 50 N m: neither mesh leaves its drive flank at any sample (the \
                integrators count a few separations of pair 1 between samples), the response \
                is not chaotic, and the pointwise target holds over the whole run",
        pointwise_target: true,
    },
];

/// The command line.
struct Options {
    seeds: u32,
    t_end: Option<f64>,
    cases: Vec<&'static Case>,
    /// `None`: every seed.
    pointwise_seeds: Option<u32>,
    fast_steps: Steps,
    out: PathBuf,
}

impl Options {
    /// The seeds whose reference also runs at the fine tolerance.
    fn pointwise(&self) -> u32 {
        self.pointwise_seeds.unwrap_or(self.seeds)
    }
}

/// The workspace root (the model crate is crates/model).
fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .parent()
        .and_then(Path::parent)
        .unwrap_or(manifest)
        .to_path_buf()
}

/// `raw`, the value of option `name`, parsed as `what`.
fn value<T: std::str::FromStr>(name: &str, raw: Option<String>, what: &str) -> Result<T, String> {
    let raw = raw.ok_or_else(|| format!("{name} needs a value: {what}"))?;
    raw.parse()
        .map_err(|_| format!("{name} {raw}: expected {what}"))
}

/// The options, or None when only the usage was asked for. `--bench`, which
/// cargo passes to every bench, is ignored.
fn parse_options(args: impl IntoIterator<Item = String>) -> Result<Option<Options>, String> {
    let mut options = Options {
        seeds: 16,
        t_end: None,
        cases: CASES.iter().collect(),
        pointwise_seeds: None,
        fast_steps: DRIVE_STEPS,
        out: PathBuf::from("target/accuracy"),
    };
    let mut args = args.into_iter().peekable();
    while let Some(arg) = args.next() {
        let (name, inline) = match arg.split_once('=') {
            Some((name, raw)) if name.starts_with("--") => (name.to_string(), Some(raw.into())),
            _ => (arg, None),
        };
        let mut raw = || {
            inline
                .clone()
                .or_else(|| args.next_if(|a| !a.starts_with("--")))
        };
        match name.as_str() {
            "--bench" => {}
            "--help" | "-h" => return Ok(None),
            "--seeds" => {
                options.seeds = value(&name, raw(), "a whole number of seeds >= 2")?;
                if options.seeds < 2 {
                    return Err(format!(
                        "--seeds {}: at least 2 (a standard error needs two)",
                        options.seeds
                    ));
                }
            }
            "--t-end" => {
                let t: f64 = value(&name, raw(), "seconds, a number > 0")?;
                if !(t.is_finite() && t > 0.0) {
                    return Err(format!("--t-end {t}: expected seconds, a number > 0"));
                }
                options.t_end = Some(t);
            }
            "--cases" => {
                let list: String = value(&name, raw(), "a comma-separated list of cases")?;
                options.cases = Vec::new();
                for wanted in list.split(',').map(str::trim) {
                    let case = CASES.iter().find(|c| c.name == wanted).ok_or_else(|| {
                        let known: Vec<&str> = CASES.iter().map(|c| c.name).collect();
                        format!(
                            "--cases: unknown case `{wanted}`; the cases are {}",
                            known.join(", ")
                        )
                    })?;
                    if options.cases.iter().any(|c| c.name == case.name) {
                        return Err(format!("--cases: `{wanted}` is named twice"));
                    }
                    options.cases.push(case);
                }
            }
            "--pointwise-seeds" => {
                options.pointwise_seeds =
                    Some(value(&name, raw(), "a whole number of seeds >= 0")?);
            }
            "--fast-steps" => {
                let list: String = value(&name, raw(), "M,F,R in microseconds")?;
                options.fast_steps = fast_steps(&list)?;
            }
            "--out" => options.out = PathBuf::from(value::<String>(&name, raw(), "a directory")?),
            _ => return Err(format!("unknown argument `{name}`")),
        }
    }
    if let Some(k) = options.pointwise_seeds
        && k > options.seeds
    {
        return Err(format!(
            "--pointwise-seeds {k}: at most --seeds ({})",
            options.seeds
        ));
    }
    options.out = workspace_root().join(&options.out);
    Ok(Some(options))
}

/// The step policy `M,F,R` (us): positive steps, a ring time >= 0.
fn fast_steps(list: &str) -> Result<Steps, String> {
    let bad = || {
        format!(
            "--fast-steps {list}: expected three numbers in us, M,F,R (largest step > 0, fine step > 0, ring time >= 0)"
        )
    };
    let us: Vec<f64> = list
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    match us[..] {
        [max, fine, ring]
            if max.is_finite()
                && max > 0.0
                && fine.is_finite()
                && fine > 0.0
                && ring.is_finite()
                && ring >= 0.0 =>
        {
            Ok(Steps {
                max: max * 1e-6,
                fine: fine * 1e-6,
                ring: ring * 1e-6,
            })
        }
        _ => Err(bad()),
    }
}

/// The drive of `case` with error seed `seed` and the run time `t_end` (the
/// scenario's when None); errors name the case and the edit at fault.
fn drive(case: &Case, seed: u32, t_end: Option<f64>) -> Result<Arc<DriveParams>, String> {
    let failed = |e: spurdyn_scenario::ScenarioError| format!("case {}: {e}", case.name);
    let mut edits = case
        .edits
        .iter()
        .map(|text| Edit::parse(text).map(|e| e.by(format!("case {}: {text}", case.name))))
        .collect::<Result<Vec<_>, _>>()
        .map_err(failed)?;
    edits.push(Edit::new("error_seed", i64::from(seed)).by(format!("seed {seed}")));
    if let Some(t) = t_end {
        edits.push(Edit::new("run.t_end_s", t).by(format!("--t-end {t}")));
    }
    let scenario = Scenario::load(case.preset, &edits).map_err(failed)?;
    let resolved = scenario.resolve().map_err(failed)?;
    Ok(Arc::new(DriveParams::new(resolved)))
}

/// Which integrator a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Fast = 0,
    Reference = 1,
    /// The reference at [`FINE_TOLERANCE`].
    Fine = 2,
}

impl Role {
    /// A run of `p` by this role's integrator, the fast one stepping by `steps`.
    fn simulation(self, p: &Arc<DriveParams>, steps: Steps) -> Simulation {
        let reference = |tolerance_scale| {
            Simulation::new(p.clone(), IntegratorKind::Reference { tolerance_scale })
        };
        match self {
            Role::Fast => Simulation::fast_with_steps(p.clone(), steps),
            Role::Reference => reference(1.0),
            Role::Fine => reference(FINE_TOLERANCE),
        }
    }

    /// Where a seed's run of this role is kept.
    fn index(self) -> usize {
        self as usize
    }

    fn name(self) -> &'static str {
        match self {
            Role::Fast => "fast",
            Role::Reference => "reference",
            Role::Fine => "reference x0.1",
        }
    }
}

/// One run's results.
struct Run {
    metrics: Metrics,
    /// CPU time of the integration (s), this thread's.
    cpu_s: f64,
    /// The LTE at every sample, kept for the pointwise seeds only.
    lte: Option<Vec<f64>>,
}

/// Runs `p` with `role`'s integrator; keeps the LTE series if `keep_lte`.
fn execute(p: &Arc<DriveParams>, role: Role, steps: Steps, keep_lte: bool) -> Result<Run, String> {
    let start = ThreadTime::now();
    let (samples, _) = common::run(role.simulation(p, steps)).map_err(|e| e.to_string())?;
    let cpu_s = start.elapsed().as_secs_f64();
    let metrics = metrics(p, &samples, p.settle, p.t_end, p.output_rate)
        .map_err(|e| format!("metrics: {e}"))?;
    let lte = keep_lte.then(|| samples.iter().map(|s| s.lte_rad).collect());
    Ok(Run {
        metrics,
        cpu_s,
        lte,
    })
}

/// A seed's runs, by [`Role::index`], as they come back.
type Slots = [Option<Result<Run, String>>; 3];

/// The runs of one seed.
struct SeedRuns {
    seed: u32,
    t_end: f64,
    output_rate: f64,
    fast: Run,
    reference: Run,
    fine: Option<Run>,
}

/// Mean and standard error of the mean.
#[derive(Debug, Clone, Copy, Serialize)]
struct Ensemble {
    mean: f64,
    standard_error: f64,
}

fn ensemble(x: &[f64]) -> Ensemble {
    Ensemble {
        mean: x.mean(),
        standard_error: x.std_dev() / (x.len() as f64).sqrt(),
    }
}

/// The paired difference fast - reference over the seeds.
#[derive(Debug, Clone, Copy, Serialize)]
struct Paired {
    /// Mean difference (the quantity's unit).
    mean: f64,
    standard_error: f64,
    /// 95 % Student-t interval of the mean difference.
    ci95: [f64; 2],
    /// The mean difference over the reference's mean.
    relative: f64,
}

fn paired(fast: &[f64], reference: &[f64]) -> Paired {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let d: Vec<f64> = fast.iter().zip(reference).map(|(f, r)| f - r).collect();
    let e = ensemble(&d);
    let t =
        StudentsT::new(0.0, 1.0, (d.len() - 1) as f64).map_or(f64::NAN, |t| t.inverse_cdf(0.975));
    let reference_mean = reference.iter().mean();
    Paired {
        mean: e.mean,
        standard_error: e.standard_error,
        ci95: [e.mean - t * e.standard_error, e.mean + t * e.standard_error],
        relative: if e.mean == 0.0 {
            0.0
        } else {
            e.mean / reference_mean
        },
    }
}

impl Paired {
    /// The interval holds 0, or the difference is within `fraction`.
    fn agrees(&self, fraction: f64) -> bool {
        (self.ci95[0] <= 0.0 && 0.0 <= self.ci95[1]) || self.relative.abs() < fraction
    }
}

/// `fast / reference - 1`: 0 when the two are equal (both 0 included),
/// infinite when only the reference is 0.
fn relative(fast: f64, reference: f64) -> f64 {
    if fast == reference {
        0.0
    } else {
        fast / reference - 1.0
    }
}

/// A quantity's ensemble mean under each integrator.
#[derive(Debug, Clone, Copy, Serialize)]
struct Compared {
    reference: f64,
    fast: f64,
    relative: f64,
}

/// The ensemble means of `quantity` over `runs`.
fn compared(runs: &[SeedRuns], quantity: impl Fn(&Run) -> f64) -> Compared {
    let mean = |pick: fn(&SeedRuns) -> &Run| {
        runs.iter()
            .map(|r| quantity(pick(r)))
            .collect::<Vec<_>>()
            .mean()
    };
    let (reference, fast) = (mean(|r| &r.reference), mean(|r| &r.fast));
    Compared {
        reference,
        fast,
        relative: relative(fast, reference),
    }
}

/// Fractions of the analysis window each pair spent in each of [`STATES`].
fn contact_fractions(m: &Metrics) -> [[f64; 4]; 2] {
    [
        [
            m.pair1_drive_flank,
            m.pair1_separated,
            m.pair1_back_flank,
            m.pair1_both_flanks,
        ],
        [
            m.pair2_drive_flank,
            m.pair2_separated,
            m.pair2_back_flank,
            m.pair2_both_flanks,
        ],
    ]
}

/// The pointwise comparison of one seed.
#[derive(Debug, Clone, Copy, Serialize)]
struct Pointwise {
    seed: u32,
    /// First sample time at which the reference at tolerance scales 1 and
    /// 0.1 differ by more than [`PARTING`] of the reference's LTE p-p; t_end
    /// if they never do.
    t_part_s: f64,
    parted: bool,
    /// max |LTE_fast - LTE_ref| over the samples before t_part, of the
    /// reference's LTE p-p.
    before_parting: f64,
    /// The same over the whole run.
    whole_run: f64,
}

/// Largest |x| (0 for none; NaN if any is NaN, so a missing figure fails).
fn largest_abs(x: impl IntoIterator<Item = f64>) -> f64 {
    x.into_iter().fold(
        0.0,
        |m: f64, v| {
            if v.is_nan() { f64::NAN } else { m.max(v.abs()) }
        },
    )
}

/// Largest |a - b| over the common samples.
fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    largest_abs(a.iter().zip(b).map(|(x, y)| x - y))
}

fn pointwise(r: &SeedRuns) -> Option<Pointwise> {
    let (fast, reference, fine) = (
        r.fast.lte.as_deref()?,
        r.reference.lte.as_deref()?,
        r.fine.as_ref()?.lte.as_deref()?,
    );
    let pp = r.reference.metrics.lte_pp_rad;
    let part = reference
        .iter()
        .zip(fine)
        .position(|(a, b)| (a - b).abs() > PARTING * pp);
    let before = part.unwrap_or(reference.len());
    Some(Pointwise {
        seed: r.seed,
        t_part_s: part.map_or(r.t_end, |k| k as f64 / r.output_rate),
        parted: part.is_some(),
        before_parting: max_difference(&fast[..before], &reference[..before]) / pp,
        whole_run: max_difference(fast, reference) / pp,
    })
}

/// One target of one case.
#[derive(Debug, Clone, Serialize)]
struct Check {
    target: &'static str,
    /// The figure held against the limit, in `unit`.
    value: f64,
    limit: f64,
    unit: &'static str,
    pass: bool,
}

impl Check {
    fn new(target: &'static str, value: f64, limit: f64, unit: &'static str) -> Self {
        Self {
            target,
            value,
            limit,
            unit,
            pass: value.abs() <= limit,
        }
    }

    /// A check whose rule is not `|value| <= limit` (an interval, a floor).
    fn judged(
        target: &'static str,
        value: f64,
        limit: f64,
        unit: &'static str,
        pass: bool,
    ) -> Self {
        Self {
            target,
            value,
            limit,
            unit,
            pass,
        }
    }

    fn verdict(&self) -> &'static str {
        if self.pass { "PASS" } else { "FAIL" }
    }
}

/// The LTE amplitude at a spectrum line.
#[derive(Debug, Clone, Serialize)]
struct Line {
    name: &'static str,
    /// The analysis window does not separate it from a neighbour
    /// (`Metrics::unresolved_frequencies`): its amplitude mixes.
    unresolved: bool,
    amplitude_rad: Compared,
    /// The paired difference of the amplitudes over the seeds (rad).
    paired: Paired,
    /// Within [`SPECTRUM_TARGET`] or [`SPECTRUM_STANDARD_ERRORS`] of it.
    pass: bool,
}

/// Mean CPU seconds per run.
#[derive(Debug, Clone, Serialize)]
struct Cost {
    fast_s: f64,
    reference_s: f64,
    fast_over_reference: f64,
    /// The reference at tolerance scale 0.1 (pointwise seeds).
    fine_s: Option<f64>,
}

/// The report of one case.
#[derive(Debug, Clone, Serialize)]
struct CaseReport {
    case: &'static str,
    preset: &'static str,
    edits: &'static [&'static str],
    about: &'static str,
    seeds: usize,
    /// rms_fast / rms_ref - 1 of each seed.
    rms_relative: Vec<f64>,
    rms_mean_abs: f64,
    rms_max_abs: f64,
    pp_reference_rad: Ensemble,
    pp_fast_rad: Ensemble,
    pp_relative: f64,
    /// The per-seed p-p difference, paired.
    pp_paired: Paired,
    /// The per-seed RMS difference, paired.
    rms_paired: Paired,
    /// Per pair, per state of [`STATES`]: ensemble mean fractions.
    contact_reference: [[f64; 4]; 2],
    contact_fast: [[f64; 4]; 2],
    /// Largest |fast - reference| over pairs and states, percentage points.
    contact_max_difference_points: f64,
    /// Where it is: pair (1, 2) and state.
    contact_max_at: (usize, &'static str),
    /// Settled contact changes per second of the window (a state that
    /// lasted 20 us; `Metrics::pair1_contact_changes_per_s`): the target.
    changes_per_s_settled: [Compared; 2],
    /// Every located change per second of the window, beside it.
    changes_per_s_raw: [Compared; 2],
    /// Changes between output samples per second of the window.
    changes_per_s_sampled: [Compared; 2],
    spectrum: Vec<Line>,
    pointwise: Vec<Pointwise>,
    cpu: Cost,
    /// The per-seed LTE p-p and RMS (rad) of the reference and the fast run.
    per_seed: Vec<PerSeed>,
    /// The reference against itself at tolerance scale 0.1, on the pointwise
    /// seeds: how closely two equally valid runs agree, the floor under any
    /// comparison of one run with another.
    floor: Option<Floor>,
    checks: Vec<Check>,
    verdict: String,
}

/// The reference's own spread between tolerance scales 1 and 0.1.
#[derive(Debug, Clone, Copy, Serialize)]
struct Floor {
    seeds: usize,
    /// Per-seed |rms(1) / rms(0.1) - 1|: mean and largest.
    rms_mean_abs: f64,
    rms_max_abs: f64,
    /// Per pair, the settled contact changes per second summed over the
    /// seeds: count(1) / count(0.1) - 1.
    changes_relative: [f64; 2],
}

impl Floor {
    /// The per-seed RMS limits (mean, largest) it sets.
    fn limits(floor: Option<&Floor>) -> (f64, f64) {
        let (mean, max) = floor.map_or((0.0, 0.0), |f| (f.rms_mean_abs, f.rms_max_abs));
        (
            FLOOR_FACTOR * mean.max(FLOOR_MINIMUM),
            FLOOR_FACTOR * max.max(FLOOR_MINIMUM),
        )
    }
}

/// A pair's settled contact changes per second of the window.
fn settled_changes(m: &Metrics, pair: usize) -> f64 {
    [m.pair1_contact_changes_per_s, m.pair2_contact_changes_per_s][pair]
}

/// The [`Floor`] of the seeds that ran the reference at both tolerances.
fn floor(runs: &[SeedRuns]) -> Option<Floor> {
    let pairs: Vec<(&Run, &Run)> = runs
        .iter()
        .filter_map(|r| r.fine.as_ref().map(|f| (&r.reference, f)))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let rms: Vec<f64> = pairs
        .iter()
        .map(|(r, f)| relative(r.metrics.lte_rms_rad, f.metrics.lte_rms_rad).abs())
        .collect();
    let changes = [0, 1].map(|pair| {
        let (mut coarse, mut fine) = (0.0, 0.0);
        for (r, f) in &pairs {
            coarse += settled_changes(&r.metrics, pair);
            fine += settled_changes(&f.metrics, pair);
        }
        relative(coarse, fine)
    });
    Some(Floor {
        seeds: pairs.len(),
        rms_mean_abs: rms.iter().mean(),
        rms_max_abs: largest_abs(rms.iter().copied()),
        changes_relative: changes,
    })
}

#[derive(Debug, Clone, Copy, Serialize)]
struct PerSeed {
    seed: u32,
    pp_reference: f64,
    pp_fast: f64,
    rms_reference: f64,
    rms_fast: f64,
}

/// The per-case figures, targets and verdict.
fn report(case: &'static Case, runs: &[SeedRuns]) -> CaseReport {
    let n = runs.len();
    let rms_relative: Vec<f64> = runs
        .iter()
        .map(|r| relative(r.fast.metrics.lte_rms_rad, r.reference.metrics.lte_rms_rad))
        .collect();
    let rms_mean_abs = rms_relative.iter().map(|d| d.abs()).mean();
    let rms_max_abs = largest_abs(rms_relative.iter().copied());

    let pp = |pick: fn(&SeedRuns) -> &Run| -> Vec<f64> {
        runs.iter().map(|r| pick(r).metrics.lte_pp_rad).collect()
    };
    let (pp_ref, pp_fast) = (pp(|r| &r.reference), pp(|r| &r.fast));
    let pp_paired = paired(&pp_fast, &pp_ref);
    let rms = |pick: fn(&SeedRuns) -> &Run| -> Vec<f64> {
        runs.iter().map(|r| pick(r).metrics.lte_rms_rad).collect()
    };
    let rms_paired = paired(&rms(|r| &r.fast), &rms(|r| &r.reference));
    let (pp_reference_rad, pp_fast_rad) = (ensemble(&pp_ref), ensemble(&pp_fast));
    let pp_relative = relative(pp_fast_rad.mean, pp_reference_rad.mean);

    let fractions = |pick: fn(&SeedRuns) -> &Run| {
        let mut mean = [[0.0; 4]; 2];
        for r in runs {
            let f = contact_fractions(&pick(r).metrics);
            for (m, f) in mean.iter_mut().flatten().zip(f.iter().flatten()) {
                *m += f / n as f64;
            }
        }
        mean
    };
    let (contact_reference, contact_fast) = (fractions(|r| &r.reference), fractions(|r| &r.fast));
    let mut contact_max_difference_points = 0.0;
    let mut contact_max_at = (1, STATES[0]);
    for pair in 0..2 {
        for (state, name) in STATES.iter().enumerate() {
            let points = 100.0 * (contact_fast[pair][state] - contact_reference[pair][state]);
            if points.abs() > contact_max_difference_points {
                contact_max_difference_points = points.abs();
                contact_max_at = (pair + 1, *name);
            }
        }
    }

    let changes_per_s_settled =
        [0, 1].map(|pair| compared(runs, |r| settled_changes(&r.metrics, pair)));
    let changes_per_s_raw = [
        compared(runs, |r| r.metrics.pair1_raw_contact_changes_per_s),
        compared(runs, |r| r.metrics.pair2_raw_contact_changes_per_s),
    ];
    let changes_per_s_sampled = [
        compared(runs, |r| r.metrics.pair1_sampled_contact_changes_per_s),
        compared(runs, |r| r.metrics.pair2_sampled_contact_changes_per_s),
    ];
    let unresolved = &runs[0].reference.metrics.unresolved_frequencies;
    let spectrum: Vec<Line> = LINES
        .iter()
        .map(|&name| {
            let amplitude = |pick: fn(&SeedRuns) -> &Run| -> Vec<f64> {
                runs.iter()
                    .map(|r| pick(r).metrics.peak(name).unwrap_or(f64::NAN))
                    .collect()
            };
            let p = paired(&amplitude(|r| &r.fast), &amplitude(|r| &r.reference));
            let amplitude_rad = compared(runs, |r| r.metrics.peak(name).unwrap_or(f64::NAN));
            Line {
                name,
                unresolved: unresolved.iter().any(|u| u == name),
                pass: amplitude_rad.relative.abs() <= SPECTRUM_TARGET
                    || p.mean.abs() <= SPECTRUM_STANDARD_ERRORS * p.standard_error,
                amplitude_rad,
                paired: p,
            }
        })
        .collect();
    let pointwise: Vec<Pointwise> = runs.iter().filter_map(pointwise).collect();

    let cpu_mean = |pick: fn(&SeedRuns) -> Option<&Run>| {
        let x: Vec<f64> = runs.iter().filter_map(pick).map(|r| r.cpu_s).collect();
        (!x.is_empty()).then(|| x.mean())
    };
    let fast_s = cpu_mean(|r| Some(&r.fast)).unwrap_or(f64::NAN);
    let reference_s = cpu_mean(|r| Some(&r.reference)).unwrap_or(f64::NAN);
    let cpu = Cost {
        fast_s,
        reference_s,
        fast_over_reference: fast_s / reference_s,
        fine_s: cpu_mean(|r| r.fine.as_ref()),
    };

    let floor = floor(runs);
    let (rms_mean_limit, rms_max_limit) = Floor::limits(floor.as_ref());
    let resolved: Vec<&Line> = spectrum.iter().filter(|l| !l.unresolved).collect();
    let worst_line = resolved
        .iter()
        .filter(|l| !l.pass)
        .chain(resolved.iter())
        .map(|l| l.amplitude_rad.relative)
        .next()
        .unwrap_or(0.0);
    let mut checks = vec![
        Check::new(
            "per-seed RMS mean",
            100.0 * rms_mean_abs,
            100.0 * rms_mean_limit,
            "%",
        ),
        Check::new(
            "per-seed RMS max",
            100.0 * rms_max_abs,
            100.0 * rms_max_limit,
            "%",
        ),
        Check::judged(
            "mean p-p",
            100.0 * pp_paired.relative,
            100.0 * MEAN_TARGET,
            "% (or 0 in the interval)",
            pp_paired.agrees(MEAN_TARGET),
        ),
        Check::judged(
            "mean RMS",
            100.0 * rms_paired.relative,
            100.0 * MEAN_TARGET,
            "% (or 0 in the interval)",
            rms_paired.agrees(MEAN_TARGET),
        ),
        Check::new(
            "contact fractions",
            contact_max_difference_points,
            CONTACT_TARGET_POINTS,
            "pp",
        ),
        Check::new(
            "contact changes/s",
            100.0 * largest_abs(changes_per_s_settled.iter().map(|c| c.relative)),
            100.0 * CHANGES_TARGET,
            "%",
        ),
        Check::judged(
            "spectrum",
            100.0 * worst_line,
            100.0 * SPECTRUM_TARGET,
            "% (or 2 se)",
            resolved.iter().all(|l| l.pass),
        ),
    ];
    if case.pointwise_target && !pointwise.is_empty() {
        checks.push(Check::new(
            "pointwise, whole run",
            100.0 * largest_abs(pointwise.iter().map(|p| p.whole_run)),
            100.0 * POINTWISE_TARGET,
            "% of p-p",
        ));
    }
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| {
            format!(
                "{} {:.3} {} (target {:.3} {})",
                c.target, c.value, c.unit, c.limit, c.unit
            )
        })
        .collect();
    let verdict = if failed.is_empty() {
        format!("PASS: all {} targets met", checks.len())
    } else {
        format!(
            "FAIL {} of {}: {}",
            failed.len(),
            checks.len(),
            failed.join("; ")
        )
    };
    CaseReport {
        case: case.name,
        preset: case.preset,
        edits: case.edits,
        about: case.about,
        seeds: n,
        rms_mean_abs,
        rms_max_abs,
        rms_relative,
        pp_reference_rad,
        pp_fast_rad,
        pp_relative,
        pp_paired,
        rms_paired,
        contact_reference,
        contact_fast,
        contact_max_difference_points,
        contact_max_at,
        changes_per_s_settled,
        changes_per_s_raw,
        changes_per_s_sampled,
        spectrum,
        pointwise,
        cpu,
        floor,
        per_seed: runs
            .iter()
            .map(|r| PerSeed {
                seed: r.seed,
                pp_reference: r.reference.metrics.lte_pp_rad,
                pp_fast: r.fast.metrics.lte_pp_rad,
                rms_reference: r.reference.metrics.lte_rms_rad,
                rms_fast: r.fast.metrics.lte_rms_rad,
            })
            .collect(),
        checks,
        verdict,
    }
}

/// A case's outcome: its report, or why its runs failed.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
enum Outcome {
    Report(Box<CaseReport>),
    Failed { case: &'static str, error: String },
}

/// The whole benchmark, as written to accuracy.json.
#[derive(Debug, Serialize)]
struct Accuracy {
    command: String,
    seeds: u32,
    t_end_s: f64,
    pointwise_seeds: u32,
    fine_tolerance_scale: f64,
    parting_fraction_of_pp: f64,
    wall_s: f64,
    cpu_s: f64,
    timing_note: &'static str,
    cases: Vec<Outcome>,
}

const TIMING_NOTE: &str = "CPU seconds per run from each worker thread's CPU clock; they are \
                           noisy when the machine is shared (other processes compete for the \
                           caches and the memory bus)";

/// Percent with a sign, from a fraction.
fn percent(x: f64) -> String {
    format!("{:+.2} %", 100.0 * x)
}

/// `value PASS` or `value FAIL` for the check named `target`.
fn judged(r: &CaseReport, target: &str, value: String) -> String {
    match r.checks.iter().find(|c| c.target == target) {
        Some(c) => format!("{value} {}", c.verdict()),
        None => value,
    }
}

/// The one-row-per-case table.
fn summary_table(outcomes: &[Outcome]) -> String {
    let mut s = String::from(
        "| case | per-seed RMS \\|Δ\\| mean / max (limit: 1.5 x floor) | reference vs itself x0.1: \
         RMS \\|Δ\\| mean / max, settled changes Δ | mean p-p ref ± se (µrad) | mean p-p fast ± se \
         (µrad) | p-p Δ [95 % CI] | RMS Δ [95 % CI] | contact Δ max | settled changes/s ref / \
         fast (pair 1, 2) | changes Δ (pair 1, 2) | raw changes/s ref / fast | spectrum Δ \
         (resolved lines) | t_part (s) | pointwise Δ before t_part / whole run (of p-p) | CPU \
         s/run fast / ref (ratio) | verdict |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for outcome in outcomes {
        let r = match outcome {
            Outcome::Report(r) => r,
            Outcome::Failed { case, error } => {
                s += &format!("| {case} | runs failed: {error} |\n");
                continue;
            }
        };
        let micro = |e: &Ensemble| format!("{:.1} ± {:.1}", 1e6 * e.mean, 1e6 * e.standard_error);
        let interval = |p: &Paired, reference: f64| {
            format!(
                "{} [{}, {}]",
                percent(p.relative),
                percent(p.ci95[0] / reference),
                percent(p.ci95[1] / reference)
            )
        };
        let rms_reference = r.per_seed.iter().map(|p| p.rms_reference).mean();
        let (settled, raw) = (&r.changes_per_s_settled, &r.changes_per_s_raw);
        let lines: Vec<String> = r
            .spectrum
            .iter()
            .filter(|l| !l.unresolved)
            .map(|l| {
                format!(
                    "{} {}{}",
                    l.name,
                    percent(l.amplitude_rad.relative),
                    if l.pass { "" } else { " (!)" }
                )
            })
            .collect();
        let (t_part, pointwise) = if r.pointwise.is_empty() {
            ("-".to_string(), "-".to_string())
        } else {
            let t = r.pointwise.iter().map(|p| p.t_part_s);
            let (lo, hi) = (
                t.clone().fold(f64::INFINITY, f64::min),
                t.fold(0.0, f64::max),
            );
            let worst = |f: fn(&Pointwise) -> f64| largest_abs(r.pointwise.iter().map(f));
            (
                format!("{lo:.3}-{hi:.3}"),
                format!(
                    "{:.2} % / {:.2} %",
                    100.0 * worst(|p| p.before_parting),
                    100.0 * worst(|p| p.whole_run)
                ),
            )
        };
        let floor = r.floor.map_or("-".to_string(), |f| {
            format!(
                "{:.2} / {:.2} % ({} seeds), {}, {}",
                100.0 * f.rms_mean_abs,
                100.0 * f.rms_max_abs,
                f.seeds,
                percent(f.changes_relative[0]),
                percent(f.changes_relative[1])
            )
        });
        let verdict = if r.checks.iter().all(|c| c.pass) {
            "PASS".to_string()
        } else {
            let failed: Vec<&str> = r
                .checks
                .iter()
                .filter(|c| !c.pass)
                .map(|c| c.target)
                .collect();
            format!("FAIL ({})", failed.join(", "))
        };
        let limits = |name: &str| {
            r.checks
                .iter()
                .find(|c| c.target == name)
                .map_or(String::new(), |c| format!("{:.2} {}", c.value, c.verdict()))
        };
        s += &format!(
            "| {} | {} / {} | {} | {} | {} | {} | {} | {} | {:.0}, {:.0} / {:.0}, {:.0} | {} | {:.0}, {:.0} / {:.0}, {:.0} | {} | {} | {} | {:.3} / {:.2} (1/{:.0}) | {} |\n",
            r.case,
            limits("per-seed RMS mean"),
            limits("per-seed RMS max"),
            floor,
            micro(&r.pp_reference_rad),
            micro(&r.pp_fast_rad),
            judged(
                r,
                "mean p-p",
                interval(&r.pp_paired, r.pp_reference_rad.mean)
            ),
            judged(r, "mean RMS", interval(&r.rms_paired, rms_reference)),
            judged(
                r,
                "contact fractions",
                format!(
                    "{:.2} pp (pair {} {})",
                    r.contact_max_difference_points, r.contact_max_at.0, r.contact_max_at.1
                )
            ),
            settled[0].reference,
            settled[1].reference,
            settled[0].fast,
            settled[1].fast,
            judged(
                r,
                "contact changes/s",
                format!(
                    "{}, {}",
                    percent(settled[0].relative),
                    percent(settled[1].relative)
                )
            ),
            raw[0].reference,
            raw[1].reference,
            raw[0].fast,
            raw[1].fast,
            judged(r, "spectrum", lines.join(", ")),
            t_part,
            judged(r, "pointwise, whole run", pointwise),
            r.cpu.fast_s,
            r.cpu.reference_s,
            1.0 / r.cpu.fast_over_reference,
            verdict,
        );
    }
    s
}

/// Each case's details: the one-line verdict, contact fractions, contact
/// changes, spectrum lines, pointwise seeds, per-seed p-p and RMS, cost.
fn details(r: &CaseReport) -> String {
    let mut s = format!(
        "### {}\n\n{} (preset {}{}).\n\nVerdict: {}\n\n",
        r.case,
        r.about,
        r.preset,
        if r.edits.is_empty() {
            String::new()
        } else {
            format!(", `--set {}`", r.edits.join("` `--set "))
        },
        r.verdict
    );
    if let Some(f) = r.floor {
        s += &format!(
            "The reference against itself (tolerance scale 1 against 0.1, {} seeds): \
             per-seed RMS |Δ| {:.2} % mean, {:.2} % largest; settled contact changes {} \
             (pair 1), {} (pair 2). No integrator can be held closer to the reference than \
             this.\n\n",
            f.seeds,
            100.0 * f.rms_mean_abs,
            100.0 * f.rms_max_abs,
            percent(f.changes_relative[0]),
            percent(f.changes_relative[1])
        );
    }
    s += "| pair | state | reference | fast | Δ (pp) |\n|---|---|---|---|---|\n";
    for pair in 0..2 {
        for (state, name) in STATES.iter().enumerate() {
            let (a, b) = (
                r.contact_reference[pair][state],
                r.contact_fast[pair][state],
            );
            s += &format!(
                "| {} | {name} | {:.2} % | {:.2} % | {:+.2} |\n",
                pair + 1,
                100.0 * a,
                100.0 * b,
                100.0 * (b - a)
            );
        }
    }
    s += "\n| contact changes/s | reference | fast | Δ |\n|---|---|---|---|\n";
    for (what, c) in [
        ("settled (lasting 20 us)", &r.changes_per_s_settled),
        ("raw (every located change)", &r.changes_per_s_raw),
        ("between output samples", &r.changes_per_s_sampled),
    ] {
        for (pair, c) in c.iter().enumerate() {
            s += &format!(
                "| pair {}, {what} | {:.1} | {:.1} | {} |\n",
                pair + 1,
                c.reference,
                c.fast,
                percent(c.relative)
            );
        }
    }
    s += "\n| LTE amplitude | reference (µrad) | fast (µrad) | Δ | paired Δ / se |\n|---|---|---|---|---|\n";
    for l in &r.spectrum {
        s += &format!(
            "| {}{} | {:.3} | {:.3} | {} | {:+.2} |\n",
            l.name,
            if l.unresolved {
                " (unresolved: not judged)"
            } else if l.pass {
                ""
            } else {
                " (FAIL)"
            },
            1e6 * l.amplitude_rad.reference,
            1e6 * l.amplitude_rad.fast,
            percent(l.amplitude_rad.relative),
            if l.paired.standard_error > 0.0 {
                l.paired.mean / l.paired.standard_error
            } else {
                0.0
            }
        );
    }
    if !r.pointwise.is_empty() {
        s += "\n| seed | t_part (s) | max \\|LTE_fast - LTE_ref\\| before t_part | over the run |\n\
              |---|---|---|---|\n";
        for p in &r.pointwise {
            s += &format!(
                "| {} | {:.3}{} | {:.3} % of p-p | {:.3} % of p-p |\n",
                p.seed,
                p.t_part_s,
                if p.parted { "" } else { " (never parted)" },
                100.0 * p.before_parting,
                100.0 * p.whole_run
            );
        }
    }
    s += "\n| seed | p-p ref (µrad) | p-p fast (µrad) | Δ | RMS ref (µrad) | RMS fast (µrad) | Δ |\n\
          |---|---|---|---|---|---|---|\n";
    for p in &r.per_seed {
        s += &format!(
            "| {} | {:.2} | {:.2} | {} | {:.3} | {:.3} | {} |\n",
            p.seed,
            1e6 * p.pp_reference,
            1e6 * p.pp_fast,
            percent(relative(p.pp_fast, p.pp_reference)),
            1e6 * p.rms_reference,
            1e6 * p.rms_fast,
            percent(relative(p.rms_fast, p.rms_reference))
        );
    }
    s += &format!(
        "\nCPU per run: fast {:.3} s, reference {:.2} s (fast/reference 1/{:.0}){}.\n\n",
        r.cpu.fast_s,
        r.cpu.reference_s,
        1.0 / r.cpu.fast_over_reference,
        r.cpu.fine_s.map_or(String::new(), |f| format!(
            ", reference at tolerance scale {FINE_TOLERANCE} {f:.2} s"
        ))
    );
    s
}

/// The markdown page: how it was run, the table, each case's verdict and
/// details.
fn page(a: &Accuracy) -> String {
    let mut s = format!(
        "# Integrator accuracy in distribution\n\n`{}`: {} error seeds per case, {} s per run, \
         the reference also at tolerance scale {} for the first {} seeds (t_part: where its \
         two runs differ by {} of its LTE p-p). Whole benchmark {:.0} s wall, {:.0} s CPU. \
         {TIMING_NOTE}.\n\nTargets (fast against reference, issue 29): per-seed LTE RMS \
         |Δ| mean and largest within {FLOOR_FACTOR} x the reference's own (tolerance scales 1 \
         against 0.1 over the same seeds, at least {} %); ensemble mean p-p and RMS: the \
         paired 95 % interval of the difference holds 0, or the difference is below {} %; \
         contact fractions within {} points; settled contact changes per second (a state \
         counted once it lasted 20 us) within {} %; each spectrum line the window resolves \
         within {} % or {SPECTRUM_STANDARD_ERRORS} standard errors; the stiff case pointwise \
         within {} of p-p over the whole run.\n\n",
        a.command,
        a.seeds,
        a.t_end_s,
        a.fine_tolerance_scale,
        a.pointwise_seeds,
        a.parting_fraction_of_pp,
        a.wall_s,
        a.cpu_s,
        100.0 * FLOOR_MINIMUM,
        100.0 * MEAN_TARGET,
        CONTACT_TARGET_POINTS,
        100.0 * CHANGES_TARGET,
        100.0 * SPECTRUM_TARGET,
        POINTWISE_TARGET,
    );
    s += &summary_table(&a.cases);
    s += "\n";
    for outcome in &a.cases {
        if let Outcome::Report(r) = outcome {
            s += &format!("- {}: {}\n", r.case, r.verdict);
        }
    }
    s += "\n## Cases\n\n";
    for outcome in &a.cases {
        if let Outcome::Report(r) = outcome {
            s += &details(r);
        }
    }
    s
}

fn main() -> ExitCode {
    let options = match parse_options(std::env::args().skip(1)) {
        Ok(Some(options)) => options,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(message) => {
            eprintln!("accuracy: {message}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("accuracy: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Resolves every case and seed, runs them all on the rayon pool, reports.
fn run(options: &Options) -> Result<(), String> {
    let wall = Instant::now();
    let seeds: Vec<u32> = (1..=options.seeds).collect();
    // Every drive first: a case that does not resolve fails before any run.
    let drives: Vec<Vec<Arc<DriveParams>>> = options
        .cases
        .par_iter()
        .map(|case| {
            seeds
                .iter()
                .map(|&seed| drive(case, seed, options.t_end))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()?;
    let mut jobs = Vec::new();
    for (c, _) in options.cases.iter().enumerate() {
        for &seed in &seeds {
            let keep = seed <= options.pointwise();
            if keep {
                jobs.push((c, seed, Role::Fine, keep));
            }
            jobs.push((c, seed, Role::Reference, keep));
            jobs.push((c, seed, Role::Fast, keep));
        }
    }
    eprintln!(
        "accuracy: {} runs ({} cases x {} seeds, {} pointwise) on {} threads",
        jobs.len(),
        options.cases.len(),
        options.seeds,
        options.pointwise(),
        rayon::current_num_threads()
    );
    let done = AtomicUsize::new(0);
    let results: Vec<Result<Run, String>> = jobs
        .par_iter()
        .with_max_len(1)
        .map(|&(c, seed, role, keep)| {
            let result = execute(
                &drives[c][seed as usize - 1],
                role,
                options.fast_steps,
                keep,
            );
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            let how = match &result {
                Ok(run) => format!("{:.2} s CPU", run.cpu_s),
                Err(e) => format!("failed: {e}"),
            };
            eprintln!(
                "accuracy: [{k:>3}/{}] {} seed {seed} {}: {how}",
                jobs.len(),
                options.cases[c].name,
                role.name()
            );
            result
        })
        .collect();
    let cpu_s = results.iter().flatten().map(|r| r.cpu_s).sum();

    let mut slots: Vec<Vec<Slots>> = options
        .cases
        .iter()
        .map(|_| seeds.iter().map(|_| [None, None, None]).collect())
        .collect();
    for (&(c, seed, role, _), result) in jobs.iter().zip(results) {
        slots[c][seed as usize - 1][role.index()] = Some(result);
    }
    let mut outcomes = Vec::new();
    for ((case, drives), slots) in options.cases.iter().zip(&drives).zip(slots) {
        let mut runs = Vec::new();
        let mut errors = Vec::new();
        for ((&seed, p), [fast, reference, fine]) in seeds.iter().zip(drives).zip(slots) {
            let mut take = |role: Role, result: Option<Result<Run, String>>| {
                result?
                    .map_err(|e| errors.push(format!("seed {seed} {}: {e}", role.name())))
                    .ok()
            };
            let fine = take(Role::Fine, fine);
            if let (Some(fast), Some(reference)) =
                (take(Role::Fast, fast), take(Role::Reference, reference))
            {
                runs.push(SeedRuns {
                    seed,
                    t_end: p.t_end,
                    output_rate: p.output_rate,
                    fast,
                    reference,
                    fine,
                });
            }
        }
        outcomes.push(if errors.is_empty() {
            Outcome::Report(Box::new(report(case, &runs)))
        } else {
            Outcome::Failed {
                case: case.name,
                error: errors.join("; "),
            }
        });
    }

    let accuracy = Accuracy {
        command: format!(
            "cargo xtask accuracy {}",
            std::env::args()
                .skip(1)
                .filter(|a| a != "--bench")
                .collect::<Vec<_>>()
                .join(" ")
        )
        .trim_end()
        .to_string(),
        seeds: options.seeds,
        t_end_s: drives[0][0].t_end,
        pointwise_seeds: options.pointwise(),
        fine_tolerance_scale: FINE_TOLERANCE,
        parting_fraction_of_pp: PARTING,
        wall_s: wall.elapsed().as_secs_f64(),
        cpu_s,
        timing_note: TIMING_NOTE,
        cases: outcomes,
    };
    println!("{}", summary_table(&accuracy.cases));
    for outcome in &accuracy.cases {
        match outcome {
            Outcome::Report(r) => println!("{}: {}", r.case, r.verdict),
            Outcome::Failed { case, error } => println!("{case}: runs failed: {error}"),
        }
    }
    println!(
        "\n{} s per run, {} seeds; whole benchmark {:.0} s wall, {:.0} s CPU. {TIMING_NOTE}.",
        accuracy.t_end_s, accuracy.seeds, accuracy.wall_s, accuracy.cpu_s
    );
    std::fs::create_dir_all(&options.out)
        .map_err(|e| format!("--out {}: {e}", options.out.display()))?;
    let write = |name: &str, text: String| {
        let path = options.out.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("accuracy.md", page(&accuracy))?;
    let json = serde_json::to_string_pretty(&accuracy).map_err(|e| e.to_string())?;
    write("accuracy.json", json + "\n")?;
    println!(
        "wrote accuracy.md and accuracy.json in {}",
        options.out.display()
    );
    if accuracy
        .cases
        .iter()
        .any(|o| matches!(o, Outcome::Failed { .. }))
    {
        return Err("some cases' runs failed (above)".into());
    }
    Ok(())
}
