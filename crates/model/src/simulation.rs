//! The stepping API: a simulation that advances to a time with inputs held, can
//! be observed, saved and restored.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::integrator::rosenbrock::Steps;
use crate::integrator::{IntegrationError, Stats};
use crate::layout::{Q, THETA0, rate};
use crate::params::DriveParams;
use crate::system::integration::{DRIVE_STEPS, DriveDopri5 as Dopri5, DriveRos2 as Ros2};
use crate::system::{Inputs, Observation, STATES, State};

/// Which integrator advances the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Adaptive Dormand-Prince 5(4) with event location; `tolerance_scale`
    /// multiplies its tolerances (1 = default).
    Reference {
        /// Tolerance multiplier.
        tolerance_scale: f64,
    },
    /// Two-stage Rosenbrock (ROS2), steps up to 50 us over the stiff modes.
    Fast,
}

impl IntegratorKind {
    /// The reference integrator at its default tolerances.
    pub const REFERENCE: Self = Self::Reference {
        tolerance_scale: 1.0,
    };

    /// The name used in outputs.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Reference { .. } => "reference",
            Self::Fast => "fast",
        }
    }
}

/// An integrator with its state (boxed: each carries several state vectors,
/// the fast one also its Jacobian and factorisation). Externally tagged (serde's
/// default), so saved states also go through compact formats that do not
/// describe themselves (the FMU's snapshots use postcard).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Dormand-Prince 5(4).
    Reference(Box<Dopri5>),
    /// ROS2.
    Fast(Box<Ros2>),
}

impl Integrator {
    fn time(&self) -> f64 {
        match self {
            Self::Reference(i) => i.t,
            Self::Fast(i) => i.t,
        }
    }

    fn state(&self) -> &State {
        match self {
            Self::Reference(i) => &i.y,
            Self::Fast(i) => &i.y,
        }
    }

    fn stats(&self) -> Stats {
        match self {
            Self::Reference(i) => i.stats(),
            Self::Fast(i) => i.stats(),
        }
    }

    fn advance_to(
        &mut self,
        params: &DriveParams,
        t: f64,
        inputs: Inputs,
    ) -> Result<(), IntegrationError> {
        match self {
            Self::Reference(i) => i.advance_to(params, t, inputs),
            Self::Fast(i) => i.advance_to(params, t, inputs),
        }
    }
}

/// Everything that changes during a run; serializable for save and restore.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationState {
    /// The integrator with its state vector.
    pub integrator: Integrator,
    /// Inputs currently held.
    pub inputs: Inputs,
}

/// One run of the drive.
#[derive(Debug, Clone)]
pub struct Simulation {
    params: Arc<DriveParams>,
    state: SimulationState,
}

/// One output sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time (s).
    pub t_s: f64,
    /// Motor angle (rad).
    pub theta0_rad: f64,
    /// Load angle (rad).
    pub theta5_rad: f64,
    /// Motor speed (rad/s).
    pub omega0_rad_s: f64,
    /// Load speed (rad/s).
    pub omega5_rad_s: f64,
    /// Load transmission error theta5 - theta0 / i (rad).
    pub lte_rad: f64,
    /// Pair 1 transmission error rb1 theta1 - rb2 theta2 (m).
    pub te1_m: f64,
    /// Pair 2 transmission error (m).
    pub te2_m: f64,
    /// Mesh force of pair 1 (N).
    pub f1_n: f64,
    /// Mesh force of pair 2 (N).
    pub f2_n: f64,
    /// Mesh stiffness of pair 1 (N/m).
    pub k1_n_per_m: f64,
    /// Mesh stiffness of pair 2 (N/m).
    pub k2_n_per_m: f64,
    /// Stiffness-weighted composite error of pair 1 (m).
    pub e1_m: f64,
    /// Of pair 2 (m).
    pub e2_m: f64,
    /// Contact of pair 1 ([`crate::mesh::Branch::contact`]): 1 drive flank, 0
    /// separated, -1 back flank, 2 tooth pairs on both flanks.
    pub contact1: i8,
    /// Contact of pair 2.
    pub contact2: i8,
    /// Motor torque (N m).
    pub m0_nm: f64,
    /// Load torque (N m).
    pub m5_nm: f64,
    /// Internal force of pair 1 while it binds, `min(F, -F')` (N; 0 unless
    /// both sides carry force).
    pub binding1_n: f64,
    /// Of pair 2 (N).
    pub binding2_n: f64,
    /// Overlap pair 1's two contacts take up while it binds (m).
    pub interference1_m: f64,
    /// Of pair 2 (m).
    pub interference2_m: f64,
    /// The integrator's contact changes so far (dynamic runs; `None` for a
    /// static equilibrium), for the metrics: not a channel.
    #[serde(skip)]
    pub counted: Option<CountedChanges>,
}

