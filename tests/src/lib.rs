//! Shared helpers of the workspace tests: where the packaged FMUs are.
//!
//! The tests load the shared libraries that `cargo xtask fmu` packaged (the
//! artefact users get), not the crates' own builds; `cargo xtask test`
//! packages before it tests. `SPURDYN_FMU_DIR` points elsewhere if needed.

use std::path::PathBuf;

/// The directory holding the unpacked FMUs (`<Id>/binaries/linux64/<Id>.so`).
pub fn fmu_dir() -> PathBuf {
    std::env::var_os("SPURDYN_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("..")
                .join("target")
                .join("fmu")
        })
}

/// The shared library of the packaged FMU `identifier`, or a message saying
/// how to make it.
pub fn shared_library(identifier: &str) -> Result<PathBuf, String> {
    let path = fmu_dir()
        .join(identifier)
        .join("binaries")
        .join("linux64")
        .join(format!("{identifier}.so"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "{} is missing: run `cargo xtask fmu` (or `cargo xtask test`, which packages first)",
            path.display()
        ))
    }
}

/// The `file:` URI of the packaged FMU's resources folder.
pub fn resource_location(identifier: &str) -> String {
    format!("file://{}/resources", fmu_dir().join(identifier).display())
}

/// Loads the packaged FMU `identifier`.
pub fn load(identifier: &str) -> Result<spurdyn_fmi2::host::LoadedFmu, String> {
    let path = shared_library(identifier)?;
    #[allow(unsafe_code)]
    // SAFETY: the library is one of this workspace's FMUs, built on
    // spurdyn-fmi2: its initialisers are Rust's (none of ours run code at
    // load) and its fmi2* symbols have the FMI 2.0 signatures.
    let fmu = unsafe { spurdyn_fmi2::host::LoadedFmu::load(&path) };
    fmu.map_err(|e| format!("cannot load {}: {e}", path.display()))
}
