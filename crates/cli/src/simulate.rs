//! `spurdyn simulate` and `spurdyn static`: a dynamic run or a static sweep,
//! written as `DIR/timeseries.csv`, `DIR/summary.json` and the figures.

use std::path::PathBuf;

use clap::Args;

use crate::ScenarioArgs;
use crate::run::{self, DynamicArgs, FigureArgs, Mode};

/// Arguments of `spurdyn static`.
#[derive(Debug, Args)]
pub struct StaticArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Simulated time (s); overrides run.t_end_s.
    #[arg(long, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    figures: FigureArgs,
}

/// Arguments of `spurdyn simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    dynamic: DynamicArgs,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    figures: FigureArgs,
}

fn report(out: &std::path::Path, m: &spurdyn_model::metrics::Metrics, what: run::Write) -> String {
    format!(
        "{}\nwrote {} in {}",
        run::headline(m),
        what.files(),
        out.display()
    )
}

/// Runs `spurdyn simulate`.
pub fn simulate(args: &SimulateArgs) -> Result<String, String> {
    let mode = Mode::Dynamic(args.dynamic.kind()?);
    let s = &args.scenario;
    let p = run::resolve(&s.scenario, &s.edits()?, args.dynamic.t_end)?;
    let bar = crate::progress::Progress::time(p.t_end, args.quiet);
    let output = args.figures.output(&args.out, &s.scenario);
    let result = run::execute(&p, mode, Some(&output), &|t| bar.at(t))?;
    bar.finish();
    for warning in spurdyn_model::binding::warnings(&p, &result.metrics) {
        eprintln!("warning: {warning}");
    }
    Ok(report(&args.out, &result.metrics, args.figures.write))
}

/// Runs `spurdyn static`: the loaded static TE at the input angles the nominal
/// speed reaches at each output time.
pub fn static_te(args: &StaticArgs) -> Result<String, String> {
    let s = &args.scenario;
    let p = run::resolve(&s.scenario, &s.edits()?, args.t_end)?;
    let output = args.figures.output(&args.out, &s.scenario);
    let result = run::execute(&p, Mode::Static, Some(&output), &|_| {})?;
    for warning in spurdyn_model::binding::warnings(&p, &result.metrics) {
        eprintln!("warning: {warning}");
    }
    Ok(report(&args.out, &result.metrics, args.figures.write))
}
