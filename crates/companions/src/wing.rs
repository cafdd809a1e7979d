//! The solar wing's flexible bending modes: the companion downstream of the
//! drive.
//!
//! The wing's total inertia about the drive axis splits into a rigid part,
//! which moves with the hub and is the drive's load inertia J5, and the
//! modal inertias `m_n` of its bending modes, which are here. Mode `n` is a
//! rotor `phi_n` on a spring and damper to the hub (the base-excitation form
//! of a cantilevered modal model):
//!
//! `phi_n'' = -omega_n^2 (phi_n - theta) - 2 zeta_n omega_n (phi_n' - theta')`
//!
//! and the wing pulls back on the hub with
//!
//! `M = drag + sum_n m_n [omega_n^2 (theta - phi_n) + 2 zeta_n omega_n (theta' - phi_n')]`,
//!
//! a resisting torque like the drive's `load_torque`. `drag` is the constant
//! torque of the wing's bearings and harness, which keeps the gears loaded.
//! The wing takes the hub's motion (angle and speed), never its acceleration:
//! the torque depends on states of both sides, so there is no algebraic loop
//! between the drive and the wing.
//!
//! Between communication points the hub is taken to move at the speed given
//! (angle `theta_k + theta'_k (t - t_k)`). Under that motion the deflection
//! `e_n = phi_n - theta` is a free damped oscillator, so a step is exact: no
//! integration error on this side of the coupling.

use serde::{Deserialize, Serialize};

/// Number of bending modes.
pub const MODES: usize = 3;

/// One bending mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Natural frequency with the hub held (Hz, > 0).
    pub frequency: f64,
    /// Damping ratio (0 <= zeta < 1).
    pub damping: f64,
    /// Modal inertia about the drive axis, the square of the mode's
    /// participation factor (kg m2, >= 0; 0 switches the mode off).
    pub inertia: f64,
    /// Tip displacement per radian of modal deflection (m/rad).
    pub tip_gain: f64,
}

/// The wing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WingParams {
    /// The wing's whole inertia about the drive axis (kg m2): the hub's
    /// rigid part plus the modal inertias.
    pub total_inertia: f64,
    /// The bending modes.
    pub modes: [Mode; MODES],
    /// Constant resisting torque of bearings and harness (N m).
    pub drag_torque: f64,
}

/// The modes' deflections relative to the hub and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WingState {
    /// `e_n = phi_n - theta` (rad).
    pub deflection: [f64; MODES],
    /// `e_n'` (rad/s).
    pub rate: [f64; MODES],
}

impl Mode {
    /// omega_n (rad/s).
    fn omega(&self) -> f64 {
        std::f64::consts::TAU * self.frequency
    }
}

impl WingParams {
    /// Sum of the modal inertias (kg m2).
    pub fn modal_inertia(&self) -> f64 {
        self.modes.iter().map(|m| m.inertia).sum()
    }

    /// The rigid part, which turns with the hub: the drive's load inertia J5.
    pub fn hub_inertia(&self) -> f64 {
        self.total_inertia - self.modal_inertia()
    }

    /// Torque on the hub, resisting (N m).
    pub fn reaction_torque(&self, state: &WingState) -> f64 {
        self.drag_torque
            - self
                .modes
                .iter()
                .zip(state.deflection.iter().zip(&state.rate))
                .map(|(m, (e, v))| {
                    let w = m.omega();
                    m.inertia * (w * w * e + 2.0 * m.damping * w * v)
                })
                .sum::<f64>()
    }

    /// Tip displacement (m).
    pub fn tip_displacement(&self, state: &WingState) -> f64 {
        self.modes
            .iter()
            .zip(&state.deflection)
            .map(|(m, e)| m.tip_gain * e)
            .sum()
    }

    /// `e''` of every mode when the hub accelerates at `hub_acceleration`
    /// (the monolithic system integrates the wing in these coordinates).
    pub fn deflection_acceleration(
        &self,
        state: &WingState,
        hub_acceleration: f64,
    ) -> [f64; MODES] {
        std::array::from_fn(|n| {
            let (m, w) = (&self.modes[n], self.modes[n].omega());
            -w * w * state.deflection[n] - 2.0 * m.damping * w * state.rate[n] - hub_acceleration
        })
    }

