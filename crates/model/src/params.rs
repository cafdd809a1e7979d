//! Resolved parameters: every number the equations of motion use, derived once
//! from a scenario and held in SI units.
//!
//! Building `DriveParams` is the only place where the scenario's user-facing
//! keys meet the physics; the right-hand side reads plain fields.

use std::f64::consts::{PI, TAU};

use serde::Serialize;
use spurdyn_scenario::format::{DriveSpec, LoadTorqueSpec};
use spurdyn_scenario::{DriveGeometry, Scenario, ScenarioError};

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

/// The load torque M5 law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Load {
    /// M5 = F_d.
    Constant {
        /// F_d (N m).
        #[serde(rename = "torque_nm")]
        torque: f64,
    },
    /// M5 = 2 F_d theta0 / theta0_end.
    Linear {
        /// F_d (N m).
        #[serde(rename = "mean_nm")]
        mean: f64,
        /// theta0 at the end of the run (rad).
        #[serde(rename = "theta_end_rad")]
        theta_end: f64,
    },
    /// M5 = F_d + A sin(2 pi f theta0 + phi).
    Sine {
        /// F_d (N m).
        #[serde(rename = "mean_nm")]
        mean: f64,
        /// A (N m).
        #[serde(rename = "amplitude_nm")]
        amplitude: f64,
        /// f (cycles per radian of input angle).
        #[serde(rename = "frequency_cycles_per_rad")]
        frequency: f64,
        /// phi (rad).
        #[serde(rename = "phase_rad")]
        phase: f64,
    },
    /// M5 is an input.
    External,
}

impl Load {
    /// dM5 / d theta0 (N m/rad).
    #[inline]
    pub fn slope(&self, theta0: f64) -> f64 {
        match *self {
            Load::Linear { mean, theta_end } => 2.0 * mean / theta_end,
            Load::Sine {
                amplitude,
                frequency,
                phase,
                ..
            } => amplitude * TAU * frequency * (TAU * frequency * theta0 + phase).cos(),
            Load::Constant { .. } | Load::External => 0.0,
        }
    }

    /// M5 at input angle `theta0`, with `external` the input value.
    #[inline]
    pub fn torque(&self, theta0: f64, external: f64) -> f64 {
        match *self {
            Load::Constant { torque } => torque,
            Load::Linear { mean, theta_end } => 2.0 * mean * theta0 / theta_end,
            Load::Sine {
                mean,
                amplitude,
                frequency,
                phase,
            } => mean + amplitude * (TAU * frequency * theta0 + phase).sin(),
            Load::External => external,
        }
    }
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

    /// Names and frequencies, the mesh frequencies with harmonics 2 and 3.
    pub fn named(&self) -> Vec<(String, f64)> {
        let mut out = vec![
            ("f_in".to_string(), self.f_in),
            ("f_mid".to_string(), self.f_mid),
            ("2f_mid".to_string(), self.f_mid_2x),
            ("f_out".to_string(), self.f_out),
        ];
        for (name, f) in [("f_mesh1", self.f_mesh1), ("f_mesh2", self.f_mesh2)] {
            out.push((name.to_string(), f));
            for h in 2..=3 {
                out.push((format!("{h}{name}"), f * f64::from(h)));
            }
        }
        out
    }
}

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
}

/// Servo bandwidth of the default PI gains, 5 Hz.
pub const SERVO_BANDWIDTH: f64 = TAU * 5.0;

