//! Writes the drive FMU's `modelDescription.xml` and `documentation/index.html`
//! into the directory given as the only argument (`cargo xtask fmu` runs it),
//! both from the variable table the shared library is built from.

use std::path::Path;
use std::process::ExitCode;
use std::time::SystemTime;

use spurdyn_fmu_drive::DriveFmu;

/// What the FMU is and how to use it, above the generated variable table.
const INTRODUCTION: &str = include_str!("../../documentation.html");

fn write(directory: &Path) -> Result<(), String> {
    let xml = spurdyn_fmi2::model_description::<DriveFmu>(SystemTime::now())
        .map_err(|problems| problems.join("\n"))?;
    let html = spurdyn_fmi2::documentation::index_html::<DriveFmu>(INTRODUCTION);
    let documentation = directory.join("documentation");
    std::fs::create_dir_all(&documentation)
        .map_err(|e| format!("cannot create {}: {e}", documentation.display()))?;
    for (path, text) in [
        (directory.join("modelDescription.xml"), xml),
        (documentation.join("index.html"), html),
    ] {
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (Some(directory), None) = (args.next(), args.next()) else {
        eprintln!("usage: spurdyn-fmu-drive-files DIRECTORY");
        return ExitCode::FAILURE;
    };
    match write(Path::new(&directory)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("spurdyn-fmu-drive-files: {message}");
            ExitCode::FAILURE
        }
    }
}
