"""Benchmark (opt-in): 1,000 beam cases through the study runner vs a bare pool loop.

The same 1,000 ``beam_modes`` solves (a grid of the design chart: 5 sections × 10 outer
diameters × 5 wall ratios × 2 materials × 2 end conditions) run twice in one test on the
same 2 worker processes:

* bare: ``ProcessPoolExecutor(2).map`` of the case function over the normalised
  parameters, results returned to the parent and dropped — the solves alone;
* runner: :func:`ringsuite.study.runner.run_study` into an empty folder — parsing,
  hashing, the lock, submission, progress bookkeeping, checkpoints every 5 s and the
  final HDF5 store.

Reported as the runner's cases per second over the bare loop's (goal >= 80 %), and, since
wall times on a shared machine move with other load, also as CPU seconds: the workers'
(``RUSAGE_CHILDREN``, the pools are joined inside each phase) and the owner's
(``RUSAGE_SELF``); ``bare CPU / (runner workers' CPU + owner CPU)`` is the ratio the wall
times tend to on an otherwise idle 2-core machine, where the owner's work takes cores from
the workers. Run with

    python -m pytest -m bench tests/bench/test_bench_study.py -s
"""

import concurrent.futures as cf
import resource
import time

import pytest

from ringsuite.study.file import parse_study
from ringsuite.study.registry import get_case_kind
from ringsuite.study.runner import run_study
from ringsuite.study.store import open_study

STUDY = """\
[study]
name = "bench_chart"
kind = "beam_modes"
[defaults]
radius_is = "outer"
n_modes = 6
[[grid]]
id = "b"
section = ["paper_rectangle", "taper_face", "internal_bevel", "keystone", "napier"]
R = {from = "30mm", to = "150mm", steps = 10}
gap = {from = "6.5mm", to = "32.5mm", steps = 10}
zip = [["R", "gap"]]
wall_ratio = [20, 22.5, 25, 27.5, 30]
material = [{name = "steel", E = "180GPa", G = "69.8GPa", rho = "7850kg/m^3"},
            {name = "grey_iron", E = "100GPa", G = "39.6825GPa", rho = "7300kg/m^3"}]
bc = ["clamped-free", "free-free"]
"""
WORKERS = 2


@pytest.mark.bench
def test_runner_overhead_against_a_bare_loop(tmp_path):
    path = tmp_path / "bench_chart.toml"
    path.write_text(STUDY)
    spec = parse_study(STUDY, str(path))
    assert len(spec.cases) == 1000
    func = get_case_kind("beam_modes").func
    params = [dict(c.params) for c in spec.cases]

    def cpu():
        me, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF,
                                                    resource.RUSAGE_CHILDREN))
        return me.ru_utime + me.ru_stime, kids.ru_utime + kids.ru_stime

    c0, t0 = cpu(), time.perf_counter()
    with cf.ProcessPoolExecutor(max_workers=WORKERS) as pool:
        n_bare = sum(1 for _ in pool.map(func, params, chunksize=1))
    bare, c1 = time.perf_counter() - t0, cpu()

    t0 = time.perf_counter()
    s = run_study(path, tmp_path / "results", jobs=WORKERS, progress=False)
    runner, c2 = time.perf_counter() - t0, cpu()
    bare_cpu = c1[1] - c0[1] + c1[0] - c0[0]
    owner_cpu, worker_cpu = c2[0] - c1[0], c2[1] - c1[1]

    assert n_bare == len(s.computed) == 1000
    assert len(open_study(s.store).cases) == 1000
    ratio = bare / runner
    print(f"\n1,000 beam cases on {WORKERS} workers: bare loop {bare:.1f} s "
          f"({1000 / bare:.2f} cases/s), runner {runner:.1f} s ({1000 / runner:.2f} cases/s): "
          f"runner at {100 * ratio:.1f} % of the bare loop's cases per second")
    cpu_ratio = bare_cpu / (worker_cpu + owner_cpu)
    print(f"CPU: bare {bare_cpu:.1f} s; runner workers {worker_cpu:.1f} s + owner "
          f"{owner_cpu:.1f} s ({1e3 * owner_cpu / 1000:.1f} ms per case): bare / runner = "
          f"{100 * cpu_ratio:.1f} %")
    assert ratio >= 0.80 and cpu_ratio >= 0.80
