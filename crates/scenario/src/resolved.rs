//! The scenario resolved: every value the equations of motion read, converted
//! to SI and typed, with the materials looked up and the mesh stiffness
//! tabulated. This is the only thing the model crate reads from a scenario, so
//! the file format (key names, user units, `kind` tags) stays in this crate.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};
use spurdyn_stiffness::MeshStiffness;

use crate::format::{DriveSpec, LoadTorqueSpec, PhaseReference, ShaftSpec, ShapingSpec};
use crate::resolve::{DriveGeometry, StiffnessTerms, mm};
use crate::{Scenario, ScenarioError};

/// How the mesh sees the errors of the slots in contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactModel {
    /// Every active slot is its own contact with its own error.
    PerPair,
    /// One mesh spring with the stiffness-weighted error.
    Weighted,
}

/// The Hertzian contact term of the potential-energy model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HertzModel {
    /// `pi b E* / 2`, independent of load (MODEL.md).
    #[default]
    Linear,
    /// The loaded Hertzian strip at the design load (Weber & Banaschek).
    Strip,
}

/// Which of a gear's errors the mesh sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ErrorsShown {
    /// Its profile error.
    pub profile: bool,
    /// Its index error.
    pub index: bool,
}

/// A solid round shaft in torsion (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedShaft {
    /// Shear modulus of its material (Pa).
    pub shear_modulus: f64,
    /// Diameter (m).
    pub diameter: f64,
    /// Free length (m).
    pub length: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
}

/// How the motor torque is produced (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DriveLaw {
    /// PI control of the motor speed.
    SpeedServo {
        /// Speed reference (input revolutions per second, Hz).
        speed_hz: f64,
        /// Proportional gain (N m s/rad); `None`: the model's default.
        gain_kp: Option<f64>,
        /// Integral gain (N m/rad); `None`: the model's default.
        gain_ki: Option<f64>,
    },
    /// A given motor torque.
    Torque {
        /// Mean M0 (N m): as given, or the load's mean reflected to the motor.
        torque: f64,
        /// Speed the run starts at (input revolutions per second, Hz).
        speed_hz: f64,
    },
    /// The motor angle follows the speed exactly.
    PrescribedMotion {
        /// Speed (input revolutions per second, Hz).
        speed_hz: f64,
    },
}

impl DriveLaw {
    /// The nominal input speed (Hz): the servo's reference, the prescribed
    /// speed, or the speed a torque drive starts at.
    pub fn speed_hz(&self) -> f64 {
        match *self {
            DriveLaw::SpeedServo { speed_hz, .. }
            | DriveLaw::PrescribedMotion { speed_hz }
            | DriveLaw::Torque { speed_hz, .. } => speed_hz,
        }
    }
}

/// The load torque law M5 (SI; angles in rad of the input shaft). Its
/// value is part of the law, so it lives here with it.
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
        /// theta0 at the end of the run at the nominal speed (rad).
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
    /// M5 = F_d + A sin(2 pi f t + phi), in time.
    SineInTime {
        /// F_d (N m).
        #[serde(rename = "mean_nm")]
        mean: f64,
        /// A (N m).
        #[serde(rename = "amplitude_nm")]
        amplitude: f64,
        /// f (Hz).
        #[serde(rename = "frequency_hz")]
        frequency: f64,
        /// phi (rad).
        #[serde(rename = "phase_rad")]
        phase: f64,
    },
    /// M5 is an input.
    External,
}

impl Load {
    /// dM5 / d theta0 (N m/rad); a law in time has none.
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
            Load::Constant { .. } | Load::SineInTime { .. } | Load::External => 0.0,
        }
    }

    /// The largest |M5| the law reaches (N m); an external load's is an
    /// input, checked where it is set (0 here).
    pub fn peak(&self) -> f64 {
        match *self {
            Load::Constant { torque } => torque.abs(),
            Load::Linear { mean, .. } => 2.0 * mean.abs(),
            Load::Sine {
                mean, amplitude, ..
            }
            | Load::SineInTime {
                mean, amplitude, ..
            } => mean.abs() + amplitude.abs(),
            Load::External => 0.0,
        }
    }

    /// The law's mean over the run (N m); an external load's is taken as 0.
    pub fn mean(&self) -> f64 {
        match *self {
            Load::Constant { torque } => torque,
            Load::Linear { mean, .. } | Load::Sine { mean, .. } | Load::SineInTime { mean, .. } => {
                mean
            }
            Load::External => 0.0,
        }
    }

    /// M5 at input angle `theta0` and time `t` (s), with `external` the
    /// input value.
    #[inline]
    pub fn torque(&self, theta0: f64, t: f64, external: f64) -> f64 {
        match *self {
            Load::Constant { torque } => torque,
            Load::Linear { mean, theta_end } => 2.0 * mean * theta0 / theta_end,
            Load::Sine {
                mean,
                amplitude,
                frequency,
                phase,
            } => mean + amplitude * (TAU * frequency * theta0 + phase).sin(),
            Load::SineInTime {
                mean,
                amplitude,
                frequency,
                phase,
            } => mean + amplitude * (TAU * frequency * t + phase).sin(),
            Load::External => external,
        }
    }
}

