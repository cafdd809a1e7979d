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
//! `W k1 = f(t, y)`, `W k2 = f(t + h, y + h k1) - 2 k1`, `y+ = y + h (3/2 k1 + 1/2 k2)`.
//! Time enters only through the stages' times: ROS2 applied to the system
//! made autonomous (time a state with rate 1) gives these stages with the
//! Jacobian's time column `df/dt` in W, and a W-method keeps order two for
//! any W, so leaving that column out costs no order;
//! Steps follow a fixed policy ([`Steps`]): coarse (so the factorisation is
//! reused), fine for a ring-down time after any impact ([`Switching::impact`]),
//! ending just past every branch change (located on a cubic Hermite
//! interpolant) and landing exactly on every requested time. There is no
//! error control: the embedded first-order solution `y + h k1` is not accurate
//! on the stiff components, so its estimate drives the step down to what an
//! explicit method would take; the method's accuracy on the quantities that
//! matter is established against the reference integrator instead (see the
//! tests and BENCHMARKS.md).

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_with::serde_as;

use super::lu::{columns_into, factor_leading, leading_block, solve_leading};
use super::{Dynamics, IntegrationError, Stats, Switching, Track};

/// A system whose Jacobian is known and whose states split into positions,
/// whose derivatives are linear in the rates alone (`dx/dt = S v`), and rates:
/// ROS2 then eliminates the positions from its linear systems
/// (a Schur complement on the rates). `P` and `V` count positions and rates;
/// together they list every state once.
pub trait SecondOrder<const N: usize, const P: usize, const V: usize>: Dynamics<N> {
    /// The positions.
    const POSITIONS: [usize; P];
    /// The rates (every other state).
    const RATES: [usize; V];

    /// The Jacobian of [`Dynamics::derivative`] in `y` at `(t, y)` on its
    /// current branch, row-major into `jac` (`N * N` entries).
    fn jacobian(&self, t: f64, y: &[f64; N], inputs: &Self::Inputs, jac: &mut [f64]);
}

/// The step policy (s): `max` between impacts, `fine` for `ring` after one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Steps {
    /// Largest step.
    pub max: f64,
    /// Step while the system rings after an impact.
    pub fine: f64,
    /// How long fine steps follow an impact.
    pub ring: f64,
}

/// Steps after which the Jacobian is refreshed even without a branch change
/// (the drive's mesh stiffness drifts with the mesh position).
const JACOBIAN_AGE: u32 = 8;
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// W = I - gamma h J for one step length, reduced to the rates.
///
/// The coupled block of W is `[[I, -gh S], [-gh K, I - gh C]]` (`gh = gamma
/// h`; `S`, `K`, `C` the Jacobian's rate-to-position, position-to-rate and
/// rate-to-rate blocks; positions never depend on positions). Eliminating the
/// positions leaves `(I - gh C - gh^2 K S) x_v = b_v + gh K b_p` and then
/// `x_p = b_p + gh S x_v`: for the drive a 10 x 10 factorisation instead of
/// 21 x 21, and solves that are mostly vectorised matrix-vector products.
#[serde_as]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Factorization<const P: usize, const V: usize> {
    /// Step length (s); `None` when empty (not NaN: the state goes through
    /// serde formats that have no NaN).
    h: Option<f64>,
    /// LU of the reduced rate matrix (column-major, inverted diagonal) and pivots.
    #[serde_as(as = "[[_; V]; V]")]
    lu: [[f64; V]; V],
    /// Size of its leading full block: the rates beyond it are coupled to
    /// nothing but themselves on this Jacobian (`lu::leading_block`), and
    /// their rows are a diagonal.
    split: usize,
    #[serde_as(as = "[_; V]")]
    pivot: [usize; V],
    /// `gh K` by columns (one per position) and `gh S` by columns (one per rate).
    #[serde_as(as = "[[_; V]; P]")]
    gh_k: [[f64; V]; P],
    #[serde_as(as = "[[_; P]; V]")]
    gh_s: [[f64; P]; V],
}

