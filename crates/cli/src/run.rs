//! One run of a scenario, shared by `simulate`, `static`, `sweep` and
//! `montecarlo`: resolve, integrate (or solve the static TE) while streaming
//! each sample to the run's files (`timeseries.csv`, `summary.json`, the
//! figures) and its metrics, and report them.

use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};
use serde::{Deserialize, Serialize};
use spurdyn_model::channels::{self, Reading};
use spurdyn_model::integrator::Stats;
use spurdyn_model::metrics::{Accumulator, Metrics};
use spurdyn_model::simulation::sample_of;
use spurdyn_model::{DriveParams, Inputs, IntegratorKind, Sample, Simulation};
use spurdyn_scenario::{Edit, Scenario};

use crate::figures::{AngleUnit, FigureOptions, Traces};
use crate::plot::Scale;

/// Integrator choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Integrator {
    /// Two-stage Rosenbrock (ROS2), steps up to 50 us over the stiff modes.
    Fast,
    /// Adaptive Dormand-Prince 5(4) with event location.
    Reference,
}

/// The options of a dynamic run, the same for `simulate`, `sweep` and
/// `montecarlo`.
#[derive(Debug, Clone, Args)]
pub struct DynamicArgs {
    /// Simulated time (s); overrides run.t_end_s.
    #[arg(long, allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Time integrator.
    #[arg(long, value_enum, default_value = "reference")]
    pub integrator: Integrator,
    /// Multiplier of the reference integrator's tolerances (convergence studies).
    #[arg(long, default_value_t = 1.0)]
    pub tolerance_scale: f64,
}

impl DynamicArgs {
    /// The integrator, with `--tolerance-scale` checked.
    pub fn kind(&self) -> Result<IntegratorKind, String> {
        if !(self.tolerance_scale.is_finite() && self.tolerance_scale > 0.0) {
            return Err(format!(
                "--tolerance-scale {} must be a positive number",
                self.tolerance_scale
            ));
        }
        Ok(match self.integrator {
            Integrator::Fast => IntegratorKind::Fast,
            Integrator::Reference => IntegratorKind::Reference {
                tolerance_scale: self.tolerance_scale,
            },
        })
    }
}

/// What is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// A time integration with this integrator.
    Dynamic(IntegratorKind),
    /// The loaded static TE at the input angles of the nominal speed.
    Static,
}

impl Mode {
    /// The name written to `summary.json`.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Dynamic(kind) => kind.name(),
            Mode::Static => "static",
        }
    }
}

/// Loads and validates `source` with `edits` and `--t-end` (as `run.t_end_s`, last).
pub fn load(source: &str, edits: &[Edit], t_end: Option<f64>) -> Result<Scenario, String> {
    let mut edits = edits.to_vec();
    if let Some(t) = t_end {
        edits.push(Edit::new("run.t_end_s", t).by(format!("--t-end {t}")));
    }
    Scenario::load(source, &edits).map_err(|e| e.to_string())
}

/// Loads `source` with `edits` (and `--t-end` as `run.t_end_s`) and resolves it.
pub fn resolve(
    source: &str,
    edits: &[Edit],
    t_end: Option<f64>,
) -> Result<Arc<DriveParams>, String> {
    let scenario = load(source, edits, t_end)?;
    let resolved = scenario.resolve().map_err(|e| e.to_string())?;
    Ok(Arc::new(DriveParams::new(resolved)))
}

/// A finished run: its metrics and counters. Its samples are not kept: they
/// go to `timeseries.csv`, the metrics and the figures as they are produced.
pub struct Run {
    /// Integrator counters (dynamic runs).
    pub stats: Option<Stats>,
    /// Wall time of computing the samples, writing excluded (s).
    pub wall_s: f64,
    /// Metrics over the analysis window.
    pub metrics: Metrics,
}

/// Where a run's files go and which are written.
#[derive(Debug, Clone, Copy)]
pub struct Output<'a> {
    /// The run's directory (created if missing).
    pub dir: &'a Path,
    /// The scenario as given, for `summary.json`.
    pub scenario: &'a str,
    /// How the figures are drawn.
    pub figures: FigureOptions,
    /// Which files are written.
    pub write: Write,
}

fn output_times(p: &DriveParams) -> impl Iterator<Item = f64> + '_ {
    let n = (p.t_end * p.output_rate).round() as u64;
    (0..=n).map(move |k| k as f64 / p.output_rate)
}

/// A consumer of a run's samples in time order.
type Each<'a> = &'a mut dyn FnMut(&Sample) -> Result<(), String>;

