//! The plain models co-simulated by the Gauss-Seidel scheme of the example
//! (motor and wing first, from the drive's motion at the step's start, then
//! the drive under their new torques) converge to the monolithic system as
//! the communication step shrinks.
//!
//! The comparison window is the ramp up, while the motor keeps the flanks
//! loaded. Once the wing's ringing reverses the mesh force (in the hold and
//! after the stop) the gears rattle in their backlash and the response
//! depends on every perturbation: there two monolithic runs at tolerances a
//! factor 10 apart already differ by about 7e-6 rad of LTE, so pointwise
//! agreement says nothing about the coupling.

use std::sync::Arc;

use spurdyn_companions::defaults::{MOTOR, PROFILE, WING, drive_edits};
use spurdyn_companions::motor::MotorInputs;
use spurdyn_companions::system::{Coupled, CoupledSample, Monolithic};
use spurdyn_companions::wing::SampledWing;
use spurdyn_model::{DriveParams, Inputs, IntegratorKind, Simulation};
use spurdyn_scenario::{Edit, Scenario};

/// (LTE, tip displacement) at every communication point of step `h` up to `stop`.
fn cosimulate(params: &Arc<DriveParams>, h: f64, stop: f64) -> Vec<(f64, f64)> {
    let mut motor_inputs = MotorInputs::default();
    let mut motor = MOTOR.initial_state(0.0, &motor_inputs);
    let mut inputs = Inputs {
        motor_torque: MOTOR.output(0.0, &motor, &motor_inputs).torque,
        load_torque: WING.drag_torque,
        omega_ref: 0.0,
    };
    let mut drive =
        Simulation::at_equilibrium(Arc::clone(params), IntegratorKind::REFERENCE, 0.0, inputs);
    let mut s = drive.sample();
    let mut wing = SampledWing::new(s.theta5_rad, s.omega5_rad_s);
    let mut out = vec![(s.lte_rad, 0.0)];
    for k in 0..(stop / h).round() as u64 {
        let t = k as f64 * h;
        motor_inputs.speed = s.omega0_rad_s;
        MOTOR.advance(&mut motor, t, h, &motor_inputs);
        wing.step(&WING, h, s.theta5_rad, s.omega5_rad_s);
        inputs.motor_torque = MOTOR.output(t + h, &motor, &motor_inputs).torque;
        inputs.load_torque = WING.reaction_torque(&wing.state);
        drive.set_inputs(inputs);
        drive.advance_to(t + h).unwrap();
        s = drive.sample();
        out.push((s.lte_rad, WING.tip_displacement(&wing.state)));
    }
    out
}

fn peak_to_peak(values: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    hi - lo
}

#[test]
fn cosimulation_converges_to_the_monolithic_system_at_first_order() {
    // Measured on the drive with Sainsot's foundation term. On the default fe
    // term the LTE converges as here (orders 1.19 and 1.16) but the tip's error
    // stops falling at 0.04 % of its p-p between 5e-4 and 2.5e-4 s (order
    // 0.21): a floor of another origin, not yet traced.
    let mut edits = drive_edits(&WING);
    edits.push(Edit::new("mesh.foundation", "sainsot"));
    let params = Arc::new(DriveParams::new(
        Scenario::load("paper-baseline", &edits)
            .and_then(|scenario| scenario.resolve())
            .unwrap(),
    ));
    let stop = PROFILE.start + PROFILE.ramp;
    let finest = 2.5e-4;
    let mut monolithic = Monolithic::new(
        Coupled::new(Arc::clone(&params), MOTOR, WING).unwrap(),
        0.0,
        0.0,
        1.0,
    );
    let reference: Vec<CoupledSample> = (0..=(stop / finest).round() as u64)
        .map(|k| {
            monolithic.advance_to(k as f64 * finest, 0.0).unwrap();
            monolithic.sample(0.0)
        })
        .collect();
    let lte_pp = peak_to_peak(reference.iter().map(|r| r.lte));
    let tip_pp = peak_to_peak(reference.iter().map(|r| r.tip_displacement));
    // Largest error over the window, relative to the reference's p-p.
    let errors: Vec<(f64, f64)> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&h| {
            let stride = (h / finest).round() as usize;
            let run = cosimulate(&params, h, stop);
            let (mut lte, mut tip) = (0.0f64, 0.0f64);
            for (k, &(l, t)) in run.iter().enumerate() {
                let r = &reference[k * stride];
                lte = lte.max((l - r.lte).abs());
                tip = tip.max((t - r.tip_displacement).abs());
            }
            println!(
                "h = {h:e} s: LTE error {lte:.3e} rad ({:.2} % of p-p), tip error {tip:.3e} m ({:.2} %)",
                100.0 * lte / lte_pp,
                100.0 * tip / tip_pp
            );
            (lte / lte_pp, tip / tip_pp)
        })
        .collect();
    // At the default 1 ms step (measured 4.9 % and 0.21 %).
    assert!(errors[0].0 < 0.1 && errors[0].1 < 0.005, "{errors:?}");
    // Each halving: first order, roughly (measured 1.2 and 1.4 for the LTE,
    // 1.4 and 2.0 for the tip).
    for pair in errors.windows(2) {
        let orders = (
            (pair[0].0 / pair[1].0).log2(),
            (pair[0].1 / pair[1].1).log2(),
        );
        println!("observed orders: LTE {:.2}, tip {:.2}", orders.0, orders.1);
        assert!(orders.0 > 0.5 && orders.1 > 0.5, "{orders:?}");
    }
}