/// One harmonic of the input angle, `amplitude sin(2 pi frequency theta0 + phase)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Wave {
    /// Amplitude (N m).
    #[serde(rename = "amplitude_nm")]
    pub amplitude: f64,
    /// Cycles per radian of input angle.
    #[serde(rename = "frequency_cycles_per_rad")]
    pub frequency: f64,
    /// Phase at theta0 = 0 (rad), any phase reference resolved.
    #[serde(rename = "phase_rad")]
    pub phase: f64,
}

/// A motor torque added to the drive's (N m): a sum of [`Wave`]s of the input
/// angle; empty for none.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Shaping {
    /// The harmonics.
    pub waves: Vec<Wave>,
}

impl Shaping {
    /// Whether it adds nothing.
    pub fn is_empty(&self) -> bool {
        self.waves.is_empty()
    }

    /// The torque at input angle `theta0` (N m).
    #[inline]
    pub fn torque(&self, theta0: f64) -> f64 {
        self.waves
            .iter()
            .map(|w| w.amplitude * (TAU * w.frequency * theta0 + w.phase).sin())
            .sum()
    }

    /// d torque / d theta0 (N m/rad).
    #[inline]
    pub fn slope(&self, theta0: f64) -> f64 {
        self.waves
            .iter()
            .map(|w| w.amplitude * TAU * w.frequency * (TAU * w.frequency * theta0 + w.phase).cos())
            .sum()
    }
}

/// Run length and output (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedRun {
    /// Simulated time (s).
    pub t_end: f64,
    /// Start of the analysis window (s).
    pub settle: f64,
    /// Output samples per second.
    pub output_rate: f64,
}

/// Everything the equations of motion take from a scenario, in SI units.
#[derive(Debug, Clone)]
pub struct ResolvedDrive {
    /// Pairs, gears (bodies, materials, errors with their phases), mesh maps.
    pub geometry: DriveGeometry,
    /// The mesh stiffness of each pair, of the scenario's model.
    pub stiffness: [MeshStiffness; 2],
    /// The terms each pair's stiffness was computed with.
    pub stiffness_terms: [StiffnessTerms; 2],
    /// Which errors of gears 1-4 the meshes see.
    pub errors_shown: [ErrorsShown; 4],
    /// Motor rotor inertia J0 (kg m^2).
    pub motor_inertia: f64,
    /// Load inertia J5 (kg m^2).
    pub load_inertia: f64,
    /// Input, mid and output shafts.
    pub shafts: [ResolvedShaft; 3],
    /// Bearing stiffness of every gear in both directions (N/m).
    pub bearing_stiffness: f64,
    /// Bearing damping ratio.
    pub bearing_damping_ratio: f64,
    /// Mesh damping ratio of both meshes.
    pub mesh_damping_ratio: f64,
    /// Contact formulation of both meshes.
    pub contact: ContactModel,
    /// Motor torque law.
    pub drive: DriveLaw,
    /// Torque added to the servo's or the torque drive's (none for prescribed motion).
    pub shaping: Shaping,
    /// Load torque law.
    pub load: Load,
    /// Run length and output.
    pub run: ResolvedRun,
    /// The largest torque at the load the mesh model holds.
    pub torque_limit: TorqueLimit,
}

/// The largest torque at the load a drive can be asked to carry, and the pair
/// that sets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueLimit {
    /// Torque at the load (N m).
    pub torque: f64,
    /// Pair 1 or 2.
    pub pair: usize,
}

