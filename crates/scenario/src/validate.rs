//! Range checks of every scenario value, each error naming its key.
//!
//! Ranges are physical (positive lengths, ratios in [0, 1)) or the limits of the
//! methods behind them (5 teeth, pressure angle 10 to 35 deg); they are checked
//! here, once, so no lower layer meets a NaN or a negative width.

use crate::format::{
    BodySpec, DriveSpec, ErrorSpec, GearSpec, LoadTorqueSpec, PairSpec, ShaftSpec,
};
use crate::{Scenario, ScenarioError};

/// Collects the checks of one section under a key prefix.
struct Checker<'a> {
    prefix: &'a str,
}

impl Checker<'_> {
    fn check(&self, key: &str, value: f64, ok: bool, allowed: &str) -> Result<(), ScenarioError> {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(ScenarioError::Range {
                key: format!("{}.{key}", self.prefix),
                value: value.to_string(),
                allowed: allowed.to_string(),
            })
        }
    }

    fn positive(&self, key: &str, value: f64) -> Result<(), ScenarioError> {
        self.check(key, value, value > 0.0, "> 0")
    }

    fn non_negative(&self, key: &str, value: f64) -> Result<(), ScenarioError> {
        self.check(key, value, value >= 0.0, ">= 0")
    }

    fn ratio(&self, key: &str, value: f64) -> Result<(), ScenarioError> {
        self.check(key, value, (0.0..=1.0).contains(&value), "0 to 1")
    }

    fn finite(&self, key: &str, value: f64) -> Result<(), ScenarioError> {
        self.check(key, value, true, "a finite number")
    }
}

/// Largest error amplitude accepted (um): far beyond any real gear, small enough
/// to catch a value typed in nm or mm by mistake.
const MAX_ERROR_UM: f64 = 1000.0;
/// Longest run accepted (s).
const MAX_RUN_S: f64 = 1e6;
/// Most output samples a run may produce.
const MAX_SAMPLES: f64 = 1e8;
/// Largest number of index harmonics.
const MAX_HARMONICS: usize = 64;

fn gear(prefix: &str, g: &GearSpec) -> Result<(), ScenarioError> {
    let c = Checker { prefix };
    c.check(
        "teeth",
        f64::from(g.teeth),
        (5..=10_000).contains(&g.teeth),
        "5 to 10000",
    )?;
    c.check(
        "profile_shift",
        g.profile_shift,
        (-1.0..=1.5).contains(&g.profile_shift),
        "-1.0 to 1.5",
    )?;
    let body = format!("{prefix}.body");
    let c = Checker { prefix: &body };
    match g.body {
        BodySpec::SolidDisc { bore_diameter_mm } => {
            c.non_negative("bore_diameter_mm", bore_diameter_mm)?
        }
        BodySpec::RimWeb {
            rim_inner_diameter_mm,
            hub_diameter_mm,
            web_width_mm,
            bore_diameter_mm,
        } => {
            c.positive("rim_inner_diameter_mm", rim_inner_diameter_mm)?;
            c.positive("hub_diameter_mm", hub_diameter_mm)?;
            c.positive("web_width_mm", web_width_mm)?;
            c.non_negative("bore_diameter_mm", bore_diameter_mm)?;
        }
        BodySpec::Explicit {
            mass_kg,
            inertia_kg_m2,
        } => {
            c.positive("mass_kg", mass_kg)?;
            c.positive("inertia_kg_m2", inertia_kg_m2)?;
        }
    }
    let errors = format!("{prefix}.errors");
    let c = Checker { prefix: &errors };
    let amplitude =
        |key: &str, v: f64| c.check(key, v, (0.0..=MAX_ERROR_UM).contains(&v), "0 to 1000 um");
    let (cycles, profile_phase, index_phases, harmonics) = match &g.errors {
        ErrorSpec::Explicit {
            profile_slope_um,
            profile_form_um,
            profile_cycles,
            index_amplitudes_um,
            profile_phase_deg,
            index_phases_deg,
        } => {
            c.check(
                "profile_slope_um",
                *profile_slope_um,
                profile_slope_um.abs() <= MAX_ERROR_UM,
                "-1000 to 1000 um",
            )?;
            amplitude("profile_form_um", *profile_form_um)?;
            if index_amplitudes_um.len() > MAX_HARMONICS {
                return Err(c.too_many(index_amplitudes_um.len()));
            }
            for (i, a) in index_amplitudes_um.iter().enumerate() {
                amplitude(&format!("index_amplitudes_um[{i}]"), *a)?;
            }
            (
                *profile_cycles,
                profile_phase_deg,
                index_phases_deg,
                index_amplitudes_um.len(),
            )
        }
        ErrorSpec::Iso1328 {
            grade,
            profile_cycles,
            profile_phase_deg,
            index_phases_deg,
            ..
        } => {
            c.check(
                "grade",
                f64::from(*grade),
                *grade <= 12,
                "0 to 12 (2013: 1 to 11)",
            )?;
            (*profile_cycles, profile_phase_deg, index_phases_deg, 1)
        }
    };
    c.check(
        "profile_cycles",
        cycles,
        (0.0..=100.0).contains(&cycles),
        "0 to 100",
    )?;
    if let Some(p) = profile_phase {
        c.finite("profile_phase_deg", *p)?;
    }
    if let Some(phases) = index_phases {
        if phases.len() != harmonics {
            return Err(ScenarioError::Design {
                key: format!("{errors}.index_phases_deg"),
                message: format!(
                    "{} phases given for {harmonics} index harmonics; give one per harmonic",
                    phases.len()
                ),
            });
        }
        for (i, p) in phases.iter().enumerate() {
            c.finite(&format!("index_phases_deg[{i}]"), *p)?;
        }
    }
    Ok(())
}

