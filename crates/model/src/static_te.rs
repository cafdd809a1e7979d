//! Static transmission error: the same force laws with inertia and damping
//! removed, solved as an equilibrium at each input position.
//!
//! The gear train is statically determinate in torque: the load torque fixes
//! every shaft torque and each pair's net force on its wheel's rotation (`T3 =
//! M5`, `F2 = T3/rb4`, `T2 = rb3 F2`, `F1 = T2/rb2`, `T1 = rb1 F1`). How a pair
//! carries its net force is not: one side alone (the drive flanks under a
//! forward load, the back flanks under a reversed one) gives the approach of that
//! side's monotone spring law and the bearings' yield along its line of action
//! in closed form; a pair that binds carries it as a drive force and a back
//! force pressing against each other, found as the minimum of the pair's
//! potential energy (both sides' springs and the bearings', a convex piecewise
//! quadratic) by Newton's method. Walking the chain from the motor to the load
//! gives every coordinate. With zero load the result is the kinematic
//! transmission error of the errors alone, at the drive-flank contact limit.

use serde::Serialize;

use crate::layout::{ACROSS, ALONG, Q, SERVO, STATES, THETA0, rate};
use spurdyn_geometry::MeshPosition;

use crate::mesh::{MeshModel, Sides};
use crate::params::DriveParams;
use crate::system::State;

/// Static equilibrium at one input position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StaticPoint {
    /// Input angle (rad).
    #[serde(rename = "theta0_rad")]
    pub theta0: f64,
    /// Relative rotations q1..q5 (rad).
    #[serde(rename = "q_rad")]
    pub q: [f64; 5],
    /// Bearing translations x1..x4 across the lines of action (m).
    #[serde(rename = "x_m")]
    pub x: [f64; 4],
    /// Bearing translations y1..y4 along the lines of action (m).
    #[serde(rename = "y_m")]
    pub y: [f64; 4],
    /// Net mesh forces on the wheels' rotation (N).
    #[serde(rename = "forces_n")]
    pub forces: [f64; 2],
    /// Each pair's drive (>= 0) and back (<= 0) force (N).
    #[serde(rename = "side_forces_n")]
    pub sides: [Sides<f64>; 2],
    /// Drive-side mesh approaches (m).
    #[serde(rename = "approach_m")]
    pub approach: [f64; 2],
    /// Back-side mesh approaches (m).
    #[serde(rename = "back_approach_m")]
    pub back_approach: [f64; 2],
    /// Shaft torques T1..T3 (N m).
    #[serde(rename = "shaft_torques_nm")]
    pub torques: [f64; 3],
}

impl StaticPoint {
    /// Load transmission error theta5 - theta0 / i (rad).
    pub fn lte(&self) -> f64 {
        self.q[4]
    }
}

/// One pair in static equilibrium under a net force.
struct PairEquilibrium {
    /// Torsional approach `rb_p q_p - rb_w q_w` (m).
    turning: f64,
    /// Both sides' approaches (m).
    approach: Sides<f64>,
    /// Both sides' forces (N).
    force: Sides<f64>,
    /// The force vector on the wheel, `G = F n + F' n'`, (x, y) in N.
    vector: [f64; 2],
}

/// Newton iterations allowed to settle a binding pair; each one that changes
/// the contacts halves at most [`MAX_HALVINGS`] times.
const MAX_NEWTON: usize = 200;
const MAX_HALVINGS: usize = 60;