impl DriveParams {
    /// Resolves `scenario`.
    pub fn new(scenario: &Scenario) -> Result<Self, ScenarioError> {
        let geometry = scenario.geometry()?;
        let gears = &geometry.gears;
        let inertia = [
            scenario.motor.inertia_kg_m2,
            gears[0].body.inertia,
            gears[1].body.inertia,
            gears[2].body.inertia,
            gears[3].body.inertia,
            scenario.load.inertia_kg_m2,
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
        let specs = [
            &scenario.shafts.input,
            &scenario.shafts.mid,
            &scenario.shafts.output,
        ];
        let joined = [(0, 1), (2, 3), (4, 5)];
        let mut shafts = Vec::with_capacity(3);
        for (index, (spec, (a, b))) in specs.into_iter().zip(joined).enumerate() {
            let key = ["shafts.input", "shafts.mid", "shafts.output"][index];
            let material = scenario.material(&spec.material, &format!("{key}.material"))?;
            shafts.push(Shaft::new(
                material.shear_modulus,
                spec.diameter_mm / 1e3,
                spec.length_mm / 1e3,
                spec.damping_ratio,
                inertia[a],
                inertia[b],
            ));
        }
        let k_b = scenario.bearings.stiffness_n_per_m;
        let bearings = mass.map(|m| Bearing {
            stiffness: k_b,
            damping: 2.0 * scenario.bearings.damping_ratio * (k_b * m).sqrt(),
        });
        let meshes = [
            MeshModel::new(scenario, &geometry, 0, [inertia[1], inertia[2]])?,
            MeshModel::new(scenario, &geometry, 1, [inertia[3], inertia[4]])?,
        ];
        let reflected_inertia = inertia[0]
            + inertia[1]
            + (inertia[2] + inertia[3]) / (i1 * i1)
            + (inertia[4] + inertia[5]) / (i1 * i2).powi(2);
        let (drive, speed_rev_s) = match scenario.drive {
            DriveSpec::SpeedServo {
                speed_rev_s,
                gain_kp,
                gain_ki,
            } => {
                let kp = gain_kp.unwrap_or(reflected_inertia * SERVO_BANDWIDTH);
                let ki = gain_ki.unwrap_or(kp * SERVO_BANDWIDTH / 4.0);
                (Drive::SpeedServo { kp, ki }, speed_rev_s)
            }
            DriveSpec::Torque { torque_nm } => (Drive::Torque { torque: torque_nm }, 0.0),
            DriveSpec::PrescribedMotion { speed_rev_s } => (Drive::PrescribedMotion, speed_rev_s),
        };
        let omega_ref = TAU * speed_rev_s;
        let t_end = scenario.run.t_end_s;
        let load = match scenario.load.torque {
            LoadTorqueSpec::Constant { torque_nm } => Load::Constant { torque: torque_nm },
            LoadTorqueSpec::Linear { mean_nm } => {
                let theta_end = omega_ref * t_end;
                if theta_end.abs() < f64::MIN_POSITIVE {
                    return Err(scenario.locate(ScenarioError::Design {
                        key: "load.torque".into(),
                        message: "a linear load needs a non-zero input speed (it is defined over the input angle of the run)".into(),
                    }));
                }
                Load::Linear {
                    mean: mean_nm,
                    theta_end,
                }
            }
            LoadTorqueSpec::Sine {
                mean_nm,
                amplitude_nm,
                frequency_cycles_per_rad,
                phase_deg,
            } => Load::Sine {
                mean: mean_nm,
                amplitude: amplitude_nm,
                frequency: frequency_cycles_per_rad,
                phase: phase_deg.to_radians(),
            },
            LoadTorqueSpec::External {} => Load::External,
        };
        let teeth = [
            p1.pinion.teeth,
            p1.wheel.teeth,
            p2.pinion.teeth,
            p2.wheel.teeth,
        ];
        Ok(Self {
            inertia,
            mass,
            base_radius,
            ratios: [i1, i2, i1 * i2],
            shafts: shafts.try_into().expect("three shafts"),
            bearings,
            meshes,
            drive,
            omega_ref,
            load,
            t_end,
            settle: scenario.run.settle_s,
            output_rate: scenario.run.output_rate_hz,
            reflected_inertia,
            characteristic_frequencies_hz: CharacteristicFrequencies::new(speed_rev_s, teeth),
            geometry,
        })
    }
}
