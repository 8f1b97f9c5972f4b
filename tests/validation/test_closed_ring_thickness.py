"""The shear beam against the converged closed 3D solid across thickness (issue 23).

The ring-like rectangle of ``tools/closed_ring_measure.py`` (radial h × axial 1.1/3.2 h,
closed, R = 50 mm), h/R = 0.01, 0.03, 0.05, 0.1: the solid climbed up the ladder toward
1e-4 to rung 6 (the in-plane estimates reach 1e-4, the out-of-plane ones stall at 2e-4 to 1.7e-3),
the curved beam with shear deformation on 32 quintic elements. Issue 23 asks
the shear beam within 0.3 % of the solid for orders 2-4 of both planes at h/R ≤ 0.1;
docs/solid_fea.md ("Closed rings across thickness") has the measured table (at most
0.13 % in plane and 0.04 % out of plane there).
"""

import importlib.util
import math
from pathlib import Path

import pytest

TOOL = Path(__file__).resolve().parents[2] / "tools" / "closed_ring_measure.py"


def _tool():
    spec = importlib.util.spec_from_file_location("closed_ring_measure", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


#: At h/R = 0.01 the solid's lowest out-of-plane pair is round-off-limited at rung 6: K
#: assembled with BLAS and without it (the CPU-independent assembly) differs by 6.4e-14
#: of its largest entry, and the pair's rung 4-6 frequencies move by 1.5e-5 .. 1.7e-4
#: (43.5305/43.5312/43.5254 Hz against 43.5298/43.5348/43.5178), so the geometric
#: estimate of that non-monotone sequence reads 1.2e-3 with one and 3.6e-3 with the
#: other; the beam agrees with either solid to 2.6e-5 .. 2.1e-4 (docs/solid_fea.md,
#: "Closed rings across thickness"). Not strict: the estimate is that noise's.
_THINNEST = pytest.mark.xfail(strict=False, reason="h/R = 0.01: the out-of-plane n = 2 "
                              "estimate is round-off-limited at rung 6 (1.2e-3 .. 3.6e-3)")


@pytest.mark.slow
@pytest.mark.parametrize("h_over_r", [pytest.param(0.01, marks=_THINNEST), 0.03, 0.05, 0.1])
def test_shear_beam_within_0p3_percent_of_the_closed_solid(h_over_r):
    tool = _tool()
    # 20 modes hold n = 2-4 of both planes of this flat rectangle (its out-of-plane
    # pairs to n = 6 lie below the in-plane n = 4)
    # 14000 DOF: rung 6, as measured; the out-of-plane estimates stall near 1e-3 there
    # (the torsion warping converges in steps of two section orders, docs/solid_fea.md)
    case = tool.solve_case("rectangle", h_over_r, tol=1e-4, sides=16, max_dof=14_000,
                           n_solid=20)
    for plane in tool.PLANES:
        for n in (2, 3, 4):
            solid, beam = case["solid"][(plane, n)], case["beam_shear"][(plane, n)]
            assert math.isfinite(solid) and math.isfinite(beam), (plane, n)
            assert case["estimate"][(plane, n)] < 2e-3, (plane, n)
            assert abs(beam / solid - 1) < 3e-3, (plane, n, beam / solid - 1)
            # the beam's model-error estimate bounds what separates it from the solid
            # (the solid's own estimate added: it is not converged to the last digit)
            bound = case["model_error_shear"][(plane, n)] + case["estimate"][(plane, n)]
            assert abs(beam / solid - 1) <= bound, (plane, n, beam / solid - 1, bound)
