//! The fast integrator: the two-stage Rosenbrock method ROS2 (Verwer et al.
//! 1999), L-stable and of order two for any approximation of the Jacobian.
//!
//! Why this method: the drive's fastest modes (bearings and meshes of the small
//! gears, up to ~90 kHz) hold any explicit method to microsecond steps, although
//! nothing the results depend on moves that fast: the excitation is at the
//! shaft and mesh frequencies (1 to 60 Hz here) and the ringing after a contact
//! change is damped within tens of microseconds. A linearly implicit method
//! steps over those modes (L-stability damps them instead of amplifying them),
//! costs two right-hand sides and two linear solves per step, and, being a
//! W-method, stays second order when the Jacobian is reused for a few steps.
//!
//! With `W = I - gamma h J`, `gamma = 1 + 1/sqrt(2)`:
//! `W k1 = f(y)`, `W k2 = f(y + h k1) - 2 k1`, `y+ = y + h (3/2 k1 + 1/2 k2)`;
//! Steps are [`MAX_STEP`] long (so the factorisation is reused), [`FINE_STEP`]
//! for [`RING_TIME`] after any tooth pair touches or leaves a flank, end just
//! past every branch change of the force law (located on a cubic Hermite
//! interpolant) and land exactly on every requested time. There is no
//! error control: the embedded first-order solution `y + h k1` is not accurate
//! on the stiff components, so its estimate drives the step down to what an
//! explicit method would take; the method's accuracy on the quantities that
//! matter is established against the reference integrator instead (see the
//! tests and BENCHMARKS.md).

use serde::{Deserialize, Serialize};

use super::lu::{factor, solve, to_columns};
use super::{IntegrationError, Stats, Track};
use crate::mesh::Branch;
use crate::params::DriveParams;
use crate::system::{Inputs, Matrix, STATES, State};

/// Largest step (s): 10 steps per millisecond of output, 90 per mesh period of
/// pair 1 at the nominal speed. Measured against the reference (BENCHMARKS.md):
/// 2e-4 moves the paper-optimized LTE RMS by 6 %, 1e-4 by under 0.1 %.
pub const MAX_STEP: f64 = 1e-4;
/// Step while the drive rings after a tooth pair touches or leaves a flank (s):
/// resolving the impact keeps its restitution, which L-stable coarse steps
/// would damp to a fully plastic one and so change the rattling that follows.
/// 5 us resolves pair 1's contact mode; 10 us moved the paper-optimized LTE
/// peak-to-peak by 5 %, 5 us and 2.5 us agree with the reference within 0.5 %.
pub const FINE_STEP: f64 = 5e-6;
/// How long fine steps follow such a change (s): a few decay times of the
/// contact modes (mesh zeta 0.07 at 7-90 kHz).
pub const RING_TIME: f64 = 1e-4;
/// Steps after which the Jacobian is refreshed even without a branch change
/// (the mesh stiffness drifts with the mesh position).
const JACOBIAN_AGE: u32 = 8;
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// Position-like states coupled through the meshes (the servo integral is one:
/// its derivative is a rate), and their rates. Left out are the bearing
/// translations across the lines of action, which nothing forces (no tooth
/// friction) and which form four independent 2 x 2 blocks of the iteration
/// matrix.
const POSITIONS: [usize; 11] = [0, 1, 2, 3, 4, 5, 10, 11, 12, 13, 28];
const RATES: [usize; 10] = [14, 15, 16, 17, 18, 19, 24, 25, 26, 27];
/// (position, rate) of each cross-LOA bearing translation.
const ACROSS: [(usize, usize); 4] = [(6, 20), (7, 21), (8, 22), (9, 23)];
const NP: usize = POSITIONS.len();
const NV: usize = RATES.len();

