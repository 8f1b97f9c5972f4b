"""Cost of one solid solve or one CalculiX run at the paper geometry: time, CPU, peak memory.

Prints one JSON line per run (docs/solid_fea.md's speed and memory tables come from it)::

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/solid_cost.py ringsuite l_headland 3
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/solid_cost.py ccx l_headland 2,30
    python tools/solid_cost.py ringsuite rect 4 --bc clamped-free --factorization superlu

``rect`` is the paper's 3.244 x 1.067 mm rectangle, any other name a shipped section.
``--trace`` adds the eigensolver's steps (forming K − σM, CHOLMOD's ordering, the
permutation, the factorisation, Lanczos):
RSS on entry and exit and VmHWM on exit of each, which finds a peak too short for the
5 ms samples. ``--ordering`` sets CHOLMOD's fill-reducing ordering (``amd``, ``metis``,
``nesdis``; default CHOLMOD's own choice, what ringsuite uses) and ``--factor-entries``
counts the factor's entries (a copy of the factor: run it apart from the memory runs).
ringsuite: rung ``LEVEL`` of the preset ladder, run in this process; wall and CPU time of
the process (imports included) and of the solve, per-phase timings, the eigensolver's
report, peak memory VmHWM and the peak RSS of each phase (sampled every 5 ms, so a
short spike may be missed by the phases but not by VmHWM). ccx: C3D20R on
``graded_section_mesh(n_thick, order=2)`` swept with ``n_arc`` quadratic arc elements,
one thread; wall, CPU (user + system) and VmHWM of the ccx process. Run one at a time
in a fresh process per measurement.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import threading
import time
from pathlib import Path

T0 = time.perf_counter()

from ringsuite.ring import Ring  # noqa: E402
from ringsuite.section import library_section  # noqa: E402
from ringsuite.section.shape import Section  # noqa: E402

R, GAP = 42.878e-3, 11.92e-3


def _status(key: str) -> float:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(key)) / 1024


def _section(name: str) -> Section:
    if name == "rect":
        return Section.rectangle(3.244e-3, 1.067e-3)
    return library_section(name)


def _instrument(steps: list, ordering: str | None, count: bool, extra: dict) -> None:
    """Wrap the eigensolver's steps to record RSS in/out and VmHWM out (``--trace``)."""
    import scipy.sparse.linalg as spla

    import ringsuite.modal.solve as ms

    def wrap(mod, attr, label, **force):
        f = getattr(mod, attr, None)
        if f is None:  # (a step an older version does not have)
            return

        def g(*a, **k):
            rss_in, t0, c0 = _status("VmRSS"), time.perf_counter(), time.process_time()
            r = f(*a, **dict(k, **force))
            steps.append({"step": label, "wall_s": round(time.perf_counter() - t0, 2),
                          "cpu_s": round(time.process_time() - c0, 2),
                          "rss_in_mb": round(rss_in),
                          "rss_out_mb": round(_status("VmRSS")),
                          "hwm_out_mb": round(_status("VmHWM"))})
            if count and label == "cholesky":
                extra["factor_entries"] = int(r.L().nnz)
            return r

        setattr(mod, attr, g)

    wrap(ms, "_shifted_lower", "K - sigma M")
    wrap(ms, "_permuted_lower", "permute")
    wrap(spla, "eigsh", "lanczos")
    try:
        import sksparse.cholmod as chm
    except ImportError:
        return
    wrap(chm, "analyze", "ordering", **({"ordering_method": ordering} if ordering else {}))
    wrap(chm, "cholesky", "cholesky")


