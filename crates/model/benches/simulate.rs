//! Ten simulated seconds of paper-baseline with both integrators:
//! `cargo bench -p spurdyn-model`. Prints wall time, steps, right-hand-side
//! evaluations, ns per evaluation and how far the two LTE results are apart.
//! A plain harness: one run each is the measurement (criterion's repetitions
//! would take minutes for no better figure).

mod common;

use std::sync::Arc;
use std::time::Instant;

use spurdyn_model::metrics::metrics;
use spurdyn_model::{DriveParams, IntegratorKind, Simulation};
use spurdyn_scenario::Scenario;

fn main() {
    let preset = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .unwrap_or_else(|| "paper-baseline".into());
    let scenario = Scenario::preset(&preset).expect("preset");
    let p = Arc::new(DriveParams::new(scenario.resolve().expect("resolves")));
    println!(
        "{preset}: {} s simulated, output {} Hz",
        p.t_end, p.output_rate
    );
    let mut results = Vec::new();
    for kind in [IntegratorKind::REFERENCE, IntegratorKind::Fast] {
        let start = Instant::now();
        let (samples, stats) =
            common::run(Simulation::new(p.clone(), kind)).expect("the preset integrates");
        let wall = start.elapsed().as_secs_f64();
        let m = metrics(&p, &samples, p.settle, p.t_end, p.output_rate).expect("metrics");
        println!(
            "{:>9}: wall {wall:7.3} s, steps {:>9}, rhs {:>9}, {:6.1} ns/rhs (all-in), LTE p-p {:.5e} rad, RMS {:.5e} rad",
            kind.name(),
            stats.steps,
            stats.rhs_evaluations,
            wall * 1e9 / stats.rhs_evaluations as f64,
            m.lte_pp_rad,
            m.lte_rms_rad
        );
        results.push(m);
    }
    let (r, f) = (&results[0], &results[1]);
    println!(
        "fast vs reference: LTE p-p {:+.3} %, RMS {:+.3} %",
        100.0 * (f.lte_pp_rad / r.lte_pp_rad - 1.0),
        100.0 * (f.lte_rms_rad / r.lte_rms_rad - 1.0)
    );
}