/// W = I - gamma h J for one step length, reduced to the rates.
///
/// The coupled block of W is `[[I, -gh S], [-gh K, I - gh C]]` (`gh = gamma
/// h`; `S`, `K`, `C` the Jacobian's rate-to-position, position-to-rate and
/// rate-to-rate blocks; positions never depend on positions). Eliminating the
/// positions leaves `(I - gh C - gh^2 K S) x_v = b_v + gh K b_p` and then
/// `x_p = b_p + gh S x_v`: a 10 x 10 factorisation instead of 21 x 21, and
/// solves that are mostly vectorised matrix-vector products.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Factorization {
    /// Step length (s); `None` when empty (not NaN: the state goes through
    /// serde formats that have no NaN).
    h: Option<f64>,
    /// LU of the reduced rate matrix (column-major, inverted diagonal) and pivots.
    lu: [[f64; NV]; NV],
    pivot: [usize; NV],
    /// `gh K` by columns (one per position) and `gh S` by columns (one per rate).
    gh_k: [[f64; NV]; NP],
    gh_s: [[f64; NP]; NV],
    /// Inverses of the four cross-LOA 2 x 2 blocks (row-major).
    across: [[f64; 4]; ACROSS.len()],
}

impl Factorization {
    /// Checks a restored factorisation: finite entries, pivots in range, a
    /// positive step when there is one.
    fn check(&self) -> Result<(), String> {
        super::finite("lu", self.lu.iter().flatten())?;
        super::finite("gh_k", self.gh_k.iter().flatten())?;
        super::finite("gh_s", self.gh_s.iter().flatten())?;
        super::finite("across", self.across.iter().flatten())?;
        if self.pivot.iter().any(|&p| p >= NV) {
            return Err("a pivot index is out of range".into());
        }
        match self.h {
            Some(h) if !(h.is_finite() && h > 0.0) => {
                Err(format!("factorised step {h} is not positive"))
            }
            _ => Ok(()),
        }
    }

    const EMPTY: Self = Self {
        h: None,
        lu: [[0.0; NV]; NV],
        pivot: [0; NV],
        gh_k: [[0.0; NV]; NP],
        gh_s: [[0.0; NP]; NV],
        across: [[0.0; 4]; ACROSS.len()],
    };

    /// W for step `h` from the row-major Jacobian `jacobian` (`t` for errors).
    fn new(jacobian: &[f64], h: f64, t: f64) -> Result<Self, IntegrationError> {
        let gh = GAMMA * h;
        let jac = |r: usize, c: usize| jacobian[r * STATES + c];
        debug_assert!(
            POSITIONS
                .iter()
                .all(|&r| POSITIONS.iter().all(|&c| jac(r, c) == 0.0)),
            "positions depend only on rates"
        );
        let gh_k: [[f64; NV]; NP] =
            std::array::from_fn(|p| std::array::from_fn(|v| gh * jac(RATES[v], POSITIONS[p])));
        let gh_s: [[f64; NP]; NV] =
            std::array::from_fn(|v| std::array::from_fn(|p| gh * jac(POSITIONS[p], RATES[v])));
        let mut reduced: [[f64; NV]; NV] = std::array::from_fn(|r| {
            std::array::from_fn(|c| f64::from(u8::from(r == c)) - gh * jac(RATES[r], RATES[c]))
        });
        // Minus gh K gh S; S holds little more than the kinematic ones.
        for (c, s_column) in gh_s.iter().enumerate() {
            for (k_column, &s) in gh_k.iter().zip(s_column) {
                if s != 0.0 {
                    for (row, k) in reduced.iter_mut().zip(k_column) {
                        row[c] -= k * s;
                    }
                }
            }
        }
        let mut pivot = [0usize; NV];
        if !factor(&mut reduced, &mut pivot) {
            return Err(IntegrationError::Singular { t });
        }
        let w = |r: usize, c: usize| -gh * jac(r, c) + f64::from(u8::from(r == c));
        let mut across = [[0.0; 4]; ACROSS.len()];
        for (inverse, &(x, v)) in across.iter_mut().zip(&ACROSS) {
            let (a, b, c, d) = (w(x, x), w(x, v), w(v, x), w(v, v));
            let det = a * d - b * c;
            if det == 0.0 {
                return Err(IntegrationError::Singular { t });
            }
            *inverse = [d / det, -b / det, -c / det, a / det];
        }
        Ok(Self {
            h: Some(h),
            lu: to_columns(&reduced),
            pivot,
            gh_k,
            gh_s,
            across,
        })
    }