    /// Advances `state` by `h` with the hub turning at a constant speed.
    pub fn advance(&self, state: &mut WingState, h: f64) {
        for (n, m) in self.modes.iter().enumerate() {
            let (e, v) = free_decay(m.omega(), m.damping, state.deflection[n], state.rate[n], h);
            state.deflection[n] = e;
            state.rate[n] = v;
        }
    }
}

/// The wing stepped from sampled hub motion (what the wing FMU holds).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampledWing {
    /// Deflections relative to the hub motion assumed over the last step.
    pub state: WingState,
    /// Hub angle that motion reached at the end of the last step (rad).
    hub_angle: f64,
    /// Hub speed held over the last step (rad/s).
    hub_speed: f64,
}

impl SampledWing {
    /// The wing at rest on a hub at `hub_angle`, turning at `hub_speed`
    /// (the modes turn with it, undeflected).
    pub fn new(hub_angle: f64, hub_speed: f64) -> Self {
        Self {
            state: WingState::default(),
            hub_angle,
            hub_speed,
        }
    }

    /// Advances by `h` from a step start where the hub is at `hub_angle`,
    /// turning at `hub_speed`. The modes' absolute angles and speeds are
    /// continuous, so a hub that is not where the last step's motion put it
    /// shifts the deflections by the difference.
    pub fn step(&mut self, wing: &WingParams, h: f64, hub_angle: f64, hub_speed: f64) {
        self.rebase(hub_angle, hub_speed);
        wing.advance(&mut self.state, h);
        self.hub_angle = hub_angle + hub_speed * h;
    }

    /// Deflections relative to a hub at `hub_angle` turning at `hub_speed`.
    pub fn rebase(&mut self, hub_angle: f64, hub_speed: f64) {
        let (da, dv) = (hub_angle - self.hub_angle, hub_speed - self.hub_speed);
        for n in 0..MODES {
            self.state.deflection[n] -= da;
            self.state.rate[n] -= dv;
        }
        self.hub_angle = hub_angle;
        self.hub_speed = hub_speed;
    }
}

