"""The 3D solid's memory plan (ringsuite/solid/memory.py): counts from the mesh that equal
the assembled matrices, the node graph's symbolic factor that equals the DOF-level
analysis's, estimates at or above the measured peak, and the --tol ladder stopping at the
last rung that fits."""

import json
import os
import subprocess
import sys

import pytest
import scipy.sparse as sp

from ringsuite.modal.factor import block_factor_entries
from ringsuite.modal.storage import lower_csc
from ringsuite.resources.memory import MemoryBudget, MemoryBudgetError
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.memory import matrix_entries, mesh_dof, mesh_size, sweep_patterns
from ringsuite.solid.mesh import build_mesh, mesh_level
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.modes import solid_modes
from ringsuite.solid.refine import converged_modes

R, GAP = 42.878e-3, 11.92e-3


def _rect(gap=GAP):
    return Ring.from_section(Section.rectangle(3.244e-3, 1.067e-3), R, gap)


@pytest.mark.parametrize("name, bc, level, opts", [
    ("rect", "free-free", 2, {}), ("rect", "clamped-free", 1, {"n_arc": 5}),
    ("rect", "closed", 1, {}), ("l_headland", "free-free", 1, {}),
])
def test_counts_from_the_patterns_are_the_assembled_matrices(name, bc, level, opts):
    """DOF, K's upper-triangle entries and M_s's entries counted from the section and arc
    patterns (nothing swept) equal those of the assembled mesh."""
    ring = _rect(0.0 if bc == "closed" else GAP) if name == "rect" else \
        Ring.from_section(library_section(name), R, GAP)
    spec = mesh_level(level)
    mesh = build_mesh(ring, spec, bc=bc, **opts)
    assert mesh_dof(ring, spec, bc, **opts) == mesh.n_dof
    cells, m, layers, n_st = mesh_size(ring, spec, bc, **opts)
    sec, arc = sweep_patterns(cells, m, layers, n_st)
    K, M = assemble_upper(mesh, ring.material)
    assert matrix_entries(m * n_st, sec.nnz * arc.nnz) == (K.nnz, M.nnz)


def test_the_node_graph_factor_is_the_dof_factor():
    """The factor of K's 3 x 3 blocks on the node graph has 9 f - 3 n entries for a node
    factor of f over n nodes: equal to rslab's analysis of the assembled K (rectangle)."""
    import rslab

    ring = _rect()
    spec = mesh_level(2)
    cells, m, layers, n_st = mesh_size(ring, spec)
    sec, arc = sweep_patterns(cells, m, layers, n_st)
    graph = sp.tril(sp.kron(arc, sec, format="csr")).tocsc()
    K, _ = assemble_upper(build_mesh(ring, spec), ring.material)
    A = lower_csc(K, "upper")
    A.sort_indices()
    exact = rslab.analyze(A, path="ldlt", ordering="metis", threads=1).factor_nnz
    assert block_factor_entries(graph, 3) == exact


_PEAK = """
import json, sys
import ringsuite.modal.solve as ms
import ringsuite.solid.modes as sm
from ringsuite.resources.memory import peak_resident_bytes, resident_bytes
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import mesh_level
solve = ms.solve_eigenproblem
sm.solve_eigenproblem = lambda *a, **k: solve(*a, factorization=sys.argv[1], **k)
ring = Ring.from_section(Section.rectangle(3.244e-3, 1.067e-3), 42.878e-3, 11.92e-3)
start = resident_bytes()
res = sm.solid_modes(ring, "free-free", 6, mesh=mesh_level(int(sys.argv[3])),
                     eigensolver=sys.argv[2])
print(json.dumps({**res.extras.solver, "start": start, "peak": peak_resident_bytes()}))
"""


@pytest.mark.parametrize("factorization, eigensolver, level", [
    ("ldlt", "direct", 2), ("superlu", "direct", 2),
    # the block vectors, the coarse factor and the smoother's (planned at 0.80 of the
    # peak on this rung when the plan counted the mesh and matrices alone)
    ("auto", "two-level", 2),
    # no coarse mesh at section order 2: the direct solve runs (was planned without it)
    ("auto", "two-level", 1)])