impl<const P: usize, const V: usize> Factorization<P, V> {
    /// Checks a restored factorisation: finite entries, pivots in range, a
    /// positive step when there is one.
    fn check(&self) -> Result<(), String> {
        super::finite("lu", self.lu.iter().flatten())?;
        super::finite("gh_k", self.gh_k.iter().flatten())?;
        super::finite("gh_s", self.gh_s.iter().flatten())?;
        if self.pivot.iter().any(|&p| p >= V) || self.split > V {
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
        lu: [[0.0; V]; V],
        split: 0,
        pivot: [0; V],
        gh_k: [[0.0; V]; P],
        gh_s: [[0.0; P]; V],
    };

    /// W for step `h` from the row-major Jacobian `jacobian` of a system with
    /// `N` states laid out as `S` says (`t` for errors).
    fn new<const N: usize, S: SecondOrder<N, P, V>>(
        jacobian: &[f64],
        h: f64,
        t: f64,
    ) -> Result<Self, IntegrationError> {
        let mut f = Self::EMPTY;
        f.factor::<N, S>(jacobian, h, t)?;
        Ok(f)
    }

    /// Makes this W for step `h` in place (see [`Factorization::new`]): the
    /// integrator refactorises tens of thousands of times a run, and a
    /// factorisation is 5 kB for the drive, which building it by value
    /// would copy each time.
    fn factor<const N: usize, S: SecondOrder<N, P, V>>(
        &mut self,
        jacobian: &[f64],
        h: f64,
        t: f64,
    ) -> Result<(), IntegrationError> {
        // Not a factorisation of any step until it is whole.
        self.h = None;
        let (positions, rates) = (S::POSITIONS, S::RATES);
        let gh = GAMMA * h;
        let jac = |r: usize, c: usize| jacobian[r * N + c];
        debug_assert!(
            positions
                .iter()
                .all(|&r| positions.iter().all(|&c| jac(r, c) == 0.0)),
            "positions depend only on rates"
        );
        for (p, column) in self.gh_k.iter_mut().enumerate() {
            for (v, k) in column.iter_mut().enumerate() {
                *k = gh * jac(rates[v], positions[p]);
            }
        }
        for (v, column) in self.gh_s.iter_mut().enumerate() {
            for (p, s) in column.iter_mut().enumerate() {
                *s = gh * jac(positions[p], rates[v]);
            }
        }
        let mut reduced: [[f64; V]; V] = std::array::from_fn(|r| {
            std::array::from_fn(|c| f64::from(u8::from(r == c)) - gh * jac(rates[r], rates[c]))
        });
        // Minus gh K gh S; for the drive, S holds little more than the
        // kinematic ones.
        for (c, s_column) in self.gh_s.iter().enumerate() {
            for (k_column, &s) in self.gh_k.iter().zip(s_column) {
                if s != 0.0 {
                    for (row, k) in reduced.iter_mut().zip(k_column) {
                        row[c] -= k * s;
                    }
                }
            }
        }
        self.split = leading_block(&reduced);
        if !factor_leading(&mut reduced, &mut self.pivot, self.split) {
            return Err(IntegrationError::Singular { t });
        }
        columns_into(&reduced, &mut self.lu);
        self.h = Some(h);
        Ok(())
    }

    /// Solves W x = b in place for a system laid out as `S` says.
    fn solve<const N: usize, S: SecondOrder<N, P, V>>(&self, b: &mut [f64; N]) {
        let (positions, rates) = (S::POSITIONS, S::RATES);
        let b_p: [f64; P] = std::array::from_fn(|i| b[positions[i]]);
        let mut x_v: [f64; V] = std::array::from_fn(|i| b[rates[i]]);
        for (column, &bp) in self.gh_k.iter().zip(&b_p) {
            for (x, k) in x_v.iter_mut().zip(column) {
                *x += k * bp;
            }
        }
        solve_leading(&self.lu, &self.pivot, &mut x_v, self.split);
        let mut x_p = b_p;
        for (column, &xv) in self.gh_s.iter().zip(&x_v) {
            for (x, s) in x_p.iter_mut().zip(column) {
                *x += s * xv;
            }
        }
        for (&i, &x) in positions.iter().zip(&x_p) {
            b[i] = x;
        }
        for (&i, &x) in rates.iter().zip(&x_v) {
            b[i] = x;
        }
    }
}

/// Integrator state: everything needed to continue bit-exactly. A system of
/// `N` states, `P` positions and `V` rates
/// ([`SecondOrder`]) with inputs `I` and branches `B`.
#[serde_as]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(
    serialize = "I: Serialize, B: Serialize",
    deserialize = "I: Deserialize<'de>, B: DeserializeOwned"
))]
pub struct Ros2<const N: usize, const P: usize, const V: usize, I, B> {
    /// Current time (s).
    pub t: f64,
    /// Current state.
    #[serde_as(as = "[_; N]")]
    pub y: [f64; N],
    /// f(y) under `inputs`.
    #[serde_as(as = "[_; N]")]
    f: [f64; N],
    inputs: I,
    /// The step policy.
    steps: Steps,
    /// Jacobian (row-major) and its age in steps.
    jacobian: Vec<f64>,
    jacobian_age: u32,
    /// Branch the Jacobian was taken on.
    jacobian_branch: B,
    /// W = I - gamma h J factorised for the current step, and the previous one
    /// kept for reuse: the step alternates between a few lengths (coarse, fine,
    /// and the odd one at an event or output time).
    /// Both live in place and `current` says which is the current one:
    /// switching between them copies nothing.
    factorizations: [Factorization<P, V>; 2],
    current: usize,
    track: Track<B>,
    /// Fine steps until this time (s).
    fine_until: f64,
}

