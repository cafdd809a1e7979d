"""The rim-compliance sweep of docs/fe/foundation-fit.json, recomputed at two of
its grid points on the coarse level it was run on (`cargo xtask fe
--foundation` runs the whole sweep): a change of the FE tool or of the tooth
outline that moves them shows up here, and the committed fit has to be made
again."""

import json
import pathlib

import pytest

from foundation import fit_geometry, geometry_cases

FIT = json.loads((pathlib.Path(__file__).resolve().parents[2] / "docs" / "fe" / "foundation-fit.json").read_text())


@pytest.mark.parametrize("teeth, h_fi", [(18, 2.0), (360, 9.0)])
def test_the_sweep_reproduces_its_committed_grid_points(drive_report, teeth, h_fi):
    committed = next(e for e in FIT["grid"] if e["teeth"] == teeth and e["h_fi"] == h_fi)
    entry = fit_geometry(geometry_cases(drive_report, teeth, h_fi))
    assert entry["theta_f_rad"] == pytest.approx(committed["theta_f_rad"], rel=1e-12)
    for got, want in zip(entry["cases"], committed["cases"]):
        assert got["a1_rad"] == pytest.approx(want["a1_rad"], abs=1e-12)
        assert got["u_over_s"] == pytest.approx(want["u_over_s"], abs=1e-12)
        # gmsh's meshes are deterministic on one machine, not across them: on
        # an AMD EPYC host the 18-tooth point comes out 3.0e-6 below the
        # committed (Intel) value, whatever BLAS kernel the solve takes (those
        # move it by 1e-12), so the mesh differs. 1e-4 holds that with a wide
        # margin and still sees any change of the tool or of the outline,
        # which moves these compliances by a per cent or so.
        assert got["fe"] == pytest.approx(want["fe"], rel=1e-4)
