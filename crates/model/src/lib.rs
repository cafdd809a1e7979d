//! The two-stage spur gear drive as a 14-DOF nonlinear dynamic system.
//!
//! - [`params`]: every value the equations need, resolved once from a scenario;
//! - [`mesh`]: mesh position, stiffness, errors and the force law with backlash;
//! - [`system`]: the equations of motion in precision-keeping coordinates;
//! - [`layout`]: where each quantity sits in the state vector;
//! - [`integrator`]: the time integrators behind [`simulation::Simulation`], the
//!   stepping API (advance to a time with inputs held, observe, save, restore);
//! - [`static_te`]: static (loaded and kinematic) transmission error;
//! - [`modal`]: natural frequencies and mode shapes (diagonal mass, faer);
//! - [`modes`]: the drive linearised at mean mesh stiffness, and its modes;
//! - [`metrics`]: LTE peak-to-peak, RMS, mean, fluctuations, amplitudes at the
//!   characteristic frequencies, contact shares over the analysis window;
//! - [`signal`]: peak-to-peak, RMS, peak prominences and amplitude spectra of
//!   the results;
//! - [`channels`]: the output quantities of a [`Sample`], declared once for the
//!   CSV, the plots and the FMU outputs.

pub mod binding;
pub mod channels;
pub mod integrator;
pub mod layout;
pub mod mesh;
pub mod metrics;
pub mod modal;
pub mod modes;
pub mod params;
pub mod signal;
pub mod simulation;
pub mod static_te;
pub mod system;

pub use params::DriveParams;
pub use simulation::{IntegratorKind, Sample, Simulation, SimulationState};
pub use system::{Inputs, STATES, State};
