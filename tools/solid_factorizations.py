"""Factor the solid's K − σM with one sparse direct solver: time, 30 solves, peak memory.

The measurement behind the choice of the default install's factorisation
(docs/solid_fea.md, "A sparse factorisation in the default install")::

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/solid_factorizations.py ldlt l_headland 2

``BACKEND`` is one of ``superlu`` (SciPy), ``ldlt`` (rslab, METIS), ``cholmod``
(scikit-sparse, METIS; needs the system's SuiteSparse), ``cholespy``, ``cvxopt`` (CHOLMOD
with AMD, the wheel's own) and ``qdldl``; the last three are not dependencies of the
package (``pip install cholespy cvxopt qdldl`` to rerun them). ``rect`` is the paper's
3.244 x 1.067 mm rectangle, any other name a shipped section; ``LEVEL`` the rung of the
preset ladder, free-free, at the paper geometry and the solid's own shift. Prints one JSON
line: factor wall and CPU time, CPU time of 30 single right-hand-side solves (what a
Lanczos run does), RSS before the factorisation (K − σM held) and the peak VmHWM, the
relative residual of one solve against the whole matrix, and one solution entry (which
the backends must agree on). One fresh process per measurement.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.modal.storage import KroneckerMass, full_from_lower, lower_csc, shifted_lower
from ringsuite.ring import Ring
from ringsuite.solid.mesh import build_mesh, mesh_level
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.modes import shift_scale

R, GAP = 42.878e-3, 11.92e-3


def _status(key: str) -> float:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(key)) / 1024


def shifted_matrix(name: str, level: int) -> sp.csc_matrix:
    """The lower triangle of K − σM the solid's eigen solve factors (free-free)."""
    from ringsuite.section import library_section
    from ringsuite.section.shape import Section

    section = Section.rectangle(3.244e-3, 1.067e-3) if name == "rect" else library_section(name)
    ring = Ring.from_section(section, R, GAP)
    m = build_mesh(ring, mesh_level(level))
    K, Ms = assemble_upper(m, ring.material)
    sigma = -shift_scale(m, ring.material)
    return sp.csc_matrix(shifted_lower(lower_csc(K, "upper"), KroneckerMass(Ms.tocsr(), 3),
                                       sigma, True, False))


def factor(backend: str, A: sp.csc_matrix):
    """A solve b -> A⁻¹ b of the symmetric A given by its lower triangle."""
    n = A.shape[0]
    if backend == "superlu":
        return spla.splu(full_from_lower(A)).solve
    if backend == "ldlt":
        import rslab
        return rslab.ldlt(A, ordering="metis", threads=1).solve
    if backend == "cholmod":
        from sksparse.cholmod import cholesky
        return cholesky(A, mode="supernodal", ordering_method="metis").solve_A
    if backend == "cholespy":
        from cholespy import CholeskySolverD, MatrixType
        F = CholeskySolverD(n, A.indptr.astype(np.int32), A.indices.astype(np.int32), A.data,
                            MatrixType.CSC)

        def solve(b):
            x = np.empty_like(b)
            F.solve(np.ascontiguousarray(b), x)
            return x
        return solve
    if backend == "cvxopt":
        import cvxopt
        import cvxopt.cholmod as cm
        C = A.tocoo()
        S = cvxopt.spmatrix(C.data, C.row.astype(np.int64), C.col.astype(np.int64), (n, n))
        del C
        cm.options["supernodal"] = 2
        F = cm.symbolic(S, uplo="L")
        cm.numeric(S, F)

        def solve(b):
            B = cvxopt.matrix(b.copy())
            cm.solve(F, B)
            return np.array(B).ravel()
        return solve
    if backend == "qdldl":
        import qdldl
        return qdldl.Solver(sp.triu(A.T).tocsc()).solve
    raise SystemExit(f"unknown backend {backend!r}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("backend")
    ap.add_argument("section", help="'rect' or a shipped section name")
    ap.add_argument("level", type=int)
    a = ap.parse_args()
    A = shifted_matrix(a.section, a.level)
    held = _status("VmRSS")
    t0, c0 = time.perf_counter(), time.process_time()
    solve = factor(a.backend, A)
    t1, c1 = time.perf_counter(), time.process_time()
    rng = np.random.default_rng(0)
    for _ in range(30):
        solve(rng.standard_normal(A.shape[0]))
    c2 = time.process_time()
    peak = _status("VmHWM")
    b = rng.standard_normal(A.shape[0])
    x = solve(b)
    resid = float(np.linalg.norm(full_from_lower(A) @ x - b) / np.linalg.norm(b))
    print(json.dumps({"backend": a.backend, "section": a.section, "level": a.level,
                      "n": A.shape[0], "nnz_lower": A.nnz, "factor_wall_s": round(t1 - t0, 2),
                      "factor_cpu_s": round(c1 - c0, 2), "solves30_cpu_s": round(c2 - c1, 2),
                      "rss_held_mb": round(held), "peak_mb": round(peak), "residual": resid,
                      "x0": float(x[0])}))


if __name__ == "__main__":
    main()