    /// Solves W x = b in place.
    fn solve(&self, b: &mut State) {
        let b_p: [f64; NP] = std::array::from_fn(|i| b[POSITIONS[i]]);
        let mut x_v: [f64; NV] = std::array::from_fn(|i| b[RATES[i]]);
        for (column, &bp) in self.gh_k.iter().zip(&b_p) {
            for (x, k) in x_v.iter_mut().zip(column) {
                *x += k * bp;
            }
        }
        solve(&self.lu, &self.pivot, &mut x_v);
        let mut x_p = b_p;
        for (column, &xv) in self.gh_s.iter().zip(&x_v) {
            for (x, s) in x_p.iter_mut().zip(column) {
                *x += s * xv;
            }
        }
        for (&i, &x) in POSITIONS.iter().zip(&x_p) {
            b[i] = x;
        }
        for (&i, &x) in RATES.iter().zip(&x_v) {
            b[i] = x;
        }
        for (m, &(x, v)) in self.across.iter().zip(&ACROSS) {
            let (bx, bv) = (b[x], b[v]);
            b[x] = m[0] * bx + m[1] * bv;
            b[v] = m[2] * bx + m[3] * bv;
        }
    }
}

/// Integrator state: everything needed to continue bit-exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ros2 {
    /// Current time (s).
    pub t: f64,
    /// Current state.
    pub y: State,
    /// f(y) under `inputs`.
    f: State,
    inputs: Inputs,
    /// Jacobian (row-major) and its age in steps.
    jacobian: Vec<f64>,
    jacobian_age: u32,
    /// Branch the Jacobian was taken on.
    jacobian_branch: Track,
    /// W = I - gamma h J factorised for the current step, and the previous one
    /// kept for reuse: the step alternates between a few lengths (coarse, fine,
    /// and the odd one at an event or output time).
    current: Factorization,
    spare: Factorization,
    track: Track,
    /// Fine steps until this time (s).
    fine_until: f64,
}

impl Ros2 {
    /// Checks a restored integrator against `params`: finite numbers, sizes,
    /// the factorisations, and the stored derivative the drive's.
    pub fn check(&self, params: &DriveParams) -> Result<(), String> {
        super::finite("t", [&self.t, &self.fine_until])?;
        super::finite("y", &self.y)?;
        super::finite("f", &self.f)?;
        if self.jacobian.len() != STATES * STATES {
            return Err(format!(
                "the Jacobian has {} entries, not {}",
                self.jacobian.len(),
                STATES * STATES
            ));
        }
        super::finite("jacobian", &self.jacobian)?;
        self.current.check()?;
        self.spare.check()?;
        let mut fresh = [0.0; STATES];
        params.derivative(&self.y, &self.inputs, &mut fresh);
        super::same_derivative(&self.f, &fresh)
    }

    /// Starts at `(t, y)`.
    pub fn new(params: &DriveParams, t: f64, y: State, inputs: Inputs) -> Self {
        let mut f = [0.0; STATES];
        let observation = params.derivative(&y, &inputs, &mut f);
        let track = Track::new(params, &y, &observation);
        Self {
            t,
            y,
            f,
            inputs,
            jacobian: vec![0.0; STATES * STATES],
            jacobian_age: u32::MAX,
            jacobian_branch: track,
            current: Factorization::EMPTY,
            spare: Factorization::EMPTY,
            track,
            fine_until: t,
        }
    }

    /// Counters so far.
    pub fn stats(&self) -> Stats {
        self.track.stats
    }

    /// Makes the Jacobian current (branch changed or aged) and W factorised for `h`.
    fn prepare(&mut self, params: &DriveParams, h: f64) -> Result<(), IntegrationError> {
        let stale = self.jacobian_age >= JACOBIAN_AGE
            || self.jacobian_branch.branches != self.track.branches;
        if stale {
            let mut j: Matrix = [0.0; STATES * STATES];
            params.jacobian(&self.y, &self.inputs, &mut j);
            self.jacobian.copy_from_slice(&j);
            self.jacobian_age = 0;
            self.jacobian_branch = self.track;
            self.track.stats.jacobians += 1;
        }
        if stale {
            self.current = Factorization::new(&self.jacobian, h, self.t)?;
            self.spare = Factorization::EMPTY;
            self.track.stats.factorizations += 1;
        } else if Some(h) != self.current.h {
            if Some(h) == self.spare.h {
                std::mem::swap(&mut self.current, &mut self.spare);
            } else {
                let fresh = Factorization::new(&self.jacobian, h, self.t)?;
                self.spare = std::mem::replace(&mut self.current, fresh);
                self.track.stats.factorizations += 1;
            }
        }
        Ok(())
    }