/// Makes the samples of a run of `p`, handing each to `each` as it is made
/// (none is kept); returns the integrator's counters (dynamic runs) and the
/// wall time of making them, `each` excluded (s).
pub(crate) fn produce(
    p: &Arc<DriveParams>,
    mode: Mode,
    progress: &dyn Fn(f64),
    each: Each,
) -> Result<(Option<Stats>, f64), String> {
    let mut computing = Duration::ZERO;
    match mode {
        Mode::Dynamic(kind) => {
            let mut sim = Simulation::new(p.clone(), kind);
            for t in output_times(p) {
                let start = Instant::now();
                sim.advance_to(t).map_err(|e| e.to_string())?;
                let sample = sim.sample();
                computing += start.elapsed();
                each(&sample)?;
                progress(t);
            }
            Ok((Some(sim.stats()), computing.as_secs_f64()))
        }
        Mode::Static => {
            let inputs = Inputs {
                motor_torque: 0.0,
                load_torque: 0.0,
                omega_ref: p.omega_ref,
            };
            for t in output_times(p) {
                let start = Instant::now();
                let y = p.initial_state(t, p.omega_ref * t, p.omega_ref, 0.0);
                let sample = sample_of(p, t, &y, &inputs);
                computing += start.elapsed();
                each(&sample)?;
            }
            Ok((None, computing.as_secs_f64()))
        }
    }
}

/// Computes a run of `p` and, given an `output`, writes its files there;
/// `progress` gets the simulated time after each output sample (for
/// progress bars). The samples are streamed: `timeseries.csv` is written
/// row by row (whole or not at all: [`crate::atomic`]), the metrics are
/// accumulated in one pass and the figures drawn from bounded traces, so
/// memory does not grow with the run's length beyond the window's LTE.
/// A run whose samples or metrics fail writes nothing (and removes the
/// directory it made).
pub fn execute(
    p: &Arc<DriveParams>,
    mode: Mode,
    output: Option<&Output>,
    progress: &dyn Fn(f64),
) -> Result<Run, String> {
    if mode == Mode::Static && p.omega_ref == 0.0 {
        return Err("static TE sweeps the input angle at the nominal speed: drive.speed_rev_s must be non-zero".into());
    }
    let made = match output {
        Some(o) if !o.dir.exists() => {
            std::fs::create_dir_all(o.dir)
                .map_err(|e| crate::atomic::io_error("cannot create", o.dir, &e))?;
            Some(o.dir)
        }
        _ => None,
    };
    let result = execute_in(p, mode, output, progress);
    if let (Err(_), Some(dir)) = (&result, made) {
        // Only succeeds if the failed run left the directory empty.
        let _ = std::fs::remove_dir(dir);
    }
    result
}

/// [`execute`] once the output directory exists.
fn execute_in(
    p: &Arc<DriveParams>,
    mode: Mode,
    output: Option<&Output>,
    progress: &dyn Fn(f64),
) -> Result<Run, String> {
    let what = output.map_or(Write::Summary, |o| o.write);
    let mut accumulator = Accumulator::new(p, p.settle, p.t_end);
    let mut traces = (what == Write::All).then(|| Traces::new(p));
    let mut compute = |row: Each| {
        let (stats, wall_s) = produce(p, mode, progress, &mut |s| {
            accumulator.push(s);
            if let Some(t) = traces.as_mut() {
                t.push(s);
            }
            row(s)
        })?;
        let metrics = accumulator
            .metrics(p.output_rate)
            .map_err(|e| format!("metrics: {e}"))?;
        Ok(Run {
            stats,
            wall_s,
            metrics,
        })
    };
    let run = match output.filter(|o| o.write != Write::Summary) {
        Some(o) => write_timeseries(&o.dir.join("timeseries.csv"), compute)?,
        None => compute(&mut |_| Ok(()))?,
    };
    if let Some(o) = output {
        write_summary(o, p, mode, &run)?;
        if let Some(t) = &traces {
            let window_lte = accumulator.window_lte();
            crate::figures::write_run_figures(o.dir, p, t, window_lte, &run.metrics, &o.figures)?;
        }
    }
    Ok(run)
}

/// `summary.json`.
#[derive(Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    integrator: &'a str,
    t_end_s: f64,
    #[serde(flatten)]
    metrics: &'a Metrics,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    counters: Option<Counters>,
    /// What the run's numbers should be read with (a pair that binds).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<String>,
}

/// The integrator's counters in `summary.json` (dynamic runs).
#[derive(Serialize)]
struct Counters {
    steps: u64,
    rejected_steps: u64,
    rhs_evals: u64,
    events: u64,
    contact_changes: [u64; 2],
    settled_contact_changes: [u64; 2],
    jacobians: u64,
    factorizations: u64,
    wall_time_s: f64,
    ns_per_rhs_eval: f64,
}

