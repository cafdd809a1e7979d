//! The drive behind the co-simulation trait: FMU parameters become scenario
//! overrides, the model crate's `Simulation` does the stepping.

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use spurdyn_fmi2::{
    Causality, CoSimModel, DefaultExperiment, Experiment, IntegerVar, ModelInfo, RealVar, Start,
    StepError, Values, Variable,
};
use spurdyn_model::channels::{self, Reading};
use spurdyn_model::{DriveParams, Inputs, IntegratorKind, Simulation, SimulationState};
use spurdyn_scenario::{Edit, Scenario, Value, preset_text};

use crate::variables::*;

/// The drive FMU's model.
pub struct DriveFmu {
    /// Built at initialisation from the parameters; `None` before.
    run: Option<Run>,
}

/// A resolved drive and its run.
struct Run {
    /// The overrides it was built from (to rebuild for a foreign snapshot).
    overrides: Overrides,
    simulation: Simulation,
}

/// Everything the FMU parameters decide, in scenario terms: the base (preset
/// name or TOML text), the typed edits over it and the integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Overrides {
    /// `scenario` parameter.
    pub scenario: String,
    /// Edits of scenario keys, applied in order.
    pub edits: Vec<Edit>,
    /// Integrator choice.
    pub integrator: IntegratorChoice,
}

/// `integrator` parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IntegratorChoice {
    /// 0: ROS2.
    Fast,
    /// 1: Dormand-Prince.
    Reference,
}

impl IntegratorChoice {
    fn kind(self) -> IntegratorKind {
        match self {
            Self::Fast => IntegratorKind::Fast,
            Self::Reference => IntegratorKind::REFERENCE,
        }
    }
}

/// What an FMU state holds besides the layer's values: the run's
/// overrides (so a snapshot restores into an instance set up differently)
/// and the simulation state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DriveState {
    overrides: Option<Overrides>,
    simulation: Option<SimulationState>,
}

/// Whether the variable with value reference `vr` holds its start value.
fn at_start(vr: u32, value: Start) -> bool {
    TABLE[vr as usize].start == Some(value)
}

/// A real parameter's value if it differs from its start value.
fn changed_real(values: &Values, var: RealVar) -> Option<f64> {
    let value = values.get(var);
    (!at_start(var.value_reference(), Start::Real(value))).then_some(value)
}

/// A mode parameter, checked against the items of its declared
/// enumeration type (every mode parameter has one).
fn mode(values: &Values, var: IntegerVar) -> Result<i32, String> {
    let value = values.get(var);
    let declared = &TABLE[var.value_reference() as usize];
    match declared.declared_type {
        Some(items) if items.item(value).is_some() => Ok(value),
        Some(items) => Err(format!(
            "{} = {value} is out of range: allowed {items}",
            declared.name
        )),
        None => Err(format!("{} has no enumeration type", declared.name)),
    }
}

/// `key` set to `value` on behalf of the parameter `var`, which errors name.
fn edit<T>(var: spurdyn_fmi2::Var<T>, key: &str, value: impl Into<Value>) -> Edit {
    let name = TABLE[var.value_reference() as usize].name;
    Edit::new(key, value).by(format!("FMU parameter {name}"))
}

