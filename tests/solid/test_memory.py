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
    resident size (VmHWM), and within the measured factor and a margin of it
    (docs/resources.md, "The plan's laws refitted", 40 solves): the direct plan within
    1.35 of the peak (1.26 measured on this rung, 1.10-1.26 on rslab's 24) and what it
    adds to the resident size at the start within 2.0 of what the solve added (1.84 here:
    the law's fixed terms weigh on this small rung); the two-level plan within 1.45 (1.34
    here; it was 1.67 before the refit, 1.11-1.42 on the 15 two-level solves)."""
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
            assert r[key] <= 1.45 * r["peak"], (key, r)
        elif level > 1 and key == "memory_plan_bytes":
            assert r[key] <= 1.35 * r["peak"], (key, r)
            assert r[key] - r["start"] <= 2.0 * (r["peak"] - r["start"]), (key, r)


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


def test_a_mesh_far_above_the_budget_is_refused_before_its_factor_is_analysed(monkeypatch):
    """half_keystone's ``finer`` preset (94,962 DOF; mesh, K and M 178 MB, a 1.5 GB plan)
    at a budget of 500 MB, the resident size held at 0: refused from the counts alone (its
    factorisation's plan without the factor's fill, 0.76 GB), before the node graph's
    symbolic analysis (0.4 s CPU, 1.4 s on a loaded machine: ``fea --mesh finer
    --no-estimate --max-memory 300MB`` was refused after it)."""
    import ringsuite.modal.factor as factor
    import ringsuite.solid.memory as memory

    monkeypatch.setattr(memory, "resident_bytes", lambda: 0.0)
    monkeypatch.setattr(factor, "resident_bytes", lambda: 0.0)
    monkeypatch.setattr(memory, "block_factor_entries",
                        lambda *a, **k: (_ for _ in ()).throw(AssertionError("analysed")))
    ring = Ring.from_section(library_section("half_keystone"), 44.5e-3, 12e-3)
    with pytest.raises(MemoryBudgetError, match=r"3D solid of 94,962 DOF .*factor's fill.* "
                                                r"above the memory budget of 500 MB"):
        solid_modes(ring, "free-free", 8, mesh="finer", memory=MemoryBudget(5e8))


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


#: Solves measured in fresh processes (``tools/solid_memory_plan.py``, docs/resources.md
#: "The plan's laws refitted"): section, mesh (rung, or section order q, arc order p, n
#: arc elements: the directions ladder's), eigensolver, the resident size when the plan
#: was made [MB] and the solve's peak VmHWM [MB].
MEASURED = [
    ("rect", "5", "direct", 142.1, 868.2), ("rect", "6", "direct", 196.4, 1613.5),
    ("l_headland", "3", "direct", 220.3, 1785.3),
    ("l_headland", "q4,p7,n4", "direct", 198.7, 1612.0),
    ("keystone", "2", "direct", 158.7, 253.9), ("paper_table3", "3", "direct", 152.1, 519.8),
    ("rect", "6", "two-level", 103.4, 324.7), ("l_headland", "3", "two-level", 124.5, 495.5),
    ("l_headland", "4", "two-level", 119.5, 845.6)]


@pytest.mark.parametrize("name, mesh, eigensolver, resident_mb, peak_mb", MEASURED)
def test_the_plan_from_the_mesh_against_measured_peaks(monkeypatch, name, mesh, eigensolver,
                                                        resident_mb, peak_mb):
    """The plan from the mesh, with the resident size each measured run had when it
    planned, against that run's peak: at least 1.05 of it (the laws were fitted to plan
    every one of 40 solves at 1.10 of its peak or more, for the spread of one solve's peak
    between runs, 3-10 %) and at most 1.30 (direct: 1.10-1.26 measured) or 1.45
    (two-level: 1.11-1.42); before the refit the L's rung 3 was planned at 1.33, the
    paper section's rung 3 at 1.47, the L's two-level rung 4 at 1.91."""
    import ringsuite.solid.memory as memory
    from ringsuite.solid.memory import plan_solid
    from ringsuite.solid.mesh import MeshSpec

    monkeypatch.setattr(memory, "resident_bytes", lambda: resident_mb * 1e6)
    section = Section.rectangle(3.244e-3, 1.067e-3) if name == "rect" else \
        library_section(name)
    if mesh.isdigit():
        spec = mesh_level(int(mesh))
    else:
        q, p, n = (int(v[1:]) for v in mesh.split(","))
        spec = MeshSpec(section_order=q, arc_order=p, tri_n_thick=q - 1, n_arc=n)
    plan = plan_solid(Ring.from_section(section, R, GAP), spec, n_modes=10,
                      eigensolver=eigensolver)
    ratio = plan["estimate_bytes"] / (peak_mb * 1e6)
    assert 1.05 <= ratio <= (1.30 if eigensolver == "direct" else 1.45), ratio
