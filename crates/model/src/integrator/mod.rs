//! Time integrators for piecewise-smooth ODE systems, behind one stepping
//! interface.
//!
//! The integrators know nothing of gears. A system supplies its right-hand side
//! ([`Dynamics`]) and the discontinuities of it ([`Switching`]): a branch, the
//! piece of the law a point is on, which a step must not straddle, and which
//! contacts it counts. The fast integrator also needs the system's Jacobian and
//! which states are positions ([`rosenbrock::SecondOrder`]). Both integrators
//! share the bookkeeping in [`Track`] (the branch at the current point, the
//! contact state, the counters) and land exactly on every requested time, so a
//! run split at such a time continues bit for bit.
//!
//! The drive implements these traits beside its equations
//! (`crate::system::integration`); the tests in `integrator/tests.rs` run
//! each integrator on toy problems with known answers.

pub mod dopri5;
// Public for the LU benchmark (`benches/lu.rs`) and the tests, not as an API.
pub mod lu;
pub mod rosenbrock;
#[cfg(test)]
mod tests;

use std::fmt::Debug;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The discontinuities of a system's right-hand side.
///
/// A branch names the smooth piece of the law a point is on (for the drive:
/// which stretch of each mesh cycle, which tooth pairs press on which flank).
/// An integrator ends a step just past the first point where it changes, found
/// on the step's interpolant, so no step straddles a discontinuity.
pub trait Switching<const N: usize> {
    /// The piece of the law a point is on.
    type Branch: Copy + PartialEq + Debug + Serialize + DeserializeOwned;

    /// The branch at `y`.
    fn branch(&self, y: &[f64; N]) -> Self::Branch;

    /// Whether `y` still lies on `from` in every part in which `to` differs
    /// from it: locating a change watches only what changed over the step (a
    /// part that left its piece and came back within the step is no event at
    /// the step's end either). By default, the whole branch.
    fn stays_on(&self, y: &[f64; N], from: &Self::Branch, to: &Self::Branch) -> bool {
        let _ = to;
        self.branch(y) == *from
    }

    /// The state of each of the (at most two) contacts whose changes
    /// [`Stats::contact_changes`] counts; any distinct codes will do.
    fn contacts(&self, branch: &Self::Branch) -> [i8; 2];

    /// Whether going from `from` to `to` makes or breaks a contact: an impact,
    /// whose ringing the fast integrator follows with fine steps.
    fn impact(&self, from: &Self::Branch, to: &Self::Branch) -> bool;

    /// How long a contact state must last to count in
    /// [`Stats::settled_contact_changes`] (s); 0 counts every change.
    fn debounce(&self) -> f64 {
        0.0
    }
}

/// A system an integrator advances: the drive alone, or the drive with further
/// states of models coupled to it (a motor, a flexible load) in one ODE, or
/// any other piecewise-smooth system.
pub trait Dynamics<const N: usize> {
    /// Inputs held constant over a call of `advance_to`.
    type Inputs: Copy + PartialEq;
    /// Where the right-hand side switches.
    type Switching: Switching<N>;

    /// The discontinuities of [`Dynamics::derivative`].
    fn switching(&self) -> &Self::Switching;

    /// The derivative `dy` of `y` at time `t` under `inputs`. Time enters
    /// through laws given in it (a load torque record, a slew profile); the
    /// integrators evaluate every stage at its own time, so such a law is
    /// followed to the method's order.
    fn derivative(&self, t: f64, y: &[f64; N], inputs: &Self::Inputs, dy: &mut [f64; N]);

    /// Absolute tolerance of each state at tolerance scale 1.
    fn absolute_tolerances(&self) -> [f64; N];

    /// [`Dynamics::derivative`] and the branch at `y`: a step's end needs
    /// both, and a system whose branch comes out of its right-hand side
    /// gives them from one evaluation. By default, the two apart.
    fn derivative_and_branch(
        &self,
        t: f64,
        y: &[f64; N],
        inputs: &Self::Inputs,
        dy: &mut [f64; N],
    ) -> <Self::Switching as Switching<N>>::Branch {
        self.derivative(t, y, inputs, dy);
        self.switching().branch(y)
    }
}