impl Overrides {
    /// The overrides the parameters in `values` ask for (the rule is in
    /// [`crate::variables`]). Validation of the values themselves is the
    /// scenario layer's, which names the scenario key.
    pub fn from_values(values: &Values) -> Result<Self, String> {
        let mut edits = Vec::new();
        let drive_mode = mode(values, DRIVE_MODE)?;
        let load_mode = mode(values, LOAD_MODE)?;
        // The speed a servo or prescribed motion follows is the omega_ref
        // input; the scenario's nominal speed only names the default.
        if !at_start(DRIVE_MODE.value_reference(), Start::Integer(drive_mode)) {
            let drive = match drive_mode {
                0 => Value::kind("torque", &[("torque_nm", 0.0.into())]),
                1 => Value::kind("speed_servo", &[("speed_rev_s", 1.0.into())]),
                _ => Value::kind("prescribed_motion", &[("speed_rev_s", 1.0.into())]),
            };
            edits.push(edit(DRIVE_MODE, "drive", drive));
        }
        let load_parameters = [
            DEFAULT_LOAD_TORQUE,
            SINE_AMPLITUDE,
            SINE_FREQUENCY,
            SINE_PHASE,
        ];
        let reference = mode(values, PHASE_REFERENCE)?;
        let reference_name = [
            "motor",
            "gear1.index",
            "gear2.index",
            "gear3.index",
            "gear4.index",
        ][reference as usize];
        let reference_changed =
            !at_start(PHASE_REFERENCE.value_reference(), Start::Integer(reference));
        let load_changed = !at_start(LOAD_MODE.value_reference(), Start::Integer(load_mode))
            || (load_mode == 2 && reference_changed)
            || load_parameters
                .iter()
                .any(|&v| changed_real(values, v).is_some());
        if load_changed {
            let mean = values.get(DEFAULT_LOAD_TORQUE);
            let load = match load_mode {
                0 => Value::kind("external", &[]),
                1 => Value::kind("constant", &[("torque_nm", mean.into())]),
                _ => Value::kind(
                    "sine",
                    &[
                        ("mean_nm", mean.into()),
                        ("amplitude_nm", values.get(SINE_AMPLITUDE).into()),
                        (
                            "frequency_cycles_per_rad",
                            values.get(SINE_FREQUENCY).into(),
                        ),
                        ("phase_deg", values.get(SINE_PHASE).to_degrees().into()),
                        ("phase_reference", reference_name.into()),
                    ],
                ),
            };
            edits.push(edit(LOAD_MODE, "load.torque", load));
        }
        let shaping = values.get(SHAPING_AMPLITUDE);
        if shaping != 0.0 {
            if drive_mode == 2 {
                return Err("shaping_amplitude: prescribed motion (drive_mode 2) takes no motor torque shaping; use drive_mode 0 or 1".into());
            }
            let sine = Value::kind(
                "sine",
                &[
                    ("amplitude_nm", shaping.into()),
                    (
                        "frequency_cycles_per_rad",
                        values.get(SHAPING_FREQUENCY).into(),
                    ),
                    ("phase_deg", values.get(SHAPING_PHASE).to_degrees().into()),
                    ("phase_reference", reference_name.into()),
                ],
            );
            edits.push(edit(SHAPING_AMPLITUDE, "drive.shaping", sine));
        }
        if let Some(j) = changed_real(values, LOAD_INERTIA) {
            edits.push(edit(LOAD_INERTIA, "load.inertia_kg_m2", j));
        }
        for (var, key) in [
            (BACKLASH1, "pair1.normal_backlash_um"),
            (BACKLASH2, "pair2.normal_backlash_um"),
        ] {
            if let Some(b) = changed_real(values, var) {
                edits.push(edit(var, key, b * UM_PER_M));
            }
        }
        if let Some(zeta) = changed_real(values, MESH_DAMPING_RATIO) {
            edits.push(edit(MESH_DAMPING_RATIO, "mesh.damping_ratio", zeta));
        }
        let seed = values.get(ERROR_SEED);
        if !at_start(ERROR_SEED.value_reference(), Start::Integer(seed)) {
            edits.push(edit(ERROR_SEED, "error_seed", i64::from(seed)));
        }
        for (var, key) in [
            (ENABLE_PE, "enable_profile_error"),
            (ENABLE_IE, "enable_index_error"),
        ] {
            let on = values.get(var);
            if !at_start(var.value_reference(), Start::Boolean(on)) {
                edits.extend((1..=4).map(|g| edit(var, &format!("gear{g}.{key}"), on)));
            }
        }
        let integrator = match mode(values, INTEGRATOR)? {
            0 => IntegratorChoice::Fast,
            _ => IntegratorChoice::Reference,
        };
        Ok(Self {
            scenario: values.get(SCENARIO).to_string(),
            edits,
            integrator,
        })
    }

