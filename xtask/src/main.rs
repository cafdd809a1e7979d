//! Project automation, run as `cargo xtask <command>` (alias in .cargo/config.toml).
//!
//! `test` is the one test command of the project: CI (`.ci/run`) calls exactly it,
//! and it sets up anything the tests need (the packaged FMU, a Python venv with
//! fmpy), so a fresh clone needs nothing else.

mod artifacts;
mod fmu;
mod gallery;
mod python;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

const USAGE: &str = "usage: cargo xtask <command>

commands:
  test    formatting check, clippy (warnings are errors), package all FMUs,
          all workspace tests, the Python tests in target/venv (fmpy, and
          the finite-element tool on its coarse mesh), and the
          Slurm example on a single-node cluster when slurm-wlm is installed
  fmu     build and package target/fmu/SpurDynDrive.fmu (the target
          directory is cargo's: CARGO_TARGET_DIR moves it)
  fmu --all
          the same for all FMUs: SpurDynDrive, SpurDynMotor, SpurDynSolarWing
  fe      the finite-element reference of both pairs' mesh stiffness: three
          mesh levels, Richardson-extrapolated (Python in target/venv, about
          half an hour on two cores); writes docs/fe/fe-stiffness.json and
          docs/images/fe-mesh-stiffness.png
  fe --foundation
          the finite-element sweep of the rim (fillet-foundation) compliance
          over tooth counts and rim depths and its fit (about 25 minutes on one
          core); writes docs/fe/foundation-fit.json and
          docs/images/fe-foundation-fit.png
  docs    regenerate docs/scenario-keys.md from the scenario key schema
  accuracy [--seeds N] [--t-end S] [--cases a,b,...] [--pointwise-seeds K] [--out DIR]
          the fast integrator against the reference over error seeds, in
          distribution (cargo bench -p spurdyn-model --bench accuracy -- ARGS;
          `cargo xtask accuracy --help` for the options); writes
          target/accuracy/accuracy.md and accuracy.json
  study-report [ARGS]
          run `spurdyn study paper --out <target dir>/study-paper ARGS` (release;
          --resume continues an interrupted run) and copy its REPORT.md,
          report.json, figures/ and verify-reference.md (if asked for) to
          docs/study-paper/, the example the README links
  gallery the README's example runs again (release), their figures copied to
          docs/images/ and their output to <target dir>/gallery/headlines.txt
  help    this text";

/// The workspace root (xtask lives one level below it).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// Runs `program` with `args` in the workspace root, echoing the command.
fn run(program: &str, args: &[&str]) -> Result<(), String> {
    run_with(program, args, &[])
}

/// [`run`] with environment variables `env` set.
fn run_with(program: &str, args: &[&str], env: &[(&str, &str)]) -> Result<(), String> {
    eprintln!("xtask: {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .envs(env.iter().copied())
        .current_dir(root())
        .status()
        .map_err(|e| format!("cannot start {program}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

/// Runs `cargo` with `args`.
fn cargo(args: &[&str]) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    run(&cargo, args)
}

/// The page of scenario keys is written by the test that checks it is
/// current, so page and check cannot disagree.
fn docs() -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let args = [
        "test",
        "-p",
        "spurdyn-scenario",
        "--lib",
        "the_page_of_keys",
    ];
    run_with(&cargo, &args, &[("SPURDYN_WRITE_DOCS", "1")])
}

/// The ensemble accuracy benchmark (crates/model/benches/accuracy.rs), its
/// options passed through.
fn accuracy(options: &[String]) -> Result<(), String> {
    let mut args = vec!["bench", "-p", "spurdyn-model", "--bench", "accuracy", "--"];
    args.extend(options.iter().map(String::as_str));
    cargo(&args)
}

/// The paper's full study, its report copied under docs/ (the example the
/// README links): the command that regenerates the committed files.
fn study_report(options: &[String]) -> Result<(), String> {
    let spurdyn = artifacts::release_binary("spurdyn-cli", "spurdyn")?;
    let from = artifacts::target_dir()?.join("study-paper");
    let out = from.to_string_lossy();
    let mut args = vec!["study", "paper", "--out", &out];
    args.extend(options.iter().map(String::as_str));
    run(&spurdyn.to_string_lossy(), &args)?;
    let to = root().join("docs/study-paper");
    let _ = std::fs::remove_dir_all(&to);
    let figures = to.join("figures");
    std::fs::create_dir_all(&figures)
        .map_err(|e| format!("cannot create {}: {e}", figures.display()))?;
    let copy = |name: &str| {
        std::fs::copy(from.join(name), to.join(name))
            .map(|_| ())
            .map_err(|e| format!("cannot copy {name}: {e}"))
    };
    copy("REPORT.md")?;
    copy("report.json")?;
    for optional in ["verify-reference.md", "verify-reference.json"] {
        if from.join(optional).is_file() {
            copy(optional)?;
        }
    }
    let entries = std::fs::read_dir(from.join("figures"))
        .map_err(|e| format!("cannot read the figures: {e}"))?;
    for entry in entries {
        let name = entry.map_err(|e| e.to_string())?.file_name();
        copy(&format!("figures/{}", name.to_string_lossy()))?;
    }
    // Each optimization's answer and figures (not its runs' time series).
    if let Ok(entries) = std::fs::read_dir(from.join("optimize")) {
        for entry in entries {
            let id = entry.map_err(|e| e.to_string())?.file_name();
            let id = id.to_string_lossy();
            std::fs::create_dir_all(to.join("optimize").join(&*id))
                .map_err(|e| format!("cannot create docs/study-paper/optimize/{id}: {e}"))?;
            for name in [
                "optimize.json",
                "optimum.toml",
                "history.csv",
                "convergence.png",
                "lte.png",
                "spectrum.png",
            ] {
                copy(&format!("optimize/{id}/{name}"))?;
            }
        }
    }
    // The README's optimizer figures are the wider optimization's: copied
    // here, so that they move with the study that makes them.
    let wider = from.join("optimize/wider");
    if wider.is_dir() {
        for (name, image) in [
            ("convergence.png", "optimize-convergence.png"),
            ("lte.png", "optimize-lte.png"),
            ("spectrum.png", "optimize-spectrum.png"),
        ] {
            let image = root().join("docs/images").join(image);
            std::fs::copy(wider.join(name), &image).map_err(|e| {
                format!(
                    "cannot copy optimize/wider/{name} to {}: {e}",
                    image.display()
                )
            })?;
        }
    }
    eprintln!("xtask: wrote {}", to.display());
    Ok(())
}

fn test() -> Result<(), String> {
    cargo(&["fmt", "--all", "--", "--check"])?;
    cargo(&[
        "clippy",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ])?;
    fmu::package_all()?;
    // The Rust tests load the packaged FMUs (tests/src/lib.rs).
    let fmu_dir = fmu::fmu_dir()?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    run_with(
        &cargo,
        &["test", "--workspace"],
        &[("SPURDYN_FMU_DIR", &fmu_dir.to_string_lossy())],
    )?;
    python::test(&fmu_dir)?;
    slurm()
}

/// The Slurm example (examples/slurm) against a single-node cluster started
/// on this machine, when Slurm is installed (.ci/run installs it; it needs
/// root to start the daemons).
fn slurm() -> Result<(), String> {
    if !Path::new("/usr/sbin/slurmctld").is_file() {
        eprintln!("xtask: slurm-wlm is not installed: the Slurm example is not tested here");
        return Ok(());
    }
    let spurdyn = artifacts::release_binary("spurdyn-cli", "spurdyn")?;
    run(
        "bash",
        &[
            "examples/slurm/local-cluster.sh",
            &spurdyn.to_string_lossy(),
        ],
    )
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let command = args.next();
    let result = match command.as_deref() {
        Some("test") => test(),
        Some("docs") => docs(),
        Some("fe") => match args.next().as_deref() {
            None => python::fe("study.py"),
            Some("--foundation") => python::fe("foundation.py"),
            Some(other) => Err(format!("unknown fe option `{other}`\n{USAGE}")),
        },
        Some("accuracy") => accuracy(&args.collect::<Vec<_>>()),
        Some("study-report") => study_report(&args.collect::<Vec<_>>()),
        Some("gallery") => gallery::gallery(),
        Some("fmu") => match args.next().as_deref() {
            None => fmu::package_default().map(|_| ()),
            Some("--all") => fmu::package_all().map(|_| ()),
            Some(other) => Err(format!("unknown fmu option `{other}`\n{USAGE}")),
        },
        Some("help") | Some("--help") | Some("-h") | None => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command `{other}`\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}
