//! Dormand-Prince 5(4) with dense output and branch-change location: the
//! reference integrator.
//!
//! Each accepted step is checked for a change of the force law's branch (a slot
//! crossing a ramp end, a tooth pair touching or leaving a flank). When one
//! happened, the first change is found by bisection on the dense output to
//! [`super::EVENT_RESOLUTION`] and the step is redone to end just past it, so no step
//! straddles a discontinuity of the right-hand side (the per-pair damping jumps
//! when a slot starts pressing). Steps are also cut to land exactly on every
//! requested time, which makes a run split at any such time identical, bit for
//! bit, to the unsplit run.

use serde::{Deserialize, Serialize};
use serde_with::serde_as;

use super::{Dynamics, IntegrationError, Stats, Switching, Track};

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Shampine's dense output (fourth-order continuous extension).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Relative tolerance before scaling. Halving every tolerance changes the paper
/// runs' LTE peak-to-peak over a 1 s window by 0.05 % (BENCHMARKS.md); over
/// longer runs the rattling response is sensitive to any perturbation and no
/// tolerance makes the 10 s peak-to-peak reproducible beyond about 0.5 %.
const RELATIVE_TOLERANCE: f64 = 4e-7;

/// The stages of one step, kept for the dense output.
struct Step<const N: usize> {
    h: f64,
    k: [[f64; N]; 7],
    y_new: [f64; N],
    error: f64,
}

/// Integrator state: everything needed to continue bit-exactly. `N` states
/// of a system with inputs `I` and branches `B` (by default the drive's).
#[serde_as]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(
    serialize = "I: Serialize, B: Serialize",
    deserialize = "I: Deserialize<'de>, B: serde::de::DeserializeOwned"
))]
pub struct Dopri5<const N: usize, I, B> {
    /// Current time (s).
    pub t: f64,
    /// Current state.
    #[serde_as(as = "[_; N]")]
    pub y: [f64; N],
    /// Derivative at (t, y) under `inputs` (first-same-as-last).
    #[serde_as(as = "[_; N]")]
    k1: [f64; N],
    /// Inputs `k1` was computed with.
    inputs: I,
    /// Step the controller proposes next (s).
    h: f64,
    /// Previous accepted error norm, for the PI controller.
    error_old: f64,
    /// Absolute tolerance of each state (scaled).
    #[serde_as(as = "[_; N]")]
    atol: [f64; N],
    /// Relative tolerance (scaled).
    rtol: f64,
    /// Branch, contact and counters at (t, y).
    track: Track<B>,
}

impl<const N: usize, I: Copy + PartialEq, B: Copy + PartialEq> Dopri5<N, I, B> {
    /// Checks a restored integrator against `system`: finite numbers, a
    /// positive step and tolerances, and the stored derivative the system's.
    pub fn check<S>(&self, system: &S) -> Result<(), String>
    where
        S: Dynamics<N, Inputs = I>,
    {
        super::finite("t", [&self.t])?;
        super::finite("y", &self.y)?;
        self.track.check(self.t)?;
        super::finite("k1", &self.k1)?;
        super::finite("atol", &self.atol)?;
        let positive = [self.h, self.rtol];
        if !(positive.iter().all(|v| v.is_finite() && *v > 0.0) && self.error_old.is_finite()) {
            return Err("step, relative tolerance or error norm out of range".into());
        }
        if self.atol.iter().any(|a| *a <= 0.0) {
            return Err("an absolute tolerance is not positive".into());
        }
        // Every tolerance is the system's times one scale (`new`).
        let scale = self.rtol / RELATIVE_TOLERANCE;
        let scaled = system.absolute_tolerances().map(|a| a * scale);
        if self
            .atol
            .iter()
            .zip(&scaled)
            .any(|(a, b)| (a - b).abs() > 1e-12 * b.abs())
        {
            return Err(
                "the absolute tolerances are not the system's at the relative one's scale".into(),
            );
        }
        let mut fresh = [0.0; N];
        system.derivative(self.t, &self.y, &self.inputs, &mut fresh);
        super::same_derivative(&self.k1, &fresh)
    }

    /// Starts `system` at `(t, y)`; `tolerance_scale` multiplies every tolerance.
    pub fn new<S>(system: &S, t: f64, y: [f64; N], inputs: I, tolerance_scale: f64) -> Self
    where
        S: Dynamics<N, Inputs = I>,
        S::Switching: Switching<N, Branch = B>,
    {
        let mut k1 = [0.0; N];
        system.derivative(t, &y, &inputs, &mut k1);
        Self {
            t,
            y,
            k1,
            inputs,
            h: 1e-7,
            error_old: 1e-4,
            atol: system.absolute_tolerances().map(|a| a * tolerance_scale),
            rtol: RELATIVE_TOLERANCE * tolerance_scale,
            track: Track::new(system.switching(), t, &y),
        }
    }

    /// Counters so far.
    pub fn stats(&self) -> Stats {
        self.track.stats
    }