/// The contact changes an integrator has counted since the run's start,
/// per pair ([`Stats::contact_changes`], [`Stats::settled_contact_changes`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CountedChanges {
    /// Every change of a pair's flank state, located as a branch change.
    pub raw: [u64; 2],
    /// Changes of the settled state (a state that lasted 20 us).
    pub settled: [u64; 2],
}

impl Simulation {
    /// A run of `params` starting at t = 0 in quasi-static equilibrium at the
    /// nominal speed, advanced by `integrator`.
    pub fn new(params: Arc<DriveParams>, integrator: IntegratorKind) -> Self {
        let inputs = Inputs::nominal(&params);
        Self::at_equilibrium(params, integrator, 0.0, inputs)
    }

    /// A run starting at time `t` in quasi-static equilibrium under `inputs`
    /// (the external load torque among them), every body turning at
    /// `inputs.omega_ref` (the motor angle is 0 at `t`). A co-simulation host
    /// starts here with the inputs it set during initialisation.
    pub fn at_equilibrium(
        params: Arc<DriveParams>,
        integrator: IntegratorKind,
        t: f64,
        inputs: Inputs,
    ) -> Self {
        let y = params.initial_state(0.0, 0.0, inputs.omega_ref, inputs.load_torque);
        Self::from_state(params, t, y, inputs, integrator)
    }

    /// A run from an arbitrary state `y` at time `t` (free vibration, tests).
    pub fn from_state(
        params: Arc<DriveParams>,
        t: f64,
        y: State,
        inputs: Inputs,
        integrator: IntegratorKind,
    ) -> Self {
        let integrator = match integrator {
            IntegratorKind::Reference { tolerance_scale } => Integrator::Reference(Box::new(
                Dopri5::new(params.as_ref(), t, y, inputs, tolerance_scale),
            )),
            IntegratorKind::Fast => return Self::fast_from(params, t, y, inputs, DRIVE_STEPS),
        };
        Self {
            params,
            state: SimulationState { integrator, inputs },
        }
    }

    /// [`Simulation::from_state`] by the fast integrator stepping by `steps`.
    fn fast_from(params: Arc<DriveParams>, t: f64, y: State, inputs: Inputs, steps: Steps) -> Self {
        let integrator =
            Integrator::Fast(Box::new(Ros2::new(params.as_ref(), t, y, inputs, steps)));
        Self {
            params,
            state: SimulationState { integrator, inputs },
        }
    }

    /// A run of `params` like [`Simulation::new`] by the fast integrator
    /// stepping by `steps` instead of [`DRIVE_STEPS`]: for studies of its
    /// step policy against the reference (`cargo xtask accuracy
    /// --fast-steps`).
    pub fn fast_with_steps(params: Arc<DriveParams>, steps: Steps) -> Self {
        let inputs = Inputs::nominal(&params);
        let y = params.initial_state(0.0, 0.0, inputs.omega_ref, inputs.load_torque);
        Self::fast_from(params, 0.0, y, inputs, steps)
    }

