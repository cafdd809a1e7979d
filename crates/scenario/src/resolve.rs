//! From a scenario to typed SI geometry: pairs, gear bodies, materials and the
//! gear set's errors with their phases.

use serde::Serialize;
use spurdyn_geometry::iso1328::{ToleranceQuery, Tolerances, tolerances};
use spurdyn_geometry::{
    BodyShape, GearBody, GearErrors, GearGeometry, GearPhases, Harmonic, IndexError, Material,
    MeshMap, PairDesign, PairErrors, PairGeometry, ProfileError, Thinning, seeded_phases,
};

use spurdyn_stiffness::{Hertz, IsoStiffness, MeshStiffness, PemOptions, PemPair, StiffnessModel};

use crate::format::{BodySpec, ErrorSpec, GearSpec, HertzModel, LoadTorqueSpec, PairSpec};
use crate::{Scenario, ScenarioError};

/// um to m. Dividing by the exact power of ten rounds correctly (10 um is
/// exactly the double nearest 1e-5 m), where multiplying by 1e-6 would not.
fn um(value: f64) -> f64 {
    value / 1e6
}

/// mm to m, correctly rounded like [`um`].
pub(crate) fn mm(value: f64) -> f64 {
    value / 1e3
}

/// One gear, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolvedGear {
    /// Material name as written in the scenario.
    pub material_name: String,
    /// Its properties.
    pub material: Material,
    /// Mass properties of the blank.
    pub body: GearBody,
    /// Profile and index errors (SI).
    pub errors: GearErrors,
    /// The phases used (drawn from the seed or given).
    pub phases: GearPhases,
    /// The ISO 1328-1 tolerances the amplitudes came from, when they did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerances: Option<Tolerances>,
}

/// The drive's geometry: both pairs and all four gears, SI units throughout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveGeometry {
    /// Pair 1 (gears 1, 2) and pair 2 (gears 3, 4).
    pub pairs: [PairGeometry; 2],
    /// Gears 1 to 4.
    pub gears: [ResolvedGear; 4],
    /// Normal backlash of each pair (m); the force law uses half of it.
    #[serde(rename = "normal_backlash_m")]
    pub normal_backlash: [f64; 2],
    /// How each pair's teeth are thinned to make that backlash.
    pub thinning: [Thinning; 2],
    /// Mesh-position maps with each pair's initial phase and tooth offset.
    #[serde(skip)]
    pub maps: [MeshMap; 2],
}

impl DriveGeometry {
    /// The errors of pair `index` (0 or 1) for the slot error lookup.
    pub fn pair_errors(&self, index: usize) -> PairErrors {
        PairErrors {
            pinion: self.gears[2 * index].errors.clone(),
            wheel: self.gears[2 * index + 1].errors.clone(),
            loa_length: self.pairs[index].loa_length,
        }
    }
}

