//! Time integrators behind one stepping interface.
//!
//! Both integrators share the bookkeeping in [`Track`]: the force law's branch
//! at the current point (a step must not straddle a change of it), the contact
//! state of each mesh (to count changes), and the counters. Both also land
//! exactly on every requested time, so a run split at such a time continues bit
//! for bit.

pub mod dopri5;
mod lu;
pub mod rosenbrock;

use serde::{Deserialize, Serialize};

use crate::mesh::Branch;
use crate::params::DriveParams;
use crate::system::{Inputs, Observation, STATES, State};

/// A system the reference integrator advances: the drive alone, or the drive
/// with further states of models coupled to it (a motor, a flexible load) in
/// one ODE. The drive's states come first, `y[..STATES]`, so the force law's
/// branches (which decide where steps must end) are the drive's.
pub trait Dynamics<const N: usize> {
    /// Inputs held constant over a call of `advance_to`.
    type Inputs: Copy + PartialEq;

    /// The drive inside.
    fn drive(&self) -> &DriveParams;

    /// The derivative `dy` of `y` under `inputs`; the observation is the
    /// drive's.
    fn derivative(&self, y: &[f64; N], inputs: &Self::Inputs, dy: &mut [f64; N]) -> Observation;

    /// Absolute tolerance of each state at tolerance scale 1.
    fn absolute_tolerances(&self) -> [f64; N];
}

/// The drive's part of a longer state vector.
#[inline]
pub fn drive_part<const N: usize>(y: &[f64; N]) -> &State {
    y[..STATES]
        .try_into()
        .expect("a coupled state starts with the drive's states")
}

impl Dynamics<STATES> for DriveParams {
    type Inputs = Inputs;

    fn drive(&self) -> &DriveParams {
        self
    }

    #[inline]
    fn derivative(&self, y: &State, inputs: &Inputs, dy: &mut State) -> Observation {
        DriveParams::derivative(self, y, inputs, dy)
    }

    fn absolute_tolerances(&self) -> State {
        let mut atol = [0.0; STATES];
        atol[0] = 4e-9; // theta0, rad
        atol[1..6].fill(4e-11); // q, rad
        atol[6..14].fill(4e-14); // bearing translations, m
        atol[14] = 4e-8; // omega0, rad/s
        atol[15..20].fill(4e-8); // q rates, rad/s
        atol[20..28].fill(4e-10); // bearing rates, m/s
        atol[28] = 4e-10; // servo integral, rad
        atol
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
    /// Changes of each mesh's contact state (drive / separated / back).
    pub contact_changes: [u64; 2],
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
        "step size {h:e} s too small at t = {t} s (a chattering contact? try a larger mesh.entry_smoothing)"
    )]
    StepTooSmall {
        /// Time (s).
        t: f64,
        /// Step (s).
        h: f64,
    },
    /// More steps than [`Budget`] allows for the span asked for.
    #[error(
        "work budget exhausted at t = {t} s: {steps} steps for this span (at most {per_second:e} per simulated second); a contact chattering without end, or inputs far outside the drive's range?"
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

/// Branch, contact and counters at the integrator's current point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Track {
    /// Branches of both meshes.
    pub branches: [Branch; 2],
    /// Contact of each mesh.
    contact: [i8; 2],
    /// Counters.
    pub stats: Stats,
}

impl Track {
    /// The bookkeeping at `y`, whose right-hand side (one evaluation, counted)
    /// gave `observation`.
    pub fn new(params: &DriveParams, y: &State, observation: &Observation) -> Self {
        Self {
            branches: params.branches(y),
            contact: observation.meshes.map(|m| m.contact),
            stats: Stats {
                rhs_evaluations: 1,
                ..Stats::default()
            },
        }
    }

    /// Records an accepted step ending on `branches` (with `observation` there).
    pub fn accept(&mut self, branches: [Branch; 2], observation: &Observation) {
        self.branches = branches;
        let contact = observation.meshes.map(|m| m.contact);
        for (count, (new, old)) in self
            .stats
            .contact_changes
            .iter_mut()
            .zip(contact.iter().zip(&self.contact))
        {
            *count += u64::from(new != old);
        }
        self.contact = contact;
        self.stats.steps += 1;
    }

    /// If the branches at a step's end, `end`, differ from the current ones, the
    /// fraction of the step (length `h`) just past the first change, found by
    /// bisection on `interpolate` (state at a fraction of the step); 1 when the
    /// change lies within the resolution of the step's end, `None` when nothing
    /// changed.
    pub fn first_change<const N: usize>(
        &self,
        params: &DriveParams,
        h: f64,
        end: [Branch; 2],
        interpolate: impl Fn(f64) -> [f64; N],
    ) -> Option<f64> {
        if end == self.branches {
            return None;
        }
        // Only the meshes that end on another branch are watched: a mesh that
        // left its branch and came back within the step is not an event at the
        // end-of-step check either.
        let changed = [0, 1].map(|m| end[m] != self.branches[m]);
        let unchanged = |y: &[f64; N]| {
            (0..2).all(|m| !changed[m] || params.branch_of(m, drive_part(y)) == self.branches[m])
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        while (hi - lo) * h > EVENT_RESOLUTION {
            let mid = 0.5 * (lo + hi);
            if unchanged(&interpolate(mid)) {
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
        Err("the stored derivative is not the system's at the stored state (another drive, or an altered state)".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_allows_its_steps_and_then_names_itself() {
        let mut budget = Budget::new(1.0, 1.0);
        let allowed = Budget::BASE;
        for _ in 0..allowed {
            budget.spend(1.0).unwrap();
        }
        let e = budget.spend(1.0005).unwrap_err();
        assert_eq!(
            e,
            IntegrationError::Budget {
                t: 1.0005,
                steps: allowed,
                per_second: Budget::PER_SECOND
            }
        );
        assert!(
            e.to_string()
                .contains("work budget exhausted at t = 1.0005 s")
        );
        // A second allows its rate on top; a span of any length stays
        // representable.
        assert_eq!(Budget::new(0.0, 1.0).left, Budget::BASE + 5_000_000);
        assert!(Budget::new(0.0, 1e300).spend(0.0).is_ok());
    }
}
