"""fmpy's cost of stepping the drive FMU: 10 s of paper-baseline at a 1 ms
communication step through FMU2Slave, reading four outputs per step (the same
loop as the Rust bench `cargo bench -p spurdyn-tests`). Not a test: run it as
`target/venv/bin/python tests/python/bench_fmu.py` after `cargo xtask fmu`."""

import shutil
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

FMU = Path(__file__).resolve().parents[2] / "target" / "fmu" / "SpurDynDrive.fmu"


def run(unzipped):
    """Wall time of one run, instantiation included."""
    md = read_model_description(unzipped)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    refs = [vr[n] for n in ["lte", "motor_speed", "load_speed", "mesh_force1"]]
    start = time.perf_counter()
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    h = 1e-3
    for k in range(10_000):
        slave.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        slave.getReal(refs)
    wall = time.perf_counter() - start
    slave.terminate()
    slave.freeInstance()
    return wall


def main():
    unzipped = extract(str(FMU))
    try:
        best = min(run(unzipped) for _ in range(3))
        print(f"FMU from fmpy (FMU2Slave loop), best of 3: {best:.3f} s")
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)


if __name__ == "__main__":
    main()