    fn error_norm(&self, y: &[f64; N], y_new: &[f64; N], err: &[f64; N]) -> f64 {
        let sum: f64 = (0..N)
            .map(|i| {
                let scale = self.atol[i] + self.rtol * y[i].abs().max(y_new[i].abs());
                let e = err[i] / scale;
                e * e
            })
            .sum();
        (sum / N as f64).sqrt()
    }

    /// One trial step of size `h` from the current point.
    fn trial<S: Dynamics<N, Inputs = I>>(&mut self, system: &S, h: f64) -> Step<N> {
        let y = &self.y;
        let mut k = [[0.0; N]; 7];
        k[0] = self.k1;
        let mut stage = [0.0; N];
        // Stage rows of the tableau and their nodes.
        let nodes = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];
        let rows: [&[f64]; 5] = [
            &[A21],
            &[A31, A32],
            &[A41, A42, A43],
            &[A51, A52, A53, A54],
            &[A61, A62, A63, A64, A65],
        ];
        let mut slope = [0.0; N];
        for (s, a) in rows.iter().enumerate() {
            for i in 0..N {
                let mut acc = 0.0;
                for (j, aj) in a.iter().enumerate() {
                    acc += aj * k[j][i];
                }
                stage[i] = y[i] + h * acc;
            }
            system.derivative(self.t + nodes[s] * h, &stage, &self.inputs, &mut slope);
            k[s + 1] = slope;
        }
        let mut y_new = [0.0; N];
        for i in 0..N {
            y_new[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        system.derivative(self.t + h, &y_new, &self.inputs, &mut slope);
        k[6] = slope;
        self.track.stats.rhs_evaluations += 6;
        let mut err = [0.0; N];
        for i in 0..N {
            err[i] = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
        }
        let error = self.error_norm(y, &y_new, &err);
        Step { h, k, y_new, error }
    }

    /// The dense output of `step` at fraction `theta` of it.
    fn dense(&self, step: &Step<N>, theta: f64) -> [f64; N] {
        let (h, k, y0, y1) = (step.h, &step.k, &self.y, &step.y_new);
        let theta1 = 1.0 - theta;
        let mut out = [0.0; N];
        for i in 0..N {
            let diff = y1[i] - y0[i];
            let bspl = h * k[0][i] - diff;
            let r5 = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
            out[i] = y0[i]
                + theta
                    * (diff + theta1 * (bspl + theta * (diff - h * k[6][i] - bspl + theta1 * r5)));
        }
        out
    }

    /// Takes `step`, which ends on `branch` of `switching`.
    fn accept<S: Switching<N, Branch = B>>(&mut self, switching: &S, step: Step<N>, branch: B) {
        self.t += step.h;
        self.y = step.y_new;
        self.k1 = step.k[6];
        self.track.accept(switching, self.t, branch);
    }

    /// Integrates to `t_target` with `inputs` held.
    pub fn advance_to<S>(
        &mut self,
        system: &S,
        t_target: f64,
        inputs: I,
    ) -> Result<(), IntegrationError>
    where
        S: Dynamics<N, Inputs = I>,
        S::Switching: Switching<N, Branch = B>,
    {
        let switching = system.switching();
        if inputs != self.inputs {
            self.inputs = inputs;
            system.derivative(self.t, &self.y, &self.inputs, &mut self.k1);
            self.track.stats.rhs_evaluations += 1;
        }
        let mut budget = super::Budget::new(self.t, t_target);
        while let Some(remaining) = super::time_left(&mut self.t, t_target) {
            budget.spend(self.t)?;
            let truncated = self.h >= remaining;
            let h = if truncated { remaining } else { self.h };
            if h <= 1e-15 * self.t.abs().max(1.0) {
                return Err(IntegrationError::StepTooSmall { t: self.t, h });
            }
            let step = self.trial(system, h);
            if !step.error.is_finite() {
                return Err(IntegrationError::NonFinite { t: self.t });
            }
            if step.error > 1.0 {
                self.track.stats.rejected += 1;
                self.h = h * (0.9 * step.error.powf(-0.2)).clamp(0.2, 1.0);
                continue;
            }
            let end = switching.branch(&step.y_new);
            if let Some(fraction) = self
                .track
                .first_change(switching, h, end, |theta| self.dense(&step, theta))
            {
                self.track.stats.events += 1;
                if fraction < 1.0 {
                    // End the step just past the first branch change.
                    let short = self.trial(system, fraction * h);
                    let end = switching.branch(&short.y_new);
                    self.accept(switching, short, end);
                    continue;
                }
            }
            // PI step-size control (Hairer's beta = 0.04).
            let factor = (0.9 * step.error.max(1e-10).powf(-0.17) * self.error_old.powf(0.04))
                .clamp(0.2, 5.0);
            let proposed = h * factor;
            self.error_old = step.error.max(1e-4);
            self.h = if truncated {
                proposed.max(self.h)
            } else {
                proposed
            };
            self.accept(switching, step, end);
        }
        Ok(())
    }
}
