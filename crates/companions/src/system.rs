//! The drive with its motor and its wing as one ODE: the reference the
//! co-simulation must converge to.
//!
//! The drive's equations are the model crate's (`DriveParams::derivative`,
//! torque drive, external load); the motor's torque and the wing's reaction
//! are its inputs at every evaluation instead of once per communication step.
//! The wing is integrated in deflections relative to the hub, driven by the
//! hub's acceleration from the same evaluation (the drive's load
//! acceleration does not depend on the wing's accelerations, so there is no
//! loop). Time is a state (`t' = 1`) so the motor's speed profile enters an
//! autonomous system. The reference integrator (Dormand-Prince with branch
//! location) advances it.

use std::sync::Arc;

use spurdyn_model::integrator::dopri5::Dopri5;
use spurdyn_model::integrator::{Dynamics, IntegrationError};
use spurdyn_model::layout::{Q, THETA0, rate};
use spurdyn_model::mesh::Branch;
use spurdyn_model::params::{Drive, Load};
use spurdyn_model::simulation::sample_of;
use spurdyn_model::system::integration::drive_part;
use spurdyn_model::{DriveParams, Inputs, STATES, State};

use crate::motor::{MotorInputs, MotorParams, MotorState};
use crate::wing::{MODES, WingParams, WingState};

/// Motor integral, then current.
const MOTOR: usize = STATES;
/// Wing deflections, then their rates.
const WING: usize = MOTOR + 2;
/// Number of states (time is the integrators' own, not a state).
pub const COUPLED_STATES: usize = WING + 2 * MODES;

/// A coupled state vector.
pub type CoupledState = [f64; COUPLED_STATES];

/// The three models in one.
#[derive(Debug, Clone)]
pub struct Coupled {
    /// The drive (torque drive, external load).
    pub drive: Arc<DriveParams>,
    /// The motor.
    pub motor: MotorParams,
    /// The wing.
    pub wing: WingParams,
}

/// What the coupled system puts out at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledSample {
    /// Time (s).
    pub t: f64,
    /// Motor speed (rad/s).
    pub motor_speed: f64,
    /// The motor's speed command (rad/s).
    pub speed_reference: f64,
    /// Motor torque (N m).
    pub motor_torque: f64,
    /// Winding current (A).
    pub current: f64,
    /// Load (hub) angle (rad).
    pub load_angle: f64,
    /// Load speed (rad/s).
    pub load_speed: f64,
    /// Load transmission error (rad).
    pub lte: f64,
    /// Wing reaction torque on the hub (N m).
    pub reaction_torque: f64,
    /// Wing tip displacement (m).
    pub tip_displacement: f64,
}

impl Coupled {
    /// Couples `drive` (which must take its motor torque and its load torque
    /// as inputs) to `motor` and `wing`.
    pub fn new(
        drive: Arc<DriveParams>,
        motor: MotorParams,
        wing: WingParams,
    ) -> Result<Self, String> {
        if !matches!(drive.drive, Drive::Torque { .. }) {
            return Err(
                "the coupled drive needs drive.kind = \"torque\" (the motor gives the torque)"
                    .into(),
            );
        }
        if drive.load != Load::External {
            return Err(
                "the coupled drive needs load.torque.kind = \"external\" (the wing gives the load)"
                    .into(),
            );
        }
        Ok(Self { drive, motor, wing })
    }

    fn parts(y: &CoupledState) -> (MotorState, WingState) {
        (
            MotorState {
                integral: y[MOTOR],
                current: y[MOTOR + 1],
            },
            WingState {
                deflection: std::array::from_fn(|n| y[WING + n]),
                rate: std::array::from_fn(|n| y[WING + MODES + n]),
            },
        )
    }

    /// The drive's inputs and the motor's at `y` (speed command `command`
    /// when the motor has no profile).
    fn inputs(
        &self,
        t: f64,
        y: &CoupledState,
        (motor, wing): &(MotorState, WingState),
        command: f64,
    ) -> (Inputs, MotorInputs) {
        let motor_inputs = MotorInputs {
            speed: y[rate(THETA0)],
            command,
        };
        let torque = self.motor.output(t, motor, &motor_inputs).torque;
        let drive_inputs = Inputs {
            motor_torque: torque,
            load_torque: self.wing.reaction_torque(wing),
            omega_ref: 0.0,
        };
        (drive_inputs, motor_inputs)
    }

    /// The start at `t`: the drive at rest in static equilibrium under the
    /// wing's drag, the motor holding it, the wing undeflected.
    pub fn initial_state(&self, t: f64, command: f64) -> CoupledState {
        let drive = self.drive.initial_state(t, 0.0, 0.0, self.wing.drag_torque);
        let mut y = [0.0; COUPLED_STATES];
        y[..STATES].copy_from_slice(&drive);
        let motor_inputs = MotorInputs {
            speed: 0.0,
            command,
        };
        let motor = self.motor.initial_state(t, &motor_inputs);
        y[MOTOR] = motor.integral;
        y[MOTOR + 1] = motor.current;
        y
    }

    /// The outputs at `(t, y)`.
    pub fn sample(&self, t: f64, y: &CoupledState, command: f64) -> CoupledSample {
        let parts = Self::parts(y);
        let (drive_inputs, motor_inputs) = self.inputs(t, y, &parts, command);
        let (motor, wing) = parts;
        let s = sample_of(&self.drive, t, drive_part(y), &drive_inputs);
        let out = self.motor.output(t, &motor, &motor_inputs);
        CoupledSample {
            t,
            motor_speed: s.omega0_rad_s,
            speed_reference: out.command,
            motor_torque: out.torque,
            current: out.current,
            load_angle: s.theta5_rad,
            load_speed: s.omega5_rad_s,
            lte: s.lte_rad,
            reaction_torque: drive_inputs.load_torque,
            tip_displacement: self.wing.tip_displacement(&wing),
        }
    }
}