/// A named material constructor.
type MaterialPreset = (&'static str, fn() -> Material);

/// Built-in materials, by scenario name.
pub const BUILTIN_MATERIALS: [MaterialPreset; 3] = [
    ("stainless-steel", Material::stainless_steel),
    ("ti6al4v", Material::ti6al4v),
    ("shaft-steel", Material::shaft_steel),
];

impl Scenario {
    /// The material called `name`: a `[materials.NAME]` table first, then the
    /// built-ins. `key` names the referring key in the error.
    pub fn material(&self, name: &str, key: &str) -> Result<Material, ScenarioError> {
        if let Some(m) = self.materials.get(name) {
            let e = m.youngs_modulus_gpa * 1e9;
            let mut material = Material::isotropic(e, m.poisson_ratio, m.density_kg_m3);
            if let Some(g) = m.shear_modulus_gpa {
                material.shear_modulus = g * 1e9;
            }
            return Ok(material);
        }
        let builtin = BUILTIN_MATERIALS.iter().find(|(n, _)| *n == name);
        builtin.map(|(_, make)| make()).ok_or_else(|| {
            let builtins: Vec<_> = BUILTIN_MATERIALS.iter().map(|(n, _)| *n).collect();
            let builtins = builtins.join(", ");
            self.locate(ScenarioError::Design {
                key: key.to_string(),
                message: format!(
                    "unknown material `{name}`: built-in {builtins}, or define a [materials.{name}] table"
                ),
            })
        })
    }

    /// Resolves the geometry of the drive; an error names the section at fault
    /// and where it was written.
    pub fn geometry(&self) -> Result<DriveGeometry, ScenarioError> {
        self.resolve_geometry().map_err(|e| self.locate(e))
    }

    fn resolve_geometry(&self) -> Result<DriveGeometry, ScenarioError> {
        let pair_specs = [
            (&self.pair1, &self.gear1, &self.gear2),
            (&self.pair2, &self.gear3, &self.gear4),
        ];
        let mut pairs = Vec::with_capacity(2);
        let mut gears = Vec::with_capacity(4);
        for (index, (spec, pinion, wheel)) in pair_specs.into_iter().enumerate() {
            let key = format!("pair{}", index + 1);
            let pair = PairGeometry::new(&design(spec, pinion, wheel)).map_err(|e| {
                // The pair's gears shape it as much as its own keys do.
                let gears = [
                    format!("gear{}", 2 * index + 1),
                    format!("gear{}", 2 * index + 2),
                ];
                let error = ScenarioError::Design {
                    key: key.clone(),
                    message: e.to_string(),
                };
                self.provenance.locate_among(error, &gears)
            })?;
            for (offset, (gear_spec, gear_geometry)) in
                [(pinion, &pair.pinion), (wheel, &pair.wheel)]
                    .into_iter()
                    .enumerate()
            {
                let number = 2 * index + offset + 1;
                gears.push(self.gear(number, gear_spec, gear_geometry, spec)?);
            }
            pairs.push(pair);
        }
        let pairs: [PairGeometry; 2] = pairs.try_into().expect("two pairs");
        let specs = [&self.pair1, &self.pair2];
        let normal_backlash = specs.map(|spec| um(spec.normal_backlash_um));
        let mut thinning = [Thinning::NONE; 2];
        for (i, spec) in specs.iter().enumerate() {
            thinning[i] =
                Thinning::for_backlash(&pairs[i], normal_backlash[i], spec.thinning_pinion_share)
                    .map_err(|e| ScenarioError::Design {
                    key: format!("pair{}", i + 1),
                    message: e.to_string(),
                })?;
        }
        let maps = [0, 1].map(|i| {
            MeshMap::new(
                &pairs[i],
                um(specs[i].initial_mesh_phase_um),
                specs[i].wheel_tooth_offset,
                &thinning[i],
            )
        });
        Ok(DriveGeometry {
            pairs,
            gears: gears.try_into().expect("four gears"),
            normal_backlash,
            thinning,
            maps,
        })
    }

    fn gear(
        &self,
        number: usize,
        spec: &GearSpec,
        geometry: &GearGeometry,
        pair: &PairSpec,
    ) -> Result<ResolvedGear, ScenarioError> {
        let key = format!("gear{number}");
        // A body or error set that does not fit is as much the gear's and its
        // pair's doing (tooth count, module, face width) as its own.
        let shaped_by = [key.clone(), format!("pair{}", number.div_ceil(2))];
        let material = self.material(&spec.material, &format!("{key}.material"))?;
        let face_width = mm(pair.face_width_mm);
        let shape = match spec.body {
            BodySpec::SolidDisc { bore_diameter_mm } => BodyShape::SolidDisc {
                bore_radius: mm(bore_diameter_mm) / 2.0,
            },
            BodySpec::RimWeb {
                rim_inner_diameter_mm,
                hub_diameter_mm,
                web_width_mm,
                bore_diameter_mm,
            } => BodyShape::RimWeb {
                rim_inner_radius: mm(rim_inner_diameter_mm) / 2.0,
                hub_radius: mm(hub_diameter_mm) / 2.0,
                web_width: mm(web_width_mm),
                bore_radius: mm(bore_diameter_mm) / 2.0,
            },
            BodySpec::Explicit {
                mass_kg,
                inertia_kg_m2,
            } => BodyShape::Explicit {
                mass: mass_kg,
                inertia: inertia_kg_m2,
            },
        };
        let body = GearBody::new(&shape, geometry.pitch_radius, face_width, material.density)
            .map_err(|e| {
                let error = ScenarioError::Design {
                    key: format!("{key}.body"),
                    message: e.to_string(),
                };
                self.provenance.locate_among(error, &shaped_by)
            })?;

        let errors_key = format!("{key}.errors");
        let design_error = |message: String| {
            let error = ScenarioError::Design {
                key: errors_key.clone(),
                message,
            };
            self.provenance.locate_among(error, &shaped_by)
        };
        let diameter_mm = 2.0 * geometry.pitch_radius * 1e3;
        // A pair's grade stands for both its gears' error tables.
        let pair_grade = pair.grade.map(|grade| ErrorSpec::Iso1328 {
            grade,
            edition: pair.grade_edition,
            extrapolate: pair.grade_extrapolate,
            profile_cycles: 1.0,
            profile_phase_deg: None,
            index_phases_deg: None,
            back_profile_phase_deg: None,
        });
        let (amplitudes, tolerance) = pair_grade
            .as_ref()
            .unwrap_or(&spec.errors)
            .amplitudes(pair.module_mm, diameter_mm)
            .map_err(design_error)?;
        let ErrorAmplitudes {
            slope_um,
            form_um,
            back_slope_um,
            back_form_um,
            cycles,
            index_um,
            profile_phase_deg,
            back_profile_phase_deg,
            index_phases_deg,
        } = amplitudes;
        let scaled = |um: f64| um * pair.profile_error_scale;
        let index_um: Vec<f64> = index_um
            .iter()
            .map(|a| a * pair.index_error_scale)
            .collect();
        let drawn = seeded_phases(self.error_seed, number as u32, index_um.len());
        let phases = GearPhases {
            profile: profile_phase_deg.map_or(drawn.profile, f64::to_radians),
            back_profile: back_profile_phase_deg.map_or(drawn.back_profile, f64::to_radians),
            index: index_phases_deg
                .map_or(drawn.index, |p| p.iter().map(|d| d.to_radians()).collect()),
        };
        let profile = ProfileError {
            slope: um(scaled(slope_um)),
            form: um(scaled(form_um)),
            cycles,
            phase: phases.profile,
        };
        let back_profile = ProfileError {
            slope: um(scaled(back_slope_um)),
            form: um(scaled(back_form_um)),
            cycles,
            phase: phases.back_profile,
        };
        let index = IndexError {
            harmonics: index_um
                .iter()
                .zip(&phases.index)
                .map(|(a, p)| Harmonic {
                    amplitude: um(*a),
                    phase: *p,
                })
                .collect(),
        };
        let errors = GearErrors::new(geometry, profile, back_profile, index)
            .map_err(|e| design_error(e.to_string()))?;
        Ok(ResolvedGear {
            material_name: spec.material.clone(),
            material,
            body,
            errors,
            phases,
            tolerances: tolerance,
        })
    }
}

/// A gear's error amplitudes in the scenario's units, whatever their source;
/// the back flanks have the drive flanks' tolerances unless measured.
struct ErrorAmplitudes {
    slope_um: f64,
    form_um: f64,
    back_slope_um: f64,
    back_form_um: f64,
    cycles: f64,
    index_um: Vec<f64>,
    profile_phase_deg: Option<f64>,
    back_profile_phase_deg: Option<f64>,
    index_phases_deg: Option<Vec<f64>>,
}

impl ErrorSpec {
    /// The amplitudes, computing ISO 1328-1 tolerances for a gear of module
    /// `module_mm` and pitch diameter `diameter_mm` when the spec asks for them.
    fn amplitudes(
        &self,
        module_mm: f64,
        diameter_mm: f64,
    ) -> Result<(ErrorAmplitudes, Option<Tolerances>), String> {
        Ok(match self {
            ErrorSpec::Explicit {
                profile_slope_um,
                profile_form_um,
                profile_cycles,
                index_amplitudes_um,
                profile_phase_deg,
                index_phases_deg,
                back_profile_slope_um,
                back_profile_form_um,
                back_profile_phase_deg,
            } => (
                ErrorAmplitudes {
                    slope_um: *profile_slope_um,
                    form_um: *profile_form_um,
                    back_slope_um: back_profile_slope_um.unwrap_or(*profile_slope_um),
                    back_form_um: back_profile_form_um.unwrap_or(*profile_form_um),
                    cycles: *profile_cycles,
                    index_um: index_amplitudes_um.clone(),
                    profile_phase_deg: *profile_phase_deg,
                    back_profile_phase_deg: *back_profile_phase_deg,
                    index_phases_deg: index_phases_deg.clone(),
                },
                None,
            ),
            ErrorSpec::Iso1328 {
                grade,
                edition,
                extrapolate,
                profile_cycles,
                profile_phase_deg,
                index_phases_deg,
                back_profile_phase_deg,
            } => {
                let query = ToleranceQuery {
                    module_mm,
                    diameter_mm,
                    grade: *grade,
                    edition: *edition,
                    extrapolate: *extrapolate,
                };
                let t = tolerances(&query).map_err(|e| e.to_string())?;
                (
                    ErrorAmplitudes {
                        slope_um: t.profile_slope_um,
                        form_um: t.profile_form_um,
                        back_slope_um: t.profile_slope_um,
                        back_form_um: t.profile_form_um,
                        cycles: *profile_cycles,
                        index_um: vec![t.cumulative_pitch_um],
                        profile_phase_deg: *profile_phase_deg,
                        back_profile_phase_deg: *back_profile_phase_deg,
                        index_phases_deg: index_phases_deg.clone(),
                    },
                    Some(t),
                )
            }
        })
    }
}

fn design(pair: &PairSpec, pinion: &GearSpec, wheel: &GearSpec) -> PairDesign {
    PairDesign {
        module: mm(pair.module_mm),
        pressure_angle: pair.pressure_angle_deg.to_radians(),
        teeth_pinion: pinion.teeth,
        teeth_wheel: wheel.teeth,
        profile_shift_pinion: pinion.profile_shift,
        profile_shift_wheel: wheel.profile_shift,
        face_width: mm(pair.face_width_mm),
        centre_distance: pair.centre_distance_mm.map(mm),
    }
}

/// Everything known about one pair's stiffness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairStiffness {
    /// The mesh stiffness the model uses (the scenario's `mesh.stiffness_model`).
    pub mesh: MeshStiffness,
    /// The potential-energy model (also the base of `constant`).
    pub pem: PemPair,
    /// ISO 6336-1 method B figures (the model of `iso6336`, the reference of all).
    pub iso: IsoStiffness,
    /// Which terms produced these numbers.
    pub terms: StiffnessTerms,
}

