//! One run of a scenario, shared by `simulate`, `static`, `sweep` and
//! `montecarlo`: resolve, integrate (or solve the static TE), write the run's
//! files (`timeseries.csv`, `summary.json`, the figures) and report metrics.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde::{Deserialize, Serialize};
use spurdyn_model::channels::{self, Reading};
use spurdyn_model::integrator::Stats;
use spurdyn_model::metrics::{Metrics, metrics};
use spurdyn_model::simulation::sample_of;
use spurdyn_model::{DriveParams, Inputs, IntegratorKind, Sample, Simulation};
use spurdyn_scenario::{Edit, Scenario};

use crate::figures::{AngleUnit, FigureOptions};
use crate::plot::Scale;

/// Integrator choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Integrator {
    /// Two-stage Rosenbrock (ROS2), steps up to 100 us over the stiff modes.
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

/// Loads `source` with `edits` (and `--t-end` as `run.t_end_s`) and resolves it.
pub fn resolve(
    source: &str,
    edits: &[Edit],
    t_end: Option<f64>,
) -> Result<Arc<DriveParams>, String> {
    let mut edits = edits.to_vec();
    if let Some(t) = t_end {
        edits.push(Edit::new("run.t_end_s", t).by(format!("--t-end {t}")));
    }
    Scenario::load(source, &edits)
        .and_then(|scenario| scenario.resolve())
        .map(|resolved| Arc::new(DriveParams::new(resolved)))
        .map_err(|e| e.to_string())
}

/// A finished run.
pub struct Run {
    /// Output samples at the scenario's output rate.
    pub samples: Vec<Sample>,
    /// Integrator counters (dynamic runs).
    pub stats: Option<Stats>,
    /// Wall time of the computation (s).
    pub wall_s: f64,
    /// Metrics over the analysis window.
    pub metrics: Metrics,
}

fn output_times(p: &DriveParams) -> impl Iterator<Item = f64> + '_ {
    let n = (p.t_end * p.output_rate).round() as u64;
    (0..=n).map(move |k| k as f64 / p.output_rate)
}

/// Computes a run of `p`; `progress` gets the simulated time after each output
/// sample (for progress bars).
pub fn execute(p: &Arc<DriveParams>, mode: Mode, progress: &dyn Fn(f64)) -> Result<Run, String> {
    let start = Instant::now();
    let (samples, stats) = match mode {
        Mode::Dynamic(kind) => {
            let mut sim = Simulation::new(p.clone(), kind);
            let mut samples = Vec::with_capacity((p.t_end * p.output_rate) as usize + 1);
            for t in output_times(p) {
                sim.advance_to(t).map_err(|e| e.to_string())?;
                samples.push(sim.sample());
                progress(t);
            }
            (samples, Some(sim.stats()))
        }
        Mode::Static => {
            if p.omega_ref == 0.0 {
                return Err("static TE sweeps the input angle at the nominal speed: drive.speed_rev_s must be non-zero".into());
            }
            let inputs = Inputs {
                motor_torque: 0.0,
                load_torque: 0.0,
                omega_ref: p.omega_ref,
            };
            let samples = output_times(p)
                .map(|t| {
                    let y = p.initial_state(p.omega_ref * t, p.omega_ref, 0.0);
                    sample_of(p, t, &y, &inputs)
                })
                .collect();
            (samples, None)
        }
    };
    let wall_s = start.elapsed().as_secs_f64();
    let metrics = metrics(p, &samples, p.settle, p.t_end, p.output_rate)
        .map_err(|e| format!("metrics: {e}"))?;
    Ok(Run {
        samples,
        stats,
        wall_s,
        metrics,
    })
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
}

/// The integrator's counters in `summary.json` (dynamic runs).
#[derive(Serialize)]
struct Counters {
    steps: u64,
    rejected_steps: u64,
    rhs_evals: u64,
    events: u64,
    contact_changes: [u64; 2],
    jacobians: u64,
    factorizations: u64,
    wall_time_s: f64,
    ns_per_rhs_eval: f64,
}

/// Writes `timeseries.csv`: the columns of the channel table, each value
/// printed with `{}` (shortest round-trip text for reals, `1`/`0`/`-1` for
/// the contact states).
fn write_timeseries(path: &Path, samples: &[Sample]) -> Result<(), String> {
    crate::atomic::write_with(path, |out| {
        writeln!(out, "{}", channels::csv_header())?;
        for s in samples {
            for (i, c) in channels::csv_columns().enumerate() {
                if i > 0 {
                    out.write_all(b",")?;
                }
                match c.value {
                    Reading::Real(f) => write!(out, "{}", f(s))?,
                    Reading::Integer(f) => write!(out, "{}", f(s))?,
                }
            }
            out.write_all(b"\n")?;
        }
        Ok(())
    })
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
    /// The options of the figures.
    pub fn options(&self) -> FigureOptions {
        FigureOptions {
            angle_unit: self.lte_unit,
            spectrum_scale: self.spectrum_scale,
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

/// Writes `dir/summary.json` of `run` and, as `what` asks, `dir/timeseries.csv`
/// and the figures.
pub fn write(
    dir: &Path,
    scenario: &str,
    p: &DriveParams,
    mode: Mode,
    run: &Run,
    figures: &FigureOptions,
    what: Write,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    if what != Write::Summary {
        write_timeseries(&dir.join("timeseries.csv"), &run.samples)?;
    }
    let counters = run.stats.map(|s| Counters {
        steps: s.steps,
        rejected_steps: s.rejected,
        rhs_evals: s.rhs_evaluations,
        events: s.events,
        contact_changes: s.contact_changes,
        jacobians: s.jacobians,
        factorizations: s.factorizations,
        wall_time_s: run.wall_s,
        ns_per_rhs_eval: run.wall_s * 1e9 / s.rhs_evaluations.max(1) as f64,
    });
    let json = crate::to_json(&Summary {
        scenario,
        integrator: mode.name(),
        t_end_s: p.t_end,
        metrics: &run.metrics,
        counters,
    })?;
    let path = dir.join("summary.json");
    crate::atomic::write(&path, json)?;
    if what == Write::All {
        crate::figures::write_run_figures(dir, p, &run.samples, &run.metrics, figures)?;
    }
    Ok(())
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