/// Width in time of the bracket a branch change is located to (s).
pub const EVENT_RESOLUTION: f64 = 1e-12;

/// Relative gap to a requested time below which the integrator is taken to be
/// there (a step ending within round-off of it after an event).
pub const TIME_SNAP: f64 = 1e-13;

/// The time left to `target` from `*t`, or `None` when the integrator is there.
/// A step that ended just short of the target (after an event) leaves a sliver
/// no step can resolve: within [`TIME_SNAP`] the point is the target, and `*t`
/// is set to it.
pub(crate) fn time_left(t: &mut f64, target: f64) -> Option<f64> {
    if *t >= target {
        return None;
    }
    let remaining = target - *t;
    if remaining <= TIME_SNAP * t.abs().max(1.0) {
        *t = target;
        return None;
    }
    Some(remaining)
}

/// The work one `advance_to` may do: [`Budget::PER_SECOND`] steps per simulated
/// second plus [`Budget::BASE`]. The rattling paper drive takes 0.44 M steps per
/// simulated second on the reference integrator and at most 0.2 M (all fine
/// steps) on the fast one; a run needing ten times that is not converging to
/// anything worth waiting for, so it ends with an error naming the cause.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Budget {
    left: u64,
    taken: u64,
}

impl Budget {
    /// Steps allowed per simulated second.
    pub const PER_SECOND: f64 = 5e6;
    /// Steps allowed in any call, however short.
    pub const BASE: u64 = 100_000;

    /// The budget of advancing from `from` to `to` (s).
    pub fn new(from: f64, to: f64) -> Self {
        let span = (to - from).max(0.0);
        Self {
            left: Self::BASE.saturating_add((Self::PER_SECOND * span).min(1e18) as u64),
            taken: 0,
        }
    }

    /// Takes one step at time `t`, or the error once the budget is spent.
    pub fn spend(&mut self, t: f64) -> Result<(), IntegrationError> {
        if self.taken >= self.left {
            return Err(IntegrationError::Budget {
                t,
                steps: self.taken,
                per_second: Self::PER_SECOND,
            });
        }
        self.taken += 1;
        Ok(())
    }
}

/// Counters of an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Branch changes located (slot ramp ends, contact changes).
    pub events: u64,
    /// Changes of each counted contact's state ([`Switching::contacts`]);
    /// for the drive, of each mesh's flank (drive, separated, back, or both
    /// at once: [`Branch::contact`]), located as branch changes. A change of
    /// the mesh force's sign while tooth pairs press on both flanks is no
    /// branch change and is not counted: its count would depend on where
    /// steps happen to end.
    pub contact_changes: [u64; 2],
    /// Changes of each counted contact's settled state: a new state counts
    /// once it has lasted [`Switching::debounce`], so a bounce shorter than
    /// that is no change (it returns to the settled state uncounted). The
    /// count depends on the trajectory only, not on where steps end: a
    /// state's duration is measured between located branch changes.
    pub settled_contact_changes: [u64; 2],
    /// Jacobian evaluations (implicit integrator).
    pub jacobians: u64,
    /// LU factorisations (implicit integrator).
    pub factorizations: u64,
}

/// Why an integration stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The step size collapsed (chattering contact, or a stiffness the method cannot follow).
    #[error(
        "step size {h:e} s too small at t = {t} s (a chattering contact, or a stiffness the method cannot follow)"
    )]
    StepTooSmall {
        /// Time (s).
        t: f64,
        /// Step (s).
        h: f64,
    },
    /// More steps than the work budget allows for the span asked for.
    #[error(
        "work budget exhausted at t = {t} s: {steps} steps for this span (at most {per_second:e} per simulated second); a contact chattering without end, or inputs far outside the system's range?"
    )]
    Budget {
        /// Time reached (s).
        t: f64,
        /// Steps taken in this call.
        steps: u64,
        /// The budget's rate (steps per simulated second).
        per_second: f64,
    },
    /// NaN or infinity in the state.
    #[error("the state became non-finite at t = {t} s")]
    NonFinite {
        /// Time (s).
        t: f64,
    },
    /// The implicit integrator's iteration matrix is singular.
    #[error("singular iteration matrix at t = {t} s")]
    Singular {
        /// Time (s).
        t: f64,
    },
}

