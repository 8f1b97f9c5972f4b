"""Opt-in: ringsuite against CalculiX at equal accuracy, both run in this session.

``pytest -m bench --benchmark-enable tests/bench/test_bench_ccx.py -s`` (skipped without
``ccx``). The rings are the paper geometry (centroid radius 42.878 mm, gap 11.92 mm)
with the rectangle 3.244 x 1.067 mm and the shipped ``l_headland`` section, free-free.
For each ring and accuracy target, each engine climbs its own list of meshes, cheapest
first, and the first whose first (or first six) frequencies are within the target of
the reference is kept: for ringsuite the preset rungs and a few other
:class:`~ringsuite.solid.mesh.MeshSpec` (section order, arc order, arc elements;
:data:`RINGSUITE_SPECS`), ordered by DOF, each in a fresh Python process (CPU and wall
time of the whole process and of the solve after the imports; peak memory VmHWM); for
ccx (C3D20R, ``--ccx``'s deck) elements across a wall x arc elements
(:data:`CCX_LADDER`), as a process with one thread (CPU and wall time, VmHWM sampled
while it runs). Both with
one thread (``OMP_NUM_THREADS=1``, ``OPENBLAS_NUM_THREADS=1``). The reference is
ringsuite's highest rung here, solved in this session (its own convergence against
ccx's finest meshes is in docs/solid_fea.md).

The ratios are recorded in ``extra_info`` and printed. The test asserts that both
engines reached the target and that ringsuite's solve took at most CalculiX's CPU
time (CPU, not wall: the machine is shared and its load changes wall times by 2-5x;
the solve, not the process: Python's imports cost a fixed ~0.4 s, which the
``cpu_time_ratio_process`` records); the memory ratio is asserted against
:data:`MEMORY_RATIO_BOUND`, a regression bound above the measured ratio, not the goal
(the goal, within CalculiX's memory, is not met: docs/solid_fea.md says why).
"""

import functools
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.calculix import ccx_executable, run_ccx, write_ccx_deck
from ringsuite.solid.mesh import MeshSpec, build_mesh, mesh_level, sweep_mesh
from ringsuite.solid.modes import solid_modes
from ringsuite.solid.section_mesh import graded_section_mesh

R, GAP = 42.878e-3, 11.92e-3
SECTIONS = {"rect": Section.rectangle(3.244e-3, 1.067e-3).outer.tolist(),
            "l_headland": library_section("l_headland").outer.tolist()}

#: The rectangle's one mode at 1e-3 is a known limit of a Python process (issue 24,
#: blocked): ccx's whole run peaks at 24 MB, the interpreter with NumPy and SciPy alone at
#: 59 MB, the solve at 139-140 MB (5.8 times; the same at 67a8ea6): strict, so a fix shows.
_RECT_FLOOR = pytest.mark.xfail(strict=True, reason="memory ratio 5.8 > 5: the interpreter, "
                                "NumPy and SciPy's floor against ccx's 24 MB (issue 24)")

CASES = [  # (section, modes compared, relative target, ringsuite reference rung)
    pytest.param("rect", 1, 1e-3, 5, marks=_RECT_FLOOR),
    ("rect", 6, 1e-4, 5),
    ("l_headland", 1, 1e-3, 3),
]

#: ringsuite meshes tried besides the rungs below the reference: (section order, arc
#: order, arc elements) on the presets' geometric section mesh.
RINGSUITE_SPECS = ((3, 4, 6), (4, 4, 4), (4, 4, 6), (4, 5, 6), (5, 5, 6), (5, 6, 6),
                   (3, 5, 6), (4, 5, 8))

#: ccx meshes tried, cheapest first: (elements across a wall, arc elements).
CCX_LADDER = ((1, 30), (1, 60), (2, 30), (2, 60), (3, 60), (4, 60), (5, 80))

#: Upper bound of ringsuite's peak memory over ccx's asserted here: a regression guard
#: above the measured 1.05-3.9 (docs/solid_fea.md), not the goal of 1.
MEMORY_RATIO_BOUND = 5.0

ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

