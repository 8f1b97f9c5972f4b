"""Opt-in benchmark: one installed state (``pytest -m bench --benchmark-enable -s``).

The paper ring, a circle with a 12 mm gap (outer radius 45.1 mm), in the 89 mm bore: the
installation (beam, multipliers, compliance), a cold contact solve (from full contact) and a
warm one (from the last contact, as a conformability chart runs). CPU times are printed
beside the issue's 50 ms; speed is asserted only as a ratio measured in the same run.
"""

import time

import pytest

from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.ring import Ring
from ringsuite.section import library_section

pytestmark = pytest.mark.bench

D = 89e-3


def test_one_installed_state(benchmark):
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3, radius_is="outer")
    Installation(ring, D).solve(Bore(D))            # imports, section properties
    c0 = time.process_time()
    inst = Installation(ring, D)
    c1 = time.process_time()
    cold = inst.solve(Bore(D))
    c2 = time.process_time()
    warm = inst.solve(Bore(D, ((2, 5e-6, 0.0),)))
    c3 = time.process_time()
    print(f"\ninstalled state, CPU: setup {1e3 * (c1 - c0):.0f} ms, cold solve "
          f"{1e3 * (c2 - c1):.0f} ms ({cold.swaps} swaps), warm solve {1e3 * (c3 - c2):.0f} ms "
          f"({warm.swaps} swaps); the issue asks < 50 ms for one installed state")
    assert warm.swaps < cold.swaps
    assert c3 - c2 < c2 - c0
    benchmark(lambda: inst.solve(Bore(D, ((2, 5e-6, 0.0),))))
