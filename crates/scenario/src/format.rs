//! The scenario's sections as typed structs, one per TOML table.
//!
//! Field names are the TOML keys. Optional keys are `Option`s; every other key
//! comes from the base scenario when the file does not give it. Each key's
//! unit, allowed range and meaning are declared in the [key
//! schema](crate::schema) and nowhere else; a key added here needs an entry
//! there, or its tests fail.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use spurdyn_geometry::iso1328::Edition;
pub use spurdyn_stiffness::{FoundationFit, ModulusConvention, StiffnessModel};

pub use crate::resolved::{ContactModel, HertzModel};

use crate::provenance::Provenance;

/// A complete scenario (after merging over its base).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// One line saying what this scenario is.
    pub description: String,
    /// Seed of the random error phases.
    pub error_seed: u64,
    /// Gear 1: pinion of pair 1, on the input shaft.
    pub gear1: GearSpec,
    /// Gear 2: wheel of pair 1, on the mid shaft.
    pub gear2: GearSpec,
    /// Gear 3: pinion of pair 2, on the mid shaft.
    pub gear3: GearSpec,
    /// Gear 4: wheel of pair 2, on the output shaft.
    pub gear4: GearSpec,
    /// Pair 1 (gears 1 and 2).
    pub pair1: PairSpec,
    /// Pair 2 (gears 3 and 4).
    pub pair2: PairSpec,
    /// User materials, by name; they add to or replace the built-in ones.
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialSpec>,
    /// Mesh model choices.
    pub mesh: MeshSpec,
    /// The motor rotor.
    pub motor: MotorSpec,
    /// The three shafts.
    pub shafts: ShaftsSpec,
    /// Bearing supports of the four gears.
    pub bearings: BearingSpec,
    /// How the motor is driven.
    pub drive: DriveSpec,
    /// The load (solar wing).
    pub load: LoadSpec,
    /// Run length.
    pub run: RunSpec,
    /// Where each key was written, so that errors found later (resolving the
    /// geometry) still name the file and line; not part of the value.
    #[serde(skip)]
    pub(crate) provenance: Provenance,
}

/// One gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearSpec {
    /// Tooth count.
    pub teeth: u32,
    /// Material name: built-in `stainless-steel`, `ti6al4v`, `shaft-steel`, or a
    /// `[materials.NAME]` table.
    pub material: String,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// Shape of the gear blank, for its mass and inertia.
    pub body: BodySpec,
    /// Manufacturing errors.
    pub errors: ErrorSpec,
    /// Let the mesh see this gear's profile error (false: a perfect profile).
    pub enable_profile_error: bool,
    /// Let the mesh see this gear's index error (false: perfect spacing).
    pub enable_index_error: bool,
}

/// Gear blank shape (`kind` = `solid_disc`, `rim_web` or `explicit`). The outer
/// diameter is the pitch diameter and the width the face width.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BodySpec {
    /// A solid disc, optionally bored.
    SolidDisc {
        /// Bore diameter (mm); 0 for none.
        #[serde(default)]
        bore_diameter_mm: f64,
    },
    /// Rim, thinner web, hub.
    RimWeb {
        /// Inner diameter of the rim (mm).
        rim_inner_diameter_mm: f64,
        /// Outer diameter of the hub (mm).
        hub_diameter_mm: f64,
        /// Axial width of the web (mm).
        web_width_mm: f64,
        /// Bore diameter (mm).
        #[serde(default)]
        bore_diameter_mm: f64,
    },
    /// Measured or CAD mass properties.
    Explicit {
        /// Mass (kg).
        mass_kg: f64,
        /// Polar moment of inertia (kg m^2).
        inertia_kg_m2: f64,
    },
}

/// Manufacturing errors of a gear (`kind` = `explicit` or `iso1328`).
///
/// Phases not given are drawn from `error_seed`; given phases describe a measured
/// gear and override the seed for that gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ErrorSpec {
    /// Amplitudes written out (the paper's tables, or measurements).
    Explicit {
        /// Profile slope deviation fHa (um).
        profile_slope_um: f64,
        /// Profile form deviation ffa (um), peak to peak.
        profile_form_um: f64,
        /// Form undulations over the active profile, fr.
        profile_cycles: f64,
        /// Index error harmonics A_1, A_2, ... (um).
        index_amplitudes_um: Vec<f64>,
        /// Phase of the profile form sine (deg); drawn from the seed if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        profile_phase_deg: Option<f64>,
        /// Phases of the index harmonics (deg); drawn from the seed if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        index_phases_deg: Option<Vec<f64>>,
        /// Back flanks' profile slope deviation fHa (um); the drive flanks' if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        back_profile_slope_um: Option<f64>,
        /// Back flanks' profile form deviation ffa (um); the drive flanks' if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        back_profile_form_um: Option<f64>,
        /// Phase of the back flanks' form sine (deg); drawn from the seed if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        back_profile_phase_deg: Option<f64>,
    },
    /// Amplitudes from the ISO 1328-1 tolerances of a grade: fHa = fHaT,
    /// ffa = ffaT, A_1 = FpT (the paper's use of its tolerance table).
    Iso1328 {
        /// Accuracy grade.
        grade: u8,
        /// Edition, `"2013"` (default) or `"1995"`.
        #[serde(default = "default_edition")]
        edition: Edition,
        /// Compute outside the standard's scope (flagged in the output).
        #[serde(default)]
        extrapolate: bool,
        /// Form undulations over the active profile, fr (default 1).
        #[serde(default = "one")]
        profile_cycles: f64,
        /// Phase of the profile form sine (deg); drawn from the seed if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        profile_phase_deg: Option<f64>,
        /// Phase of the index harmonic (deg); drawn from the seed if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        index_phases_deg: Option<Vec<f64>>,
        /// Phase of the back flanks' form sine (deg); drawn from the seed if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        back_profile_phase_deg: Option<f64>,
    },
}

