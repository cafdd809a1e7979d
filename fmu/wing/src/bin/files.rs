//! Writes the wing FMU's `modelDescription.xml` and
//! `documentation/index.html` into the directory given as the only argument
//! (`cargo xtask fmu` runs it).

use std::process::ExitCode;

use spurdyn_fmu_wing::WingFmu;

/// What the FMU is and how to use it, above the generated variable table.
const INTRODUCTION: &str = include_str!("../../documentation.html");

fn main() -> ExitCode {
    spurdyn_fmi2::files::main::<WingFmu>(env!("CARGO_BIN_NAME"), INTRODUCTION)
}