/// Branch, contact and counters at the integrator's current point, for a
/// system whose branches are `B`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "B: Serialize", deserialize = "B: DeserializeOwned"))]
pub struct Track<B> {
    /// The branch at the current point.
    pub branch: B,
    /// The state of each counted contact.
    contact: [i8; 2],
    /// Since when (s) each contact has been in its state.
    since: [f64; 2],
    /// The state each contact last held for the debounce time.
    settled: [i8; 2],
    /// Counters.
    pub stats: Stats,
}

impl<B: Copy + PartialEq> Track<B> {
    /// The bookkeeping at `(t, y)`, whose right-hand side has been evaluated
    /// once (counted).
    pub fn new<const N: usize, S: Switching<N, Branch = B>>(
        system: &S,
        t: f64,
        y: &[f64; N],
    ) -> Self {
        let branch = system.branch(y);
        let contact = system.contacts(&branch);
        Self {
            branch,
            contact,
            since: [t; 2],
            settled: contact,
            stats: Stats {
                rhs_evaluations: 1,
                ..Stats::default()
            },
        }
    }

    /// Records an accepted step ending at `t` on `branch`.
    pub fn accept<const N: usize, S: Switching<N, Branch = B>>(
        &mut self,
        system: &S,
        t: f64,
        branch: B,
    ) {
        let contact = system.contacts(&branch);
        let debounce = system.debounce();
        for (m, &new) in contact.iter().enumerate() {
            // The state held until `t` settles if it lasted long enough.
            self.settle(m, t, debounce);
            if new != self.contact[m] {
                self.stats.contact_changes[m] += 1;
                self.contact[m] = new;
                self.since[m] = t;
                // With no debounce time the new state settles at once.
                self.settle(m, t, debounce);
            }
        }
        self.branch = branch;
        self.stats.steps += 1;
    }

    /// Counts contact `m`'s state as settled once it has lasted `debounce`.
    fn settle(&mut self, m: usize, t: f64, debounce: f64) {
        if self.contact[m] != self.settled[m] && t - self.since[m] >= debounce {
            self.settled[m] = self.contact[m];
            self.stats.settled_contact_changes[m] += 1;
        }
    }

    /// Checks a restored track: finite times, none after `t`.
    pub fn check(&self, t: f64) -> Result<(), String> {
        finite("since", &self.since)?;
        if self.since.iter().any(|s| *s > t) {
            return Err("a contact state starts after the current time".into());
        }
        Ok(())
    }

    /// If the branch at a step's end, `end`, differs from the current one, the
    /// fraction of the step (length `h`) just past the first change, found by
    /// bisection on `interpolate` (state at a fraction of the step); 1 when the
    /// change lies within the resolution of the step's end, `None` when nothing
    /// changed.
    pub fn first_change<const N: usize, S: Switching<N, Branch = B>>(
        &self,
        system: &S,
        h: f64,
        end: B,
        interpolate: impl Fn(f64) -> [f64; N],
    ) -> Option<f64> {
        if end == self.branch {
            return None;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        while (hi - lo) * h > EVENT_RESOLUTION {
            let mid = 0.5 * (lo + hi);
            if system.stays_on(&interpolate(mid), &self.branch, &end) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(hi)
    }
}

/// `Err` naming `what` unless every value is finite: a restored state is
/// checked like a parameter before any arithmetic touches it.
pub(crate) fn finite<'a>(
    what: &str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), String> {
    match values.into_iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("{what}[{i}] is not a finite number")),
    }
}

/// `Err` unless the stored derivative is, bit for bit, the one the system
/// gives at the stored state: the invariant a first-same-as-last or
/// Rosenbrock step relies on, and a check that state, inputs and parameters
/// belong together.
pub(crate) fn same_derivative<const N: usize>(
    stored: &[f64; N],
    fresh: &[f64; N],
) -> Result<(), String> {
    if stored
        .iter()
        .zip(fresh)
        .all(|(a, b)| a.to_bits() == b.to_bits())
    {
        Ok(())
    } else {
        Err("the stored derivative is not the system's at the stored state (another system, or an altered state)".into())
    }
}
