//! `spurdyn init` and `spurdyn scenarios`: where a user starts a scenario from.
//!
//! Both are thin: the scenario crate writes the commented scenario and holds the
//! presets; this module only names the option at fault in errors.

use std::fmt::Write;

use clap::Args;
use spurdyn_scenario::{PRESETS, ROOT_PRESET, Scenario, commented_scenario};

/// Arguments of `spurdyn init`.
#[derive(Debug, Args)]
pub struct InitArgs {
    /// The preset to write out (`spurdyn scenarios` lists them).
    #[arg(long, default_value = ROOT_PRESET)]
    preset: String,
}

/// Runs `spurdyn init`: the preset as a scenario file with every key, its unit
/// and its default, to redirect into a file and edit.
pub fn init(args: &InitArgs) -> Result<String, String> {
    commented_scenario(&args.preset)
        .map(|text| text.trim_end().to_string())
        .map_err(|e| format!("--preset {}: {e}", args.preset))
}

/// Runs `spurdyn scenarios`: each preset with its description.
pub fn scenarios() -> Result<String, String> {
    let width = PRESETS
        .iter()
        .map(|(name, _)| name.len())
        .max()
        .unwrap_or(0);
    let mut out = String::new();
    for (name, _) in PRESETS {
        let preset = Scenario::preset(name).map_err(|e| e.to_string())?;
        let _ = writeln!(out, "{name:<width$}  {}", preset.description);
    }
    let _ = write!(
        out,
        "\n`spurdyn init --preset NAME > my.toml` writes one out with every key documented."
    );
    Ok(out)
}
