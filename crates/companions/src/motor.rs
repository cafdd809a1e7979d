//! A DC motor in a current-fed speed loop: the companion upstream of the drive.
//!
//! The controller forms a torque demand from the speed error (PI) plus a
//! feedforward (the profile's acceleration times an inertia, and a constant
//! torque), limits it, and asks the winding for the current `demand / Kt`.
//! The drive electronics applies `u = R i_d + Kt omega` (back-EMF compensated),
//! so the winding `L di/dt = u - R i - Kt omega` reduces to a first-order lag
//! of time constant `L / R` from demanded to actual current. `L = 0` makes the
//! current follow the demand at once.
//!
//! The rotor's inertia is not here: it is the drive's J0, which the motor
//! torque acts on (counting it twice would slow the drive's input). The motor
//! sees the rotor through the measured speed only.
//!
//! Why the gains are small: between communication points the motor holds the
//! measured speed, so its proportional gain is a damper fed with a stale
//! speed. On what turns rigidly with the rotor over a step (rotor, pinions,
//! wheels: 2.24e-6 kg m2 in the paper drive) that diverges once `h kp / J`
//! passes 2 (the drive's own servo gain, `J_red w_c`, would give 70 at 1 ms).
//! Below that the limit is a mode the step cannot resolve: rotor and gears
//! swing at 133 Hz against the output shaft's compliance (1.56 N m/rad at the
//! motor), and a sampled damper feeds it once the step nears half its
//! period. Measured with the defaults: Gauss-Seidel (companions first) holds
//! at 2 ms and diverges at 4 ms (so does kp / 2; with no feedback 8 ms is
//! stable); Jacobi, one step more of delay, holds at 1 ms and diverges from
//! 1.25 ms. The feedforward needs no measurement and does the tracking.

use serde::{Deserialize, Serialize};

use crate::profile::SpeedProfile;

/// Shortest winding time constant `L / R` other than 0 (s): the current lag
/// is integrated in substeps of an eighth of it, so a shorter one would cost
/// millions of substeps per millisecond for a lag nothing can see (use 0).
pub const MIN_TIME_CONSTANT: f64 = 1e-6;

/// The motor and its controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorParams {
    /// Torque constant Kt (N m/A), also the back-EMF constant (V s/rad).
    pub torque_constant: f64,
    /// Winding resistance R (ohm, > 0).
    pub resistance: f64,
    /// Winding inductance L (H): 0, or at least [`MIN_TIME_CONSTANT`] times R.
    pub inductance: f64,
    /// Largest torque the controller demands, either sense (N m, > 0).
    pub torque_limit: f64,
    /// Proportional gain (N m s/rad).
    pub kp: f64,
    /// Integral gain (N m/rad).
    pub ki: f64,
    /// Inertia the acceleration feedforward assumes (kg m2; 0: none).
    pub feedforward_inertia: f64,
    /// Constant torque added to the demand (N m): the load's resisting torque
    /// referred to the motor.
    pub feedforward_torque: f64,
    /// The speed command's source: a profile, or (None) an input.
    pub profile: Option<SpeedProfile>,
}

/// The controller's and the winding's states.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MotorState {
    /// Integral of the speed error (rad).
    pub integral: f64,
    /// Winding current (A).
    pub current: f64,
}

/// What the motor puts out at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorOutput {
    /// Torque on the rotor, Kt i (N m).
    pub torque: f64,
    /// Winding current (A).
    pub current: f64,
    /// Terminal voltage the electronics applies (V).
    pub voltage: f64,
    /// The speed command in use (rad/s).
    pub command: f64,
}

/// The motor's inputs: measured speed and (without a profile) the command.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorInputs {
    /// Motor speed measured on the drive (rad/s).
    pub speed: f64,
    /// Speed command when there is no profile (rad/s).
    pub command: f64,
}

impl MotorParams {
    /// Checks the winding's time constant (the one range that joins two
    /// parameters), naming `inductance`.
    pub fn check_winding(&self) -> Result<(), String> {
        let tau = self.inductance / self.resistance;
        if self.inductance == 0.0 || tau >= MIN_TIME_CONSTANT {
            Ok(())
        } else {
            Err(format!(
                "inductance = {} is out of range: allowed 0, or inductance / resistance >= {MIN_TIME_CONSTANT:e} s (a shorter winding lag is invisible: give 0 and the current follows the demand at once)",
                self.inductance
            ))
        }
    }

    /// The speed command and its rate at `t`.
    fn command(&self, t: f64, inputs: &MotorInputs) -> (f64, f64) {
        match &self.profile {
            Some(profile) => profile.command(t),
            None => (inputs.command, 0.0),
        }
    }