    /// The scenario: `scenario` is a preset name unless it contains a line
    /// break or `=`, then it is TOML text.
    pub fn scenario(&self) -> Result<Scenario, String> {
        let text = self.scenario.trim();
        let (toml, origin) = if text.contains('\n') || text.contains('=') {
            (text, "scenario parameter")
        } else {
            (preset_text(text).map_err(|e| e.to_string())?, text)
        };
        Scenario::from_toml(toml, origin, &self.edits).map_err(|e| e.to_string())
    }

    /// The resolved drive.
    pub fn params(&self) -> Result<Arc<DriveParams>, String> {
        let resolved = self.scenario()?.resolve().map_err(|e| e.to_string())?;
        Ok(Arc::new(DriveParams::new(resolved)))
    }
}

/// The inputs as the model holds them.
fn inputs(values: &Values) -> Inputs {
    Inputs {
        motor_torque: values.get(MOTOR_TORQUE),
        load_torque: values.get(LOAD_TORQUE),
        omega_ref: values.get(OMEGA_REF),
    }
}

/// Checks the inputs the run will use against the drive's ranges: the
/// scenario's speed range and the torque at which the mesh model ends
/// ([`DriveParams::torque_limit`]), so an absurd input is an error naming it,
/// not an endless or meaningless step.
fn check_inputs(p: &DriveParams, inputs: &Inputs) -> Result<(), String> {
    let limit = p.torque_limit.torque;
    let checks = [
        (
            "omega_ref",
            inputs.omega_ref,
            // The table's max (so the XML's bound is the one checked).
            TABLE[OMEGA_REF.value_reference() as usize]
                .max
                .unwrap_or(f64::INFINITY),
            "rad/s (1000 rev/s)",
        ),
        (
            "motor_torque",
            inputs.motor_torque,
            limit / p.ratios[2],
            "N m (where the meshes would deflect a module)",
        ),
        (
            "load_torque",
            inputs.load_torque,
            limit,
            "N m (where the meshes would deflect a module)",
        ),
    ];
    for (name, value, max, unit) in checks {
        if value.is_nan() || value.abs() > max {
            return Err(format!(
                "{name} = {value} is out of range: allowed -{max:.6e} to {max:.6e} {unit}"
            ));
        }
    }
    Ok(())
}

/// Writes the outputs of the run's current point: each output reads its
/// channel (the declarations in [`crate::variables`] take the names from
/// the channel table, so every output has one).
fn write_outputs(simulation: &Simulation, values: &mut Values) {
    let s = simulation.sample();
    for var in TABLE.iter().filter(|v| v.causality == Causality::Output) {
        if let Some(channel) = channels::by_fmu_name(var.name) {
            let vr = var.value_reference;
            match channel.value {
                Reading::Real(read) => values.set(RealVar::new(vr), read(&s)),
                Reading::Integer(read) => values.set(IntegerVar::new(vr), read(&s)),
            }
        }
    }
}

impl CoSimModel for DriveFmu {
    const MODEL_IDENTIFIER: &'static str = "SpurDynDrive";
    /// 2: the two-sided mesh (a branch holds the back side's stretch, the
    /// fast integrator's coupled block takes the cross-LOA bearings).
    /// 3: the integrators track each contact's settled state (debounced
    /// contact changes).
    /// 4: the fast integrator's coarse step is 50 us (a state saved with
    /// 100 us steps would continue under another policy).
    const STATE_VERSION: u32 = 4;
    type State = DriveState;

    fn info() -> ModelInfo {
        ModelInfo {
            model_name: "SpurDynDrive",
            description: "Two-stage spur gear drive of a solar-wing drive mechanism: 14-DOF nonlinear dynamics with time-varying mesh stiffness, backlash, profile and index errors (spurdyn)",
            author: "spurdyn",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: Some(DefaultExperiment {
                start_time: 0.0,
                stop_time: 2.0,
                step_size: 1e-3,
                tolerance: None,
            }),
        }
    }

