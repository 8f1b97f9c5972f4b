"""Where the two-level solve's memory goes, and its coarse factor's variants (issue 24).

One fresh process per run, one thread (``OMP_NUM_THREADS=1``), the L section at the paper
geometry (R 42.878 mm, gap 11.92 mm), free-free, six elastic modes on (4, 6, 4)::

    python tools/solid_two_level_memory.py phases
    python tools/solid_two_level_memory.py factor rslab-metis      # the coarse factor alone
    python tools/solid_two_level_memory.py factor rslab32-amf      # float32 factor, AMF
    python tools/solid_two_level_memory.py factor splu-COLAMD      # SuperLU, its ordering
    python tools/solid_two_level_memory.py solve f32               # the solve with it

``phases``: the resident size, VmHWM and glibc's heap (``mallinfo2``: its size, in use,
free) at the solve's phases. ``factor VARIANT``: only the coarse pencil (section order 2,
12 075 DOF) factorised, ``rslab[32]-ORDERING`` (32: ``factor_dtype="float32"``) or
``splu-PERMC``; the peak above the resident size before it, rslab's ``memory_plan``, the
residual of one solve. ``solve VARIANT``: the whole solve with the coarse factor ``f64``
(as shipped), ``f32``, ``f32r2`` (float32, two refinement steps per solve) or ``amf``;
its steps, CPU time, VmHWM and frequencies against the shipped solve's.
docs/solid_fea.md ("The two-level solve's peak") has the numbers.
"""

from __future__ import annotations

import ctypes
import functools
import json
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.modal import block
from ringsuite.modal.storage import KroneckerMass, full_from_lower, shifted_lower
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.solid import modes
from ringsuite.solid.mesh import MeshSpec, build_mesh
from ringsuite.solid.model import assemble_upper

RING = Ring.from_section(library_section("l_headland"), 42.878e-3, 11.92e-3)
MESH = MeshSpec(section_order=4, arc_order=6, n_arc=4)


def _status() -> dict[str, float]:
    with open("/proc/self/status") as f:
        return {k: int(v.split()[0]) / 1024 for k, v in (x.split(":") for x in f)
                if k in ("VmRSS", "VmHWM")}


def _heap() -> dict[str, float]:
    class Info(ctypes.Structure):
        _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks",
                                                    "hblkhd", "usmblks", "fsmblks",
                                                    "uordblks", "fordblks", "keepcost")]
    info = ctypes.CDLL(None).mallinfo2
    info.restype = Info
    i = info()
    return {"heap": i.arena / 2**20, "in_use": i.uordblks / 2**20, "free": i.fordblks / 2**20}


def phases() -> None:
    """RSS, VmHWM and glibc's heap at the solve's phases."""
    def mark(name):
        print(json.dumps({"at": name, **{k: round(v) for k, v in {**_status(),
                                                                   **_heap()}.items()}}))

    def wrap(mod, name):
        f = getattr(mod, name)

        @functools.wraps(f)
        def g(*a, **k):
            mark(name + " >")
            out = f(*a, **k)
            mark(name + " <")
            return out
        setattr(mod, name, g)
    for name in ("swept_stiffness_and_mass", "_two_level"):
        wrap(modes, name)
    for name in ("_block_smoother", "_iterate", "_exact_step"):
        wrap(block, name)
    mark("ring")
    modes.solid_modes(RING, "free-free", 6, mesh=MESH, eigensolver="two-level")
    mark("end")


def factor(variant: str) -> None:
    """The coarse pencil's factorisation alone."""
    mc = build_mesh(RING, MeshSpec(section_order=2, arc_order=6, n_arc=4))
    Kc, Mc = assemble_upper(mc, RING.material)
    A = shifted_lower(sp.csr_matrix(Kc).T, KroneckerMass(Mc, 3),
                      -modes.shift_scale(mc, RING.material), True, False)
    del Kc
    ctypes.CDLL(None).malloc_trim(0)
    before = _status()["VmRSS"]
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")  # VmHWM from here
    c0 = time.process_time()
    kind, ordering = variant.split("-", 1)
    out = {"variant": variant, "n": A.shape[0], "rss_before_mb": round(before)}
    if kind.startswith("rslab"):
        import rslab
        sym = rslab.analyze(A, path="ldlt", ordering=ordering, threads=1)
        dtype = "float32" if kind == "rslab32" else "float64"
        out["plan_mb"] = {k: round(v / 1e6, 1) for k, v in
                          sym.memory_plan(dtype=dtype, threads=1).items()
                          if k.endswith("bytes")}
        F = sym.factor(A.data, **({"factor_dtype": dtype} if kind == "rslab32" else {}))
        out["factor_entries"] = int(F.factor_nnz)
        out["inertia"] = str(F.diagnostics()["numeric"].get("inertia"))
    else:
        F = spla.splu(full_from_lower(A), permc_spec=ordering)
        out["factor_entries"] = int(F.nnz)
    out["factor_cpu_s"] = round(time.process_time() - c0, 3)
    b = np.random.default_rng(1).standard_normal(A.shape[0])
    x = F.solve(b)
    s = _status()
    out["peak_above_mb"] = round(s["VmHWM"] - before)
    out["resident_after_mb"] = round(s["VmRSS"] - before)
    r = A @ x + A.T @ x - A.diagonal() * x - b
    out["residual"] = float(np.linalg.norm(r) / np.linalg.norm(b))
    print(json.dumps(out))


def solve(variant: str) -> None:
    """The whole solve with the coarse factor ``variant``."""
    shipped = block.factorize
    first = [True]

    def factorize(held, factorization, memory=None, *a, **k):
        if not first[0] or variant == "f64":
            return shipped(held, factorization, memory, *a, **k)
        first[0] = False  # (the coarse pencil is the first factorisation)
        import rslab
        A = held.pop()
        sym = rslab.analyze(A, path="ldlt", ordering="amf" if variant == "amf" else "metis",
                            threads=1)
        F = sym.factor(A.data, **({"factor_dtype": "float32"} if "f32" in variant else {}))
        refine = 2 if variant == "f32r2" else 0
        return (lambda b: F.solve(b, refine=refine)), "ldlt", int(F.factor_nnz)
    block.factorize = factorize
    res = modes.solid_modes(RING, "free-free", 6, mesh=MESH, eigensolver="two-level")
    s = res.extras.solver
    print(json.dumps({"variant": variant, "cpu_s": round(time.process_time(), 2),
                      "peak_mb": round(_status()["VmHWM"]), "steps": s["steps"],
                      "f": res.frequencies_hz.tolist()}))


if __name__ == "__main__":
    what = sys.argv[1]
    if what == "phases":
        phases()
    else:
        {"factor": factor, "solve": solve}[what](sys.argv[2])
