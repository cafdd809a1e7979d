//! `spurdyn modes`: natural frequencies of the linearised drive.

use std::fmt::Write;

use clap::Args;
use serde::Serialize;
use spurdyn_model::DriveParams;
use spurdyn_model::modes::{COORDINATES, Flanks};

use crate::ScenarioArgs;

/// Arguments of `spurdyn modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// The flanks pair 1 is linearised on: its drive flanks (a forward load),
    /// its back flanks (a reversed one) or both (a binding pair).
    #[arg(long, value_enum, default_value_t = FlanksArg::Drive)]
    pair1_flanks: FlanksArg,
    /// The flanks pair 2 is linearised on.
    #[arg(long, value_enum, default_value_t = FlanksArg::Drive)]
    pair2_flanks: FlanksArg,
}

/// A contact state to linearise a mesh about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum FlanksArg {
    /// The drive flanks.
    Drive,
    /// The back flanks.
    Back,
    /// Both flanks at once.
    Both,
}

impl FlanksArg {
    fn flanks(self) -> Flanks {
        match self {
            FlanksArg::Drive => Flanks::Drive,
            FlanksArg::Back => Flanks::Back,
            FlanksArg::Both => Flanks::Both,
        }
    }
}

#[derive(Serialize)]
struct ModeReport {
    index: usize,
    frequency_hz: f64,
    rigid_body: bool,
    /// Coordinate with the largest share of the mode's kinetic energy.
    dominant: &'static str,
    /// Mass-normalised shape by coordinate name.
    shape: Vec<(&'static str, f64)>,
}

/// Runs the command.
pub fn run(args: &ModesArgs) -> Result<String, String> {
    let scenario = args.scenario.load()?;
    let p = DriveParams::new(scenario.resolve().map_err(|e| e.to_string())?);
    let flanks = [args.pair1_flanks.flanks(), args.pair2_flanks.flanks()];
    let modes = p.modes_about(flanks).map_err(|e| e.to_string())?;
    let mass = p.linearized().mass;
    let reports: Vec<ModeReport> = modes
        .iter()
        .enumerate()
        .map(|(index, m)| {
            // m_i phi_i^2 sums to 1 for a mass-normalised shape: each term is the
            // coordinate's share of the modal kinetic energy.
            let dominant = (0..COORDINATES.len())
                .max_by(|&a, &b| {
                    (mass[a] * m.shape[a].powi(2)).total_cmp(&(mass[b] * m.shape[b].powi(2)))
                })
                .map_or("", |i| COORDINATES[i]);
            ModeReport {
                index: index + 1,
                frequency_hz: m.frequency_hz,
                rigid_body: m.rigid_body,
                dominant,
                shape: COORDINATES
                    .iter()
                    .copied()
                    .zip(m.shape.iter().copied())
                    .collect(),
            }
        })
        .collect();
    if args.json {
        return crate::to_json(&reports);
    }
    let mut out = format!(
        "natural modes of {} (linearised at mean mesh stiffness, pair 1 on its {} flanks, pair 2 on its {})\n",
        args.scenario.scenario,
        format!("{:?}", flanks[0]).to_lowercase(),
        format!("{:?}", flanks[1]).to_lowercase(),
    );
    for r in &reports {
        let _ = writeln!(
            out,
            "  {:>2}  {:>12.3} Hz  {}{}",
            r.index,
            r.frequency_hz,
            r.dominant,
            if r.rigid_body { "  (rigid body)" } else { "" }
        );
    }
    Ok(out.trim_end().to_string())
}
