"""Opt-in benchmark: issue 22's costs (``pytest -m bench --benchmark-enable -s``).

"One installed state (contact solve included) < 50 ms": the paper ring, a circle with a
12 mm gap (outer radius 45.1 mm), in the 89 mm bore, solved cold (from full contact, 42
swaps) on an :class:`Installation` built before (its setup — beam, multipliers, compliance,
the recovery's operators — is timed and printed, not asserted): the contact state alone and
the default solve with the second-order twist (docs/bore.md, "The second-order twist": K_σ,
the eversion load factor, the KKT solve), both asserted.
"A conformability chart of 11 orders × 40 amplitudes < 5 s on 2 cores": the paper ring
designed for a uniform pattern
(as docs/bore.md's conformability table), orders 2..12, each at 40 amplitudes up to 1.5 ×
its Dunaevsky A_n, every state from full contact, on a pool of 2 processes (as the study
runner's ``process`` executor). CPU times with one BLAS thread (set before numpy loads:
``OPENBLAS_NUM_THREADS=1``; the conftest does not).
"""

import os
import statistics
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from ringsuite.bore.bore import Bore
from ringsuite.bore.conformability import conformability_chart, dunaevsky, preload
from ringsuite.bore.install import Installation
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section

pytestmark = pytest.mark.bench

D = 89e-3
#: The issue's budgets [s].
STATE_S, CHART_S = 0.050, 5.0
ORDERS, AMPLITUDES, WORKERS = range(2, 13), 40, 2


def test_one_installed_state():
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3, radius_is="outer")
    Installation(ring, D).solve(Bore(D))            # imports, section properties
    c0 = time.process_time()
    inst = Installation(ring, D)
    setup = time.process_time() - c0
    cold, swaps = [], set()
    for _ in range(7):
        c1 = time.process_time()
        r = inst.solve(Bore(D), warm=False, second_order=False)
        cold.append(time.process_time() - c1)
        swaps.add(r.swaps)
    c2 = time.process_time()
    warm = inst.solve(Bore(D, ((2, 5e-6, 0.0),)), second_order=False)
    c3 = time.process_time()
    full = []
    for _ in range(7):                              # with the second-order twist
        c4 = time.process_time()
        second = inst.solve(Bore(D), warm=False)
        full.append(time.process_time() - c4)
    state, whole = statistics.median(cold), statistics.median(full)
    print(f"\ninstalled state, CPU at load {os.getloadavg()[0]:.1f}: setup {1e3 * setup:.0f} ms; "
          f"cold contact solve median {1e3 * state:.1f} ms (min {1e3 * min(cold):.1f}, "
          f"{swaps} swaps); warm solve {1e3 * (c3 - c2):.1f} ms ({warm.swaps} swaps); with "
          f"the second-order twist (K_σ, its stability, its solve) median {1e3 * whole:.1f} ms "
          f"(min {1e3 * min(full):.1f}, {whole / state:.1f}x, Λ = "
          f"{second.eversion_load_factor:.6g}); issue: < {1e3 * STATE_S:.0f} ms")
    assert swaps == {42}                            # the cold solve pivots as measured
    assert warm.swaps < 42
    assert second.twist_order == "second order"
    assert state < STATE_S
    assert whole < STATE_S


def _chart_worker():
    """A pool worker's installation of the uniform-design paper ring, once per process."""
    global _INST, _Q0
    ring = Ring.from_section(library_section("paper_table3"), 44.5e-3, 11.9e-3,
                             material=Material()).with_free_shape("uniform", 0.3e-3, D)
    _INST = Installation(ring, D, shear=False)
    _Q0 = preload(_INST, Bore(D))


def _chart_order(order: int):
    """One order's row of the chart: (order, A_n, states, CPU seconds of its states, the
    worker's pid and its CPU seconds so far, its setup included)."""
    c0 = time.process_time()
    A = dunaevsky(_INST, _Q0, order)
    states = conformability_chart(_INST, Bore(D), order,
                                  np.linspace(0.0, 1.5 * A, AMPLITUDES + 1)[1:], q0=_Q0)
    c1 = time.process_time()
    return order, A, states, c1 - c0, os.getpid(), c1


def test_conformability_chart():
    load = os.getloadavg()[0]
    w0 = time.perf_counter()
    with ProcessPoolExecutor(WORKERS, initializer=_chart_worker) as pool:
        rows = list(pool.map(_chart_order, ORDERS))
    wall = time.perf_counter() - w0
    states_cpu = sum(r[3] for r in rows)
    workers_cpu = {}
    for r in rows:
        workers_cpu[r[4]] = max(workers_cpu.get(r[4], 0.0), r[5])
    per_state = states_cpu / (len(rows) * AMPLITUDES)
    print(f"\nconformability chart {len(rows)} orders x {AMPLITUDES} amplitudes on "
          f"{WORKERS} processes: wall {wall:.2f} s (pool, setups and all; issue: < "
          f"{CHART_S:g} s) at load {load:.1f} before the run; CPU {states_cpu:.2f} s in the "
          f"states ({1e3 * per_state:.1f} ms each), {sum(workers_cpu.values()):.2f} s in the "
          f"workers (setups included), the busier {max(workers_cpu.values()):.2f} s")
    first_lit = {}
    for order, A, states, *_ in rows:
        lifted = states[:, 0].astype(bool)
        # no light away from the tips well below A_n, light at 1.5 A_n (the limit is
        # 0.95-1.11 A_n at the crest: docs/bore.md), and once lit it stays lit
        assert not lifted[:AMPLITUDES // 2].any(), order
        assert lifted[-1], order
        first = int(np.argmax(lifted))
        assert lifted[first:].all(), order
        first_lit[order] = 1.5 * (first + 1) / AMPLITUDES
        assert 0.9 < first_lit[order] < 1.2, (order, A)
    print("first light away from the tips [A_n]: "
          + ", ".join(f"{n}: {v:.4g}" for n, v in first_lit.items()))
    assert per_state < STATE_S
    # the chart fits the budget on two free cores: the busier worker's CPU
    assert max(workers_cpu.values()) < CHART_S
    if load < 1.0:              # the wall clock only where the cores are not shared
        assert wall < CHART_S