/// The choices a pair's stiffness was computed with, reported beside its
/// numbers (`params --json`, `stiffness --json`) so a figure says which
/// contact and foundation terms made it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StiffnessTerms {
    /// The mesh stiffness model (`mesh.stiffness_model`).
    pub model: StiffnessModel,
    /// The potential-energy model's options: modulus convention, the bodies'
    /// inner radii, the contact term (`mesh.hertz`) and the foundation fit
    /// (`mesh.foundation`).
    #[serde(flatten)]
    pub pem: PemOptions,
    /// The entry/exit smoothing ramp, in base pitches (`mesh.entry_smoothing`).
    pub entry_smoothing: f64,
}

impl Scenario {
    /// Inner radius of gear `number`'s body for the fillet foundation (m): its
    /// bore, or its rim's inner radius, or else the radius of the shaft it is
    /// mounted on, where a solid gear is held.
    pub fn foundation_inner_radius(&self, number: usize) -> f64 {
        let gear = [&self.gear1, &self.gear2, &self.gear3, &self.gear4][number - 1];
        match gear.body {
            BodySpec::SolidDisc { bore_diameter_mm } if bore_diameter_mm > 0.0 => {
                mm(bore_diameter_mm) / 2.0
            }
            BodySpec::RimWeb {
                rim_inner_diameter_mm,
                ..
            } => mm(rim_inner_diameter_mm) / 2.0,
            _ => {
                let shaft = match number {
                    1 => &self.shafts.input,
                    2 | 3 => &self.shafts.mid,
                    _ => &self.shafts.output,
                };
                mm(shaft.diameter_mm) / 2.0
            }
        }
    }