/// Writes `timeseries.csv` while `compute` runs, one row per sample it
/// hands over: the columns of the channel table, each value printed with
/// `{}` (shortest round-trip text for reals, `1`/`0`/`-1` for the contact
/// states). The file is renamed into place only if `compute` succeeds.
fn write_timeseries(
    path: &Path,
    compute: impl FnOnce(Each) -> Result<Run, String>,
) -> Result<Run, String> {
    let cannot = |e: std::io::Error| crate::atomic::io_error("cannot write", path, &e);
    let mut run = None;
    crate::atomic::through(path, |temporary| {
        let mut out = BufWriter::new(File::create(temporary).map_err(cannot)?);
        writeln!(out, "{}", channels::csv_header()).map_err(cannot)?;
        run = Some(compute(&mut |s| write_row(&mut out, s).map_err(cannot))?);
        out.flush().map_err(cannot)
    })?;
    run.ok_or_else(|| format!("{}: the run ended without a result", path.display()))
}

/// One row of `timeseries.csv`.
fn write_row(out: &mut impl std::io::Write, s: &Sample) -> std::io::Result<()> {
    for (i, c) in channels::csv_columns().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        match c.value {
            Reading::Real(f) => write!(out, "{}", f(s))?,
            Reading::Integer(f) => write!(out, "{}", f(s))?,
        }
    }
    out.write_all(b"\n")
}

/// How the run figures are drawn and which files are written (`simulate`
/// and `static` options).
#[derive(Debug, Clone, Args)]
pub struct FigureArgs {
    /// Which files to write.
    #[arg(long, value_enum, default_value = "all")]
    pub write: Write,
    /// Unit of the LTE in the figures (the CSV is always in rad).
    #[arg(long, value_enum, default_value = "arcsec")]
    pub lte_unit: AngleUnit,
    /// Amplitude axis of spectrum.png.
    #[arg(long, value_enum, default_value = "log")]
    pub spectrum_scale: Scale,
}

impl FigureArgs {
    /// The output of a run written to `dir` of `scenario` as these options say.
    pub fn output<'a>(&self, dir: &'a Path, scenario: &'a str) -> Output<'a> {
        Output {
            dir,
            scenario,
            figures: FigureOptions {
                angle_unit: self.lte_unit,
                spectrum_scale: self.spectrum_scale,
            },
            write: self.write,
        }
    }
}

/// Which of a run's files are written (`--write`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Write {
    /// timeseries.csv, summary.json and the figures.
    #[default]
    All,
    /// timeseries.csv and summary.json, no figures.
    Data,
    /// summary.json only: for batches of thousands of cases.
    Summary,
}

impl Write {
    /// The files a run writes, for reports.
    pub fn files(self) -> &'static str {
        match self {
            Write::All => "timeseries.csv, summary.json, lte.png, spectrum.png, mesh.png",
            Write::Data => "timeseries.csv, summary.json",
            Write::Summary => "summary.json",
        }
    }
}

/// Writes `summary.json` of `run` in `o.dir`.
fn write_summary(o: &Output, p: &DriveParams, mode: Mode, run: &Run) -> Result<(), String> {
    let counters = run.stats.map(|s| Counters {
        steps: s.steps,
        rejected_steps: s.rejected,
        rhs_evals: s.rhs_evaluations,
        events: s.events,
        contact_changes: s.contact_changes,
        settled_contact_changes: s.settled_contact_changes,
        jacobians: s.jacobians,
        factorizations: s.factorizations,
        wall_time_s: run.wall_s,
        ns_per_rhs_eval: run.wall_s * 1e9 / s.rhs_evaluations.max(1) as f64,
    });
    let json = crate::to_json(&Summary {
        scenario: o.scenario,
        integrator: mode.name(),
        t_end_s: p.t_end,
        metrics: &run.metrics,
        counters,
        warnings: spurdyn_model::binding::warnings(p, &run.metrics),
    })?;
    crate::atomic::write(&o.dir.join("summary.json"), json)
}

/// The one-line report of a run, with how far the output shaft turns in the
/// window (a peak-to-peak depends on it).
pub fn headline(m: &Metrics) -> String {
    format!(
        "LTE peak-to-peak {:.4e} rad ({:.2} arcsec), RMS {:.4e} rad, mean {:.4e} rad over [{}, {}] s ({:.3} output revolutions)",
        m.lte_pp_rad,
        m.lte_pp_arcsec,
        m.lte_rms_rad,
        m.lte_mean_rad,
        m.window_s[0],
        m.window_s[1],
        m.window_output_revolutions
    )
}
