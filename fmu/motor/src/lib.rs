//! `SpurDynMotor`: the DC motor and speed controller of `spurdyn-companions`
//! as an FMI 2.0 Co-Simulation FMU, the drive FMU's upstream companion.
//!
//! The crate is the model's side of the `spurdyn-fmi2` layer: a variable table
//! ([`variables`]) and the trait implementation ([`motor`]); the layer owns the
//! C interface, its checks and the FMU states. `cargo xtask fmu --all`
//! packages the shared library with the modelDescription.xml and
//! documentation that the `spurdyn-fmu-motor-files` binary writes from the
//! same table.
//!
//! # Causality
//!
//! Motion in, torque out: the motor takes the drive's measured `motor_speed`
//! and gives the `motor_torque` the drive's input shaft takes. The rotor's
//! inertia is not in this FMU: it is the drive's J0, which the torque acts on,
//! and counting it here as well would make the input twice as sluggish.
//!
//! # Why the default gains suit a 1 ms communication step
//!
//! Between communication points the motor holds the
//! measured speed, so its proportional gain is a damper fed with a stale
//! speed. On what turns rigidly with the rotor over a step (rotor, pinions,
//! wheels: 2.24e-6 kg m2 in the paper drive) that diverges once `h kp / J`
//! passes 2 (the drive's own servo gain, `J_red w_c`, would give 70 at 1 ms).
//! Below that the limit is a mode the step cannot resolve: rotor and gears
//! swing at 133 Hz against the output shaft's compliance (1.56 N m/rad at the
//! motor), and a sampled damper feeds it once the step nears half its
//! period. Measured with the defaults: Gauss-Seidel (companions first) holds
//! at 2 ms and diverges at 4 ms (so does kp / 2; with no feedback 8 ms is
//! stable); Jacobi, one step more of delay, holds at 1 ms and diverges from
//! 1.25 ms. The feedforward needs no measurement and does the tracking.
//!
//! Within a step the FMU integrates with classical Runge-Kutta in equal
//! substeps short against the winding's `L / R` (see
//! `spurdyn_companions::motor::MotorParams::advance`), landing exactly on
//! every communication point; an FMU state taken at a point continues bit
//! for bit.

pub mod motor;
pub mod variables;

pub use motor::MotorFmu;

spurdyn_fmi2::export_fmu!(motor::MotorFmu);
