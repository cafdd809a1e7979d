//! The drive linearised about a contact state: mass and stiffness matrices in
//! absolute coordinates and their natural modes.
//!
//! Each mesh is taken in contact on the flanks asked for (the drive flanks by
//! default: the loaded drive) with its cycle-mean stiffness on each, backlash
//! and errors ignored, bearings and shafts as they are. A side in contact
//! stiffens its own line of action: the drive side's runs along y, the back
//! side's along n', which loads the bearings across y too. The drive mode decides
//! how the motor is held: with a torque input it is free, and the drive's
//! rotation appears as a rigid-body mode at 0 Hz; the speed servo's integral
//! gain acts as a torsional spring from the motor to the reference (its
//! proportional gain is damping and drops out); prescribed motion holds the motor
//! still, so its coordinate is removed (its entry in every shape is 0).

use serde::{Deserialize, Serialize};

use crate::modal::{ModalError, Mode, natural_modes};
use crate::params::{Drive, DriveParams};

/// Number of coordinates: theta0..theta5, x1..x4, y1..y4.
pub const DOF: usize = 14;

/// Names of the coordinates, in matrix order.
pub const COORDINATES: [&str; DOF] = [
    "theta0", "theta1", "theta2", "theta3", "theta4", "theta5", "x1", "x2", "x3", "x4", "y1", "y2",
    "y3", "y4",
];

/// Diagonal mass and full stiffness (row-major) of the linearised drive.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearSystem {
    /// Diagonal of the mass matrix (kg m^2 for rotations, kg for translations).
    pub mass: Vec<f64>,
    /// Stiffness matrix, row-major DOF x DOF.
    pub stiffness: Vec<f64>,
}

/// Which flanks of a mesh a linearisation takes in contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Flanks {
    /// The drive flanks (a forward load).
    #[default]
    Drive,
    /// The back flanks (a reversed load).
    Back,
    /// Both at once (a binding pair).
    Both,
}

impl DriveParams {
    /// The drive linearised at mean mesh stiffness on its drive flanks.
    pub fn linearized(&self) -> LinearSystem {
        self.linearized_about([Flanks::Drive; 2])
    }

    /// The drive linearised at mean mesh stiffness with each mesh on the
    /// flanks `flanks` names.
    pub fn linearized_about(&self, flanks: [Flanks; 2]) -> LinearSystem {
        let mut k = vec![0.0; DOF * DOF];
        let mut add = |g: &[(usize, f64)], stiffness: f64| {
            for &(i, gi) in g {
                for &(j, gj) in g {
                    k[i * DOF + j] += stiffness * gi * gj;
                }
            }
        };
        for (s, (a, b)) in self.shafts.iter().zip([(0, 1), (2, 3), (4, 5)]) {
            add(&[(a, 1.0), (b, -1.0)], s.stiffness);
        }
        let rb = &self.base_radius;
        for (m, mesh) in self.meshes.iter().enumerate() {
            let (p, w) = (2 * m, 2 * m + 1);
            let [nx, ny] = mesh.back_line;
            // delta = rb_p theta_p - rb_w theta_w + (y_p - y_w); delta' the
            // same with (d_p - d_w) . n'.
            let drive = [
                (1 + p, rb[p]),
                (1 + w, -rb[w]),
                (10 + p, 1.0),
                (10 + w, -1.0),
            ];
            let back = [
                (1 + p, rb[p]),
                (1 + w, -rb[w]),
                (10 + p, ny),
                (10 + w, -ny),
                (6 + p, nx),
                (6 + w, -nx),
            ];
            if flanks[m] != Flanks::Back {
                add(&drive, mesh.mean_stiffness);
            }
            if flanks[m] != Flanks::Drive {
                add(&back, mesh.mean_stiffness);
            }
        }
        for (g, bearing) in self.bearings.iter().enumerate() {
            add(&[(6 + g, 1.0)], bearing.stiffness);
            add(&[(10 + g, 1.0)], bearing.stiffness);
        }
        match self.drive {
            Drive::Torque { .. } => {}
            Drive::SpeedServo { ki, .. } => add(&[(0, 1.0)], ki),
            Drive::PrescribedMotion => {}
        }
        let mut mass = self.inertia.to_vec();
        mass.extend_from_slice(&self.mass);
        mass.extend_from_slice(&self.mass);
        LinearSystem { mass, stiffness: k }
    }

    /// Natural modes of the drive linearised on its drive flanks, ascending;
    /// every shape has one entry per coordinate of [`COORDINATES`].
    pub fn modes(&self) -> Result<Vec<Mode>, ModalError> {
        self.modes_about([Flanks::Drive; 2])
    }

    /// Natural modes of the drive linearised with each mesh on `flanks`.
    pub fn modes_about(&self, flanks: [Flanks; 2]) -> Result<Vec<Mode>, ModalError> {
        let system = self.linearized_about(flanks);
        if self.drive != Drive::PrescribedMotion {
            return natural_modes(&system.mass, &system.stiffness);
        }
        // The held motor: drop its row and column, then put its zero back.
        let n = DOF - 1;
        let stiffness: Vec<f64> = (1..DOF)
            .flat_map(|i| (1..DOF).map(move |j| (i, j)))
            .map(|(i, j)| system.stiffness[i * DOF + j])
            .collect();
        debug_assert_eq!(stiffness.len(), n * n);
        let mut modes = natural_modes(&system.mass[1..], &stiffness)?;
        for mode in &mut modes {
            mode.shape.insert(0, 0.0);
        }
        Ok(modes)
    }
}