    /// The output torque (N m) the strip contact is evaluated at:
    /// `mesh.hertz_torque_nm`, or else the magnitude of the load's mean torque
    /// (0 for an external load).
    pub fn hertz_design_torque(&self) -> f64 {
        self.mesh.hertz_torque_nm.unwrap_or_else(|| {
            match self.load.torque {
                LoadTorqueSpec::Constant { torque_nm } => torque_nm,
                LoadTorqueSpec::Linear { mean_nm }
                | LoadTorqueSpec::Sine { mean_nm, .. }
                | LoadTorqueSpec::SineInTime { mean_nm, .. } => mean_nm,
                LoadTorqueSpec::External {} => 0.0,
            }
            .abs()
        })
    }

    /// The contact model of pair `index` of `drive`: for the strip, the mesh
    /// force that carries the design torque, `T / r_b4` on pair 2 and that
    /// times `r_b3 / r_b2` on pair 1.
    fn hertz(&self, drive: &DriveGeometry, index: usize) -> Hertz {
        match self.mesh.hertz {
            HertzModel::Linear => Hertz::Linear,
            HertzModel::Strip => {
                let [p1, p2] = &drive.pairs;
                let pair2 = self.hertz_design_torque() / p2.wheel.base_radius;
                let force_n = match index {
                    0 => pair2 * p2.pinion.base_radius / p1.wheel.base_radius,
                    _ => pair2,
                };
                Hertz::Strip { force_n }
            }
        }
    }

