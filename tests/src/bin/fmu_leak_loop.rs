//! Loads the packaged drive FMU and runs whole life cycles (instantiate,
//! initialise, step, get / serialize / restore a state, reset, free) `N`
//! times (`fmu-leak-loop N`, default 3). The leak test runs it under valgrind;
//! it exits non-zero if any call fails.

use std::process::ExitCode;

use spurdyn_fmi2::host::{HostInstance, LogBook};
use spurdyn_fmi2::{CoSimModel, Status};
use spurdyn_fmu_drive::DriveFmu;
use spurdyn_fmu_drive::variables::{LOAD_TORQUE, LTE};
use spurdyn_tests::{load, resource_location};

fn cycle(api: &spurdyn_fmi2::host::Fmi2Api, log: &LogBook) -> Result<(), String> {
    let check = |what: &str, s: Status| {
        if s == Status::Ok {
            Ok(())
        } else {
            Err(format!("{what}: {s:?} {:?}", log.take()))
        }
    };
    let location = resource_location(DriveFmu::MODEL_IDENTIFIER);
    let instance = HostInstance::instantiate(
        api,
        "leak",
        DriveFmu::GUID,
        Some(&location),
        &log.callbacks(),
        false,
    )
    .ok_or("instantiate returned NULL")?;
    check("setup", instance.setup_experiment(None, 0.0, None))?;
    check("enter", instance.enter_initialization_mode())?;
    check("exit", instance.exit_initialization_mode())?;
    let (mut t, h) = (0.0, 1e-3);
    for _ in 0..5 {
        check("step", instance.do_step(t, h))?;
        t += h;
    }
    let state = instance
        .get_state()
        .map_err(|s| format!("get state: {s:?}"))?;
    let bytes = instance
        .serialize_state(state)
        .map_err(|s| format!("serialize: {s:?}"))?;
    let copy = instance
        .deserialize_state(&bytes)
        .map_err(|s| format!("deserialize: {s:?}"))?;
    check(
        "set input",
        instance.set_real(&[LOAD_TORQUE.value_reference()], &[0.06]),
    )?;
    check("step", instance.do_step(t, h))?;
    check("set state", instance.set_state(copy))?;
    check("free state", instance.free_state(copy))?;
    instance
        .get_real(&[LTE.value_reference()])
        .map_err(|s| format!("get: {s:?}"))?;
    check("terminate", instance.terminate())?;
    check("reset", instance.reset())?;
    Ok(())
}

fn main() -> ExitCode {
    let cycles: usize = std::env::args()
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or(3);
    let fmu = match load(DriveFmu::MODEL_IDENTIFIER) {
        Ok(fmu) => fmu,
        Err(e) => {
            eprintln!("fmu-leak-loop: {e}");
            return ExitCode::FAILURE;
        }
    };
    let log = LogBook::new();
    for k in 0..cycles {
        if let Err(e) = cycle(fmu.api(), &log) {
            eprintln!("fmu-leak-loop: cycle {k}: {e}");
            return ExitCode::FAILURE;
        }
    }
    // Keep the library mapped to the end, as a host process does: unloading
    // it would turn its one-time globals (the instance registry, about 1 kB,
    // the same for any number of cycles) into "definitely lost" blocks and
    // hide what the test is after, memory lost per life cycle.
    std::mem::forget(fmu);
    ExitCode::SUCCESS
}
