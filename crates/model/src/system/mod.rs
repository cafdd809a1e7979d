//! The equations of motion (docs/model.md, "The dynamic model") in precision-keeping
//! coordinates.
//!
//! The state holds the motor angle `theta0` absolutely and every other body
//! relative to the rigid-body rotation: `q_i = theta_i - theta0 / r_i` with
//! `r = 1, i1, i1, i, i` for gears 1-4 and the load. A mesh's approach then never
//! subtracts two large angles (the rigid parts cancel identically because
//! `rb_w / rb_p = z_w / z_p`), and the load transmission error is simply `q5`,
//! accurate after any amount of rotation. Mesh positions take `theta0` and the
//! small `q` apart (see `MeshMap::position_offset`).
//!
//! The layout of the state vector is named in [`crate::layout`].

pub mod integration;

use serde::{Deserialize, Serialize};
use spurdyn_geometry::MeshPosition;

use crate::mesh::{Branch, MeshForce, Sides};
use crate::params::{Drive, DriveParams};

use crate::layout::{ACROSS, ALONG, Q, THETA0, rate};
pub use crate::layout::{RATES, SERVO, STATES};

/// A state vector.
pub type State = [f64; STATES];

/// Inputs held constant over a step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Motor torque M0 for the torque drive (N m).
    pub motor_torque: f64,
    /// Load torque M5 for the external load (N m).
    pub load_torque: f64,
    /// Speed reference (rad/s) for the servo and prescribed motion.
    pub omega_ref: f64,
}

impl Inputs {
    /// The inputs a run of `params` holds unless told otherwise: the scenario's
    /// motor torque (torque drive) or zero, no external load, the nominal speed.
    pub fn nominal(params: &DriveParams) -> Self {
        Self {
            motor_torque: match params.drive {
                Drive::Torque { torque } => torque,
                _ => 0.0,
            },
            load_torque: 0.0,
            omega_ref: params.omega_ref,
        }
    }
}

/// What the right-hand side computed besides the derivative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Observation {
    /// The two mesh forces.
    pub meshes: [MeshForce; 2],
    /// Motor torque M0 (N m).
    pub motor_torque: f64,
    /// Load torque M5 (N m).
    pub load_torque: f64,
}

impl DriveParams {
    /// Both sides' mesh positions of the two pinions (gear 1 at `theta0 +
    /// q1`, gear 3 at `theta0 / i1 + q3`).
    #[inline]
    pub fn positions(&self, y: &State) -> [Sides<MeshPosition>; 2] {
        [self.position_of(0, y), self.position_of(1, y)]
    }

    /// Both sides' positions of mesh `mesh` (0 or 1) alone.
    #[inline]
    fn position_of(&self, mesh: usize, y: &State) -> Sides<MeshPosition> {
        let pinion_angle = if mesh == 0 {
            y[THETA0]
        } else {
            y[THETA0] / self.ratios[0]
        };
        self.meshes[mesh].positions(pinion_angle, y[Q[2 * mesh]])
    }

    /// The approaches of both meshes, each side along its own line of action:
    /// `delta = rb_p q_p - rb_w q_w + (d_p - d_w) . n` and `delta'` the same
    /// along n'.
    #[inline]
    pub fn approaches(&self, y: &State) -> [Sides<f64>; 2] {
        [self.approach(0, y), self.approach(1, y)]
    }

    /// The approaches of mesh `mesh` (0 or 1) alone, of positions `y` (a
    /// state, or from [`RATES`] on its rates).
    #[inline]
    fn approach(&self, mesh: usize, y: &[f64]) -> Sides<f64> {
        let rb = &self.base_radius;
        let (p, w) = (2 * mesh, 2 * mesh + 1);
        let turning = rb[p] * y[Q[p]] - rb[w] * y[Q[w]];
        let [nx, ny] = self.meshes[mesh].back_line;
        let along = y[ALONG[p]] - y[ALONG[w]];
        let across = y[ACROSS[p]] - y[ACROSS[w]];
        Sides {
            drive: turning + along,
            back: turning + ny * along + nx * across,
        }
    }

