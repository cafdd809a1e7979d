//! Resolved parameters: every number the equations of motion use, derived once
//! from a resolved scenario (SI already) and held in SI units.
//!
//! The scenario crate converts the user's keys and units
//! (`Scenario::resolve`); here the SI values become the equations' own
//! quantities (shaft stiffness, damping coefficients, default servo gains), so
//! the right-hand side reads plain fields.

use std::f64::consts::{PI, TAU};

use serde::Serialize;
pub use spurdyn_scenario::resolved::Load;
pub use spurdyn_scenario::resolved::Shaping;
use spurdyn_scenario::resolved::{DriveLaw, ResolvedDrive, TorqueLimit};
use spurdyn_scenario::{DriveGeometry, StiffnessTerms};
use spurdyn_stiffness::MeshStiffness;

use crate::mesh::MeshModel;

/// A torsional shaft between two bodies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shaft {
    /// Torsional stiffness G pi d^4 / (32 l) (N m/rad).
    #[serde(rename = "stiffness_n_m_per_rad")]
    pub stiffness: f64,
    /// Damping 2 zeta sqrt(k J_eq) (N m s/rad).
    #[serde(rename = "damping_n_m_s_per_rad")]
    pub damping: f64,
}

impl Shaft {
    fn new(shear_modulus: f64, diameter: f64, length: f64, ratio: f64, j_a: f64, j_b: f64) -> Self {
        let stiffness = shear_modulus * PI * diameter.powi(4) / (32.0 * length);
        let j_eq = j_a * j_b / (j_a + j_b);
        Self {
            stiffness,
            damping: 2.0 * ratio * (stiffness * j_eq).sqrt(),
        }
    }
}

/// A gear's bearing support, the same in both directions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bearing {
    /// Stiffness (N/m).
    #[serde(rename = "stiffness_n_per_m")]
    pub stiffness: f64,
    /// Damping 2 zeta sqrt(k m) (N s/m).
    #[serde(rename = "damping_n_s_per_m")]
    pub damping: f64,
}

/// How the motor torque M0 is produced.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Drive {
    /// M0 is an input.
    Torque {
        /// Torque until an input overrides it (N m).
        #[serde(rename = "torque_nm")]
        torque: f64,
    },
    /// PI control of the motor speed.
    SpeedServo {
        /// Proportional gain (N m s/rad).
        kp: f64,
        /// Integral gain (N m/rad).
        ki: f64,
    },
    /// theta0 = omega_ref t; M0 is the reaction.
    PrescribedMotion,
}

/// Named frequencies of the drive at a given input speed (Hz).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CharacteristicFrequencies {
    /// Input shaft rotation f_in.
    pub f_in: f64,
    /// Mid shaft rotation f_in z1/z2.
    pub f_mid: f64,
    /// Twice the mid shaft rotation.
    pub f_mid_2x: f64,
    /// Output shaft rotation f_mid z3/z4.
    pub f_out: f64,
    /// Mesh frequency of pair 1, z1 f_in.
    pub f_mesh1: f64,
    /// Mesh frequency of pair 2, z3 f_mid.
    pub f_mesh2: f64,
}

impl CharacteristicFrequencies {
    /// The frequencies at input speed `f_in` (Hz) for tooth counts `z`.
    pub fn new(f_in: f64, z: [u32; 4]) -> Self {
        let z = z.map(f64::from);
        let f_mid = f_in * z[0] / z[1];
        Self {
            f_in,
            f_mid,
            f_mid_2x: 2.0 * f_mid,
            f_out: f_mid * z[2] / z[3],
            f_mesh1: z[0] * f_in,
            f_mesh2: z[2] * f_mid,
        }
    }

