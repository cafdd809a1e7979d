"""Runs the start / hold / stop manoeuvre of the co-simulated drive, motor and
solar wing (see `cosim.py`) and plots it.

    python examples/cosim/run.py [--step 1e-3] [--stop 6]
        [--integrator fast|reference] [--rollback THRESHOLD]
        [--out docs/images/cosim.png]

The FMUs come from target/fmu (`cargo xtask fmu --all`). The figure has the
motor speed over its reference, the load transmission error in arc seconds,
the wing tip's displacement in mm and the wing's reaction torque on the hub.
"""

import argparse
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

import cosim  # noqa: E402

DEFAULT_OUT = cosim.ROOT / "docs" / "images" / "cosim.png"


def plot(result, out, title):
    """Four stacked panels over time, written to `out`."""
    t = result.time
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(9, 9), constrained_layout=True)
    speed, lte, tip, torque = axes
    speed.plot(t, result.speed_reference, color="0.6", lw=2.5, label="speed reference (motor FMU)")
    speed.plot(t, result.motor_speed, color="C0", lw=0.8, label="motor speed (drive FMU)")
    speed.set_ylabel("motor speed\n(rad/s)")
    speed.legend(loc="upper right", fontsize=8)
    lte.plot(t, result.lte * cosim.ARCSEC_PER_RAD, color="C1", lw=0.6)
    lte.set_ylabel("LTE\n(arcsec)")
    tip.plot(t, result.tip_displacement * 1e3, color="C2", lw=0.8)
    tip.set_ylabel("wing tip\ndisplacement (mm)")
    torque.plot(t, result.reaction_torque, color="C3", lw=0.8)
    torque.set_ylabel("wing reaction\ntorque (N m)")
    torque.set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    fig.suptitle(title, fontsize=10)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--step", type=float, default=cosim.DEFAULT_STEP, help="communication step, s")
    parser.add_argument("--stop", type=float, default=cosim.DEFAULT_STOP, help="stop time, s")
    parser.add_argument("--integrator", choices=sorted(cosim.INTEGRATORS), default="reference",
                        help="the drive FMU's integrator (fast: ~10x quicker, see README)")
    parser.add_argument("--rollback", type=float, default=None, metavar="THRESHOLD",
                        help="redo a step in halves when a torque changes by more than THRESHOLD N m")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="figure to write")
    args = parser.parse_args()

    start = time.perf_counter()
    result = cosim.simulate(step=args.step, stop=args.stop, integrator=args.integrator, rollback=args.rollback)
    elapsed = time.perf_counter() - start
    rollback = "" if args.rollback is None else f", rollback above {args.rollback:g} N m"
    title = (f"SpurDynDrive + SpurDynMotor + SpurDynSolarWing, Gauss-Seidel, "
             f"h = {args.step * 1e3:g} ms, {args.integrator} drive integrator{rollback}")
    plot(result, args.out, title)
    print(f"simulated {args.stop:g} s in {elapsed:.1f} s wall; {int(result.rollbacks.sum())} rollbacks")
    print(f"peak |LTE| {max(abs(result.lte)) * cosim.ARCSEC_PER_RAD:.2f} arcsec, "
          f"peak |tip| {max(abs(result.tip_displacement)) * 1e3:.3f} mm, "
          f"peak |reaction| {max(abs(result.reaction_torque)):.3f} N m")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
