//! The models that run beside the gear drive, in plain Rust (no FMI): the
//! motor upstream, the solar wing downstream, and all three in one ODE.
//!
//! - [`profile`]: the start / hold / stop speed manoeuvre;
//! - [`motor`]: DC motor, current lag, PI speed loop with feedforward;
//! - [`wing`]: the wing's bending modes driven by the hub's motion;
//! - [`system`]: drive + motor + wing integrated together (the reference a
//!   co-simulation is checked against);
//! - [`defaults`]: the motor and wing for the paper's drive.
//!
//! Causality: the drive takes torques (motor, wing reaction) and gives
//! motion; the motor and the wing take motion and give torques. Each side's
//! output then depends on its own states only, so a co-simulation master has
//! no algebraic loop to solve, and the feedback through a stale sample is
//! bounded by the companions' gains (see [`motor`] and [`wing`]).

pub mod defaults;
pub mod motor;
pub mod profile;
pub mod system;
pub mod wing;
