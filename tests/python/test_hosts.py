"""The FMUs in three hosts besides fmpy: libcosim, ecos and fmi-sim (see
hosts.py), compared with fmpy.

- The drive alone over 2 s at 1 ms (default parameters: the speed servo at
  1 rev/s): every host's LTE within 0.1 % of fmpy's LTE range at every
  communication point of the first 0.5 s, before the runs part (a host's
  communication times differ from fmpy's in their last bits, and the
  rattling drive amplifies that) with the same share of each contact state
  there, and over the whole 2 s the same LTE RMS.
- The three FMUs under Jacobi coupling (libcosim and ecos; fmi-sim hosts one
  FMU only) over the ramp up and into the hold (3 s): the host's run is the
  fmpy Jacobi master's (examples/cosim) bit for bit when the master is given
  the host's communication points; against the master on t_k = k h, the
  tip displacement (a smooth response) stays within the coupling error
  test_cosim.py allows at 1 ms, and the LTE, where the gears rattle from the
  motor's start on and one bit of time moves the impacts, agrees in its RMS
  and contact shares.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "cosim"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import cosim  # noqa: E402
import hosts  # noqa: E402
from test_cosim import TOLERANCE_1MS, start_values  # noqa: E402

STEP = 1e-3
DRIVE_STOP = 2.0
SYSTEM_STOP = 3.0
#: Largest pointwise LTE difference from fmpy, drive alone, over fmpy's LTE
#: range, up to DRIVE_PARTS s. On the two-sided drive libcosim's difference
#: grows from 1.8e-5 at 0.3 s and 6.2e-5 at 0.5 s to 1.3e-3 at 0.7 s and
#: 9.9e-3 at 2 s: the exponential parting of a chaotic response, not a host's
#: error (on the one-sided drive it had reached 1.1-5.5e-3 at 2 s, and
#: fmi-sim's 5.5e-3 was the same parting).
DRIVE_TOLERANCE = 1e-3
DRIVE_PARTS = 0.5
#: Largest relative difference of the LTE's RMS from fmpy's in the system
#: (measured 1e-3 and 7e-4), and of a contact state's share of the points
#: (in both runs, as a fraction of all points).
RMS_TOLERANCE = 1e-2
SHARE_TOLERANCE = 2e-2

DRIVE_RECORDED = [("drive", "lte"), ("drive", "contact1"), ("drive", "contact2")]
SYSTEM_RECORDED = DRIVE_RECORDED + [("wing", "tip_displacement")]


def shares(contact):
    """The fraction of points in each contact state."""
    states, counts = np.unique(np.asarray(contact, dtype=int), return_counts=True)
    return dict(zip(states.tolist(), (counts / len(contact)).tolist()))


def assert_same_shares(a, b, what):
    sa, sb = shares(a), shares(b)
    for state in set(sa) | set(sb):
        assert abs(sa.get(state, 0.0) - sb.get(state, 0.0)) <= SHARE_TOLERANCE, f"{what}: {sa} vs {sb}"


@pytest.fixture(scope="module")
def paths():
    return hosts.paths()


@pytest.fixture(scope="module")
def fmpy_drive(paths):
    """fmpy's run of the drive alone at t_1 .. t_N."""
    result = simulate_fmu(
        str(paths[cosim.DRIVE]),
        stop_time=DRIVE_STOP,
        output_interval=STEP,
        output=[var for _, var in DRIVE_RECORDED],
    )
    assert len(result) == round(DRIVE_STOP / STEP) + 1
    return {var: result[var][1:] for _, var in DRIVE_RECORDED}


def run_drive(host, path):
    if host == "fmi-sim":
        if hosts.fmi_sim_executable() is None:
            pytest.skip("fmi-sim is not installed (`cargo install fmi-sim --locked`; cargo xtask test does it)")
        return hosts.fmi_sim(path, DRIVE_RECORDED, STEP, DRIVE_STOP)
    run = getattr(hosts, host.replace("-", "_"))
    return run({cosim.DRIVE: path}, {}, [], DRIVE_RECORDED, STEP, DRIVE_STOP)


@pytest.mark.parametrize("host", hosts.HOSTS)
def test_the_drive_alone_runs_as_in_fmpy(paths, fmpy_drive, host):
    result = run_drive(host, paths[cosim.DRIVE])
    reference = fmpy_drive["lte"]
    assert len(result["lte"]) == len(reference)
    before = np.arange(1, len(reference) + 1) * STEP <= DRIVE_PARTS
    difference = np.max(np.abs(result["lte"] - reference)[before]) / np.ptp(reference)
    print(f"{host}: drive alone, largest LTE difference from fmpy to {DRIVE_PARTS} s {difference:.2e} of its range")
    assert difference <= DRIVE_TOLERANCE
    rms = lambda lte: np.sqrt(np.mean((lte - np.mean(lte)) ** 2))
    assert abs(rms(result["lte"]) / rms(reference) - 1.0) <= RMS_TOLERANCE
    # Contact states switch a few dozen times a second: after the runs part
    # their 2 s shares are two samples of a few dozen switches each, so they
    # are compared where the runs are one.
    for pair in ("contact1", "contact2"):
        assert_same_shares(result[pair][before], fmpy_drive[pair][before], f"{host} {pair}")