impl Dynamics<COUPLED_STATES> for Coupled {
    /// The speed command (used when the motor has no profile).
    type Inputs = f64;
    /// The coupled models are smooth: the drive's meshes are where it switches.
    type Switching = DriveParams;

    fn switching(&self) -> &DriveParams {
        &self.drive
    }

    fn derivative(&self, t: f64, y: &CoupledState, command: &f64, dy: &mut CoupledState) {
        let parts = Self::parts(y);
        let (drive_inputs, motor_inputs) = self.inputs(t, y, &parts, *command);
        let mut drive_rate: State = [0.0; STATES];
        self.drive
            .derivative(t, drive_part(y), &drive_inputs, &mut drive_rate);
        dy[..STATES].copy_from_slice(&drive_rate);
        let i = self.drive.ratios[2];
        let hub_acceleration = drive_rate[rate(THETA0)] / i + drive_rate[rate(Q[4])];
        let (motor, wing) = parts;
        let motor_rate = self.motor.derivative(t, &motor, &motor_inputs);
        dy[MOTOR] = motor_rate.integral;
        dy[MOTOR + 1] = motor_rate.current;
        let wing_acceleration = self.wing.deflection_acceleration(&wing, hub_acceleration);
        for n in 0..MODES {
            dy[WING + n] = wing.rate[n];
            dy[WING + MODES + n] = wing_acceleration[n];
        }
    }

    fn absolute_tolerances(&self) -> CoupledState {
        let mut atol = [0.0; COUPLED_STATES];
        atol[..STATES].copy_from_slice(&Dynamics::absolute_tolerances(self.drive.as_ref()));
        atol[MOTOR] = 4e-10; // speed integral, rad
        atol[MOTOR + 1] = 1e-10; // current, A
        atol[WING..WING + MODES].fill(4e-12); // deflections, rad
        atol[WING + MODES..].fill(4e-10); // deflection rates, rad/s
        atol
    }
}

/// A run of the coupled system by the reference integrator.
#[derive(Debug, Clone)]
pub struct Monolithic {
    system: Coupled,
    integrator: Dopri5<COUPLED_STATES, f64, [Branch; 2]>,
}

impl Monolithic {
    /// Starts `system` at `t` (see [`Coupled::initial_state`]) with the speed
    /// command `command` held; `tolerance_scale` multiplies the tolerances.
    pub fn new(system: Coupled, t: f64, command: f64, tolerance_scale: f64) -> Self {
        let y = system.initial_state(t, command);
        let integrator = Dopri5::new(&system, t, y, command, tolerance_scale);
        Self { system, integrator }
    }

    /// Advances to `t` with the speed command `command`.
    pub fn advance_to(&mut self, t: f64, command: f64) -> Result<(), IntegrationError> {
        self.integrator.advance_to(&self.system, t, command)
    }

    /// The outputs now, `command` being the held speed command.
    pub fn sample(&self, command: f64) -> CoupledSample {
        self.system
            .sample(self.integrator.t, &self.integrator.y, command)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::defaults::{MOTOR, WING, drive};
    use spurdyn_scenario::Scenario;

    fn coupled() -> Coupled {
        Coupled::new(drive(&WING).unwrap(), MOTOR, WING).unwrap()
    }

    #[test]
    fn the_start_is_an_equilibrium() {
        // Before the profile starts nothing moves: the feedforward torque
        // holds the drag through the drive's static deflections.
        let system = coupled();
        let mut run = Monolithic::new(system, 0.0, 0.0, 1.0);
        let start = run.sample(0.0);
        run.advance_to(0.15, 0.0).unwrap();
        let later = run.sample(0.0);
        assert!(later.motor_speed.abs() < 1e-6, "{}", later.motor_speed);
        assert!((later.lte - start.lte).abs() < 1e-9);
        assert!(later.tip_displacement.abs() < 1e-12);
        assert_eq!(later.t, 0.15);
        // The drag referred to the motor is the feedforward torque.
        let i = run.system.drive.ratios[2];
        assert!((MOTOR.feedforward_torque - WING.drag_torque / i).abs() < 1e-15);
    }

    #[test]
    fn the_feedforward_inertia_is_the_system_reflected_to_the_motor() {
        // J0 + J1 + (J2 + J3)/i1^2 + (J4 + hub + modes)/i^2: the drive's
        // reflected inertia with the wing's modal inertias added.
        let system = coupled();
        let i = system.drive.ratios[2];
        let reflected = system.drive.reflected_inertia + WING.modal_inertia() / (i * i);
        assert!(
            (MOTOR.feedforward_inertia / reflected - 1.0).abs() < 0.01,
            "{reflected}"
        );
    }

    #[test]
    fn a_drive_that_makes_its_own_torque_is_refused() {
        let drive = Arc::new(DriveParams::new(
            Scenario::preset("paper-baseline")
                .unwrap()
                .resolve()
                .unwrap(),
        ));
        let e = Coupled::new(drive, MOTOR, WING).unwrap_err();
        assert!(e.contains("drive.kind"), "{e}");
    }
}
