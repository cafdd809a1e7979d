//! `SpurDynSolarWing`: the solar wing's bending modes of `spurdyn-companions`
//! as an FMI 2.0 Co-Simulation FMU, the drive FMU's downstream companion.
//!
//! The crate is the model's side of the `spurdyn-fmi2` layer: a variable table
//! ([`variables`]) and the trait implementation ([`wing`]); the layer owns the
//! C interface, its checks and the FMU states. `cargo xtask fmu --all`
//! packages the shared library with the modelDescription.xml and
//! documentation that the `spurdyn-fmu-wing-files` binary writes from the
//! same table.
//!
//! # Causality
//!
//! Motion in, torque out: the wing takes the hub's angle and speed (the
//! drive's `load_angle` and `load_speed`) and gives the `reaction_torque` the
//! drive's `load_torque` input takes. It takes no acceleration: its torque
//! depends on its own deflections and the hub's motion, both known at a
//! communication point, while the drive's acceleration depends on that
//! torque, so a torque computed from the acceleration would close an
//! algebraic loop the master would have to iterate. The wing's rigid part
//! (`hub_inertia`, the total minus the modal inertias) is not here: it turns
//! with the hub and belongs in the drive's `load_inertia`, so that the inertia
//! is counted once.
//!
//! # Stability at a 1 ms communication step
//!
//! Over a step the wing holds the hub's speed and extrapolates its angle,
//! and the drive holds the wing's torque. The springs the wing puts on the
//! hub are slow against that: together about 9.4e3 N m/rad, which on the
//! 25 kg m2 hub is a 3 Hz motion, and the fastest mode is 12 Hz, so each
//! period spans some 80 communication steps (`omega h` about 0.08, far from
//! the `omega h` of order 1 where a sampled spring coupling goes unstable).
//! Given the held hub motion each step is exact (each mode's deflection is a
//! free damped oscillation), so the wing adds no integration error; an FMU
//! state taken at a communication point continues bit for bit.

pub mod variables;
pub mod wing;

pub use wing::WingFmu;

spurdyn_fmi2::export_fmu!(wing::WingFmu);