_RUN = """
import json, time
t0 = time.perf_counter()
import numpy as np
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import MeshSpec, mesh_level  # noqa: F401  (the spec's repr)
from ringsuite.solid.modes import solid_modes
import sksparse.cholmod  # noqa: F401  (imported by the solve; counted as an import here)
t1, c1 = time.perf_counter(), time.process_time()
ring = Ring.from_section(Section(np.array({outer})), {R}, {GAP})
r = solid_modes(ring, n_modes=6, mesh={spec})
t2 = time.perf_counter()
hwm = next(int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('VmHWM'))
print(json.dumps({{"n_dof": r.n_dof, "wall_s": t2 - t0, "solve_wall_s": t2 - t1,
                  "cpu_s": time.process_time(), "solve_cpu_s": time.process_time() - c1,
                  "peak_mb": hwm / 1024, "f": r.frequencies_hz.tolist(),
                  "solver": r.extras.solver}}))
"""


def _ringsuite(outer, spec):
    code = _RUN.format(outer=outer, R=R, GAP=GAP, spec=repr(spec))
    if not _has_cholmod():
        code = code.replace("import sksparse.cholmod", "pass  #")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=dict(os.environ, **ONE_THREAD)).stdout
    res = json.loads(out.strip().splitlines()[-1])
    res["f"] = np.array(res["f"])
    res["mesh"] = repr(spec)
    return res


def _has_cholmod():
    from ringsuite.modal.solve import cholmod_available

    return cholmod_available()


def _ringsuite_specs(outer, ref_level):
    """The rungs below the reference and RINGSUITE_SPECS, by DOF (free-free)."""
    specs = [mesh_level(level) for level in range(1, ref_level)]
    specs += [MeshSpec(section_order=q, arc_order=p, n_arc=n) for q, p, n in RINGSUITE_SPECS]
    ring = Ring.from_section(Section(np.array(outer)), R, GAP)
    dof = [build_mesh(ring, s).n_dof for s in specs]
    return [specs[i] for i in np.argsort(dof, kind="stable")]


def _ccx(tmp_path, outer, nt, n_arc):
    section = Section(np.array(outer))
    sec = graded_section_mesh(section, n_thick=nt, order=2)
    m = sweep_mesh(Ring.from_section(section, R, GAP), n_arc=n_arc, section_mesh=sec)
    run = run_ccx(write_ccx_deck(tmp_path / "ring.inp", m, n_modes=6))
    return {"n_dof": run.n_dof, "wall_s": run.seconds, "cpu_s": run.cpu_seconds,
            "peak_mb": run.peak_rss_mb, "f": run.frequencies_hz[6:12],
            "mesh": f"n_thick {nt}, {n_arc} arc"}


@pytest.mark.bench
@pytest.mark.skipif(ccx_executable() is None, reason="ccx (CalculiX) not installed")
@pytest.mark.parametrize(("name", "k", "target", "ref_level"), CASES)
def test_bench_against_calculix(benchmark, tmp_path, name, k, target, ref_level):
    outer = SECTIONS[name]
    ring = Ring.from_section(Section(np.array(outer)), R, GAP)
    ref = solid_modes(ring, n_modes=6, mesh=mesh_level(ref_level)).frequencies_hz

    def ok(f):
        return bool(np.all(np.abs(f[:k] / ref[:k] - 1) <= target))

    ours = None
    for spec in _ringsuite_specs(outer, ref_level):
        ours = _ringsuite(outer, spec)
        if ok(ours["f"]):
            break
    theirs = None
    for nt, n_arc in CCX_LADDER:
        theirs = _ccx(tmp_path, outer, nt, n_arc)
        if ok(theirs["f"]):
            break
    benchmark.pedantic(lambda: None, rounds=1, iterations=1)
    info = {
        "ringsuite": {key: v for key, v in ours.items() if key != "f"},
        "ccx": {key: v for key, v in theirs.items() if key != "f"},
        "cpu_time_ratio_solve": ours["solve_cpu_s"] / theirs["cpu_s"],
        "cpu_time_ratio_process": ours["cpu_s"] / theirs["cpu_s"],
        "wall_time_ratio": ours["wall_s"] / theirs["wall_s"],
        "memory_ratio": ours["peak_mb"] / theirs["peak_mb"],
        "errors_ringsuite": (ours["f"][:k] / ref[:k] - 1).tolist(),
        "errors_ccx": (theirs["f"][:k] / ref[:k] - 1).tolist(),
    }
    benchmark.extra_info.update(info)
    print(f"\n{name}, {k} mode(s) within {target:g}: {json.dumps(info, default=str)}")
    assert ok(ours["f"]) and ok(theirs["f"])
    assert info["cpu_time_ratio_solve"] <= 1.0
    assert info["memory_ratio"] <= MEMORY_RATIO_BOUND


