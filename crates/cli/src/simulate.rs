//! `spurdyn simulate` and `spurdyn static`: a dynamic run or a static sweep,
//! written as `DIR/timeseries.csv` and `DIR/summary.json` with the same layout.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde::Serialize;
use spurdyn_model::metrics::{Metrics, metrics};
use spurdyn_model::simulation::sample_of;
use spurdyn_model::{DriveParams, Inputs, IntegratorKind, Sample, Simulation};

use crate::ScenarioArgs;

/// Integrator choice on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Integrator {
    /// Two-stage Rosenbrock (ROS2), steps up to 100 us over the stiff modes.
    Fast,
    /// Adaptive Dormand-Prince 5(4) with event location.
    Reference,
}

impl Integrator {
    fn kind(self, tolerance_scale: f64) -> IntegratorKind {
        match self {
            Integrator::Fast => IntegratorKind::Fast,
            Integrator::Reference => IntegratorKind::Reference { tolerance_scale },
        }
    }
}

/// Arguments shared by `simulate` and `static`.
#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Simulated time (s); overrides run.t_end_s.
    #[arg(long)]
    t_end: Option<f64>,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
}

/// Arguments of `spurdyn simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Time integrator.
    #[arg(long, value_enum, default_value = "reference")]
    integrator: Integrator,
    /// Multiplier of the reference integrator's tolerances (convergence studies).
    #[arg(long, default_value_t = 1.0)]
    tolerance_scale: f64,
}

#[derive(Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    integrator: &'a str,
    t_end_s: f64,
    #[serde(flatten)]
    metrics: Metrics,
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

const COLUMNS: &str = "t_s,theta0_rad,theta5_rad,omega0_rad_s,omega5_rad_s,lte_rad,te1_m,te2_m,f1_n,f2_n,k1_n_per_m,k2_n_per_m,e1_m,e2_m,contact1,contact2,m0_nm,m5_nm";

fn write_timeseries(path: &Path, samples: &[Sample]) -> Result<(), String> {
    let mut out = String::with_capacity(200 * samples.len());
    out.push_str(COLUMNS);
    out.push('\n');
    for s in samples {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            s.t_s,
            s.theta0_rad,
            s.theta5_rad,
            s.omega0_rad_s,
            s.omega5_rad_s,
            s.lte_rad,
            s.te1_m,
            s.te2_m,
            s.f1_n,
            s.f2_n,
            s.k1_n_per_m,
            s.k2_n_per_m,
            s.e1_m,
            s.e2_m,
            s.contact1,
            s.contact2,
            s.m0_nm,
            s.m5_nm
        );
    }
    std::fs::write(path, out).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Loads the scenario with `--t-end` applied and resolves it.
fn resolve(args: &RunArgs) -> Result<Arc<DriveParams>, String> {
    let mut sets = args.scenario.sets.clone();
    if let Some(t) = args.t_end {
        sets.push(format!("run.t_end_s={t:e}"));
    }
    let scenario = spurdyn_scenario::Scenario::load(&args.scenario.scenario, &sets)
        .map_err(|e| e.to_string())?;
    DriveParams::new(&scenario)
        .map(Arc::new)
        .map_err(|e| e.to_string())
}

fn output_times(p: &DriveParams) -> impl Iterator<Item = f64> + '_ {
    let n = (p.t_end * p.output_rate).round() as u64;
    (0..=n).map(move |k| k as f64 / p.output_rate)
}

fn finish(
    args: &RunArgs,
    p: &DriveParams,
    samples: &[Sample],
    summary: impl FnOnce(Metrics) -> Result<String, String>,
) -> Result<String, String> {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create --out {}: {e}", args.out.display()))?;
    write_timeseries(&args.out.join("timeseries.csv"), samples)?;
    let m = metrics(p, samples, p.settle, p.t_end, p.output_rate)
        .map_err(|e| format!("metrics: {e}"))?;
    let text = format!(
        "LTE peak-to-peak {:.4e} rad ({:.2} arcsec), RMS {:.4e} rad over [{}, {}] s",
        m.lte_pp_rad, m.lte_pp_arcsec, m.lte_rms_rad, m.window_s[0], m.window_s[1]
    );
    let json = summary(m)?;
    let path = args.out.join("summary.json");
    std::fs::write(&path, json).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(format!(
        "{text}\nwrote {} and {}",
        args.out.join("timeseries.csv").display(),
        path.display()
    ))
}

/// Runs `spurdyn simulate`.
pub fn simulate(args: &SimulateArgs) -> Result<String, String> {
    let p = resolve(&args.run)?;
    let start = Instant::now();
    if !(args.tolerance_scale.is_finite() && args.tolerance_scale > 0.0) {
        return Err(format!(
            "--tolerance-scale {} must be a positive number",
            args.tolerance_scale
        ));
    }
    let kind = args.integrator.kind(args.tolerance_scale);
    let mut sim = Simulation::new(p.clone(), kind);
    let mut samples = Vec::with_capacity((p.t_end * p.output_rate) as usize + 1);
    for t in output_times(&p) {
        sim.advance_to(t).map_err(|e| e.to_string())?;
        samples.push(sim.sample());
    }
    let wall = start.elapsed().as_secs_f64();
    let stats = sim.stats();
    finish(&args.run, &p, &samples, |metrics| {
        crate::to_json(&Summary {
            scenario: &args.run.scenario.scenario,
            integrator: kind.name(),
            t_end_s: p.t_end,
            metrics,
            steps: stats.steps,
            rejected_steps: stats.rejected,
            rhs_evals: stats.rhs_evaluations,
            events: stats.events,
            contact_changes: stats.contact_changes,
            jacobians: stats.jacobians,
            factorizations: stats.factorizations,
            wall_time_s: wall,
            ns_per_rhs_eval: wall * 1e9 / stats.rhs_evaluations.max(1) as f64,
        })
    })
}

#[derive(Serialize)]
struct StaticSummary<'a> {
    scenario: &'a str,
    integrator: &'a str,
    t_end_s: f64,
    #[serde(flatten)]
    metrics: Metrics,
}

/// Runs `spurdyn static`: the loaded static TE at the input angles the nominal
/// speed reaches at each output time.
pub fn static_te(args: &RunArgs) -> Result<String, String> {
    let p = resolve(args)?;
    if p.omega_ref == 0.0 {
        return Err("static TE sweeps the input angle at the nominal speed: drive.speed_rev_s must be non-zero (a torque drive has none)".into());
    }
    let inputs = Inputs {
        motor_torque: 0.0,
        load_torque: 0.0,
        omega_ref: p.omega_ref,
    };
    let samples: Vec<Sample> = output_times(&p)
        .map(|t| {
            let y = p.initial_state(p.omega_ref * t, p.omega_ref, 0.0);
            sample_of(&p, t, &y, &inputs)
        })
        .collect();
    finish(args, &p, &samples, |metrics| {
        crate::to_json(&StaticSummary {
            scenario: &args.scenario.scenario,
            integrator: "static",
            t_end_s: p.t_end,
            metrics,
        })
    })
}
