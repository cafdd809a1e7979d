//! The default companions: a motor and a wing for the paper's drive, and the
//! drive set up to run between them.
//!
//! The wing: 50 kg m2 about the drive axis in all (the paper preset's load inertia),
//! of which three cantilever bending modes carry 20, 4 and 1 kg m2 at 0.8,
//! 4.5 and 12 Hz with 2 % damping; the 25 kg m2 left turn rigidly with the
//! hub and are the drive's J5. The bearings and harness resist with the
//! paper's 0.05 N m.
//!
//! The motor: a small brushed DC motor (Kt 0.025 N m/A, 5 ohm, 0.5 mH: a
//! 0.1 ms winding) limited to 0.1 N m, in a speed loop with acceleration and
//! drag feedforward. The feedforward inertia is the drive + wing inertia
//! reflected to the motor; the PI gains are sized for a 1 ms communication
//! step (see [`crate::motor`]).

use std::f64::consts::TAU;
use std::sync::Arc;

use spurdyn_model::DriveParams;
use spurdyn_scenario::{Edit, Scenario, Value};

use crate::motor::MotorParams;
use crate::profile::SpeedProfile;
use crate::wing::{Mode, WingParams};

/// The default wing.
pub const WING: WingParams = WingParams {
    total_inertia: 50.0,
    modes: [
        Mode {
            frequency: 0.8,
            damping: 0.02,
            inertia: 20.0,
            tip_gain: 3.0,
        },
        Mode {
            frequency: 4.5,
            damping: 0.02,
            inertia: 4.0,
            tip_gain: 1.0,
        },
        Mode {
            frequency: 12.0,
            damping: 0.02,
            inertia: 1.0,
            tip_gain: 0.5,
        },
    ],
    drag_torque: 0.05,
};

/// The default manoeuvre: 1 rev/s at the motor after a 2 s ramp from 0.2 s,
/// held 1 s, then a 2 s ramp to rest at 5.2 s. Ramps of 1 s (about one
/// period of the wing's first mode against the hub) left the wing ringing
/// at +-4 N m on the hub; 2 s ramps leave about +-0.3 N m.
pub const PROFILE: SpeedProfile = SpeedProfile {
    speed: TAU,
    start: 0.2,
    ramp: 2.0,
    hold: 1.0,
};

/// The default motor (with [`PROFILE`]).
pub const MOTOR: MotorParams = MotorParams {
    torque_constant: 0.025,
    resistance: 5.0,
    inductance: 5e-4,
    torque_limit: 0.1,
    kp: 1e-3,
    ki: 1e-4,
    feedforward_inertia: 5.0e-3,
    feedforward_torque: 5e-4,
    profile: Some(PROFILE),
};

/// The scenario edits (over `paper-baseline`) that make the drive take its
/// motor torque and its load from the companions, with the wing's hub as its
/// load inertia.
pub fn drive_edits(wing: &WingParams) -> Vec<Edit> {
    let origin = "the companions' drive";
    vec![
        Edit::new("drive", Value::kind("torque", &[("torque_nm", 0.0.into())])).by(origin),
        Edit::new("load.torque", Value::kind("external", &[])).by(origin),
        Edit::new("load.inertia_kg_m2", wing.hub_inertia()).by(origin),
    ]
}

/// The paper drive resolved with [`drive_edits`] for `wing`: the drive
/// between the companions.
pub fn drive(wing: &WingParams) -> Result<Arc<DriveParams>, String> {
    Scenario::load("paper-baseline", &drive_edits(wing))
        .and_then(|scenario| scenario.resolve())
        .map(|resolved| Arc::new(DriveParams::new(resolved)))
        .map_err(|e| e.to_string())
}
