//! Static transmission error: the same force laws with inertia and damping
//! removed, solved as an equilibrium at each input position.
//!
//! The gear train is statically determinate: the load torque fixes every shaft
//! torque and mesh force (`T3 = M5`, `F2 = T3/rb4`, `T2 = rb3 F2`, `F1 = T2/rb2`,
//! `T1 = rb1 F1`), the bearings yield `F/k`, and each mesh's approach follows from
//! its (piecewise-linear, monotone) spring law at the deflected position. Walking
//! the chain from the motor to the load gives every coordinate without iteration.
//! With zero load the result is the kinematic transmission error of the errors
//! alone, at the drive-flank contact limit.

use serde::Serialize;

use crate::layout::{ALONG, Q, SERVO, STATES, THETA0, rate};
use crate::params::DriveParams;
use crate::system::State;

/// Static equilibrium at one input position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StaticPoint {
    /// Input angle (rad).
    #[serde(rename = "theta0_rad")]
    pub theta0: f64,
    /// Relative rotations q1..q5 (rad).
    #[serde(rename = "q_rad")]
    pub q: [f64; 5],
    /// Bearing translations y1..y4 along the lines of action (m).
    #[serde(rename = "y_m")]
    pub y: [f64; 4],
    /// Mesh forces (N).
    #[serde(rename = "forces_n")]
    pub forces: [f64; 2],
    /// Mesh approaches (m).
    #[serde(rename = "approach_m")]
    pub approach: [f64; 2],
    /// Shaft torques T1..T3 (N m).
    #[serde(rename = "shaft_torques_nm")]
    pub torques: [f64; 3],
}

impl StaticPoint {
    /// Load transmission error theta5 - theta0 / i (rad).
    pub fn lte(&self) -> f64 {
        self.q[4]
    }
}

impl DriveParams {
    /// The equilibrium at input angle `theta0` under load torque `load_torque`.
    pub fn static_equilibrium(&self, theta0: f64, load_torque: f64) -> StaticPoint {
        let rb = &self.base_radius;
        let k = self.shafts.map(|s| s.stiffness);
        let kb = self.bearings.map(|b| b.stiffness);
        let t3 = load_torque;
        let f2 = t3 / rb[3];
        let t2 = rb[2] * f2;
        let f1 = t2 / rb[1];
        let t1 = rb[0] * f1;
        let y = [-f1 / kb[0], f1 / kb[1], -f2 / kb[2], f2 / kb[3]];
        let q1 = -t1 / k[0];
        let d1 = self.meshes[0].static_approach(self.meshes[0].map.position_offset(theta0, q1), f1);
        let q2 = (rb[0] * q1 + y[0] - y[1] - d1) / rb[1];
        let q3 = q2 - t2 / k[1];
        let d2 = self.meshes[1].static_approach(
            self.meshes[1]
                .map
                .position_offset(theta0 / self.ratios[0], q3),
            f2,
        );
        let q4 = (rb[2] * q3 + y[2] - y[3] - d2) / rb[3];
        let q5 = q4 - t3 / k[2];
        StaticPoint {
            theta0,
            q: [q1, q2, q3, q4, q5],
            y,
            forces: [f1, f2],
            approach: [d1, d2],
            torques: [t1, t2, t3],
        }
    }

    /// The state of quasi-static equilibrium at `theta0` under the load law,
    /// every body turning at the speed `omega` of the input: the start of a run.
    pub fn initial_state(&self, theta0: f64, omega: f64, external_load: f64) -> State {
        let p = self.static_equilibrium(theta0, self.load.torque(theta0, external_load));
        let mut y = [0.0; STATES];
        y[THETA0] = theta0;
        for (&i, &q) in Q.iter().zip(&p.q) {
            y[i] = q;
        }
        for (&i, &along) in ALONG.iter().zip(&p.y) {
            y[i] = along;
        }
        y[rate(THETA0)] = omega;
        if let crate::params::Drive::SpeedServo { ki, .. } = self.drive {
            // The integral state that makes the servo torque balance the load.
            if ki > 0.0 {
                y[SERVO] = p.torques[0] / ki;
            }
        }
        y
    }
}