impl Checker<'_> {
    fn too_many(&self, n: usize) -> ScenarioError {
        ScenarioError::Range {
            key: format!("{}.index_amplitudes_um", self.prefix),
            value: format!("{n} harmonics"),
            allowed: format!("at most {MAX_HARMONICS} harmonics"),
        }
    }
}

fn pair(prefix: &str, p: &PairSpec) -> Result<(), ScenarioError> {
    let c = Checker { prefix };
    c.check(
        "module_mm",
        p.module_mm,
        p.module_mm > 0.0 && p.module_mm <= 100.0,
        "0 < m <= 100 mm",
    )?;
    let alpha = p.pressure_angle_deg;
    c.check(
        "pressure_angle_deg",
        alpha,
        (10.0..=35.0).contains(&alpha),
        "10 to 35 deg",
    )?;
    c.check(
        "face_width_mm",
        p.face_width_mm,
        p.face_width_mm > 0.0 && p.face_width_mm <= 2000.0,
        "0 < b <= 2000 mm",
    )?;
    let j = p.normal_backlash_um;
    c.check(
        "normal_backlash_um",
        j,
        (0.0..=MAX_ERROR_UM).contains(&j),
        "0 to 1000 um",
    )?;
    if let Some(a) = p.centre_distance_mm {
        c.positive("centre_distance_mm", a)?;
    }
    c.finite("initial_mesh_phase_um", p.initial_mesh_phase_um)
}

fn shaft(prefix: &str, s: &ShaftSpec) -> Result<(), ScenarioError> {
    let c = Checker { prefix };
    c.positive("diameter_mm", s.diameter_mm)?;
    c.positive("length_mm", s.length_mm)?;
    c.ratio("damping_ratio", s.damping_ratio)
}

