//! `spurdyn init` and `spurdyn scenarios`.
//! (Placeholder until the commands land.)

use clap::Args;

/// Arguments of `spurdyn init`.
#[derive(Debug, Args)]
pub struct InitArgs {}

/// Runs `spurdyn init`.
pub fn init(_args: &InitArgs) -> Result<String, String> {
    Err("spurdyn init is not built yet".into())
}

/// Runs `spurdyn scenarios`.
pub fn scenarios() -> Result<String, String> {
    Err("spurdyn scenarios is not built yet".into())
}