/// Displacement and rate after time `t` of `x'' + 2 zeta w x' + w^2 x = 0`
/// from `(x0, v0)`, underdamped (`zeta < 1`).
pub fn free_decay(w: f64, zeta: f64, x0: f64, v0: f64, t: f64) -> (f64, f64) {
    let sigma = zeta * w;
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let (s, c) = (wd * t).sin_cos();
    let decay = (-sigma * t).exp();
    let b = (v0 + sigma * x0) / wd;
    let x = decay * (x0 * c + b * s);
    let v = decay * ((b * wd - sigma * x0) * c - (x0 * wd + sigma * b) * s);
    (x, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    const ONE_MODE: WingParams = WingParams {
        total_inertia: 50.0,
        modes: [
            Mode {
                frequency: 0.8,
                damping: 0.02,
                inertia: 20.0,
                tip_gain: 3.0,
            },
            Mode {
                frequency: 1.0,
                damping: 0.0,
                inertia: 0.0,
                tip_gain: 0.0,
            },
            Mode {
                frequency: 1.0,
                damping: 0.0,
                inertia: 0.0,
                tip_gain: 0.0,
            },
        ],
        drag_torque: 0.05,
    };

    /// Deflection of mode 1 sampled every `h` for `n` steps from `e0`, hub held.
    fn decay(wing: &WingParams, e0: f64, h: f64, n: usize) -> Vec<f64> {
        let mut sampled = SampledWing::new(0.0, 0.0);
        sampled.state.deflection[0] = e0;
        (0..n)
            .map(|_| {
                sampled.step(wing, h, 0.0, 0.0);
                sampled.state.deflection[0]
            })
            .collect()
    }

    #[test]
    fn free_decay_rings_at_the_damped_frequency_and_decays_by_the_log_decrement() {
        let (h, e0) = (1e-4, 1e-3);
        let history = decay(&ONE_MODE, e0, h, 100_000);
        // Upward zero crossings, interpolated: the damped period.
        let crossings: Vec<f64> = history
            .windows(2)
            .enumerate()
            .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
            .map(|(k, w)| (k as f64 + 1.0 + w[0] / (w[0] - w[1])) * h)
            .collect();
        let zeta: f64 = 0.02;
        let wd = TAU * 0.8 * (1.0 - zeta * zeta).sqrt();
        let period = (crossings.last().unwrap() - crossings[0]) / (crossings.len() - 1) as f64;
        assert!((period - TAU / wd).abs() < 1e-6, "{period}");
        // Successive maxima shrink by exp(2 pi zeta / sqrt(1 - zeta^2)).
        let peaks: Vec<f64> = history
            .windows(3)
            .filter(|w| w[1] > w[0] && w[1] > w[2])
            .map(|w| w[1])
            .collect();
        let decrement = (peaks[0] / peaks[5]).ln() / 5.0;
        let expected = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
        assert!(
            (decrement - expected).abs() < 1e-4 * expected,
            "{decrement} vs {expected}"
        );
    }

    #[test]
    fn exact_steps_agree_with_runge_kutta_on_the_modal_equation() {
        let w = TAU * 0.8;
        let zeta = 0.02;
        let (h, e0) = (1e-4, 1e-3);
        let history = decay(&ONE_MODE, e0, h, 20_000);
        let f = |x: f64, v: f64| (v, -w * w * x - 2.0 * zeta * w * v);
        let (mut x, mut v) = (e0, 0.0);
        for exact in &history {
            let k1 = f(x, v);
            let k2 = f(x + 0.5 * h * k1.0, v + 0.5 * h * k1.1);
            let k3 = f(x + 0.5 * h * k2.0, v + 0.5 * h * k2.1);
            let k4 = f(x + h * k3.0, v + h * k3.1);
            x += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            assert!((x - exact).abs() < 1e-12, "{x} vs {exact}");
        }
    }

    #[test]
    fn an_undamped_mode_keeps_its_energy_and_pulls_back_on_the_hub() {
        let mut wing = ONE_MODE;
        wing.modes[0].damping = 0.0;
        let w = TAU * wing.modes[0].frequency;
        let energy = |s: &WingState| s.rate[0].powi(2) + (w * s.deflection[0]).powi(2);
        let mut sampled = SampledWing::new(0.0, 0.0);
        sampled.state.deflection[0] = 1e-3;
        let e_start = energy(&sampled.state);
        for _ in 0..10_000 {
            sampled.step(&wing, 7.3e-4, 0.0, 0.0);
        }
        assert!((energy(&sampled.state) / e_start - 1.0).abs() < 1e-12);
        // A mode deflected ahead of the hub drives it: less resisting torque.
        let ahead = WingState {
            deflection: [1e-3, 0.0, 0.0],
            rate: [0.0; MODES],
        };
        let spring = wing.modes[0].inertia * w * w;
        assert!((wing.reaction_torque(&ahead) - (0.05 - spring * 1e-3)).abs() < 1e-15);
        assert!((wing.tip_displacement(&ahead) - 3e-3).abs() < 1e-18);
        assert_eq!(ONE_MODE.hub_inertia(), 30.0);
    }

    #[test]
    fn a_hub_moving_on_as_predicted_leaves_the_deflections_alone() {
        // Hub at constant speed from the start: the modes turn with it, and
        // a hub that jumps ahead deflects them backwards by the jump.
        let mut sampled = SampledWing::new(1.0, 0.5);
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            sampled.step(&ONE_MODE, 1e-3, 1.0 + 0.5 * t, 0.5);
        }
        // Round-off of angles near 1 rad only (2e-16 a step).
        assert!(sampled.state.deflection[0].abs() < 1e-13 && sampled.state.rate[0].abs() < 1e-13);
        sampled.rebase(1.0 + 0.5 * 0.1 + 1e-4, 0.5);
        assert!((sampled.state.deflection[0] + 1e-4).abs() < 1e-13);
    }
}
