"""Paired cost of ``ringsuite fea``: two source trees, alternated, one fresh process per run.

Prints one JSON line per run and a summary: CPU time (user + system, the whole process,
imports included), peak memory VmHWM and the frequencies printed, with CHOLMOD hidden (a
fresh install: rslab's LDLᵀ) and one thread, as the CalculiX bench runs ``fea``
(tests/bench/test_bench_ccx.py)::

    git archive main | tar -x -C /tmp/base
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/fea_cost_pairs.py /tmp/base . \\
        --pairs 3 -- fea --rect 3.244mm 1.067mm --radius 42.878mm --gap 11.92mm \\
        --modes 4 --tol 1e-3 --json

Each run starts in its tree with the tree first on ``PYTHONPATH`` (an editable install's
finder comes after both).
Runs alternate (before, after, before, ...) so that the shared machine's load falls on
both alike; CPU time, not wall, is compared.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

_RUN = """
import json, resource, sys
assert sys.modules.get("ringsuite") is None
sys.modules["sksparse"] = sys.modules["sksparse.cholmod"] = None  # a fresh install
import io, contextlib
import ringsuite
from ringsuite.cli.main import main
out = io.StringIO()
with contextlib.redirect_stdout(out):
    code = main(sys.argv[1:])
ru = resource.getrusage(resource.RUSAGE_SELF)
hwm = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM"))
f = [m["frequency_hz"] for m in json.loads(out.getvalue())["results"]["modes"]]
print(json.dumps({"source": ringsuite.__file__, "code": code,
                  "cpu_s": ru.ru_utime + ru.ru_stime, "peak_mb": hwm / 1024,
                  "f": [repr(x) for x in f]}))
"""


def run(tree: str, argv: list[str]) -> dict:
    env = dict(os.environ, PYTHONPATH=os.path.abspath(tree), OMP_NUM_THREADS="1",
               OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-c", _RUN, *argv], capture_output=True,
                          text=True, check=True, env=env, cwd=tree)  # (-c puts cwd first)
    if not proc.stdout.strip():
        raise SystemExit(f"error: {tree}: the run printed nothing ({proc.stderr.strip()})")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", help="source tree of the reference (holds ringsuite/)")
    ap.add_argument("after", help="source tree measured against it")
    ap.add_argument("--pairs", type=int, default=3, help="runs of each (default 3)")
    ap.epilog = "the ringsuite arguments follow a '--'"
    own = sys.argv[1:]
    if "--" not in own:
        ap.error("give the ringsuite arguments after '--'")
    cut = own.index("--")
    a, argv = ap.parse_args(own[:cut]), own[cut + 1:]
    runs: dict[str, list] = {"before": [], "after": []}
    for _ in range(a.pairs):
        for label, tree in (("before", a.before), ("after", a.after)):
            r = run(tree, argv)
            runs[label].append(r)
            print(json.dumps({"tree": label, **r}), flush=True)
    summary = {k: {"cpu_s": sorted(round(r["cpu_s"], 2) for r in v),
                   "peak_mb": sorted(round(r["peak_mb"]) for r in v)} for k, v in runs.items()}
    freqs = {tuple(r["f"]) for v in runs.values() for r in v}
    summary["frequencies_identical"] = len(freqs) == 1
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