impl MeshModel {
    /// The pair's equilibrium at positions `pos` under net force `net` (N),
    /// the bearings' compliances summed to `compliance` (m/N, pinion's plus
    /// wheel's). NaN approaches when none exists (a non-finite position).
    fn equilibrium(&self, pos: Sides<MeshPosition>, net: f64, compliance: f64) -> PairEquilibrium {
        let c2 = self.back_line[1]; // n . n' = cos 2 alpha'
        // One side alone: the closed form, kept unless the other side presses.
        let single = if net >= 0.0 {
            let delta = self.static_drive_approach(pos.drive, net);
            let turning = delta + compliance * net;
            Sides {
                drive: (delta, net),
                back: (turning - compliance * c2 * net, 0.0),
            }
        } else {
            let back = self.static_back_approach(pos.back, net);
            let turning = back + compliance * net;
            Sides {
                drive: (turning - compliance * c2 * net, 0.0),
                back: (back, net),
            }
        };
        let approach = Sides {
            drive: single.drive.0,
            back: single.back.0,
        };
        let springs = self.static_springs(pos, approach);
        let other_presses = if net >= 0.0 {
            springs.back.0 != 0.0
        } else {
            springs.drive.0 != 0.0
        };
        if !other_presses {
            let force = Sides {
                drive: single.drive.1,
                back: single.back.1,
            };
            return PairEquilibrium {
                turning: approach.drive + compliance * (force.drive + c2 * force.back),
                approach,
                force,
                vector: self.force_vector(force),
            };
        }
        // Start Newton at the single-side solution: tau, and rho = -compliance G.
        let turning = approach.drive + compliance * (single.drive.1 + c2 * single.back.1);
        let vector = self.force_vector(Sides {
            drive: single.drive.1,
            back: single.back.1,
        });
        let start = [turning, -compliance * vector[0], -compliance * vector[1]];
        self.binding_equilibrium(pos, net, compliance, start)
    }

    /// A binding pair's equilibrium by Newton's method on its potential energy
    /// `V(tau, rho) = V_drive(tau + rho . n) + V_back(tau + rho . n') + |rho|^2
    /// / (2 compliance) - net tau` over the torsional approach tau and the
    /// bearings' relative displacement rho, started at `start` = (tau, rho_x,
    /// rho_y). Convex and piecewise quadratic,
    /// so each Newton step on a fixed set of pressing slots is exact and a
    /// halving of the step keeps the energy falling when the set changes.
    fn binding_equilibrium(
        &self,
        pos: Sides<MeshPosition>,
        net: f64,
        compliance: f64,
        start: [f64; 3],
    ) -> PairEquilibrium {
        let [nx, ny] = self.back_line;
        let approach = |z: &[f64; 3]| Sides {
            drive: z[0] + z[2],
            back: z[0] + nx * z[1] + ny * z[2],
        };
        // z = (tau, rho_x, rho_y); the energy and its gradient and Hessian.
        let evaluate = |z: &[f64; 3]| {
            let springs = self.static_springs(pos, approach(z));
            let (f, k, v) = springs.drive;
            let (fb, kb, vb) = springs.back;
            let energy = v + vb + (z[1] * z[1] + z[2] * z[2]) / (2.0 * compliance) - net * z[0];
            let gradient = [
                f + fb - net,
                nx * fb + z[1] / compliance,
                f + ny * fb + z[2] / compliance,
            ];
            let (a, b) = ([1.0, 0.0, 1.0], [1.0, nx, ny]);
            let mut hessian = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    hessian[i][j] = k * a[i] * a[j] + kb * b[i] * b[j];
                }
                if i > 0 {
                    hessian[i][i] += 1.0 / compliance;
                }
            }
            (energy, gradient, hessian, Sides { drive: f, back: fb })
        };
        let mut z = start;
        let (mut energy, mut gradient, mut hessian, mut force) = evaluate(&z);
        for _ in 0..MAX_NEWTON {
            // Settled when every component of the gradient (a force) is
            // round-off beside the forces in play.
            let scale = net.abs().max(force.drive).max(1e-6);
            if gradient.iter().all(|g| g.abs() <= 1e-10 * scale) {
                break;
            }
            let Some(step) = solve3(&hessian, &gradient) else {
                break;
            };
            let mut t = 1.0;
            let mut moved = false;
            for _ in 0..MAX_HALVINGS {
                let trial = [z[0] - t * step[0], z[1] - t * step[1], z[2] - t * step[2]];
                let next = evaluate(&trial);
                if next.0 <= energy {
                    z = trial;
                    (energy, gradient, hessian, force) = next;
                    moved = true;
                    break;
                }
                t *= 0.5;
            }
            if !moved {
                break;
            }
        }
        let approach = approach(&z);
        PairEquilibrium {
            turning: z[0],
            approach,
            force,
            vector: self.force_vector(force),
        }
    }
}

