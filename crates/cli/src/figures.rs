//! The figures every run writes beside its files.
//! (Placeholder until the figures land: writes nothing.)

use std::path::Path;

use spurdyn_model::metrics::Metrics;
use spurdyn_model::{DriveParams, Sample};

/// Writes `dir/lte.png`, `dir/spectrum.png` and `dir/mesh.png`.
pub fn write_run_figures(
    _dir: &Path,
    _p: &DriveParams,
    _samples: &[Sample],
    _metrics: &Metrics,
) -> Result<(), String> {
    Ok(())
}
