//! `spurdyn`: gear drive dynamics from the command line.
//!
//! Each subcommand lives in its own module and returns its report as text or
//! JSON; `main` only parses arguments, prints, and turns errors into a message
//! and a non-zero exit status (no panics on user input).

mod atomic;
mod batch;
mod batch_charts;
mod compare;
mod figures;
mod geometry;
mod heat_map;
mod init;
mod merge;
mod modes;
mod montecarlo;
mod optimize;
mod outdir;
mod params;
mod plot;
mod plot_cmd;
mod progress;
mod run;
mod simulate;
mod stiffness;
mod study;
mod sweep;
mod tolerance;

use std::io::Write;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use spurdyn_scenario::{Edit, Scenario};

/// Dynamics of precision spur gear drives.
#[derive(Debug, Parser)]
#[command(name = "spurdyn", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Geometry of both pairs and mass properties of the four gears.
    Geometry(geometry::GeometryArgs),
    /// ISO 1328-1 flank tolerances of one gear (um).
    Tolerance(tolerance::ToleranceArgs),
    /// Mesh stiffness of one pair over a mesh cycle, against ISO 6336.
    Stiffness(stiffness::StiffnessArgs),
    /// Dynamic run: DIR/timeseries.csv and DIR/summary.json.
    Simulate(simulate::SimulateArgs),
    /// Static TE over the run's input angles, same files as simulate.
    Static(simulate::StaticArgs),
    /// Natural frequencies of the linearised drive.
    Modes(modes::ModesArgs),
    /// The fully resolved parameters (JSON).
    Params(params::ParamsArgs),
    /// Overlay a column (or its spectrum) of several runs' CSV files or of a sweep's cases.
    Plot(plot_cmd::PlotArgs),
    /// Vary one scenario key (or a grid of two) over many runs, in parallel.
    Sweep(sweep::SweepArgs),
    /// Metrics over many gear sets with independently drawn error phases.
    Montecarlo(montecarlo::MonteCarloArgs),
    /// Two scenarios over the same gear sets: paired differences with 95 % intervals.
    Compare(compare::CompareArgs),
    /// A design robust over gear sets: minimise a metric over --vary keys, verified out of sample.
    Optimize(optimize::OptimizeArgs),
    /// A whole study (`paper`: the reference paper's, claim by claim) over many gear sets.
    Study(study::StudyArgs),
    /// Join the directories of a sharded sweep, Monte Carlo or study.
    Merge(merge::MergeArgs),
    /// Print a fully commented scenario (every key, unit and default) to start from.
    Init(init::InitArgs),
    /// List the built-in presets.
    Scenarios,
}

/// The scenario options shared by every scenario-based subcommand.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// A preset (paper-baseline, paper-optimized) or a scenario TOML file.
    #[arg(long, default_value = "paper-baseline")]
    scenario: String,
    /// Override a scenario key, e.g. --set pair1.face_width_mm=4 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

impl ScenarioArgs {
    /// The `--set`s as edits: the one place they are parsed.
    pub fn edits(&self) -> Result<Vec<Edit>, String> {
        Edit::parse_all(&self.sets).map_err(|e| e.to_string())
    }

    /// Loads and validates the scenario.
    pub fn load(&self) -> Result<Scenario, String> {
        Scenario::load(&self.scenario, &self.edits()?).map_err(|e| e.to_string())
    }
}

/// Pretty JSON of a report (the reports contain only plain data).
pub fn to_json<T: serde::Serialize>(value: &T) -> Result<String, String> {
    serde_json::to_string_pretty(value).map_err(|e| format!("cannot write JSON: {e}"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Geometry(args) => geometry::run(args),
        Command::Tolerance(args) => tolerance::run(args),
        Command::Stiffness(args) => stiffness::run(args),
        Command::Simulate(args) => simulate::simulate(args),
        Command::Static(args) => simulate::static_te(args),
        Command::Modes(args) => modes::run(args),
        Command::Params(args) => params::run(args),
        Command::Plot(args) => plot_cmd::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Montecarlo(args) => montecarlo::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Study(args) => study::run(args),
        Command::Optimize(args) => optimize::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Init(args) => init::init(args),
        Command::Scenarios => init::scenarios(),
    };
    match result {
        Ok(text) => {
            // A closed pipe (`spurdyn ... | head`) is the reader's choice, not an error.
            let mut out = std::io::stdout().lock();
            match writeln!(out, "{text}") {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    eprintln!("error: cannot write the output: {e}");
                    ExitCode::FAILURE
                }
                _ => ExitCode::SUCCESS,
            }
        }
        Err(message) => {
            eprintln!("error: {message}");
            if batch::interrupted() {
                // 128 + SIGINT, as the shell reports a process ended by Ctrl-C.
                ExitCode::from(130)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