    /// The limited torque demand, and whether the limit holds it against the
    /// speed error (then the integral stops: anti-windup).
    fn demand(&self, t: f64, state: &MotorState, inputs: &MotorInputs) -> (f64, bool) {
        let (command, rate) = self.command(t, inputs);
        let error = command - inputs.speed;
        let raw = self.feedforward_torque
            + self.feedforward_inertia * rate
            + self.kp * error
            + self.ki * state.integral;
        let limited = raw.clamp(-self.torque_limit, self.torque_limit);
        let winding_up = limited != raw && error * raw > 0.0;
        (limited, winding_up)
    }

    /// The state at `t` with no speed integral yet and the current at the
    /// demand: at rest, with the feedforward torque holding the load, the
    /// motor starts in equilibrium.
    pub fn initial_state(&self, t: f64, inputs: &MotorInputs) -> MotorState {
        let zero = MotorState::default();
        MotorState {
            integral: 0.0,
            current: self.demand(t, &zero, inputs).0 / self.torque_constant,
        }
    }

    /// The time derivative of `state` at `t`. With `L = 0` the current is
    /// algebraic (see [`Self::output`]) and its derivative is reported as 0.
    pub fn derivative(&self, t: f64, state: &MotorState, inputs: &MotorInputs) -> MotorState {
        let (command, _) = self.command(t, inputs);
        let (demand, winding_up) = self.demand(t, state, inputs);
        MotorState {
            integral: if winding_up {
                0.0
            } else {
                command - inputs.speed
            },
            current: if self.inductance > 0.0 {
                (demand / self.torque_constant - state.current) * self.resistance / self.inductance
            } else {
                0.0
            },
        }
    }

    /// The outputs at `t`.
    pub fn output(&self, t: f64, state: &MotorState, inputs: &MotorInputs) -> MotorOutput {
        let (demand, _) = self.demand(t, state, inputs);
        let demanded = demand / self.torque_constant;
        let current = if self.inductance > 0.0 {
            state.current
        } else {
            demanded
        };
        MotorOutput {
            torque: self.torque_constant * current,
            current,
            voltage: self.resistance * demanded + self.torque_constant * inputs.speed,
            command: self.command(t, inputs).0,
        }
    }

