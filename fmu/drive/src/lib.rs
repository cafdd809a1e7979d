//! `SpurDynDrive`: the two-stage spur gear drive of `spurdyn-model` as an FMI
//! 2.0 Co-Simulation FMU.
//!
//! The crate is the model's side of the `spurdyn-fmi2` layer: a variable table
//! ([`variables`]) and the trait implementation ([`drive`]); the layer owns the
//! C interface, its checks and the FMU states. `cargo xtask fmu` packages the
//! shared library with the modelDescription.xml and documentation that the
//! `spurdyn-fmu-drive-files` binary writes from the same table.
//!
//! Between communication points the FMU integrates with the inputs held; it
//! lands exactly on every communication point, so any step sizes may be mixed
//! and an FMU state taken at a point continues bit for bit.

pub mod drive;
pub mod variables;

pub use drive::DriveFmu;

spurdyn_fmi2::export_fmu!(drive::DriveFmu);
