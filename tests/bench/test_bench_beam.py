"""Opt-in benchmark: beam-model convergence and cost (``pytest -m bench --benchmark-enable``).

Prints the convergence table of every discretisation and formulation and
benchmarks the default curved model against the paper's FD model at 0.1 %.
Speed is reported as a ratio measured in the same run, never asserted as wall time.
"""

import numpy as np
import pytest

from ringsuite.beam.convergence import convergence_table, format_table
from ringsuite.beam.model import DEFAULT_SIZE, build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.ring import BeamSection, Ring

pytestmark = pytest.mark.bench

SECTION = BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12)
RING = Ring(SECTION, radius=44.5e-3, gap=10e-3)
SIZES = {"fd": (26, 51, 101, 201, 401, 801), "hermite3": (8, 16, 32, 64),
         "hermite5": (3, 4, 6, 8, 12, 16, 24)}


@pytest.mark.parametrize("formulation", ["curved", "paper"])
@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_convergence_tables(formulation, bc, record_property):
    tables = {d: convergence_table(RING, bc, formulation, d, sizes, n_modes=6)
              for d, sizes in SIZES.items()}
    for t in tables.values():
        print("\n" + format_table(t))
    assert tables["fd"].order == pytest.approx(2.0, abs=0.3)
    assert tables["hermite3"].order > 3.5
    assert tables["hermite5"].order > 6.0
    # the default size reaches 0.1 % on the first six modes
    default = tables["hermite5"]
    i = list(default.sizes).index(DEFAULT_SIZE["hermite5"]) if DEFAULT_SIZE["hermite5"] in \
        default.sizes else -1
    assert default.errors[i].max() < 1e-3


def test_bench_default_curved_solve(benchmark):
    def solve():
        return solve_modes(build_model(RING, "clamped-free"), 6).frequencies_hz

    f = benchmark(solve)
    assert np.all(np.isfinite(f))


def test_bench_fd_at_same_accuracy(benchmark):
    """The paper's method (FD) at the size that reaches 0.1 % on six modes."""
    t = convergence_table(RING, "clamped-free", "curved", "fd", SIZES["fd"], repeat=1)
    n = t.size_for(1e-3)

    def solve():
        return solve_modes(build_model(RING, "clamped-free", "curved", "fd", n), 6).frequencies_hz

    benchmark(solve)


def _median_seconds(fn, repeat: int = 15) -> float:
    import time

    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return float(np.median(times))


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_non_circular_solve_within_1p5_of_the_circular(bc):
    """Issue 21: the beam along a free shape (κ(s) at every quadrature point, per-element
    assembly) against the circle of the same ring, build and solve, CPU medians in one run."""
    from ringsuite.section import library_section

    circle = Ring.from_section(library_section("l_headland"), 42.878e-3, 11.92e-3)
    shaped = circle.with_free_shape("uniform", 0.3e-3)

    def solve(ring):
        return lambda: solve_modes(build_model(ring, bc), 6)

    solve(shaped)()  # warm the caches alike
    t_circle, t_shaped = _median_seconds(solve(circle)), _median_seconds(solve(shaped))
    print(f"\n{bc}: circle {1e3 * t_circle:.1f} ms, free shape {1e3 * t_shaped:.1f} ms, "
          f"ratio {t_shaped / t_circle:.2f}")
    assert t_shaped < 1.5 * t_circle
