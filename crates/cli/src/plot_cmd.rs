//! `spurdyn plot`: overlays of columns from several runs' CSV files.
//! (Placeholder until the command lands.)

use clap::Args;

/// Arguments of `spurdyn plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {}

/// Runs `spurdyn plot`.
pub fn run(_args: &PlotArgs) -> Result<String, String> {
    Err("spurdyn plot is not built yet".into())
}