    /// The approaches' rates of both meshes.
    #[inline]
    pub fn approach_rates(&self, y: &State) -> [Sides<f64>; 2] {
        let v = &y[RATES..SERVO];
        [self.approach(0, v), self.approach(1, v)]
    }

    /// Branch of each mesh's force law (for event location).
    #[inline]
    pub fn branches(&self, y: &State) -> [Branch; 2] {
        [self.branch_of(0, y), self.branch_of(1, y)]
    }

    /// Branch of mesh `mesh` (0 or 1) alone: event location bisects only on
    /// the meshes whose branch changed over a step.
    #[inline]
    pub fn branch_of(&self, mesh: usize, y: &State) -> Branch {
        self.meshes[mesh].branch(self.position_of(mesh, y), self.approach(mesh, y))
    }

    /// The derivative `dy` of state `y` at time `t` (s) under `inputs`;
    /// allocation-free. Time enters only through a load law given in it.
    #[inline]
    pub fn derivative(&self, t: f64, y: &State, inputs: &Inputs, dy: &mut State) -> Observation {
        let (positions, approach, rates) = (
            self.positions(y),
            self.approaches(y),
            self.approach_rates(y),
        );
        let meshes = [0, 1].map(|m| self.meshes[m].force(positions[m], approach[m], rates[m]));
        self.motion(t, y, inputs, meshes, dy)
    }

    /// [`DriveParams::derivative`] and the branch at `y`
    /// ([`DriveParams::branches`]) from one evaluation of each mesh's
    /// springs: what an integrator needs at a step's end.
    #[inline]
    pub fn derivative_and_branches(
        &self,
        t: f64,
        y: &State,
        inputs: &Inputs,
        dy: &mut State,
    ) -> (Observation, [Branch; 2]) {
        let (positions, approach, rates) = (
            self.positions(y),
            self.approaches(y),
            self.approach_rates(y),
        );
        let both =
            [0, 1].map(|m| self.meshes[m].force_and_branch(positions[m], approach[m], rates[m]));
        let meshes = both.map(|(force, _)| force);
        (
            self.motion(t, y, inputs, meshes, dy),
            both.map(|(_, branch)| branch),
        )
    }

    /// The derivative given the two mesh forces at `y`.
    #[inline]
    fn motion(
        &self,
        t: f64,
        y: &State,
        inputs: &Inputs,
        meshes: [MeshForce; 2],
        dy: &mut State,
    ) -> Observation {
        let rb = &self.base_radius;
        let j = &self.inertia;
        let [i1, _, i] = self.ratios;
        let v = &y[RATES..SERVO];
        let [s1, s2, s3] = &self.shafts;
        let [q1, q2, q3, q4, q5] = Q;
        let t1 = -s1.stiffness * y[q1] - s1.damping * v[q1];
        let t2 = s2.stiffness * (y[q2] - y[q3]) + s2.damping * (v[q2] - v[q3]);
        let t3 = s3.stiffness * (y[q4] - y[q5]) + s3.damping * (v[q4] - v[q5]);
        let (f1, f2) = (meshes[0].force, meshes[1].force);

        let m5 = self.load.torque(y[THETA0], t, inputs.load_torque);
        // The shaping torque adds to the torque drive's and the servo's; an
        // empty one is skipped rather than added as 0 (a -0 torque stays -0).
        let shaped = |m0: f64| {
            if self.shaping.is_empty() {
                m0
            } else {
                m0 + self.shaping.torque(y[THETA0])
            }
        };
        let (m0, theta0_rate, theta0_acc) = match self.drive {
            Drive::Torque { .. } => {
                let m0 = shaped(inputs.motor_torque);
                (m0, v[THETA0], (m0 - t1) / j[0])
            }
            Drive::SpeedServo { kp, ki } => {
                let m0 = shaped(kp * (inputs.omega_ref - v[THETA0]) + ki * y[SERVO]);
                (m0, v[THETA0], (m0 - t1) / j[0])
            }
            // The motor follows the reference exactly; its torque is the reaction.
            Drive::PrescribedMotion => (t1, inputs.omega_ref, 0.0),
        };
        dy[THETA0] = theta0_rate;
        dy[THETA0 + 1..RATES].copy_from_slice(&v[THETA0 + 1..]);
        dy[rate(THETA0)] = theta0_acc;
        let acc = [
            (t1 - rb[0] * f1) / j[1],
            (rb[1] * f1 - t2) / j[2],
            (t2 - rb[2] * f2) / j[3],
            (rb[3] * f2 - t3) / j[4],
            (t3 - m5) / j[5],
        ];
        let reference = [
            theta0_acc,
            theta0_acc / i1,
            theta0_acc / i1,
            theta0_acc / i,
            theta0_acc / i,
        ];
        for b in 0..5 {
            dy[rate(Q[b])] = acc[b] - reference[b];
        }
        // Each pair's force vector on its wheel, G = F n + F' n' (x, y); on
        // the pinion -G.
        let vectors = [0, 1].map(|m| self.meshes[m].force_vector(meshes[m].sides));
        for g in 0..4 {
            let (k, c, m) = (
                self.bearings[g].stiffness,
                self.bearings[g].damping,
                self.mass[g],
            );
            let sign = if g % 2 == 0 { -1.0 } else { 1.0 };
            let [gx, gy] = vectors[g / 2];
            let (x, y_) = (ACROSS[g], ALONG[g]);
            dy[rate(x)] = (sign * gx - c * v[x] - k * y[x]) / m;
            dy[rate(y_)] = (sign * gy - c * v[y_] - k * y[y_]) / m;
        }
        dy[SERVO] = match self.drive {
            Drive::SpeedServo { .. } => inputs.omega_ref - v[THETA0],
            _ => 0.0,
        };
        Observation {
            meshes,
            motor_torque: m0,
            load_torque: m5,
        }
    }
}