# --- `fea --tol 1e-3` against CalculiX at the same accuracy (issue 24) -----------------

#: The fresh install's ``fea --tol`` run: the CLI in a fresh process, one thread, CHOLMOD
#: hidden (the README's two commands and CI install none); CPU time of the process
#: (imports included) and of the command after the imports, peak memory.
_FEA = """
import json, sys, time
sys.modules["sksparse"] = sys.modules["sksparse.cholmod"] = None  # a fresh install: no CHOLMOD
from ringsuite.cli.main import main
c1 = time.process_time()
code = main({argv})
hwm = next(int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('VmHWM'))
print(json.dumps({{"code": code, "cpu_s": time.process_time(), "solve_cpu_s":
                  time.process_time() - c1, "peak_mb": hwm / 1024}}), file=sys.stderr)
"""

#: Largest fea CPU and memory over ccx's asserted here: regression bounds above the ratios
#: measured (CPU 3.4-4.2 rectangle, 1.37-1.72 L; memory 8.9-10.9 and 5.3-5.4;
#: docs/solid_fea.md, "fea --tol 1e-3 against CalculiX"), not the goal of 1, which the
#: fresh install meets on neither ring.
TOL_CPU_RATIO_BOUND = {"rect": 8.0, "l_headland": 3.0}
TOL_MEMORY_RATIO_BOUND = {"rect": 12.0, "l_headland": 7.0}

#: The converged solid each is checked against: the rectangle's rung 5 (≈ 1e-5 above its
#: limit); for the L not its rung 4 (131 712 DOF, 4.4 GB peak: above this machine's 3 GB
#: per-run budget) but section order 5 (rung 4's) with arc order 5 on 7 elements, 96 768
#: DOF, 2.97 GB: mode 1 within 6e-7 of rung 4, modes 2-4 within ≈ 1e-5 of the arc's limit
#: (its 6- and 7-element solves; docs/solid_fea.md, "fea --tol 1e-3 against CalculiX").
TOL_REFERENCE_MESH = {"rect": mesh_level(5),
                      "l_headland": MeshSpec(section_order=5, arc_order=5, n_arc=7)}


#: The ``fea --tol`` ladders benchmarked: the presets' rungs (the default) and the
#: per-direction ladder, each with the direct eigensolver (the default) and the two-level
#: one (issue 24; docs/solid_fea.md).
TOL_LADDERS = {"rungs": [], "directions": ["--ladder", "directions"],
               "rungs-two-level": ["--eigensolver", "two-level"],
               "directions-two-level": ["--ladder", "directions", "--eigensolver", "two-level"]}


@functools.cache
def _tol_reference(name):
    """The converged solid of TOL_REFERENCE_MESH, solved once per session (its own process)."""
    return _ringsuite(SECTIONS[name], TOL_REFERENCE_MESH[name])


def _fea_tol(name, tol, k, ladder="rungs"):
    """``ringsuite fea ... --modes k --tol tol --json`` in a fresh one-thread process."""
    ring = (["--rect", "3.244mm", "1.067mm"] if name == "rect"
            else ["--section", name])
    argv = ["fea", *ring, "--radius", f"{R * 1e3}mm", "--gap", f"{GAP * 1e3}mm",
            "--modes", str(k), "--tol", str(tol), "--json", *TOL_LADDERS[ladder]]
    proc = subprocess.run([sys.executable, "-c", _FEA.format(argv=argv)], capture_output=True,
                          text=True, check=True, env=dict(os.environ, **ONE_THREAD))
    cost = json.loads(proc.stderr.strip().splitlines()[-1])
    return json.loads(proc.stdout), cost