/// One trial step: the state at its end, the derivative and the branch
/// there.
struct Trial<const N: usize, B> {
    y: [f64; N],
    f: [f64; N],
    branch: B,
}

impl<const N: usize, const P: usize, const V: usize, I, B> Ros2<N, P, V, I, B>
where
    I: Copy + PartialEq,
    B: Copy + PartialEq,
{
    /// Checks a restored integrator against `system`: finite numbers, sizes,
    /// the step policy, the factorisations, and the stored derivative the
    /// system's.
    pub fn check<S: SecondOrder<N, P, V, Inputs = I>>(&self, system: &S) -> Result<(), String> {
        super::finite("t", [&self.t, &self.fine_until])?;
        super::finite("y", &self.y)?;
        self.track.check(self.t)?;
        super::finite("f", &self.f)?;
        let Steps { max, fine, ring } = self.steps;
        if !([max, fine].iter().all(|h| h.is_finite() && *h > 0.0)
            && fine <= max
            && ring.is_finite()
            && ring >= 0.0)
        {
            return Err("the step policy is out of range".into());
        }
        if self.jacobian.len() != N * N {
            return Err(format!(
                "the Jacobian has {} entries, not {}",
                self.jacobian.len(),
                N * N
            ));
        }
        super::finite("jacobian", &self.jacobian)?;
        if self.current > 1 {
            return Err(format!(
                "factorisation index {} is not 0 or 1",
                self.current
            ));
        }
        for f in &self.factorizations {
            f.check()?;
            // An empty slot is never read before it is refactorised, so only
            // an alteration can put numbers into it.
            if f.h.is_none() && *f != Factorization::EMPTY {
                return Err("an empty factorisation holds values".into());
            }
            // W is a function of the stored Jacobian and its step (a new
            // Jacobian empties the other factorisation): one that differs
            // from that function's value was altered.
            if let Some(h) = f.h {
                let fresh = Factorization::new::<N, S>(&self.jacobian, h, self.t)
                    .map_err(|e| e.to_string())?;
                if fresh != *f {
                    return Err(format!(
                        "the factorisation for step {h} s is not the stored Jacobian's"
                    ));
                }
            }
        }
        let mut fresh = [0.0; N];
        system.derivative(self.t, &self.y, &self.inputs, &mut fresh);
        super::same_derivative(&self.f, &fresh)
    }

    /// Starts `system` at `(t, y)` stepping by `steps`.
    pub fn new<S>(system: &S, t: f64, y: [f64; N], inputs: I, steps: Steps) -> Self
    where
        S: SecondOrder<N, P, V, Inputs = I>,
        S::Switching: Switching<N, Branch = B>,
    {
        let mut f = [0.0; N];
        system.derivative(t, &y, &inputs, &mut f);
        let track = Track::new(system.switching(), t, &y);
        Self {
            t,
            y,
            f,
            inputs,
            steps,
            jacobian: vec![0.0; N * N],
            jacobian_age: u32::MAX,
            jacobian_branch: track.branch,
            factorizations: [Factorization::EMPTY; 2],
            current: 0,
            track,
            fine_until: t,
        }
    }

    /// The step policy it steps by.
    pub fn steps(&self) -> Steps {
        self.steps
    }

    /// Counters so far.
    pub fn stats(&self) -> Stats {
        self.track.stats
    }

    /// Makes the Jacobian current (branch changed or aged) and W factorised for `h`.
    fn prepare<S: SecondOrder<N, P, V, Inputs = I>>(
        &mut self,
        system: &S,
        h: f64,
    ) -> Result<(), IntegrationError> {
        let stale = self.jacobian_age >= JACOBIAN_AGE || self.jacobian_branch != self.track.branch;
        if stale {
            system.jacobian(self.t, &self.y, &self.inputs, &mut self.jacobian);
            self.jacobian_age = 0;
            self.jacobian_branch = self.track.branch;
            self.track.stats.jacobians += 1;
            self.factorizations[self.current].factor::<N, S>(&self.jacobian, h, self.t)?;
            // Emptied whole, so that a restored state's empty slot can be
            // checked to hold nothing (`check`).
            self.factorizations[1 - self.current] = Factorization::EMPTY;
            self.track.stats.factorizations += 1;
        } else if Some(h) != self.factorizations[self.current].h {
            // The other one becomes current, refactorised unless it is for `h`.
            self.current = 1 - self.current;
            if Some(h) != self.factorizations[self.current].h {
                self.factorizations[self.current].factor::<N, S>(&self.jacobian, h, self.t)?;
                self.track.stats.factorizations += 1;
            }
        }
        Ok(())
    }

    /// One step of size `h` from the current point.
    fn trial<S>(&mut self, system: &S, h: f64) -> Result<Trial<N, B>, IntegrationError>
    where
        S: SecondOrder<N, P, V, Inputs = I>,
        S::Switching: Switching<N, Branch = B>,
    {
        self.prepare(system, h)?;
        let mut k1 = self.f;
        let w = &self.factorizations[self.current];
        w.solve::<N, S>(&mut k1);
        let mut stage = [0.0; N];
        for i in 0..N {
            stage[i] = self.y[i] + h * k1[i];
        }
        let mut k2 = [0.0; N];
        system.derivative(self.t + h, &stage, &self.inputs, &mut k2);
        for i in 0..N {
            k2[i] -= 2.0 * k1[i];
        }
        w.solve::<N, S>(&mut k2);
        let mut y = [0.0; N];
        for i in 0..N {
            y[i] = self.y[i] + h * (1.5 * k1[i] + 0.5 * k2[i]);
        }
        let mut f = [0.0; N];
        let branch = system.derivative_and_branch(self.t + h, &y, &self.inputs, &mut f);
        self.track.stats.rhs_evaluations += 2;
        if !y.iter().all(|v| v.is_finite()) {
            return Err(IntegrationError::NonFinite { t: self.t });
        }
        Ok(Trial { y, f, branch })
    }

    /// Integrates to `t_target` with `inputs` held.
    pub fn advance_to<S>(
        &mut self,
        system: &S,
        t_target: f64,
        inputs: I,
    ) -> Result<(), IntegrationError>
    where
        S: SecondOrder<N, P, V, Inputs = I>,
        S::Switching: Switching<N, Branch = B>,
    {
        if inputs != self.inputs {
            self.inputs = inputs;
            system.derivative(self.t, &self.y, &self.inputs, &mut self.f);
            self.track.stats.rhs_evaluations += 1;
            self.jacobian_age = u32::MAX;
        }
        let switching = system.switching();
        let mut budget = super::Budget::new(self.t, t_target);
        while let Some(remaining) = super::time_left(&mut self.t, t_target) {
            budget.spend(self.t)?;
            let step = if self.t < self.fine_until {
                self.steps.fine
            } else {
                self.steps.max
            };
            let h = step.min(remaining);
            let trial = self.trial(system, h)?;
            let (y0, f0) = (self.y, self.f);
            let hermite = |theta: f64| -> [f64; N] {
                // Cubic Hermite on (y0, f0) and the step's end.
                let (t2, t3) = (theta * theta, theta * theta * theta);
                let (h00, h10, h01, h11) = (
                    2.0 * t3 - 3.0 * t2 + 1.0,
                    t3 - 2.0 * t2 + theta,
                    -2.0 * t3 + 3.0 * t2,
                    t3 - t2,
                );
                std::array::from_fn(|i| {
                    h00 * y0[i] + h10 * h * f0[i] + h01 * trial.y[i] + h11 * h * trial.f[i]
                })
            };
            if let Some(fraction) = self.track.first_change(switching, h, trial.branch, hermite) {
                self.track.stats.events += 1;
                if fraction < 1.0 {
                    // Redo the step to end just past the first branch change.
                    let short = self.trial(system, fraction * h)?;
                    self.commit(switching, fraction * h, short);
                    continue;
                }
            }
            self.commit(switching, h, trial);
        }
        Ok(())
    }

    /// Takes a step of length `h` to `trial`.
    fn commit<S: Switching<N, Branch = B>>(&mut self, switching: &S, h: f64, trial: Trial<N, B>) {
        let branch = trial.branch;
        self.t += h;
        self.y = trial.y;
        self.f = trial.f;
        self.jacobian_age = self.jacobian_age.saturating_add(1);
        let before = self.track.branch;
        self.track.accept(switching, self.t, branch);
        if switching.impact(&before, &branch) {
            self.fine_until = self.t + self.steps.ring;
        }
    }
}
