//! The drive as the integrators see it: where its right-hand side switches
//! (a mesh's force law), which states are positions, its tolerances and the
//! fast integrator's step policy for it. The integrators themselves
//! (`crate::integrator`) know no gears.

use crate::integrator::dopri5::Dopri5;
use crate::integrator::rosenbrock::{Ros2, SecondOrder, Steps};
use crate::integrator::{Dynamics, Switching};
use crate::layout::{ACROSS, ALONG, Q, SERVO, THETA0, rate};
use crate::mesh::Branch;
use crate::params::DriveParams;

use super::{Inputs, Matrix, STATES, State};

/// How long a mesh's flank state must last to count as a contact change
/// (s): a tooth pair that leaves a flank and returns within 20 us has
/// bounced at a gap of nanometres (the contact modes ring at 7-90 kHz),
/// below any tooth surface's roughness, and how many such bounces there
/// are depends on the integrator more than on the drive (BENCHMARKS.md,
/// issue 14). The raw count is kept beside it.
pub const CONTACT_DEBOUNCE: f64 = 20e-6;

/// The reference integrator on the drive alone.
pub type DriveDopri5 = Dopri5<STATES, Inputs, [Branch; 2]>;
/// The fast integrator on the drive alone: 15 positions, 14 rates.
pub type DriveRos2 = Ros2<STATES, 15, 14, Inputs, [Branch; 2]>;

/// The drive's part of a longer state vector.
#[inline]
pub fn drive_part<const N: usize>(y: &[f64; N]) -> &State {
    y[..STATES]
        .try_into()
        .expect("a coupled state starts with the drive's states")
}

/// The drive switches where a mesh's force law does, in a state that starts
/// with the drive's (the drive alone, or coupled to further models).
impl<const N: usize> Switching<N> for DriveParams {
    type Branch = [Branch; 2];

    #[inline]
    fn branch(&self, y: &[f64; N]) -> [Branch; 2] {
        self.branches(drive_part(y))
    }

    #[inline]
    fn stays_on(&self, y: &[f64; N], from: &[Branch; 2], to: &[Branch; 2]) -> bool {
        (0..2).all(|m| to[m] == from[m] || self.branch_of(m, drive_part(y)) == from[m])
    }

    fn contacts(&self, branch: &[Branch; 2]) -> [i8; 2] {
        branch.map(|b| b.contact())
    }

    fn impact(&self, from: &[Branch; 2], to: &[Branch; 2]) -> bool {
        from.iter().zip(to).any(|(a, b)| a.contacts != b.contacts)
    }

    fn debounce(&self) -> f64 {
        CONTACT_DEBOUNCE
    }
}

impl Dynamics<STATES> for DriveParams {
    type Inputs = Inputs;
    type Switching = DriveParams;

    fn switching(&self) -> &DriveParams {
        self
    }

    #[inline]
    fn derivative(&self, t: f64, y: &State, inputs: &Inputs, dy: &mut State) {
        DriveParams::derivative(self, t, y, inputs, dy);
    }

    fn derivative_and_branch(
        &self,
        t: f64,
        y: &State,
        inputs: &Inputs,
        dy: &mut State,
    ) -> [Branch; 2] {
        self.derivative_and_branches(t, y, inputs, dy).1
    }

    fn absolute_tolerances(&self) -> State {
        use crate::layout::{ACROSS, ALONG, Q, SERVO, THETA0, rate};
        let mut atol = [0.0; STATES];
        atol[THETA0] = 4e-9; // rad
        atol[rate(THETA0)] = 4e-8; // rad/s
        for q in Q {
            atol[q] = 4e-11; // rad
            atol[rate(q)] = 4e-8; // rad/s
        }
        for x in ACROSS.into_iter().chain(ALONG) {
            atol[x] = 4e-14; // m
            atol[rate(x)] = 4e-10; // m/s
        }
        atol[SERVO] = 4e-10; // rad
        atol
    }
}

/// The drive: positions are the angles, the bearing translations and the
/// servo integral (its derivative is a rate). The translations across the
/// drive lines of action are coupled too: back-flank contact loads them along
/// the back line of action.
impl SecondOrder<STATES, 15, 14> for DriveParams {
    const POSITIONS: [usize; 15] = [
        THETA0, Q[0], Q[1], Q[2], Q[3], Q[4], ACROSS[0], ACROSS[1], ACROSS[2], ACROSS[3], ALONG[0],
        ALONG[1], ALONG[2], ALONG[3], SERVO,
    ];
    const RATES: [usize; 14] = [
        rate(THETA0),
        rate(Q[0]),
        rate(Q[1]),
        rate(Q[2]),
        rate(Q[3]),
        rate(Q[4]),
        rate(ACROSS[0]),
        rate(ACROSS[1]),
        rate(ACROSS[2]),
        rate(ACROSS[3]),
        rate(ALONG[0]),
        rate(ALONG[1]),
        rate(ALONG[2]),
        rate(ALONG[3]),
    ];

    fn jacobian(&self, _: f64, y: &[f64; STATES], inputs: &Inputs, jac: &mut [f64]) {
        let mut j: Matrix = [0.0; STATES * STATES];
        DriveParams::jacobian(self, y, inputs, &mut j);
        jac.copy_from_slice(&j);
    }
}

/// The drive's step policy for the fast integrator: [`MAX_STEP`],
/// [`FINE_STEP`], [`RING_TIME`].
pub const DRIVE_STEPS: Steps = Steps {
    max: MAX_STEP,
    fine: FINE_STEP,
    ring: RING_TIME,
};

/// Largest step (s): 20 steps per millisecond of output. What sets it is the
/// numerical damping ROS2 adds to the modes it resolves: the output wheel's
/// 0.8 kHz mode and its bearing's 1.5 kHz modes, where pair 2 rattles under
/// a torque drive, take a damping ratio of 0.19 and 0.39 from 100 us steps
/// (on top of the meshes' 0.07), 0.05 and 0.18 from 50 us ones. Measured
/// over 16 gear sets against the reference (BENCHMARKS.md, issue 29): at
/// 1e-4 the torque-driven LTE p-p was 2.6 % low and pair 2 on its drive
/// flank 6 points too often; at 5e-5 the p-p, RMS and spectral lines agree
/// (paired intervals hold 0) for 1.2 times the CPU of a speed-servo run;
/// 2.5e-5 gains little more for 1.8 times.
pub const MAX_STEP: f64 = 5e-5;
/// Step while the drive rings after a tooth pair touches or leaves a flank (s):
/// resolving the impact keeps its restitution, which L-stable coarse steps
/// would damp to a fully plastic one and so change the rattling that follows.
/// 5 us resolves pair 1's contact mode; 10 us moved the paper-optimized LTE
/// peak-to-peak by 5 %, 5 us and 2.5 us agree with the reference within 0.5 %.
pub const FINE_STEP: f64 = 5e-6;
/// How long fine steps follow such a change (s): a few decay times of the
/// contact modes (mesh zeta 0.07 at 7-90 kHz).
pub const RING_TIME: f64 = 1e-4;