/// The torque at the load at which a pair's static mesh deflection `F / k_mean`
/// reaches one module. A real gear breaks long before (its tooth root at some
/// hundredth of it); the model's contact law, which lets teeth overlap
/// linearly, means nothing beyond. Torques are refused there, so that no
/// accepted value drives the states to overflow.
pub fn torque_limit(geometry: &DriveGeometry, stiffness: &[MeshStiffness; 2]) -> TorqueLimit {
    let [p1, p2] = &geometry.pairs;
    // Pair 2's force acts on gear 4 (the load's shaft); pair 1's on gear 2,
    // whose torque reaches the load times the second stage's ratio.
    let levers = [p1.wheel.base_radius * p2.ratio, p2.wheel.base_radius];
    let [t1, t2] =
        [0, 1].map(|i| stiffness[i].mean() * geometry.pairs[i].design.module * levers[i]);
    if t1 <= t2 {
        TorqueLimit {
            torque: t1,
            pair: 1,
        }
    } else {
        TorqueLimit {
            torque: t2,
            pair: 2,
        }
    }
}

impl Scenario {
    /// Resolves the scenario into the SI values the model uses; an error names
    /// the key at fault and where it was written.
    pub fn resolve(&self) -> Result<ResolvedDrive, ScenarioError> {
        let geometry = self.geometry()?;
        let [first, second] = [
            self.pair_stiffness(&geometry, 0)?,
            self.pair_stiffness(&geometry, 1)?,
        ];
        let stiffness_terms = [first.terms, second.terms];
        let stiffness = [first.mesh, second.mesh];
        let errors_shown =
            [&self.gear1, &self.gear2, &self.gear3, &self.gear4].map(|g| ErrorsShown {
                profile: g.enable_profile_error,
                index: g.enable_index_error,
            });
        let shaft = |key: &str, spec: &ShaftSpec| -> Result<ResolvedShaft, ScenarioError> {
            let material = self.material(&spec.material, &format!("{key}.material"))?;
            Ok(ResolvedShaft {
                shear_modulus: material.shear_modulus,
                diameter: mm(spec.diameter_mm),
                length: mm(spec.length_mm),
                damping_ratio: spec.damping_ratio,
            })
        };
        let shafts = [
            shaft("shafts.input", &self.shafts.input)?,
            shaft("shafts.mid", &self.shafts.mid)?,
            shaft("shafts.output", &self.shafts.output)?,
        ];
        let speed_hz = match self.drive {
            DriveSpec::SpeedServo { speed_rev_s, .. }
            | DriveSpec::Torque { speed_rev_s, .. }
            | DriveSpec::PrescribedMotion { speed_rev_s } => speed_rev_s,
        };
        let run = ResolvedRun {
            t_end: self.run.t_end_s,
            settle: self.run.settle_s,
            output_rate: self.run.output_rate_hz,
        };
        let load = match self.load.torque {
            LoadTorqueSpec::Constant { torque_nm } => Load::Constant { torque: torque_nm },
            LoadTorqueSpec::Linear { mean_nm } => {
                let theta_end = TAU * speed_hz * run.t_end;
                if theta_end.abs() < f64::MIN_POSITIVE {
                    return Err(self.locate(ScenarioError::Design {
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
                phase_reference,
            } => Load::Sine {
                mean: mean_nm,
                amplitude: amplitude_nm,
                frequency: frequency_cycles_per_rad,
                phase: self.phase(
                    &geometry,
                    phase_deg,
                    phase_reference,
                    "load.torque.phase_reference",
                )?,
            },
            LoadTorqueSpec::SineInTime {
                mean_nm,
                amplitude_nm,
                frequency_hz,
                phase_deg,
            } => Load::SineInTime {
                mean: mean_nm,
                amplitude: amplitude_nm,
                frequency: frequency_hz,
                phase: phase_deg.to_radians(),
            },
            LoadTorqueSpec::External {} => Load::External,
        };
        let (drive, shaping) = match &self.drive {
            DriveSpec::SpeedServo {
                gain_kp,
                gain_ki,
                shaping,
                ..
            } => (
                DriveLaw::SpeedServo {
                    speed_hz,
                    gain_kp: *gain_kp,
                    gain_ki: *gain_ki,
                },
                shaping,
            ),
            DriveSpec::Torque {
                torque_nm, shaping, ..
            } => {
                let ratio = geometry.pairs[0].ratio * geometry.pairs[1].ratio;
                let torque = torque_nm.unwrap_or(load.mean() / ratio);
                (DriveLaw::Torque { torque, speed_hz }, shaping)
            }
            DriveSpec::PrescribedMotion { .. } => (DriveLaw::PrescribedMotion { speed_hz }, &None),
        };
        let shaping = match shaping {
            None => Shaping::default(),
            Some(spec) => self.shaping(&geometry, spec)?,
        };
        let limit = torque_limit(&geometry, &stiffness);
        let ratio = geometry.pairs[0].ratio * geometry.pairs[1].ratio;
        let shaped = shaping.waves.iter().map(|w| w.amplitude.abs()).sum::<f64>();
        let mean_drive = match drive {
            DriveLaw::Torque { torque, .. } => torque.abs(),
            _ => 0.0,
        };
        let peaks = [
            ("load.torque", load.peak(), "the load's peak torque"),
            (
                "drive",
                (mean_drive + shaped) * ratio,
                "the motor's peak torque times the ratio",
            ),
        ];
        for (key, peak, what) in peaks {
            if peak.is_nan() || peak > limit.torque {
                return Err(self.locate(ScenarioError::Design {
                    key: key.into(),
                    message: format!(
                        "{what}, {peak:e} N m at the load, is beyond the \
                         {:.4e} N m at which pair {}'s static mesh deflection F / k_mean would exceed one \
                         module: the teeth would pass through each other, outside any model of a mesh",
                        limit.torque, limit.pair
                    ),
                }));
            }
        }
        Ok(ResolvedDrive {
            geometry,
            stiffness,
            stiffness_terms,
            errors_shown,
            motor_inertia: self.motor.inertia_kg_m2,
            load_inertia: self.load.inertia_kg_m2,
            shafts,
            bearing_stiffness: self.bearings.stiffness_n_per_m,
            bearing_damping_ratio: self.bearings.damping_ratio,
            mesh_damping_ratio: self.mesh.damping_ratio,
            contact: self.mesh.contact,
            drive,
            shaping,
            load,
            run,
            torque_limit: limit,
        })
    }

    /// A law's phase at theta0 = 0 (rad): `phase_deg` from the motor angle,
    /// or from the first index-error harmonic of the gear `reference` names
    /// (`key` in errors), so a phase found for one gear set keeps its meaning
    /// for every seed: the law is then in phase with that harmonic at
    /// `phase_deg` = 0, when it turns once per revolution of that gear.
    fn phase(
        &self,
        geometry: &DriveGeometry,
        phase_deg: f64,
        reference: PhaseReference,
        key: &str,
    ) -> Result<f64, ScenarioError> {
        let phase = phase_deg.to_radians();
        let Some(gear) = reference.gear() else {
            return Ok(phase);
        };
        let pair = (gear - 1) / 2;
        let offset = geometry.maps[pair].tooth_angle_offsets()[(gear - 1) % 2];
        match geometry.gears[gear - 1].phases.index.first() {
            Some(psi) => Ok(phase + offset + psi),
            None => Err(self.locate(ScenarioError::Design {
                key: key.to_string(),
                message: format!("gear{gear} has no index-error harmonic to lock the phase to"),
            })),
        }
    }

    /// The drive's shaping law.
    fn shaping(
        &self,
        geometry: &DriveGeometry,
        spec: &ShapingSpec,
    ) -> Result<Shaping, ScenarioError> {
        let key = "drive.shaping.phase_reference";
        let waves = match spec {
            ShapingSpec::Sine {
                amplitude_nm,
                frequency_cycles_per_rad,
                phase_deg,
                phase_reference,
            } => vec![Wave {
                amplitude: *amplitude_nm,
                frequency: *frequency_cycles_per_rad,
                phase: self.phase(geometry, *phase_deg, *phase_reference, key)?,
            }],
            ShapingSpec::Harmonics {
                amplitudes_nm,
                frequencies_cycles_per_rad,
                phases_deg,
                phase_reference,
            } => {
                let phases = phases_deg
                    .clone()
                    .unwrap_or_else(|| vec![0.0; amplitudes_nm.len()]);
                let mut waves = Vec::with_capacity(amplitudes_nm.len());
                for ((a, f), p) in amplitudes_nm
                    .iter()
                    .zip(frequencies_cycles_per_rad)
                    .zip(phases)
                {
                    waves.push(Wave {
                        amplitude: *a,
                        frequency: *f,
                        phase: self.phase(geometry, p, *phase_reference, key)?,
                    });
                }
                waves
            }
        };
        Ok(Shaping { waves })
    }
}