def system_parameters(paths):
    """The drive's start values of `cosim.drive_parameters` with the modes
    (Enumerations, which libcosim and ecos cannot set) given as the scenario
    text they stand for; the integrator is the default, fast."""
    parameters = cosim.drive_parameters("fast", cosim.wing_hub_inertia(paths[cosim.WING]))
    assert (parameters.pop("drive_mode"), parameters.pop("load_mode"), parameters.pop("integrator")) == (0, 0, 0)
    return {cosim.DRIVE: {**parameters, "scenario": hosts.TORQUE_DRIVE_UNDER_INPUT_LOAD}}


def master(paths, steps):
    """The fmpy Jacobi master of examples/cosim stepped through `steps`, a
    list of (communication point, step size); the recorded outputs after
    each step."""
    system = cosim.System(paths, "fast", "jacobi", None, STEP / 16, steps[-1][0] + 2 * STEP)
    rows = []
    try:
        getters = []
        for name, var in SYSTEM_RECORDED:
            component = system.components[name]
            get = component.slave.getReal if component.variables[var].type == "Real" else component.slave.getInteger
            getters.append((get, component.vrs([var])))
        for t, h in steps:
            system._step(t, h)
            rows.append([get(vrs)[0] for get, vrs in getters])
    finally:
        system.free()
    return hosts._columns(SYSTEM_RECORDED, rows)


def host_steps(host, n):
    """The n steps (t_k, h_k) as `host` makes them: libcosim counts integer
    nanoseconds and passes t_k = k h / 1e9 with h_k = t_{k+1} - t_k in
    double; ecos adds h to a running sum and passes h; fmpy (the master's
    own grid) passes t_k = k h and h."""
    if host == "libcosim":
        nanos = round(STEP * 1e9)
        points = [k * nanos / 1e9 for k in range(n + 1)]
        return [(t, t_next - t) for t, t_next in zip(points[:-1], points[1:])]
    if host == "ecos":
        steps, t = [], 0.0
        for _ in range(n):
            steps.append((t, STEP))
            t += STEP
        return steps
    return [(k * STEP, STEP) for k in range(n)]


@pytest.fixture(scope="module")
def fmpy_system(paths):
    return master(paths, host_steps("fmpy", round(SYSTEM_STOP / STEP)))


@pytest.mark.parametrize("host", ["libcosim", "ecos"])
def test_the_three_fmus_run_under_jacobi_as_in_fmpy(paths, fmpy_system, host):
    components = {name: paths[name] for name in cosim.COMPONENTS}
    run = getattr(hosts, host)
    result = run(components, system_parameters(paths), cosim.CONNECTIONS, SYSTEM_RECORDED, STEP, SYSTEM_STOP)
    n = round(SYSTEM_STOP / STEP)
    # The host's scheme, initialisation and connections are the master's
    # (which sets the modes themselves): given the host's communication
    # points, the master is the host.
    replay = master(paths, host_steps(host, n))
    for _, var in SYSTEM_RECORDED:
        assert np.array_equal(result[var], replay[var]), f"{host} differs from the fmpy master on its own points in {var}"
    # Against the master on t_k = k h.
    reference = fmpy_system
    motor = start_values(paths[cosim.MOTOR])
    window = round((motor["profile_start"] + motor["profile_ramp"]) / STEP)
    tip = np.max(np.abs(result["tip_displacement"][:window] - reference["tip_displacement"][:window]))
    tip /= np.ptp(reference["tip_displacement"][:window])
    lte = np.max(np.abs(result["lte"][:window] - reference["lte"][:window])) / np.ptp(reference["lte"][:window])
    rms = math.sqrt(np.mean(result["lte"] ** 2)) / math.sqrt(np.mean(reference["lte"] ** 2)) - 1.0
    print(f"{host}: system, ramp up: tip {tip:.2e}, LTE {lte:.2e} of range (pointwise); LTE RMS {rms:+.2e}")
    assert tip <= TOLERANCE_1MS["tip_displacement"]
    assert abs(rms) <= RMS_TOLERANCE
    for pair in ("contact1", "contact2"):
        assert_same_shares(result[pair], reference[pair], f"{host} {pair}")