    /// A run continuing from a saved state; a state that does not hold
    /// together (non-finite numbers, sizes, another drive) is refused.
    pub fn restore(params: Arc<DriveParams>, state: SimulationState) -> Result<Self, String> {
        super::integrator::finite(
            "inputs",
            [
                &state.inputs.motor_torque,
                &state.inputs.load_torque,
                &state.inputs.omega_ref,
            ],
        )?;
        match &state.integrator {
            Integrator::Reference(i) => i.check(params.as_ref()),
            // Every saved fast run steps by the drive's policy (only the
            // accuracy benchmark's runs, never saved, step by another).
            Integrator::Fast(i) if i.steps() != DRIVE_STEPS => Err(format!(
                "its step policy {:?} is not the drive's",
                i.steps()
            )),
            Integrator::Fast(i) => i.check(params.as_ref()),
        }
        .map_err(|e| format!("a restored state is refused: {e}"))?;
        Ok(Self { params, state })
    }

    /// The state to save.
    pub fn save(&self) -> SimulationState {
        self.state.clone()
    }

    /// The parameters.
    pub fn params(&self) -> &DriveParams {
        &self.params
    }

    /// The parameters, shared: a new run of the same drive starts without
    /// resolving them again.
    pub fn shared_params(&self) -> Arc<DriveParams> {
        Arc::clone(&self.params)
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.state.integrator.time()
    }

    /// Current state vector.
    pub fn state_vector(&self) -> &State {
        self.state.integrator.state()
    }

    /// Counters so far.
    pub fn stats(&self) -> Stats {
        self.state.integrator.stats()
    }

    /// Sets the inputs held from now on.
    pub fn set_inputs(&mut self, inputs: Inputs) {
        self.state.inputs = inputs;
    }

    /// Advances to `t` (>= the current time) with the inputs held.
    pub fn advance_to(&mut self, t: f64) -> Result<(), IntegrationError> {
        self.state
            .integrator
            .advance_to(&self.params, t, self.state.inputs)
    }

    /// The outputs at the current state.
    pub fn sample(&self) -> Sample {
        let stats = self.stats();
        Sample {
            counted: Some(CountedChanges {
                raw: stats.contact_changes,
                settled: stats.settled_contact_changes,
            }),
            ..sample_of(
                &self.params,
                self.time(),
                self.state.integrator.state(),
                &self.state.inputs,
            )
        }
    }
}

/// The outputs of state `y` at time `t` under `inputs` (also used for static
/// equilibria, which are states with every body at the nominal speed).
pub fn sample_of(p: &DriveParams, t: f64, y: &State, inputs: &Inputs) -> Sample {
    let mut dy = [0.0; STATES];
    let o: Observation = p.derivative(t, y, inputs, &mut dy);
    let positions = p.positions(y);
    let [(k1, e1), (k2, e2)] = [0, 1].map(|m| p.meshes[m].drive_values(positions[m].drive));
    let branches = p.branches(y);
    let [_, _, i] = p.ratios;
    let rb = &p.base_radius;
    let omega0 = dy[THETA0];
    let load = Q[4];
    Sample {
        t_s: t,
        theta0_rad: y[THETA0],
        theta5_rad: y[THETA0] / i + y[load],
        omega0_rad_s: omega0,
        omega5_rad_s: omega0 / i + y[rate(load)],
        lte_rad: y[load],
        te1_m: rb[0] * y[Q[0]] - rb[1] * y[Q[1]],
        te2_m: rb[2] * y[Q[2]] - rb[3] * y[Q[3]],
        f1_n: o.meshes[0].force,
        f2_n: o.meshes[1].force,
        k1_n_per_m: k1,
        k2_n_per_m: k2,
        e1_m: e1,
        e2_m: e2,
        contact1: branches[0].contact(),
        contact2: branches[1].contact(),
        m0_nm: o.motor_torque,
        m5_nm: o.load_torque,
        binding1_n: o.meshes[0].binding_force(),
        binding2_n: o.meshes[1].binding_force(),
        interference1_m: o.meshes[0].interference,
        interference2_m: o.meshes[1].interference,
        counted: None,
    }
}
