//! `spurdyn params`: the fully resolved parameter set.

use std::fmt::Write;

use clap::Args;
use spurdyn_model::DriveParams;

use crate::ScenarioArgs;

/// Arguments of `spurdyn params`.
#[derive(Debug, Args)]
pub struct ParamsArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Print every resolved value and each gear's drawn phases as JSON (the
    /// text form is a summary).
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(args: &ParamsArgs) -> Result<String, String> {
    let scenario = args.scenario.load()?;
    let p = DriveParams::new(scenario.resolve().map_err(|e| e.to_string())?);
    if args.json {
        return crate::to_json(&p);
    }
    let mut out = format!(
        "resolved parameters of {} (--json for all of them)\n",
        args.scenario.scenario
    );
    let list = |values: &[f64]| {
        values
            .iter()
            .map(|v| format!("{v:.4e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(out, "  inertias J0..J5        {} kg m2", list(&p.inertia));
    let _ = writeln!(out, "  gear masses            {} kg", list(&p.mass));
    let _ = writeln!(
        out,
        "  shaft stiffness        {} N m/rad",
        list(&p.shafts.map(|s| s.stiffness))
    );
    let mean = p.meshes.each_ref().map(|m| m.mean_stiffness);
    let _ = writeln!(out, "  mean mesh stiffness    {} N/m", list(&mean));
    let _ = writeln!(
        out,
        "  half backlash          {} m",
        list(&p.meshes.each_ref().map(|m| m.beta))
    );
    let _ = writeln!(
        out,
        "  reflected inertia      {:.4e} kg m2",
        p.reflected_inertia
    );
    let _ = writeln!(out, "  drive                  {:?}", p.drive);
    let _ = writeln!(out, "  load                   {:?}", p.load);
    let f = &p.characteristic_frequencies_hz;
    let _ = writeln!(
        out,
        "  frequencies            f_in {:.4} Hz, f_mesh1 {:.4} Hz, f_mesh2 {:.4} Hz, f_out {:.5} Hz",
        f.f_in, f.f_mesh1, f.f_mesh2, f.f_out
    );
    Ok(out.trim_end().to_string())
}