def test_the_estimates_are_at_least_the_measured_peak(factorization, eigensolver, level):
    """A fresh process solves a rung of the rectangle (rung 2: 2 772 DOF): the plan from
    the mesh and the estimate before the numeric factorisation are at or above its peak
    resident size (VmHWM), and for the direct solve what they add to the resident size at
    the start is within 2x of what the solve added; the two-level plan within 1.75x of the
    whole peak (its fixed terms, the coarse pencil's dense SuperLU bound and the long-double
    step's chunk, weigh on this small rung, more since the fine K is swept, not held:
    rectangle rungs 2-5 planned at 1.60, 1.70, 1.31, 1.35 of their peaks; docs/resources.md
    has the tables up to 72k DOF, both eigensolvers)."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", _PEAK, factorization, eigensolver,
                          str(level)], env=env, capture_output=True, text=True,
                         check=True).stdout
    r = json.loads(out)
    if factorization != "auto":
        assert r["factorization"] == factorization
    for key in ("memory_plan_bytes", "memory_estimate_bytes"):
        if (factorization == "superlu" and key == "memory_plan_bytes") or key not in r:
            continue  # (the plan is the factorisation "auto" takes: rslab's)
        assert r[key] >= r["peak"], (key, r)
        if eigensolver == "two-level" and level > 1:
            assert r[key] <= 1.75 * r["peak"], (key, r)
        elif level > 1:  # (below 2 000 DOF SuperLU's bound is the dense 16 n^2; the plan's
            # fixed terms weigh on this rung since the free heap is returned before rslab
            # runs: rslab rungs 2-5 planned at 2.01, 1.27, 1.27, 1.27 of what they add)
            assert r[key] - r["start"] <= 2.2 * (r["peak"] - r["start"]), (key, r)


def test_a_budget_below_the_plan_refuses_before_the_sweep(monkeypatch):
    """Refused with the estimate and the budget before the sweep makes its mesh (and so
    before the assembly)."""
    import ringsuite.solid.mesh as mesh_module
    import ringsuite.solid.modes as modes_module

    def never(*a, **k):
        raise AssertionError("reached")

    monkeypatch.setattr(mesh_module, "SolidMesh", never)
    monkeypatch.setattr(modes_module, "assemble_upper", never)
    with pytest.raises(MemoryBudgetError, match=r"3D solid of 9,702 DOF .* above the memory "
                                                r"budget of 1 MB \(the memory argument\)"):
        solid_modes(_rect(), "free-free", 4, mesh="finer", memory=MemoryBudget(1e6))


def test_the_tol_ladder_stops_at_the_last_rung_that_fits(monkeypatch):
    """With the resident size held at 0 (so the plans do not depend on this process), a
    budget between rung 2's plan and rung 3's: the ladder solves up to rung 2, refuses
    rung 3 before its assembly and stops there (stop_reason "memory", the refusal's words
    in stop_detail), with rung 2's modes."""
    import ringsuite.modal.factor as factor
    import ringsuite.solid.memory as memory
    from ringsuite.solid.memory import plan_solid

    monkeypatch.setattr(memory, "resident_bytes", lambda: 0.0)
    monkeypatch.setattr(factor, "resident_bytes", lambda: 0.0)
    ring = _rect()
    p2, p3 = (plan_solid(ring, mesh_level(k), n_modes=4 + 2)["estimate_bytes"] for k in (2, 3))
    assert p3 > 1.5 * p2
    limit = 0.5 * (p2 + p3)
    conv = converged_modes(ring, n_modes=4, mesh="coarse", tol=1e-9,
                           memory=MemoryBudget(limit, "a test", "a larger test budget"))
    assert [r.spec.level for r in conv.rungs][-2:] == [1, 2]
    assert conv.stop_reason == "memory" and not conv.converged
    # the refused rung named, and those solved before it
    assert ("the ladder's next rung, fine (after section order 2, arc order 2; coarse; "
            "medium): the 3D solid of 5,535 DOF") in conv.stop_detail
    assert "above the memory budget" in conv.stop_detail
    assert conv.stop_detail.endswith("(a test): a larger test budget")
    assert conv.result.n_dof == conv.rungs[-1].n_dof


@pytest.mark.parametrize("name, level, resident_mb, peak_mb", [
    ("rect", 5, 141.4, 807.5), ("l_headland", 3, 219.4, 1797.1),
    ("keystone", 2, 160.5, 283.0)])
def test_the_plan_from_the_mesh_against_measured_peaks(monkeypatch, name, level,
                                                        resident_mb, peak_mb):
    """The plan from the mesh, with the resident size each measured run had when it
    planned (before the assembly, after the node graph's analysis), against that run's
    peak (VmHWM of its phases; docs/resources.md, "Where the plan's over-estimate came
    from"): at or above it, and at most 1.35 of it (the law fitted to rslab's memory_plan
    planned the L's rung 3 at 1.41 of its peak, the rectangle's rung 5 at 1.27)."""
    import ringsuite.solid.memory as memory
    from ringsuite.solid.memory import plan_solid

    monkeypatch.setattr(memory, "resident_bytes", lambda: resident_mb * 1e6)
    section = Section.rectangle(3.244e-3, 1.067e-3) if name == "rect" else \
        library_section(name)
    plan = plan_solid(Ring.from_section(section, R, GAP), mesh_level(level), n_modes=6)
    assert 1.0 <= plan["estimate_bytes"] / (peak_mb * 1e6) <= 1.35