    /// The names of [`CharacteristicFrequencies::named`], in its order.
    pub fn names() -> impl Iterator<Item = &'static str> {
        NAMED_FREQUENCIES.iter().map(|(name, _)| *name)
    }

    /// Names and frequencies, the mesh frequencies with harmonics 2 and 3.
    pub fn named(&self) -> Vec<(String, f64)> {
        NAMED_FREQUENCIES
            .iter()
            .map(|(name, f)| (name.to_string(), f(self)))
            .collect()
    }
}

/// How a named frequency is read from [`CharacteristicFrequencies`].
type Frequency = fn(&CharacteristicFrequencies) -> f64;

/// The named frequencies: name and how it is read.
const NAMED_FREQUENCIES: [(&str, Frequency); 10] = [
    ("f_in", |c| c.f_in),
    ("f_mid", |c| c.f_mid),
    ("2f_mid", |c| c.f_mid_2x),
    ("f_out", |c| c.f_out),
    ("f_mesh1", |c| c.f_mesh1),
    ("2f_mesh1", |c| c.f_mesh1 * 2.0),
    ("3f_mesh1", |c| c.f_mesh1 * 3.0),
    ("f_mesh2", |c| c.f_mesh2),
    ("2f_mesh2", |c| c.f_mesh2 * 2.0),
    ("3f_mesh2", |c| c.f_mesh2 * 3.0),
];

/// Everything the equations of motion need, resolved and in SI units.
#[derive(Debug, Clone, Serialize)]
pub struct DriveParams {
    /// Polar inertias J0..J5 (kg m^2): motor, gears 1-4, load.
    #[serde(rename = "inertias_kg_m2")]
    pub inertia: [f64; 6],
    /// Gear masses m1..m4 (kg), for the bearing translations.
    #[serde(rename = "gear_masses_kg")]
    pub mass: [f64; 4],
    /// Base radii rb1..rb4 (m).
    #[serde(rename = "base_radii_m")]
    pub base_radius: [f64; 4],
    /// Stage ratios i1 = z2/z1 and i2 = z4/z3, and the total i = i1 i2.
    pub ratios: [f64; 3],
    /// Input, mid and output shafts.
    pub shafts: [Shaft; 3],
    /// Bearings of gears 1-4.
    pub bearings: [Bearing; 4],
    /// The two meshes.
    pub meshes: [MeshModel; 2],
    /// Motor torque law.
    pub drive: Drive,
    /// Motor torque added to the servo's or the torque drive's, a function of
    /// the input angle (empty: none).
    #[serde(skip_serializing_if = "Shaping::is_empty")]
    pub shaping: Shaping,
    /// Speed reference (rad/s of the input); also the initial speed.
    #[serde(rename = "omega_ref_rad_s")]
    pub omega_ref: f64,
    /// Load torque law.
    pub load: Load,
    /// Run length (s).
    #[serde(rename = "t_end_s")]
    pub t_end: f64,
    /// Start of the analysis window (s).
    #[serde(rename = "settle_s")]
    pub settle: f64,
    /// Output samples per second.
    #[serde(rename = "output_rate_hz")]
    pub output_rate: f64,
    /// Inertia reflected to the motor, J0 + J1 + (J2 + J3)/i1^2 + (J4 + J5)/i^2.
    #[serde(rename = "reflected_inertia_kg_m2")]
    pub reflected_inertia: f64,
    /// Frequencies at the nominal speed.
    pub characteristic_frequencies_hz: CharacteristicFrequencies,
    /// The geometry the parameters came from (pairs, gears, phases).
    pub geometry: DriveGeometry,
    /// The terms each pair's mesh stiffness was computed with (model,
    /// contact, foundation, modulus convention, smoothing).
    pub stiffness_terms: [StiffnessTerms; 2],
    /// The largest torque at the load the mesh model holds: where a pair's
    /// static deflection reaches one module (inputs beyond it are refused).
    #[serde(skip)]
    pub torque_limit: TorqueLimit,
}

/// Servo bandwidth of the default PI gains, 5 Hz.
pub const SERVO_BANDWIDTH: f64 = TAU * 5.0;