/// The solution of the 3 x 3 system `a x = b` by Cramer's rule; `None` when
/// `a` is singular (no slot presses on one of the sides).
fn solve3(a: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if !(d.is_finite() && d.abs() > 0.0) {
        return None;
    }
    let mut x = [0.0; 3];
    for (col, xi) in x.iter_mut().enumerate() {
        let mut m = *a;
        for row in 0..3 {
            m[row][col] = b[row];
        }
        *xi = det(&m) / d;
    }
    Some(x)
}

impl DriveParams {
    /// The equilibrium at input angle `theta0` under load torque `load_torque`.
    pub fn static_equilibrium(&self, theta0: f64, load_torque: f64) -> StaticPoint {
        let rb = &self.base_radius;
        let k = self.shafts.map(|s| s.stiffness);
        let kb = self.bearings.map(|b| b.stiffness);
        let t3 = load_torque;
        let f2 = t3 / rb[3];
        let t2 = rb[2] * f2;
        let f1 = t2 / rb[1];
        let t1 = rb[0] * f1;
        let q1 = -t1 / k[0];
        let first = self.meshes[0].equilibrium(
            self.meshes[0].positions(theta0, q1),
            f1,
            1.0 / kb[0] + 1.0 / kb[1],
        );
        let q2 = (rb[0] * q1 - first.turning) / rb[1];
        let q3 = q2 - t2 / k[1];
        let second = self.meshes[1].equilibrium(
            self.meshes[1].positions(theta0 / self.ratios[0], q3),
            f2,
            1.0 / kb[2] + 1.0 / kb[3],
        );
        let q4 = (rb[2] * q3 - second.turning) / rb[3];
        let q5 = q4 - t3 / k[2];
        // The bearings yield under -G (pinion) and G (wheel).
        let pairs = [&first, &second];
        let translation = |axis: usize| {
            [0, 1, 2, 3].map(|g| {
                let sign = if g % 2 == 0 { -1.0 } else { 1.0 };
                sign * pairs[g / 2].vector[axis] / kb[g]
            })
        };
        StaticPoint {
            theta0,
            q: [q1, q2, q3, q4, q5],
            x: translation(0),
            y: translation(1),
            forces: [f1, f2],
            sides: [first.force, second.force],
            approach: [first.approach.drive, second.approach.drive],
            back_approach: [first.approach.back, second.approach.back],
            torques: [t1, t2, t3],
        }
    }

    /// The state of quasi-static equilibrium at time `t` and angle `theta0`
    /// under the load law, every body turning at the speed `omega` of the
    /// input: the start of a run, or a static TE sample.
    pub fn initial_state(&self, t: f64, theta0: f64, omega: f64, external_load: f64) -> State {
        let p = self.static_equilibrium(theta0, self.load.torque(theta0, t, external_load));
        let mut y = [0.0; STATES];
        y[THETA0] = theta0;
        for (&i, &q) in Q.iter().zip(&p.q) {
            y[i] = q;
        }
        for (&i, &along) in ALONG.iter().zip(&p.y) {
            y[i] = along;
        }
        for (&i, &across) in ACROSS.iter().zip(&p.x) {
            y[i] = across;
        }
        y[rate(THETA0)] = omega;
        if let crate::params::Drive::SpeedServo { ki, .. } = self.drive {
            // The integral state that makes the servo torque balance the load.
            if ki > 0.0 {
                y[SERVO] = p.torques[0] / ki;
            }
        }
        y
    }
}
