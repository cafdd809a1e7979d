//! What the benches share: one run of a drive over its whole time at its
//! output rate.

use spurdyn_model::integrator::{IntegrationError, Stats};
use spurdyn_model::{Sample, Simulation};

/// The samples of `sim`'s drive `p` at t = 0, 1 / rate, ..., t_end
/// (`p.output_rate`, `p.t_end`), and the integrator's counters at the end.
pub fn run(mut sim: Simulation) -> Result<(Vec<Sample>, Stats), IntegrationError> {
    let p = sim.shared_params();
    let n = (p.t_end * p.output_rate).round() as usize;
    let mut samples = Vec::with_capacity(n + 1);
    for k in 0..=n {
        sim.advance_to(k as f64 / p.output_rate)?;
        samples.push(sim.sample());
    }
    Ok((samples, sim.stats()))
}