impl DriveParams {
    /// The parameters of a resolved scenario (`Scenario::resolve`).
    pub fn new(resolved: ResolvedDrive) -> Self {
        let ResolvedDrive {
            geometry,
            stiffness,
            stiffness_terms,
            errors_shown,
            motor_inertia,
            load_inertia,
            shafts: shaft_specs,
            bearing_stiffness: k_b,
            bearing_damping_ratio,
            mesh_damping_ratio,
            contact,
            drive: drive_law,
            shaping,
            load,
            run,
            torque_limit,
        } = resolved;
        let gears = &geometry.gears;
        let inertia = [
            motor_inertia,
            gears[0].body.inertia,
            gears[1].body.inertia,
            gears[2].body.inertia,
            gears[3].body.inertia,
            load_inertia,
        ];
        let mass = [0, 1, 2, 3].map(|i| gears[i].body.mass);
        let [p1, p2] = &geometry.pairs;
        let base_radius = [
            p1.pinion.base_radius,
            p1.wheel.base_radius,
            p2.pinion.base_radius,
            p2.wheel.base_radius,
        ];
        let (i1, i2) = (p1.ratio, p2.ratio);
        let joined = [(0, 1), (2, 3), (4, 5)];
        let shafts = [0, 1, 2].map(|k| {
            let (spec, (a, b)) = (shaft_specs[k], joined[k]);
            Shaft::new(
                spec.shear_modulus,
                spec.diameter,
                spec.length,
                spec.damping_ratio,
                inertia[a],
                inertia[b],
            )
        });
        let bearings = mass.map(|m| Bearing {
            stiffness: k_b,
            damping: 2.0 * bearing_damping_ratio * (k_b * m).sqrt(),
        });
        let [stiffness1, stiffness2] = stiffness;
        let mesh = |index: usize, stiffness: MeshStiffness, inertias: [f64; 2]| {
            let shown = [errors_shown[2 * index], errors_shown[2 * index + 1]];
            MeshModel::new(
                &geometry,
                index,
                stiffness,
                shown,
                inertias,
                mesh_damping_ratio,
                contact,
            )
        };
        let meshes = [
            mesh(0, stiffness1, [inertia[1], inertia[2]]),
            mesh(1, stiffness2, [inertia[3], inertia[4]]),
        ];
        let reflected_inertia = inertia[0]
            + inertia[1]
            + (inertia[2] + inertia[3]) / (i1 * i1)
            + (inertia[4] + inertia[5]) / (i1 * i2).powi(2);
        let speed_rev_s = drive_law.speed_hz();
        let drive = match drive_law {
            DriveLaw::SpeedServo {
                gain_kp, gain_ki, ..
            } => {
                let kp = gain_kp.unwrap_or(reflected_inertia * SERVO_BANDWIDTH);
                let ki = gain_ki.unwrap_or(kp * SERVO_BANDWIDTH / 4.0);
                Drive::SpeedServo { kp, ki }
            }
            DriveLaw::Torque { torque, .. } => Drive::Torque { torque },
            DriveLaw::PrescribedMotion { .. } => Drive::PrescribedMotion,
        };
        let omega_ref = TAU * speed_rev_s;
        let teeth = [
            p1.pinion.teeth,
            p1.wheel.teeth,
            p2.pinion.teeth,
            p2.wheel.teeth,
        ];
        Self {
            inertia,
            mass,
            base_radius,
            ratios: [i1, i2, i1 * i2],
            shafts,
            bearings,
            meshes,
            drive,
            shaping,
            omega_ref,
            load,
            t_end: run.t_end,
            settle: run.settle,
            output_rate: run.output_rate,
            reflected_inertia,
            characteristic_frequencies_hz: CharacteristicFrequencies::new(speed_rev_s, teeth),
            geometry,
            stiffness_terms,
            torque_limit,
        }
    }
}
