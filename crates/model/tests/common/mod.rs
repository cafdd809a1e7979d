//! Scenario helpers for the model tests.
#![allow(dead_code)]

use std::sync::Arc;

use spurdyn_model::{DriveParams, Inputs, IntegratorKind, STATES, Simulation};
use spurdyn_scenario::{Edit, Scenario};

/// Overrides that make the drive ideal: no errors, constant stiffness.
pub const IDEAL: &[&str] = &[
    "gear1.enable_profile_error=false",
    "gear2.enable_profile_error=false",
    "gear3.enable_profile_error=false",
    "gear4.enable_profile_error=false",
    "gear1.enable_index_error=false",
    "gear2.enable_index_error=false",
    "gear3.enable_index_error=false",
    "gear4.enable_index_error=false",
    "mesh.stiffness_model=constant",
];

/// Everything that dissipates or drives, switched off: no damping anywhere,
/// no motor or load torque.
pub const FREE: &[&str] = &[
    "mesh.damping_ratio=0",
    "shafts.input.damping_ratio=0",
    "shafts.mid.damping_ratio=0",
    "shafts.output.damping_ratio=0",
    "bearings.damping_ratio=0",
    "drive={kind=\"torque\",torque_nm=0.0}",
    "load.torque={kind=\"constant\",torque_nm=0.0}",
];

/// No backlash on either pair.
pub const NO_BACKLASH: &[&str] = &["pair1.normal_backlash_um=0", "pair2.normal_backlash_um=0"];

/// Parameters of `preset` with the override lists applied.
pub fn params(preset: &str, sets: &[&[&str]]) -> Arc<DriveParams> {
    let edits: Vec<Edit> = sets
        .iter()
        .flat_map(|s| s.iter().map(|v| Edit::parse(v).unwrap()))
        .collect();
    let scenario = Scenario::load(preset, &edits).unwrap();
    Arc::new(DriveParams::new(scenario.resolve().unwrap()))
}

/// A run of `p` from state `y` at t = 0 under a constant motor torque
/// `motor_torque` and no load or speed reference, by the reference integrator
/// at `tolerance_scale` of its tolerances: a drive released from a chosen
/// state.
pub fn released(
    p: &Arc<DriveParams>,
    y: [f64; STATES],
    motor_torque: f64,
    tolerance_scale: f64,
) -> Simulation {
    let inputs = Inputs {
        motor_torque,
        load_torque: 0.0,
        omega_ref: 0.0,
    };
    Simulation::from_state(
        p.clone(),
        0.0,
        y,
        inputs,
        IntegratorKind::Reference { tolerance_scale },
    )
}