fn default_edition() -> Edition {
    Edition::Iso2013
}

fn one() -> f64 {
    1.0
}

fn half() -> f64 {
    0.5
}

/// One gear pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairSpec {
    /// Module (mm).
    pub module_mm: f64,
    /// Standard pressure angle (deg).
    pub pressure_angle_deg: f64,
    /// Face width (mm).
    pub face_width_mm: f64,
    /// Normal backlash, the full free play along the line of action (um).
    pub normal_backlash_um: f64,
    /// Share of the tooth thinning that makes the backlash taken by the pinion
    /// (the wheel takes the rest).
    #[serde(default = "half")]
    pub thinning_pinion_share: f64,
    /// Operating centre distance (mm); absent: the one the profile shifts imply.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_distance_mm: Option<f64>,
    /// Initial mesh phase u0 (um of LOA travel).
    pub initial_mesh_phase_um: f64,
    /// Initial wheel tooth offset n0.
    pub wheel_tooth_offset: u32,
    /// ISO 1328-1 grade of both gears: replaces their `errors` by the
    /// tolerances of this grade.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grade: Option<u8>,
    /// Edition of `grade`.
    #[serde(default = "default_edition")]
    pub grade_edition: Edition,
    /// Compute `grade`'s tolerances outside the standard's scope.
    #[serde(default)]
    pub grade_extrapolate: bool,
    /// Factor on both gears' profile error amplitudes (slope and form).
    #[serde(default = "one")]
    pub profile_error_scale: f64,
    /// Factor on both gears' index error amplitudes.
    #[serde(default = "one")]
    pub index_error_scale: f64,
}

/// A material (`[materials.NAME]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus (GPa).
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Density (kg/m^3).
    pub density_kg_m3: f64,
    /// Shear modulus (GPa); absent: the isotropic E / (2 (1 + nu)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus_gpa: Option<f64>,
}

/// Mesh model choices, shared by both pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Stiffness model: `pem`, `iso6336`, or `constant` (at the PEM cycle mean).
    pub stiffness_model: StiffnessModel,
    /// Young's modulus of the PEM beam and foundation terms: `plane_stress` (E) or
    /// `plane_strain` (E / (1 - nu^2)).
    pub modulus_convention: ModulusConvention,
    /// Contact formulation.
    pub contact: ContactModel,
    /// Mesh damping ratio zeta_m.
    pub damping_ratio: f64,
    /// Entry/exit smoothing ramp length in base pitches.
    pub entry_smoothing: f64,
    /// Hertzian contact term: `linear` or `strip`.
    #[serde(default)]
    pub hertz: HertzModel,
    /// Output torque (N m) the strip contact is evaluated at; absent: the
    /// magnitude of the load's mean torque.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hertz_torque_nm: Option<f64>,
    /// Coefficients of the PEM fillet-foundation term: `sainsot` or `fe`.
    #[serde(default)]
    pub foundation: FoundationFit,
}

/// The motor rotor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Rotor inertia J0 (kg m^2).
    pub inertia_kg_m2: f64,
}

/// The three shafts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftsSpec {
    /// Motor to gear 1.
    pub input: ShaftSpec,
    /// Gear 2 to gear 3.
    pub mid: ShaftSpec,
    /// Gear 4 to the load.
    pub output: ShaftSpec,
}

/// A solid round shaft in torsion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftSpec {
    /// Diameter (mm).
    pub diameter_mm: f64,
    /// Free length in torsion (mm).
    pub length_mm: f64,
    /// Material name (its shear modulus is used).
    pub material: String,
    /// Damping ratio.
    pub damping_ratio: f64,
}

/// The gears' bearing supports (all four gears, both directions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingSpec {
    /// Radial stiffness (N/m).
    pub stiffness_n_per_m: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
}

