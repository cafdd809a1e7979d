//! The body of an FMU crate's `-files` binary, which writes the archive's
//! generated files.

use std::path::Path;
use std::process::ExitCode;
use std::time::SystemTime;

use crate::model::CoSimModel;

/// Writes `modelDescription.xml` and `documentation/index.html` of `M`
/// (whose page starts with `introduction`) into `directory`.
fn write<M: CoSimModel>(directory: &Path, introduction: &str) -> Result<(), String> {
    let xml =
        crate::model_description::<M>(SystemTime::now()).map_err(|problems| problems.join("\n"))?;
    let html = crate::documentation::index_html::<M>(introduction);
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

/// The `main` of an FMU's `-files` binary called `program`: writes the
/// files of `M` into the directory given as the only argument (`cargo xtask
/// fmu` runs it), both from the variable table the shared library is built
/// from, so the description cannot drift from the binary.
pub fn main<M: CoSimModel>(program: &str, introduction: &str) -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (Some(directory), None) = (args.next(), args.next()) else {
        eprintln!("usage: {program} DIRECTORY");
        return ExitCode::FAILURE;
    };
    match write::<M>(Path::new(&directory), introduction) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{program}: {message}");
            ExitCode::FAILURE
        }
    }
}