def run_ringsuite(name: str, level: int, bc: str, factorization: str, trace: bool = False,
                  ordering: str | None = None, count: bool = False) -> dict:
    import ringsuite.solid.modes as sm
    from ringsuite.modal.solve import solve_eigenproblem
    from ringsuite.solid.mesh import mesh_level

    def solve(*args, **kwargs):
        return solve_eigenproblem(*args, factorization=factorization, **kwargs)

    sm.solve_eigenproblem = solve  # the one eigensolver, with the factorisation asked for
    steps: list = []
    extra: dict = {}
    if trace or ordering or count:
        _instrument(steps, ordering, count, extra)
    phase, peaks, stop, hwm = ["start"], {}, [], {}

    def enter(msg: str) -> None:  # VmHWM at the end of each phase, then the next phase
        hwm[phase[0]] = round(_status("VmHWM"))
        phase[0] = msg.split()[0]

    def sample():
        while not stop:
            peaks[phase[0]] = max(peaks.get(phase[0], 0.0), _status("VmRSS"))
            time.sleep(0.005)

    th = threading.Thread(target=sample, daemon=True)
    th.start()
    t1 = time.perf_counter()
    ring = Ring.from_section(_section(name), R, GAP)
    r = sm.solid_modes(ring, bc=bc, n_modes=6, mesh=mesh_level(level),
                       progress=enter)
    t2 = time.perf_counter()
    stop.append(True)
    th.join()
    out_extra = {"phase_hwm_mb": hwm, **({"steps": steps} if steps else {}), **extra}
    return {"engine": "ringsuite", "section": name, "bc": bc, "level": level,
            "n_dof": r.n_dof, "wall_s": t2 - T0, "solve_wall_s": t2 - t1,
            "cpu_s": time.process_time(), "peak_mb": _status("VmHWM"),
            "phase_peak_mb": {k: round(v) for k, v in peaks.items()}, **out_extra,
            "timings_s": r.extras.timings, "solver": r.extras.solver,
            "f_hz": r.frequencies_hz.tolist()}


def run_ccx_mesh(name: str, n_thick: int, n_arc: int, bc: str) -> dict:
    from ringsuite.solid.calculix import run_ccx, write_ccx_deck
    from ringsuite.solid.mesh import sweep_mesh
    from ringsuite.solid.section_mesh import graded_section_mesh

    section = _section(name)
    sec = graded_section_mesh(section, n_thick=n_thick, order=2)
    m = sweep_mesh(Ring.from_section(section, R, GAP), n_arc=n_arc, section_mesh=sec)
    with tempfile.TemporaryDirectory() as tmp:
        run = run_ccx(write_ccx_deck(Path(tmp) / "ring.inp", m, n_modes=6, bc=bc))
    f = run.frequencies_hz[6:12] if bc == "free-free" else run.frequencies_hz[:6]
    return {"engine": "ccx", "section": name, "bc": bc, "n_thick": n_thick, "n_arc": n_arc,
            "n_dof": run.n_dof, "wall_s": run.seconds, "cpu_s": run.cpu_seconds,
            "peak_mb": run.peak_rss_mb, "f_hz": f.tolist()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("engine", choices=["ringsuite", "ccx"])
    ap.add_argument("section", help="'rect' or a shipped section name")
    ap.add_argument("mesh", help="ringsuite: the rung; ccx: N_THICK,N_ARC")
    ap.add_argument("--bc", default="free-free", choices=["free-free", "clamped-free"])
    ap.add_argument("--factorization", default="auto",
                    choices=["auto", "cholmod", "ldlt", "superlu"])
    ap.add_argument("--trace", action="store_true", help="RSS and VmHWM of the solve's steps")
    ap.add_argument("--ordering", choices=["amd", "metis", "nesdis"],
                    help="CHOLMOD's ordering (default: CHOLMOD's own choice)")
    ap.add_argument("--factor-entries", action="store_true",
                    help="count CHOLMOD's factor entries (copies the factor)")
    a = ap.parse_args()
    if a.engine == "ringsuite":
        out = run_ringsuite(a.section, int(a.mesh), a.bc, a.factorization, a.trace,
                            a.ordering, a.factor_entries)
    else:
        nt, n_arc = (int(x) for x in a.mesh.split(","))
        out = run_ccx_mesh(a.section, nt, n_arc, a.bc)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
