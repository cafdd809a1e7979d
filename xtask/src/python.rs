//! The Python side of the tests: a venv under `target/venv` with the pinned
//! packages of `tests/python/requirements.txt`, then pytest on `tests/python`.
//! Made once and reused; re-made when the requirements change. The
//! co-simulation tests compare against `spurdyn-monolithic`, built first.

use std::path::PathBuf;

use crate::{cargo, root, run};

/// Creates or refreshes the venv; returns its Python.
fn venv() -> Result<PathBuf, String> {
    let root = root();
    let venv = root.join("target").join("venv");
    let python = venv.join("bin").join("python");
    let requirements = root.join("tests").join("python").join("requirements.txt");
    let stamp = venv.join("requirements.installed");
    let wanted = std::fs::read_to_string(&requirements)
        .map_err(|e| format!("cannot read {}: {e}", requirements.display()))?;
    if python.is_file() && std::fs::read_to_string(&stamp).ok().as_deref() == Some(&wanted) {
        return Ok(python);
    }
    let host_python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".to_string());
    run(
        &host_python,
        &["-m", "venv", "--clear", &venv.to_string_lossy()],
    )?;
    run(
        &python.to_string_lossy(),
        &[
            "-m",
            "pip",
            "install",
            "--quiet",
            "-r",
            &requirements.to_string_lossy(),
        ],
    )?;
    std::fs::write(&stamp, wanted).map_err(|e| format!("cannot write {}: {e}", stamp.display()))?;
    Ok(python)
}

/// Runs pytest on `tests/python` against the packaged FMUs and the
/// monolithic reference of the co-simulation tests.
pub fn test() -> Result<(), String> {
    let python = venv()?;
    cargo(&[
        "build",
        "--release",
        "-p",
        "spurdyn-companions",
        "--bin",
        "spurdyn-monolithic",
    ])?;
    let tests = root().join("tests").join("python");
    run(
        &python.to_string_lossy(),
        &["-m", "pytest", "-q", &tests.to_string_lossy()],
    )
}