impl Scenario {
    /// Checks every value's range; the first failure names its key and where
    /// the key was written.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.check_ranges().map_err(|e| self.locate(e))
    }

    fn check_ranges(&self) -> Result<(), ScenarioError> {
        for (prefix, g) in [
            ("gear1", &self.gear1),
            ("gear2", &self.gear2),
            ("gear3", &self.gear3),
            ("gear4", &self.gear4),
        ] {
            gear(prefix, g)?;
        }
        pair("pair1", &self.pair1)?;
        pair("pair2", &self.pair2)?;
        for (name, m) in &self.materials {
            let prefix = format!("materials.{name}");
            let c = Checker { prefix: &prefix };
            c.positive("youngs_modulus_gpa", m.youngs_modulus_gpa)?;
            c.check(
                "poisson_ratio",
                m.poisson_ratio,
                (0.0..0.5).contains(&m.poisson_ratio),
                "0 <= nu < 0.5",
            )?;
            c.positive("density_kg_m3", m.density_kg_m3)?;
            if let Some(g) = m.shear_modulus_gpa {
                c.positive("shear_modulus_gpa", g)?;
            }
        }
        let c = Checker { prefix: "mesh" };
        c.ratio("damping_ratio", self.mesh.damping_ratio)?;
        let w = self.mesh.entry_smoothing;
        c.check(
            "entry_smoothing",
            w,
            (0.0..=0.25).contains(&w),
            "0 to 0.25 base pitches",
        )?;
        Checker { prefix: "motor" }.positive("inertia_kg_m2", self.motor.inertia_kg_m2)?;
        shaft("shafts.input", &self.shafts.input)?;
        shaft("shafts.mid", &self.shafts.mid)?;
        shaft("shafts.output", &self.shafts.output)?;
        let c = Checker { prefix: "bearings" };
        c.positive("stiffness_n_per_m", self.bearings.stiffness_n_per_m)?;
        c.ratio("damping_ratio", self.bearings.damping_ratio)?;
        let c = Checker { prefix: "drive" };
        match self.drive {
            DriveSpec::SpeedServo {
                speed_rev_s,
                gain_kp,
                gain_ki,
            } => {
                c.check(
                    "speed_rev_s",
                    speed_rev_s,
                    speed_rev_s.abs() <= 1000.0,
                    "-1000 to 1000 rev/s",
                )?;
                if let Some(k) = gain_kp {
                    c.positive("gain_kp", k)?;
                }
                if let Some(k) = gain_ki {
                    c.non_negative("gain_ki", k)?;
                }
            }
            DriveSpec::Torque { torque_nm } => c.finite("torque_nm", torque_nm)?,
            DriveSpec::PrescribedMotion { speed_rev_s } => c.check(
                "speed_rev_s",
                speed_rev_s,
                speed_rev_s.abs() <= 1000.0,
                "-1000 to 1000 rev/s",
            )?,
        }
        Checker { prefix: "load" }.positive("inertia_kg_m2", self.load.inertia_kg_m2)?;
        let c = Checker {
            prefix: "load.torque",
        };
        match self.load.torque {
            LoadTorqueSpec::Constant { torque_nm } => c.finite("torque_nm", torque_nm)?,
            LoadTorqueSpec::Linear { mean_nm } => c.finite("mean_nm", mean_nm)?,
            LoadTorqueSpec::Sine {
                mean_nm,
                amplitude_nm,
                frequency_cycles_per_rad,
                phase_deg,
            } => {
                c.finite("mean_nm", mean_nm)?;
                c.finite("amplitude_nm", amplitude_nm)?;
                c.non_negative("frequency_cycles_per_rad", frequency_cycles_per_rad)?;
                c.finite("phase_deg", phase_deg)?;
            }
            LoadTorqueSpec::External {} => {}
        }
        let c = Checker { prefix: "run" };
        c.positive("t_end_s", self.run.t_end_s)?;
        let (t, s) = (self.run.t_end_s, self.run.settle_s);
        c.check("settle_s", s, s >= 0.0 && s < t, "0 <= settle < t_end_s")?;
        c.check("t_end_s", t, t <= MAX_RUN_S, "0 < t_end_s <= 1e6 s")?;
        let rate = self.run.output_rate_hz;
        c.check(
            "output_rate_hz",
            rate,
            rate > 0.0 && rate <= 1e6,
            "0 < rate <= 1e6 Hz",
        )?;
        c.check(
            "output_rate_hz",
            rate,
            t * rate <= MAX_SAMPLES,
            "t_end_s x output_rate_hz <= 1e8 samples (the time series is held in memory)",
        )
    }
}
