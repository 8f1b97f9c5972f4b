"""Benchmark: a free shape and every design quantity from a pressure pattern (issue 21:
< 5 ms). Timed in process CPU time (``time.process_time``), not wall time: the shared
2-core machine this was written on ran at a load of 4-8, which stretched wall times 3-4x.

    python -m pytest -m bench --benchmark-enable tests/bench/test_bench_free_shape.py
"""

import time

import pytest

from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import parse_pattern
from ringsuite.section import library_section

pytestmark = pytest.mark.bench


@pytest.mark.benchmark(timer=time.process_time)
@pytest.mark.parametrize("text", ["uniform", "fourier:c2=-0.336,c4=0.05"])
def test_free_shape_from_a_pattern(benchmark, text):
    sec = DesignSection.from_section(library_section("paper_table3"))
    pattern = parse_pattern(text)
    d = benchmark(design_free_shape, 0.089, 0.3e-3, pattern, sec, 180e9, ft=8.0)
    assert d.free_gap > 0
    if benchmark.stats is not None:       # --benchmark-disable runs it once, unmeasured
        assert benchmark.stats.stats.median < 5e-3
