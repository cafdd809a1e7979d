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
//! # Why the default gains suit a 1 ms Gauss-Seidel coupling
//!
//! Whichever FMU a master steps first, the motor computes each step's torque
//! from a speed sampled at the step's start and held: its proportional term
//! is a damper fed with a speed up to one step old. What that torque
//! accelerates within a millisecond is only what turns rigidly with the rotor
//! (rotor, pinions and wheels, about 2.3e-6 kg m2 in the paper drive; the
//! load sits behind the output shaft's 4 Hz compliance). A speed error then
//! shrinks by the factor `1 - h kp / J` per step, and overshoots ever more
//! once `h kp / J` passes 1, diverging beyond 2. The default `kp = 1e-3 N m
//! s/rad` gives `h kp / J` of about 0.43 at `h = 1 ms`, a smooth decay; `ki`
//! acts on the time scale `kp / ki` = 10 s, four orders of magnitude above
//! the step, and does not change that. Tracking the profile is left to
//! the feedforward (command rate times `feedforward_inertia`, plus
//! `feedforward_torque`), which needs no measured speed and so adds nothing to
//! the loop through the stale sample. Larger gains or communication steps must
//! keep `h kp / J` well below 2.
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
