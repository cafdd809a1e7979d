"""The finite-element mesh stiffness of both paper pairs against spurdyn's
default potential-energy model, on the coarse mesh level (the full study,
`cargo xtask fe`, refines twice more and extrapolates).

The FE/PEM ratio of the cycle mean that the study measured is pinned here with
the tolerance docs/model.md states: a change of the PEM (or of the FE tool)
that moves the ratio outside it shows up as a failure, and the documented
agreement has to be measured again, never widened to pass.
"""

import json
import subprocess

import numpy as np
import pytest

from conftest import spurdyn
from study import PATH, paper_forces
from tooth import Pair

# FE mean / PEM mean of the mesh stiffness at the paper's load over the
# scenario's default PEM: the Richardson-extrapolated FE of
# docs/fe/fe-stiffness.json (`cargo xtask fe`, after the load was turned onto
# the flank normal), and the band the coarse level with three positions must
# land in. Over the fe foundation (the default since the FE settled it); over
# the sainsot one they were 0.894 and 0.686.
MEASURED_RATIO = {1: 0.8655, 2: 0.9016}
TOLERANCE = 0.005


def pem_mean(pair):
    out = subprocess.run(
        [spurdyn(), "stiffness", "--pair", str(pair), "--json", "--set", "mesh.entry_smoothing=0"],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout)["summary"]["mean_stiffness_n_per_m"]


@pytest.mark.parametrize("index", [0, 1])
def test_fe_mesh_stiffness_agrees_with_the_default_pem_as_measured(drive_report, index):
    pair = Pair(drive_report, index)
    force = paper_forces(drive_report)[index]
    path = PATH[::3]
    positions = pair.contact_start + path * (pair.contact_end - pair.contact_start)
    stiffness = []
    for s in positions:
        cp, cw, _ = pair.compliances(s, [force], 0, "strain")
        stiffness.append(1.0 / (cp[0] + cw[0]))
    cycle, _ = pair.mesh_cycle(positions, np.array(stiffness))
    ratio = cycle.mean() / pem_mean(index + 1)
    assert ratio == pytest.approx(MEASURED_RATIO[index + 1], abs=TOLERANCE)