    /// The stiffness of pair `index` (0 or 1) of `drive`.
    pub fn pair_stiffness(
        &self,
        drive: &DriveGeometry,
        index: usize,
    ) -> Result<PairStiffness, ScenarioError> {
        let pair = &drive.pairs[index];
        let (pinion, wheel) = (&drive.gears[2 * index], &drive.gears[2 * index + 1]);
        let options = PemOptions {
            convention: self.mesh.modulus_convention,
            pinion_inner_radius: Some(self.foundation_inner_radius(2 * index + 1)),
            wheel_inner_radius: Some(self.foundation_inner_radius(2 * index + 2)),
            hertz: self.hertz(drive, index),
            foundation: self.mesh.foundation,
        };
        let pem = PemPair::new(pair, &pinion.material, &wheel.material, &options);
        let iso = IsoStiffness::new(
            pair,
            pinion.material.youngs_modulus,
            wheel.material.youngs_modulus,
        );
        let smoothing = self.mesh.entry_smoothing;
        let built = match self.mesh.stiffness_model {
            StiffnessModel::Pem => MeshStiffness::pem(pair, &pem, smoothing),
            StiffnessModel::Iso6336 => MeshStiffness::iso6336(pair, iso.mesh_n_per_m, smoothing),
            StiffnessModel::Constant => MeshStiffness::pem(pair, &pem, smoothing)
                .and_then(|m| MeshStiffness::constant(pair, m.mean(), smoothing)),
        };
        let mesh = built.map_err(|e| {
            self.locate(ScenarioError::Design {
                key: "mesh".into(),
                message: e.to_string(),
            })
        })?;
        Ok(PairStiffness {
            mesh,
            pem,
            iso,
            terms: StiffnessTerms {
                model: self.mesh.stiffness_model,
                pem: options,
                entry_smoothing: smoothing,
            },
        })
    }
}