/// How the motor is driven (`kind`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DriveSpec {
    /// PI control of the motor speed.
    SpeedServo {
        /// Speed reference (input revolutions per second).
        speed_rev_s: f64,
        /// Proportional gain (N m s/rad); absent: J_red w_c.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gain_kp: Option<f64>,
        /// Integral gain (N m/rad); absent: Kp w_c / 4.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gain_ki: Option<f64>,
        /// A torque added to the servo's (feedforward shaping).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shaping: Option<ShapingSpec>,
    },
    /// A given motor torque.
    Torque {
        /// Mean motor torque (N m); absent: the torque that holds
        /// `speed_rev_s` against the load's mean.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        torque_nm: Option<f64>,
        /// Speed the run starts at in steady state (input revolutions per
        /// second); 0 starts at rest.
        #[serde(default)]
        speed_rev_s: f64,
        /// A torque added to the mean (input-torque shaping).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shaping: Option<ShapingSpec>,
    },
    /// The motor angle follows the speed exactly.
    PrescribedMotion {
        /// Speed (input revolutions per second).
        speed_rev_s: f64,
    },
}

/// A motor torque added to the drive's: a sine or a sum of harmonics of the
/// input angle (`kind`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapingSpec {
    /// A sin(2 pi f theta0 + phi).
    Sine {
        /// A (N m).
        amplitude_nm: f64,
        /// f, cycles per radian of input angle.
        frequency_cycles_per_rad: f64,
        /// phi (deg).
        #[serde(default)]
        phase_deg: f64,
        /// What phi is measured from.
        #[serde(default)]
        phase_reference: PhaseReference,
    },
    /// sum_k A_k sin(2 pi f_k theta0 + phi_k).
    Harmonics {
        /// A_k (N m).
        amplitudes_nm: Vec<f64>,
        /// f_k, cycles per radian of input angle, one per amplitude.
        frequencies_cycles_per_rad: Vec<f64>,
        /// phi_k (deg), one per amplitude; absent: all 0.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        phases_deg: Option<Vec<f64>>,
        /// What the phases are measured from.
        #[serde(default)]
        phase_reference: PhaseReference,
    },
}

/// What the phase of a sine law is measured from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PhaseReference {
    /// The motor angle: phi is the phase at theta0 = 0.
    #[default]
    #[serde(rename = "motor")]
    Motor,
    /// Gear 1's first index-error harmonic.
    #[serde(rename = "gear1.index")]
    Gear1Index,
    /// Gear 2's first index-error harmonic.
    #[serde(rename = "gear2.index")]
    Gear2Index,
    /// Gear 3's first index-error harmonic.
    #[serde(rename = "gear3.index")]
    Gear3Index,
    /// Gear 4's first index-error harmonic.
    #[serde(rename = "gear4.index")]
    Gear4Index,
}

impl PhaseReference {
    /// The gear (1 to 4) whose index error the phase is locked to.
    pub fn gear(self) -> Option<usize> {
        match self {
            PhaseReference::Motor => None,
            PhaseReference::Gear1Index => Some(1),
            PhaseReference::Gear2Index => Some(2),
            PhaseReference::Gear3Index => Some(3),
            PhaseReference::Gear4Index => Some(4),
        }
    }
}

/// The load.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// Load inertia J5 (kg m^2).
    pub inertia_kg_m2: f64,
    /// Resisting torque at the load.
    pub torque: LoadTorqueSpec,
}

/// The load's resisting torque M5 (`kind`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum LoadTorqueSpec {
    /// M5 = F_d.
    Constant {
        /// F_d (N m).
        torque_nm: f64,
    },
    /// M5 = 2 F_d theta0 / theta0_end: rises linearly, mean F_d over the run.
    Linear {
        /// F_d (N m).
        mean_nm: f64,
    },
    /// M5 = F_d + A sin(2 pi f theta0 + phi).
    Sine {
        /// F_d (N m).
        mean_nm: f64,
        /// A (N m).
        amplitude_nm: f64,
        /// f, cycles per radian of input angle (1/(2 pi): once per input revolution).
        frequency_cycles_per_rad: f64,
        /// phi (deg).
        #[serde(default)]
        phase_deg: f64,
        /// What phi is measured from.
        #[serde(default)]
        phase_reference: PhaseReference,
    },
    /// M5 = F_d + A sin(2 pi f t + phi), a law in time (a slew's or a
    /// structure's disturbance), not in the drive's angle.
    SineInTime {
        /// F_d (N m).
        mean_nm: f64,
        /// A (N m).
        amplitude_nm: f64,
        /// f (Hz).
        frequency_hz: f64,
        /// phi (deg) at t = 0.
        #[serde(default)]
        phase_deg: f64,
    },
    /// Supplied by a co-simulation host.
    External {},
}

/// Run length and output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Simulated time (s).
    pub t_end_s: f64,
    /// Start-up time excluded from the metrics (s).
    pub settle_s: f64,
    /// Output samples per second of simulated time.
    pub output_rate_hz: f64,
}
