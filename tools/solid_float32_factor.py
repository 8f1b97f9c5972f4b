"""One solve of the L's K − σM with a float64 or a float32 rslab LDLᵀ factor, refined.

The measurement behind the float32 factor's verdict (docs/solid_fea.md, "A float32
factor")::

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/solid_float32_factor.py 2 float32

``LEVEL`` is the rung of the preset ladder of the shipped ``l_headland`` section, free-free
at the paper geometry; the shift and K − σM are those of the solve (the eigensolver's own
path, stopped at its first solve). Prints one JSON line: factor CPU time, the factor's
bytes by rslab's diagnostics, its inertia and smallest pivot, VmHWM before and after the
factorisation, and for one right-hand side (the first Lanczos vector) the iterations of
GMRES(50) and of COCG (the symmetric short recurrence) to a relative residual of 1e-10
with the factor as the preconditioner (at most 200), and of 5 steps of plain iterative
refinement (its distance to the Krylov solution). One fresh process per measurement.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

import ringsuite.modal.factor as factor
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.solid.mesh import mesh_level
from ringsuite.solid.modes import solid_modes

OUT: dict = {}


class _Done(Exception):
    """Raised at the first solve: the measurement is of one solve."""


def _hwm() -> float:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmHWM")) / 1024


class _Solve:
    def __init__(self, F):
        self.F, self.factor_nnz = F, F.factor_nnz

    def solve(self, b: np.ndarray) -> np.ndarray:
        c0 = time.process_time()
        for name, kw in (("gmres", {"restart": 50}), ("cocg", {})):
            r = getattr(self.F, name)(b, tol=1e-10, maxit=200, **kw)
            OUT[name] = {"iters": r.iters, "converged": bool(r.converged),
                         "final_res": float(r.final_res)}
        x = self.F.solve(b, refine=5)
        OUT["refine5_vs_cocg"] = float(np.linalg.norm(x - r.x) / np.linalg.norm(r.x))
        OUT["krylov_cpu_s"] = time.process_time() - c0
        raise _Done


class _Symbolic:
    def __init__(self, sym, dtype: str):
        self.sym, self.dtype = sym, dtype

    def factor(self, data):
        OUT["hwm_before_factor_mb"] = _hwm()
        c0 = time.process_time()
        F = self.sym.factor(data, factor_dtype=self.dtype)
        OUT["factor_cpu_s"] = time.process_time() - c0
        diag = F.diagnostics()
        OUT["factor_mb"] = {s["name"]: (s.get("bytes") or 0) / 2**20 for s in diag["stages"]}
        OUT["inertia"], OUT["min_pivot"] = diag["numeric"]["inertia"], diag["numeric"]["min_pivot"]
        OUT["hwm_after_factor_mb"] = _hwm()
        return _Solve(F)


def main(level: int, dtype: str) -> None:
    analysis = factor._ldlt_analysis
    factor._ldlt_analysis = lambda rslab, A: _Symbolic(analysis(rslab, A), dtype)
    ring = Ring.from_section(library_section("l_headland"), 42.878e-3, 11.92e-3)
    try:
        solid_modes(ring, n_modes=6, mesh=mesh_level(level))
    except _Done:
        pass
    print(json.dumps({"level": level, "factor_dtype": dtype, **OUT,
                      "cpu_s": time.process_time(), "peak_mb": _hwm()}))


if __name__ == "__main__":
    main(int(sys.argv[1]), sys.argv[2])
