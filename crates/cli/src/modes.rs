//! `spurdyn modes`: natural frequencies of the linearised drive.

use std::fmt::Write;

use clap::Args;
use serde::Serialize;
use spurdyn_model::DriveParams;
use spurdyn_model::modes::COORDINATES;

use crate::ScenarioArgs;

/// Arguments of `spurdyn modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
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
    let modes = p.modes().map_err(|e| e.to_string())?;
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
        "natural modes of {} (linearised at mean mesh stiffness)\n",
        args.scenario.scenario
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