    /// One step of size `h`: (new state, f there, observation there).
    fn trial(
        &mut self,
        params: &DriveParams,
        h: f64,
    ) -> Result<(State, State, crate::system::Observation), IntegrationError> {
        self.prepare(params, h)?;
        let mut k1 = self.f;
        self.current.solve(&mut k1);
        let mut stage = [0.0; STATES];
        for i in 0..STATES {
            stage[i] = self.y[i] + h * k1[i];
        }
        let mut k2 = [0.0; STATES];
        params.derivative(&stage, &self.inputs, &mut k2);
        for i in 0..STATES {
            k2[i] -= 2.0 * k1[i];
        }
        self.current.solve(&mut k2);
        let mut y_new = [0.0; STATES];
        for i in 0..STATES {
            y_new[i] = self.y[i] + h * (1.5 * k1[i] + 0.5 * k2[i]);
        }
        let mut f_new = [0.0; STATES];
        let observation = params.derivative(&y_new, &self.inputs, &mut f_new);
        self.track.stats.rhs_evaluations += 2;
        if !y_new.iter().all(|v| v.is_finite()) {
            return Err(IntegrationError::NonFinite { t: self.t });
        }
        Ok((y_new, f_new, observation))
    }

    /// Integrates to `t_target` with `inputs` held.
    pub fn advance_to(
        &mut self,
        params: &DriveParams,
        t_target: f64,
        inputs: Inputs,
    ) -> Result<(), IntegrationError> {
        if inputs != self.inputs {
            self.inputs = inputs;
            params.derivative(&self.y, &self.inputs, &mut self.f);
            self.track.stats.rhs_evaluations += 1;
            self.jacobian_age = u32::MAX;
        }
        let mut budget = super::Budget::new(self.t, t_target);
        while let Some(remaining) = super::time_left(&mut self.t, t_target) {
            budget.spend(self.t)?;
            let step = if self.t < self.fine_until {
                FINE_STEP
            } else {
                MAX_STEP
            };
            let h = step.min(remaining);
            let (y_new, f_new, observation) = self.trial(params, h)?;
            let (y0, f0) = (self.y, self.f);
            let hermite = |theta: f64| -> State {
                // Cubic Hermite on (y0, f0) and (y_new, f_new).
                let (t2, t3) = (theta * theta, theta * theta * theta);
                let (h00, h10, h01, h11) = (
                    2.0 * t3 - 3.0 * t2 + 1.0,
                    t3 - 2.0 * t2 + theta,
                    -2.0 * t3 + 3.0 * t2,
                    t3 - t2,
                );
                std::array::from_fn(|i| {
                    h00 * y0[i] + h10 * h * f0[i] + h01 * y_new[i] + h11 * h * f_new[i]
                })
            };
            let end = params.branches(&y_new);
            if let Some(fraction) = self.track.first_change(params, h, end, hermite) {
                self.track.stats.events += 1;
                if fraction < 1.0 {
                    // Redo the step to end just past the first branch change.
                    let (y_e, f_e, obs_e) = self.trial(params, fraction * h)?;
                    let end = params.branches(&y_e);
                    self.commit(fraction * h, y_e, f_e, &obs_e, end);
                    continue;
                }
            }
            self.commit(h, y_new, f_new, &observation, end);
        }
        Ok(())
    }

    /// Takes a step of length `h` to `y` (f(y) = `f`), ending on `branches`.
    fn commit(
        &mut self,
        h: f64,
        y: State,
        f: State,
        observation: &crate::system::Observation,
        branches: [Branch; 2],
    ) {
        self.t += h;
        self.y = y;
        self.f = f;
        self.jacobian_age = self.jacobian_age.saturating_add(1);
        let before = self.track.branches;
        self.track.accept(branches, observation);
        if branches
            .iter()
            .zip(&before)
            .any(|(a, b)| a.contacts != b.contacts)
        {
            self.fine_until = self.t + RING_TIME;
        }
    }
}
