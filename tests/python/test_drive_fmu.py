"""The drive FMU in fmpy, the host most users will step it from.

Run by `cargo xtask test` (which packages the FMU and makes the venv first);
the FMU path comes from SPURDYN_DRIVE_FMU, default target/fmu/SpurDynDrive.fmu.
"""

import math
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("SPURDYN_DRIVE_FMU", ROOT / "target" / "fmu" / "SpurDynDrive.fmu"))

# The paper drive: input speed 1 rev/s, ratio 100.
OMEGA_IN = 2.0 * math.pi
RATIO = 100.0


@pytest.fixture(scope="module")
def unzipped():
    assert FMU.is_file(), f"{FMU} is missing: run `cargo xtask fmu`"
    directory = extract(str(FMU), unzipdir=tempfile.mkdtemp(prefix="spurdyn-fmu-"))
    yield directory
    shutil.rmtree(directory, ignore_errors=True)


def test_validate_reports_zero_problems():
    problems = validate_fmu(str(FMU))
    assert problems == [], "\n".join(problems)


def test_model_description_declares_the_contract():
    md = read_model_description(str(FMU))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "SpurDynDrive"
    assert md.coSimulation.canGetAndSetFMUstate
    assert md.coSimulation.canSerializeFMUstate
    by_name = {v.name: v for v in md.modelVariables}
    for name in ["motor_torque", "load_torque", "omega_ref"]:
        assert by_name[name].causality == "input"
    for name in ["motor_angle", "motor_speed", "load_angle", "load_speed", "lte",
                 "lte_arcsec", "te1", "te2", "mesh_force1", "mesh_force2",
                 "mesh_stiffness1", "mesh_stiffness2", "contact1", "contact2"]:
        assert by_name[name].causality == "output", name
    assert by_name["lte"].unit == "rad"
    assert by_name["error_seed"].type == "Integer"
    # The mode parameters are enumerations with named items.
    for name, declared, items in [
        ("drive_mode", "DriveMode", ["torque", "speed_servo", "prescribed_motion"]),
        ("load_mode", "LoadMode", ["input", "constant", "sine"]),
        ("integrator", "Integrator", ["fast", "reference"]),
    ]:
        v = by_name[name]
        assert v.type == "Enumeration" and v.declaredType.name == declared, name
        assert [item.name for item in v.declaredType.items] == items
        assert [int(item.value) for item in v.declaredType.items] == list(range(len(items)))
    assert {t.name for t in md.typeDefinitions} == {"DriveMode", "LoadMode", "PhaseReference", "Integrator"}
    # Every range the FMU checks is declared: omega_ref's 1000 rev/s.
    assert float(by_name["omega_ref"].max) == pytest.approx(2.0 * math.pi * 1000.0, rel=1e-15)
    assert by_name["scenario"].type == "String"


def test_simulate_two_seconds_with_a_load_torque_table():
    # External load (load_mode 0) from an input table: the paper's 0.05 N m,
    # raised to 0.5 N m at 1 s. The load turns at the input speed over the
    # ratio, and the LTE stays within the plausible few 1e-4 rad.
    signals = np.array(
        [(0.0, 0.05), (1.0, 0.05), (1.0, 0.5), (2.0, 0.5)],
        dtype=[("time", np.double), ("load_torque", np.double)],
    )
    result = simulate_fmu(
        str(FMU),
        stop_time=2.0,
        output_interval=1e-3,
        start_values={"load_mode": 0},
        input=signals,
        output=["load_speed", "lte", "lte_arcsec", "mesh_force2", "contact1"],
    )
    assert len(result) >= 2000
    late = result[result["time"] > 0.5]
    assert np.all(np.isfinite(late["lte"]))
    assert np.allclose(late["lte_arcsec"], late["lte"] * 180.0 * 3600.0 / math.pi, rtol=1e-12)
    mean_speed = float(np.mean(late["load_speed"]))
    assert abs(mean_speed - OMEGA_IN / RATIO) < 0.05 * OMEGA_IN / RATIO
    assert 1e-6 < np.ptp(late["lte"]) < 5e-3
    # A heavier load presses pair 2 harder on average: its mean force rises
    # by the load step over rb4 (5.3 N), against which the load's 1.7 Hz
    # swing over half a second windows moves each mean by a few newtons (at
    # 0.05 to 0.1 N m, the step this test once took, the swing decided it).
    before = result[(result["time"] > 0.5) & (result["time"] < 1.0)]["mesh_force2"]
    after = result[result["time"] > 1.5]["mesh_force2"]
    assert np.mean(after) > np.mean(before)


def _slave(unzipped, name):
    md = read_model_description(unzipped)
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    return slave, vrs


def test_rollback_with_get_and_set_state_repeats_the_step_exactly(unzipped):
    slave, vrs = _slave(unzipped, "rollback")
    outputs = [vrs[n] for n in ["lte", "motor_angle", "load_speed", "mesh_force1", "te2"]]
    t, h = 0.0, 1e-3
    for _ in range(50):
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    state = slave.getFMUstate()
    slave.setReal([vrs["motor_torque"]], [0.0])
    slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    first = slave.getReal(outputs)
    # Roll back and repeat: bit-identical.
    slave.setFMUstate(state)
    slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    assert slave.getReal(outputs) == first
    # Through the serialized bytes too.
    slave.setFMUstate(state)
    data = slave.serializeFMUstate(state)
    restored = slave.deSerializeFMUstate(data)
    slave.setFMUstate(restored)
    slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    assert slave.getReal(outputs) == first
    slave.freeFMUstate(state)
    slave.freeFMUstate(restored)
    slave.terminate()
    slave.freeInstance()


def test_variable_communication_steps_are_accepted(unzipped):
    # Ten 1 ms steps against 1, 2, 3 and 4 ms steps over the same 10 ms, inputs
    # held: both are runs of the same system, landing exactly on their
    # communication points. Not bitwise equal: the fine-step windows after
    # contact changes fall differently on the two step grids, a difference of
    # the integrator's local error (about 2e-6 of the motor angle here).
    a, vrs = _slave(unzipped, "steps-a")
    b, _ = _slave(unzipped, "steps-b")
    for k in range(10):
        a.doStep(currentCommunicationPoint=k * 1e-3, communicationStepSize=1e-3)
    t = 0.0
    for h in (1e-3, 2e-3, 3e-3, 4e-3):
        b.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    names = ["motor_angle", "load_angle", "lte"]
    ra = a.getReal([vrs[n] for n in names])
    rb = b.getReal([vrs[n] for n in names])
    for name, x, y in zip(names, ra, rb):
        assert abs(x - y) < 1e-5 * abs(x), (name, x, y)
    for s in (a, b):
        s.terminate()
        s.freeInstance()