/// A dense STATES x STATES matrix, row-major.
pub type Matrix = [f64; STATES * STATES];

impl DriveParams {
    /// The Jacobian of [`DriveParams::derivative`] at `y` on its current branch
    /// (mesh slopes from [`crate::mesh::MeshModel::force_slopes`]; the slow
    /// dependence of mesh stiffness, error and sine/linear load on position is
    /// kept only where it is exact and cheap: the load's dependence on theta0).
    // Row and column indices are the physics here (state numbers), so the
    // loops index several arrays by them on purpose.
    #[allow(clippy::needless_range_loop)]
    pub fn jacobian(&self, y: &State, inputs: &Inputs, jac: &mut Matrix) {
        // Independent of time: a law in time has no slope in the state.
        jac.fill(0.0);
        let mut set = |row: usize, col: usize, value: f64| jac[row * STATES + col] += value;
        let rb = &self.base_radius;
        let j = &self.inertia;
        let [i1, _, i] = self.ratios;
        let [s1, s2, s3] = &self.shafts;
        // Kinematics: d(position)/dt = rate.
        if self.drive != Drive::PrescribedMotion {
            set(THETA0, rate(THETA0), 1.0);
        }
        for k in THETA0 + 1..RATES {
            set(k, rate(k), 1.0);
        }
        let positions = self.positions(y);
        let approach = self.approaches(y);
        let rates = self.approach_rates(y);
        let slopes = [
            self.meshes[0].force_slopes(positions[0], approach[0], rates[0]),
            self.meshes[1].force_slopes(positions[1], approach[1], rates[1]),
        ];
        // Gradients of each side's approach over the positions (and, the
        // same, of their rates over the rates).
        let grads = |m: usize| -> Sides<[(usize, f64); 6]> {
            let (p, w) = (2 * m, 2 * m + 1);
            let [nx, ny] = self.meshes[m].back_line;
            let side = |along: f64, across: f64| {
                [
                    (Q[p], rb[p]),
                    (Q[w], -rb[w]),
                    (ALONG[p], along),
                    (ALONG[w], -along),
                    (ACROSS[p], across),
                    (ACROSS[w], -across),
                ]
            };
            Sides {
                drive: side(1.0, 0.0),
                back: side(ny, nx),
            }
        };
        // Generalised forces on each body as linear combinations of the states:
        // (row of the body's acceleration, [(state, coefficient)]).
        let mut torque = [[0.0; STATES]; 6];
        // T1 = -k1 q1 - c1 v1 acts +T1 on gear 1, -T1 on the motor.
        let t1 = [(Q[0], -s1.stiffness), (rate(Q[0]), -s1.damping)];
        let t2 = [
            (Q[1], s2.stiffness),
            (Q[2], -s2.stiffness),
            (rate(Q[1]), s2.damping),
            (rate(Q[2]), -s2.damping),
        ];
        let t3 = [
            (Q[3], s3.stiffness),
            (Q[4], -s3.stiffness),
            (rate(Q[3]), s3.damping),
            (rate(Q[4]), -s3.damping),
        ];
        for &(c, a) in &t1 {
            torque[0][c] -= a;
            torque[1][c] += a;
        }
        for &(c, a) in &t2 {
            torque[2][c] -= a;
            torque[3][c] += a;
        }
        for &(c, a) in &t3 {
            torque[4][c] -= a;
            torque[5][c] += a;
        }
        // Each side's force as a linear combination of the states, and the
        // net force on the wheel's rotation.
        let mut side_force = [[[0.0; STATES]; 2]; 2];
        for m in 0..2 {
            let g = grads(m);
            for (s, (grad, slope)) in [(g.drive, slopes[m].drive), (g.back, slopes[m].back)]
                .into_iter()
                .enumerate()
            {
                for &(c, gc) in &grad {
                    side_force[m][s][c] += slope.0 * gc;
                    side_force[m][s][rate(c)] += slope.1 * gc;
                }
            }
        }
        let force = side_force.map(|[drive, back]| {
            let mut net = [0.0; STATES];
            for c in 0..STATES {
                net[c] = drive[c] + back[c];
            }
            net
        });
        for c in 0..STATES {
            torque[1][c] -= rb[0] * force[0][c];
            torque[2][c] += rb[1] * force[0][c];
            torque[3][c] -= rb[2] * force[1][c];
            torque[4][c] += rb[3] * force[1][c];
        }
        if !self.shaping.is_empty() {
            torque[0][THETA0] += self.shaping.slope(y[THETA0]);
        }
        match self.drive {
            Drive::Torque { .. } => {}
            Drive::SpeedServo { kp, ki } => {
                torque[0][rate(THETA0)] -= kp;
                torque[0][SERVO] += ki;
                set(SERVO, rate(THETA0), -1.0);
            }
            Drive::PrescribedMotion => torque[0] = [0.0; STATES],
        }
        let _ = inputs;
        torque[5][THETA0] -= self.load.slope(y[THETA0]);
        // Accelerations: theta0'' = torque0 / J0; q_b'' = torque_b / J_b - theta0'' / r_b.
        let reference = [1.0, i1, i1, i, i];
        for c in 0..STATES {
            let a0 = torque[0][c] / j[0];
            set(rate(THETA0), c, a0);
            for b in 0..5 {
                set(
                    rate(Q[b]),
                    c,
                    torque[1 + b][c] / j[1 + b] - a0 / reference[b],
                );
            }
        }
        // Bearings: the force vector G = F n + F' n' on the wheel, -G on the
        // pinion.
        let load = [-1.0, 1.0, -1.0, 1.0];
        for g in 0..4 {
            let (k, c, m) = (
                self.bearings[g].stiffness,
                self.bearings[g].damping,
                self.mass[g],
            );
            let (x, y_) = (ACROSS[g], ALONG[g]);
            set(rate(x), x, -k / m);
            set(rate(x), rate(x), -c / m);
            set(rate(y_), y_, -k / m);
            set(rate(y_), rate(y_), -c / m);
            let mesh = g / 2;
            let [nx, ny] = self.meshes[mesh].back_line;
            let [drive, back] = &side_force[mesh];
            for col in 0..STATES {
                set(rate(x), col, load[g] * nx * back[col] / m);
                set(rate(y_), col, load[g] * (drive[col] + ny * back[col]) / m);
            }
        }
    }
}