    /// Advances `state` from `t` to `t + h` with `inputs` held, by classical
    /// Runge-Kutta in equal substeps of at most an eighth of the winding's
    /// time constant (relative error of the current's decay about 3e-7 per
    /// substep) and of 50 us.
    pub fn advance(&self, state: &mut MotorState, t: f64, h: f64, inputs: &MotorInputs) {
        let mut limit: f64 = 5e-5;
        if self.inductance > 0.0 {
            limit = limit.min(0.125 * self.inductance / self.resistance);
        }
        let n = (h / limit).ceil().max(1.0);
        let dt = h / n;
        for k in 0..n as u64 {
            let t0 = t + k as f64 * dt;
            let f = |s: &MotorState, at: f64| self.derivative(at, s, inputs);
            let add = |s: &MotorState, d: &MotorState, c: f64| MotorState {
                integral: s.integral + c * d.integral,
                current: s.current + c * d.current,
            };
            let k1 = f(state, t0);
            let k2 = f(&add(state, &k1, 0.5 * dt), t0 + 0.5 * dt);
            let k3 = f(&add(state, &k2, 0.5 * dt), t0 + 0.5 * dt);
            let k4 = f(&add(state, &k3, dt), t0 + dt);
            state.integral +=
                dt / 6.0 * (k1.integral + 2.0 * k2.integral + 2.0 * k3.integral + k4.integral);
            state.current +=
                dt / 6.0 * (k1.current + 2.0 * k2.current + 2.0 * k3.current + k4.current);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A motor with only the parts a test names.
    fn bare() -> MotorParams {
        MotorParams {
            torque_constant: 0.025,
            resistance: 5.0,
            inductance: 5e-4,
            torque_limit: 1.0,
            kp: 0.0,
            ki: 0.0,
            feedforward_inertia: 0.0,
            feedforward_torque: 0.0,
            profile: None,
        }
    }

    #[test]
    fn the_current_rises_with_the_windings_time_constant() {
        // Proportional control of a held speed error: a constant demand, so
        // i(t) = i_d (1 - exp(-t R / L)).
        let motor = MotorParams { kp: 2e-3, ..bare() };
        let inputs = MotorInputs {
            speed: 0.0,
            command: 3.0,
        };
        let demand = motor.kp * 3.0 / motor.torque_constant;
        let tau = motor.inductance / motor.resistance;
        let mut state = MotorState::default();
        let h = 2.5e-5;
        for k in 1..=40 {
            motor.advance(&mut state, (k - 1) as f64 * h, h, &inputs);
            let exact = demand * (1.0 - (-(k as f64) * h / tau).exp());
            // 8 substeps per time constant: 3e-7 of the decay per substep.
            assert!((state.current - exact).abs() < 1e-6 * demand, "k = {k}");
        }
        let out = motor.output(1.0, &state, &inputs);
        assert!((out.torque - motor.torque_constant * state.current).abs() < 1e-15);
        // The electronics applies R i_d + Kt omega.
        let spinning = MotorInputs {
            speed: 2.0,
            command: 3.0,
        };
        let demand = motor.kp * 1.0 / motor.torque_constant;
        let v = motor.output(0.0, &state, &spinning).voltage;
        assert!((v - (motor.resistance * demand + motor.torque_constant * 2.0)).abs() < 1e-12);
    }

    #[test]
    fn the_pi_loop_on_a_rigid_rotor_answers_a_speed_step_as_a_second_order_system() {
        // J w' = Kp (W - w) + Ki int(W - w), current following the demand
        // (L = 0): w / W = 1 - exp(-s t) (cos(wd t) - s / wd sin(wd t)) with
        // s = Kp / 2J, wd = sqrt(Ki / J - s^2).
        let j = 1e-3;
        let motor = MotorParams {
            kp: 2e-3,
            ki: 0.1,
            inductance: 0.0,
            ..bare()
        };
        let command = 5.0;
        let (sigma, wd) = (
            motor.kp / (2.0 * j),
            (motor.ki / j - (motor.kp / (2.0 * j)).powi(2)).sqrt(),
        );
        // Rotor and controller together by classical Runge-Kutta.
        let rate = |state: &MotorState, speed: f64| {
            let inputs = MotorInputs { speed, command };
            let torque = motor.output(0.0, state, &inputs).torque;
            (motor.derivative(0.0, state, &inputs).integral, torque / j)
        };
        let (mut state, mut speed) = (MotorState::default(), 0.0);
        let h = 1e-4;
        for k in 1..=20_000 {
            let shifted = |d: (f64, f64), c: f64| {
                (
                    MotorState {
                        integral: state.integral + c * d.0,
                        current: 0.0,
                    },
                    speed + c * d.1,
                )
            };
            let k1 = rate(&state, speed);
            let (s2, w2) = shifted(k1, 0.5 * h);
            let k2 = rate(&s2, w2);
            let (s3, w3) = shifted(k2, 0.5 * h);
            let k3 = rate(&s3, w3);
            let (s4, w4) = shifted(k3, h);
            let k4 = rate(&s4, w4);
            state.integral += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            speed += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            let t = k as f64 * h;
            let exact = command
                * (1.0 - (-sigma * t).exp() * ((wd * t).cos() - sigma / wd * (wd * t).sin()));
            assert!(
                (speed - exact).abs() < 1e-9 * command,
                "t = {t}: {speed} vs {exact}"
            );
        }
    }

    #[test]
    fn a_winding_faster_than_a_microsecond_is_refused() {
        assert_eq!(bare().check_winding(), Ok(()));
        assert_eq!(
            MotorParams {
                inductance: 0.0,
                ..bare()
            }
            .check_winding(),
            Ok(())
        );
        let e = MotorParams {
            inductance: 1e-12,
            ..bare()
        }
        .check_winding()
        .unwrap_err();
        assert!(
            e.starts_with("inductance = 0.000000000001 is out of range: allowed 0, or inductance / resistance >= 1e-6 s"),
            "{e}"
        );
    }

    #[test]
    fn the_torque_limit_holds_and_the_integral_stops_winding_up() {
        let motor = MotorParams {
            kp: 1.0,
            ki: 10.0,
            torque_limit: 0.1,
            ..bare()
        };
        let inputs = MotorInputs {
            speed: 0.0,
            command: 100.0,
        };
        let mut state = MotorState::default();
        motor.advance(&mut state, 0.0, 0.05, &inputs);
        assert_eq!(state.integral, 0.0);
        let out = motor.output(0.05, &state, &inputs);
        assert!((out.torque - 0.1).abs() < 1e-9, "{}", out.torque);
        // Leaving the limit, the integral runs again.
        let slow = MotorInputs {
            speed: 0.0,
            command: 0.01,
        };
        assert!(motor.derivative(0.0, &state, &slow).integral > 0.0);
    }

    #[test]
    fn the_initial_state_holds_the_feedforward_torque_at_rest() {
        let motor = MotorParams {
            kp: 1e-3,
            ki: 1e-4,
            feedforward_torque: 5e-4,
            ..bare()
        };
        let inputs = MotorInputs::default();
        let state = motor.initial_state(0.0, &inputs);
        let d = motor.derivative(0.0, &state, &inputs);
        assert_eq!((d.integral, d.current), (0.0, 0.0));
        assert!((motor.output(0.0, &state, &inputs).torque - 5e-4).abs() < 1e-18);
    }
}