    fn variables() -> &'static [Variable] {
        TABLE
    }

    fn instantiate(_values: &Values, _resource_location: Option<&str>) -> Result<Self, String> {
        Ok(Self { run: None })
    }

    fn initialize(&mut self, values: &mut Values, experiment: &Experiment) -> Result<(), String> {
        let overrides = Overrides::from_values(values)?;
        // Resolving the drive tabulates the mesh stiffness: reuse it when
        // only the inputs changed since the last call.
        let params = match &self.run {
            Some(run) if run.overrides == overrides => run.simulation.shared_params(),
            _ => overrides.params()?,
        };
        check_inputs(&params, &inputs(values))?;
        let simulation = Simulation::at_equilibrium(
            params,
            overrides.integrator.kind(),
            experiment.start_time,
            inputs(values),
        );
        write_outputs(&simulation, values);
        self.run = Some(Run {
            overrides,
            simulation,
        });
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), StepError> {
        let run = self
            .run
            .as_mut()
            .ok_or_else(|| StepError::Error("the drive is not initialised".into()))?;
        let simulation = &mut run.simulation;
        let now = inputs(values);
        check_inputs(simulation.params(), &now).map_err(StepError::Error)?;
        simulation.set_inputs(now);
        let result = simulation.advance_to(t + h);
        write_outputs(simulation, values);
        result.map_err(|e| StepError::Discard {
            reached: simulation.time(),
            reason: e.to_string(),
        })
    }

    fn save(&self) -> DriveState {
        DriveState {
            overrides: self.run.as_ref().map(|r| r.overrides.clone()),
            simulation: self.run.as_ref().map(|r| r.simulation.save()),
        }
    }

    fn restore(&mut self, state: &DriveState) -> Result<(), String> {
        self.run = match (&state.overrides, &state.simulation) {
            (Some(overrides), Some(saved)) => {
                let params = match &self.run {
                    Some(run) if &run.overrides == overrides => run.simulation.shared_params(),
                    _ => overrides.params()?,
                };
                Some(Run {
                    overrides: overrides.clone(),
                    simulation: Simulation::restore(params, saved.clone())?,
                })
            }
            _ => None,
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spurdyn_model::params::{Drive, Load};

    fn paper() -> DriveParams {
        DriveParams::new(
            Scenario::preset("paper-baseline")
                .unwrap()
                .resolve()
                .unwrap(),
        )
    }

    #[test]
    fn the_table_is_valid_fmi() {
        spurdyn_fmi2::validate(TABLE, DriveFmu::units()).unwrap();
    }

    #[test]
    fn start_values_are_the_paper_baseline_values() {
        // The override rule (a parameter at its start value keeps the
        // scenario's value) is only right if the starts are the preset's.
        let p = paper();
        let v = Values::new(TABLE);
        assert_eq!(v.get(LOAD_INERTIA), p.inertia[5]);
        assert_eq!(v.get(OMEGA_REF), p.omega_ref);
        assert!(matches!(p.drive, Drive::SpeedServo { .. }));
        assert_eq!(v.get(DRIVE_MODE), 1);
        assert_eq!(
            p.load,
            Load::Constant {
                torque: v.get(DEFAULT_LOAD_TORQUE)
            }
        );
        assert_eq!(v.get(LOAD_MODE), 1);
        assert_eq!(v.get(LOAD_TORQUE), v.get(DEFAULT_LOAD_TORQUE));
        for (m, var) in [BACKLASH1, BACKLASH2].into_iter().enumerate() {
            assert!((2.0 * p.meshes[m].beta - v.get(var)).abs() < 1e-18);
        }
        assert_eq!(p.meshes[0].damping_ratio, v.get(MESH_DAMPING_RATIO));
        let scenario = Scenario::preset("paper-baseline").unwrap();
        assert_eq!(i64::from(v.get(ERROR_SEED)), scenario.error_seed as i64);
        // The sine load starts as the reference study's first sine case (no preset
        // holds it): A = 0.05 N m, one cycle per input revolution.
        assert_eq!(v.get(SINE_AMPLITUDE), 0.05);
        assert_eq!(v.get(SINE_FREQUENCY), 1.0 / std::f64::consts::TAU);
        assert_eq!(v.get(SCENARIO), "paper-baseline");
    }

    #[test]
    fn parameters_at_their_start_values_leave_the_scenario_alone() {
        let o = Overrides::from_values(&Values::new(TABLE)).unwrap();
        assert!(o.edits.is_empty(), "{:?}", o.edits);
        assert_eq!(o.integrator, IntegratorChoice::Fast);
        // A whole scenario text is authoritative for what the host left alone.
        let mut v = Values::new(TABLE);
        let text = format!(
            "{}\n",
            spurdyn_scenario::preset_text("paper-baseline").unwrap()
        )
        .replace("inertia_kg_m2 = 50.0", "inertia_kg_m2 = 20.0");
        v.set(SCENARIO, text);
        let p = Overrides::from_values(&v).unwrap().params().unwrap();
        assert_eq!(p.inertia[5], 20.0);
    }

    #[test]
    fn changed_parameters_reach_the_resolved_drive() {
        let mut v = Values::new(TABLE);
        v.set(LOAD_INERTIA, 10.0);
        v.set(BACKLASH2, 40e-6);
        v.set(MESH_DAMPING_RATIO, 0.1);
        v.set(LOAD_MODE, 2);
        v.set(SINE_AMPLITUDE, 0.2);
        v.set(SINE_PHASE, 0.5);
        v.set(DRIVE_MODE, 2);
        v.set(ENABLE_IE, false);
        v.set(INTEGRATOR, 1);
        let o = Overrides::from_values(&v).unwrap();
        assert_eq!(o.integrator, IntegratorChoice::Reference);
        let p = o.params().unwrap();
        assert_eq!(p.inertia[5], 10.0);
        assert!((2.0 * p.meshes[1].beta - 40e-6).abs() < 1e-18);
        assert_eq!(p.meshes[1].damping_ratio, 0.1);
        assert_eq!(p.drive, Drive::PrescribedMotion);
        match p.load {
            Load::Sine {
                mean,
                amplitude,
                frequency,
                phase,
            } => {
                assert_eq!((mean, amplitude), (0.05, 0.2));
                assert_eq!(frequency, 1.0 / std::f64::consts::TAU);
                assert!((phase - 0.5).abs() < 1e-15);
            }
            other => panic!("{other:?}"),
        }
        // Index errors off on every gear: the index tables are all zero.
        let scenario = o.scenario().unwrap();
        for gear in [
            &scenario.gear1,
            &scenario.gear2,
            &scenario.gear3,
            &scenario.gear4,
        ] {
            assert!(!gear.enable_index_error && gear.enable_profile_error);
        }
    }

    #[test]
    fn the_arcsec_display_unit_is_the_models_arcsec() {
        let rad = DriveFmu::units().iter().find(|u| u.name == "rad").unwrap();
        let arcsec = rad.display_unit("arcsec").unwrap();
        assert_eq!(
            arcsec.factor.to_bits(),
            spurdyn_model::metrics::ARCSEC_PER_RAD.to_bits()
        );
    }

    #[test]
    fn shaping_and_phase_reference_reach_the_laws() {
        let mut v = Values::new(TABLE);
        v.set(DRIVE_MODE, 0);
        v.set(LOAD_MODE, 2);
        v.set(SHAPING_AMPLITUDE, 1e-3);
        let motor = Overrides::from_values(&v).unwrap().params().unwrap();
        assert_eq!(motor.shaping.waves.len(), 1);
        assert_eq!(motor.shaping.waves[0].amplitude, 1e-3);
        assert_eq!(motor.shaping.waves[0].phase, 0.0);
        v.set(PHASE_REFERENCE, 1);
        let locked = Overrides::from_values(&v).unwrap().params().unwrap();
        // Locked: both sines start at gear 1's index phase (and tooth offset).
        let gear1 = locked.geometry.gears[0].phases.index[0]
            + locked.meshes[0].map.tooth_angle_offsets()[0];
        assert!((locked.shaping.waves[0].phase - gear1).abs() < 1e-15);
        match locked.load {
            Load::Sine { phase, .. } => assert!((phase - gear1).abs() < 1e-15),
            other => panic!("{other:?}"),
        }
        v.set(DRIVE_MODE, 2);
        let e = Overrides::from_values(&v).unwrap_err();
        assert!(e.starts_with("shaping_amplitude:"), "{e}");
    }

    #[test]
    fn absurd_inputs_and_torques_are_refused_by_name() {
        let p = paper();
        let nominal = Inputs::nominal(&p);
        assert!(check_inputs(&p, &nominal).is_ok());
        for (name, inputs) in [
            (
                "omega_ref",
                Inputs {
                    omega_ref: 1e12,
                    ..nominal
                },
            ),
            (
                "motor_torque",
                Inputs {
                    motor_torque: 1e12,
                    ..nominal
                },
            ),
            (
                "load_torque",
                Inputs {
                    load_torque: -1e300,
                    ..nominal
                },
            ),
            (
                "load_torque",
                Inputs {
                    load_torque: f64::NAN,
                    ..nominal
                },
            ),
        ] {
            let e = check_inputs(&p, &inputs).unwrap_err();
            assert!(e.starts_with(&format!("{name} = ")), "{e}");
        }
        // The parameters: a default load of 1e300 N m is the scenario's error.
        let mut v = Values::new(TABLE);
        v.set(DEFAULT_LOAD_TORQUE, 1e300);
        let e = Overrides::from_values(&v).unwrap().params().unwrap_err();
        assert!(e.contains("load.torque") && e.contains("one module"), "{e}");
    }

    #[test]
    fn declared_bounds_are_the_scenario_ranges() {
        // The XML's max of backlash1 is the key's 1000 um: the scenario
        // accepts it and refuses the next value up, naming the key.
        let max = TABLE[BACKLASH1.value_reference() as usize].max.unwrap();
        assert_eq!(max * UM_PER_M, 1000.0);
        let mut v = Values::new(TABLE);
        v.set(BACKLASH1, max);
        assert!(Overrides::from_values(&v).unwrap().scenario().is_ok());
        v.set(BACKLASH1, max * (1.0 + 1e-9));
        let e = Overrides::from_values(&v).unwrap().scenario().unwrap_err();
        assert!(
            e.starts_with("FMU parameter backlash1: pair1.normal_backlash_um"),
            "{e}"
        );
        assert!(e.ends_with("allowed 0 to 1000 um"), "{e}");
        let damping = &TABLE[MESH_DAMPING_RATIO.value_reference() as usize];
        assert_eq!((damping.min, damping.max), (Some(0.0), Some(1.0)));
    }

    #[test]
    fn bad_parameters_are_named_with_their_range() {
        let mut v = Values::new(TABLE);
        v.set(DRIVE_MODE, 7);
        let e = Overrides::from_values(&v).unwrap_err();
        assert_eq!(
            e,
            "drive_mode = 7 is out of range: allowed 0 torque, 1 speed_servo, 2 prescribed_motion"
        );
        let mut v = Values::new(TABLE);
        v.set(SCENARIO, "paper-nonexistent");
        let e = Overrides::from_values(&v).unwrap().params().unwrap_err();
        assert!(e.contains("paper-nonexistent"), "{e}");
        let mut v = Values::new(TABLE);
        v.set(BACKLASH1, -1e-6);
        let e = Overrides::from_values(&v).unwrap().params().unwrap_err();
        assert!(e.contains("pair1.normal_backlash_um"), "{e}");
    }
}