@pytest.mark.bench
@pytest.mark.skipif(ccx_executable() is None, reason="ccx (CalculiX) not installed")
@pytest.mark.parametrize("ladder", list(TOL_LADDERS))
@pytest.mark.parametrize("name", ["rect", "l_headland"])
def test_bench_fea_tol_against_calculix(benchmark, tmp_path, name, ladder):
    """`fea --tol 1e-3`, four modes, free-free: it reaches 1e-3 against a converged solid,
    its estimate is not below the true error, and (the L, the rungs) its ladder's CPU time
    is at most 1.5x that of the cheapest rung that meets the tolerance (the directions
    ladder's ratio is recorded: its section step alone costs ≈ 0.4 of its answer,
    docs/solid_fea.md); its CPU time and memory against CalculiX's cheapest mesh at the
    same accuracy are recorded (and bounded, TOL_*_RATIO_BOUND)."""
    tol, k = 1e-3, 4
    outer = SECTIONS[name]
    reference = _tol_reference(name)  # its own process: its memory is returned before fea
    ref = reference["f"][:k]
    out, cost = _fea_tol(name, tol, k, ladder)
    assert cost["code"] == 0
    est = out["results"]["error_estimate"]
    f = np.array([m["frequency_hz"] for m in out["results"]["modes"]])
    true = f / ref - 1
    assert est["converged"] and np.all(np.abs(true) <= tol), true
    assert np.all(np.array(est["relative_error_estimate"]) >= true)
    rungs, seconds = est["rungs"], out["timings_s"]["rungs_cpu"]
    meets = [i for i, r in enumerate(rungs)
             if np.all(np.abs(np.array(r["frequencies_hz"]) / ref - 1) <= tol)]
    ladder_ratio = sum(seconds) / seconds[meets[0]]  # CPU of the ladder / of that rung
    theirs = None
    for nt, n_arc in CCX_LADDER:
        theirs = _ccx(tmp_path, outer, nt, n_arc)
        if np.all(np.abs(theirs["f"][:k] / ref - 1) <= tol):
            break
    benchmark.pedantic(lambda: None, rounds=1, iterations=1)
    info = {
        "fea": {**cost, "ladder": ladder,
                "rungs": [(r["level"], r["section_order"], r["arc_order"], r["n_dof"],
                           round(s, 2)) for r, s in zip(rungs, seconds, strict=True)],
                "errors": true.tolist(), "estimates": est["relative_error_estimate"]},
        "ccx": {key: v for key, v in theirs.items() if key != "f"},
        "errors_ccx": (theirs["f"][:k] / ref - 1).tolist(),
        "reference": {key: reference[key] for key in ("mesh", "n_dof", "cpu_s", "peak_mb")},
        "cheapest_meeting_rung": (rungs[meets[0]]["section_order"],
                                  rungs[meets[0]]["arc_order"], rungs[meets[0]]["n_dof"]),
        "ladder_to_answer_cpu_ratio": sum(seconds) / seconds[-1],  # (solved last, both)
        "ladder_to_cheapest_rung_cpu_ratio": ladder_ratio,
        "cpu_time_ratio_process": cost["cpu_s"] / theirs["cpu_s"],
        "cpu_time_ratio_solve": cost["solve_cpu_s"] / theirs["cpu_s"],
        "memory_ratio": cost["peak_mb"] / theirs["peak_mb"],
    }
    benchmark.extra_info.update(info)
    print(f"\n{name}, fea --tol {tol:g}, {k} modes: {json.dumps(info, default=str)}")
    assert np.all(np.abs(info["errors_ccx"]) <= tol)
    if name == "l_headland" and ladder == "rungs":
        assert ladder_ratio <= 1.5
    assert info["cpu_time_ratio_solve"] <= TOL_CPU_RATIO_BOUND[name]
    assert info["memory_ratio"] <= TOL_MEMORY_RATIO_BOUND[name]
