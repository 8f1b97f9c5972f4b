"""The 3D solid's memory, planned from its mesh before anything large is allocated.

A solve holds the mesh, K's upper triangle, the scalar node mass M_s and then the sparse
factor of K − σM, whose fill depends on the mesh (the L section's rungs need 21–23 MB per
1 000 DOF, the rectangle's about half: docs/resources.md), not on the DOF count alone.
:func:`ringsuite.solid.modes.solid_modes` checks its budget (a
:class:`ringsuite.resources.memory.MemoryBudget`) three times, each estimate the process's resident
size at that point plus what the next steps add:

1. **Counts, before the sweep** (:func:`check_solid`): the mesh is a section mesh swept
   along the arc, so its node graph is the Kronecker product of the section's and the
   arc's patterns and its size is known from those two small patterns: the nodes, the
   elements, K's upper triangle (9 entries per node pair off the diagonal, 6 on it) and
   M_s (one per node pair); for the direct solve also the factorisation's plan without
   the factor's fill (the plan's terms in K's entries and the DOF: a lower bound of
   step 2's), so that a mesh far above the budget is refused before the analysis of
   step 2 runs (0.4-1.4 s on the presets ``finer``). Nothing is allocated at the mesh's
   size before it.
2. **The node graph's symbolic factorisation, before the assembly**
   (:func:`check_solid` too): the factor of K − σM has 3 × 3 blocks on the node
   graph's factor, so its entries are 9 f − 3 n for a node factor of f entries over n
   nodes (equal to the DOF-level analysis's count on the rectangle's rungs and the L's
   rungs 2–3, within 5 % elsewhere, measured: docs/resources.md), for a ninth of the
   analysis's work (20–40 ms against 0.5–1.6 s on the L). The factorisation's peak heap is
   then :func:`ringsuite.modal.factor.planned_heap` of those entries; the estimate is also
   checked against the process's address-space limit with what rslab maps beyond it
   (:func:`ringsuite.modal.factor.native_mapped`).
3. **Before the numeric factorisation**, in :func:`ringsuite.modal.factor.factorize`, on
   the assembled K − σM: rslab's own ``memory_plan`` (exact), or SuperLU's bound.

The two-level eigensolver (``eigensolver="two-level"``, :mod:`ringsuite.modal.block`)
factorises no K − σM of this mesh; step 2 then plans what it holds instead
(:func:`two_level_plan`): the coarse mesh's K and M and its pencil's factor (planned as
step 2 plans a factor, on the coarse mesh's own node patterns), the prolongation, the
smoother's factors of every station's diagonal block, and the block vectors of the
iteration and of its last, long-double step. Where the mesh has no coarse mesh (section
order 2, triangles) the direct solve runs and is planned as such.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ringsuite.modal.block import EXACT_CHUNK, GUARD
from ringsuite.modal.factor import (
    CHOLMOD_MIN_DOF,
    block_factor_entries,
    native_mapped,
    planned_factorization,
    planned_heap,
)
from ringsuite.modal.solve import lanczos_bytes
from ringsuite.resources.memory import (
    MemoryBudget,
    MemoryBudgetError,
    budget_or_default,
    resident_bytes,
)
from ringsuite.solid.model import _pairs

#: Bytes per node held by the mesh (3 coordinates, the arc coordinate, the station) and
#: per element-node index [B].
MESH_BYTES_PER_NODE = 40.0
MESH_BYTES_PER_ELEMENT_NODE = 8.0

#: Bytes of a sparse entry (a float64 value and a 32-bit index) [B].
ENTRY_BYTES = 12.0


def _pattern(rows: np.ndarray, cols: np.ndarray, n: int) -> sp.csr_matrix:
    return sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))


def sweep_patterns(section_cells: np.ndarray, n_section: int, layers: np.ndarray,
                   n_stations: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """The section's and the arc's node patterns (both triangles): node ``j m + i`` (arc
    station j, section node i) is coupled to the nodes of the Kronecker product."""
    s_rows, s_cols, _, _ = _pairs(section_cells, n_section)
    a_rows, a_cols, _, _ = _pairs(layers, n_stations)
    return _pattern(s_rows, s_cols, n_section), _pattern(a_rows, a_cols, n_stations)


def matrix_entries(n_nodes: int, node_pairs: int) -> tuple[int, int]:
    """(entries of K's upper triangle, entries of M_s) for a node graph of ``node_pairs``
    entries (both triangles, the diagonal included) over ``n_nodes`` nodes."""
    return 9 * (node_pairs - n_nodes) // 2 + 6 * n_nodes, node_pairs


def held_bytes(n_nodes: int, n_elements: int, element_nodes: int, node_pairs: int,
               k_share: float = 1.0) -> float:
    """What a solve holds before its factorisation [B]: the mesh, K's upper triangle (CSR,
    3 n row pointers; ``k_share`` of its entries when K is swept, :func:`swept_share`) and
    M_s."""
    k_entries, m_entries = matrix_entries(n_nodes, node_pairs)
    return (MESH_BYTES_PER_NODE * n_nodes
            + MESH_BYTES_PER_ELEMENT_NODE * n_elements * element_nodes
            + ENTRY_BYTES * (k_share * k_entries + m_entries) + 4.0 * 4 * n_nodes)


def swept_share(ring, bc: str, layers: np.ndarray, eigensolver: str) -> float:
    """The share of the fine K's entries the solve holds: 1 for the assembled K; with the
    two-level solve on a sweep around the axis (:mod:`ringsuite.solid.swept_stiffness`: one
    matrix per arc-element length) 1/n_arc when the arc is uniform (free-free, closed),
    else 1 (a graded clamped arc: bounded by the assembled K)."""
    from ringsuite.solid.modes import stiffness_swept

    uniform = bc in ("free-free", "closed")
    return 1.0 / len(layers) if uniform and stiffness_swept(ring, eigensolver) else 1.0


#: A lower bound of what a solve holds per DOF before its section is meshed (the mesh,
#: K's upper triangle and M_s of a uniform P2 sweep: ≥ 75 entries of K per DOF) [B].
SWEEP_BYTES_PER_DOF = 1e3


def uniform_sweep_dof(ring, size: float, n_arc: int | None) -> int:
    """DOF of :func:`ringsuite.solid.mesh.sweep_mesh`'s uniform P2 sweep of in-section
    element ``size`` [m], estimated before its section is meshed: ≈ 4 A / h² section
    nodes, 2 n_arc + 1 stations (n_arc from ``ARC_ASPECT`` unless given), 3 DOF each."""
    import math

    from ringsuite.section.geometry import geometric_properties
    from ringsuite.solid.mesh import ARC_ASPECT

    area = geometric_properties(ring.shape).area
    arc = n_arc or max(8, math.ceil(ring.radius * ring.opening_angle / (ARC_ASPECT * size)))
    return int(3 * 4 * area / size**2 * (2 * arc + 1))


def check_uniform_sweep(memory: MemoryBudget | None, ring, size: float,
                        n_arc: int | None) -> None:
    """Refuse a uniform sweep of element ``size`` whose estimated DOF
    (:func:`uniform_sweep_dof`) cannot fit at :data:`SWEEP_BYTES_PER_DOF`, before its
    section is meshed (a tiny ``size`` makes the section mesh itself large)."""
    n_dof = uniform_sweep_dof(ring, size, n_arc)
    budget_or_default(memory).check(
        f"the 3D solid of about {n_dof:,} DOF (element size {size:.3g} m; its mesh, K and M "
        "alone)", resident_bytes() + SWEEP_BYTES_PER_DOF * n_dof, ADVICE)


def _what(n_dof: int) -> str:
    return f"the 3D solid of {n_dof:,} DOF"


#: The library's words for what makes a refused solid fit (a budget's advice replaces them).
ADVICE = "a coarser mesh, fewer arc elements or a larger memory budget"


def check_solid(memory: MemoryBudget | None, section_cells: np.ndarray, n_section: int,
                layers: np.ndarray, n_stations: int, n_modes: int,
                coarse: tuple | None = None, k_share: float = 1.0) -> dict:
    """Steps 1 and 2 (module docstring) for the sweep of ``section_cells`` (over
    ``n_section`` section nodes) along the arc elements' station ``layers`` (over
    ``n_stations`` stations), solved for ``n_modes`` modes (rigid ones included), before
    the sweep allocates anything: refuse above the budget, else return the plan
    (:func:`factor_plan`, or :func:`two_level_plan` for ``coarse``) with
    ``estimate_bytes``, the process's estimated peak [B]. ``coarse``: the two-level
    solve's coarse mesh as :func:`mesh_size` counts it (None: the direct solve);
    ``k_share`` the share of the fine K's entries held (:func:`swept_share`: 1 assembled)."""
    resident = resident_bytes()
    sec, arc = sweep_patterns(section_cells, n_section, layers, n_stations)
    n_nodes = n_section * n_stations
    n_el = len(section_cells) * len(layers)
    held = held_bytes(n_nodes, n_el, section_cells.shape[1] * layers.shape[1],
                      sec.nnz * arc.nnz, k_share)
    budget = budget_or_default(memory)
    if coarse is None:  # (the plan without its factor's entries: a lower bound of step 2's)
        lower = resident + held + factor_plan(sec, arc, n_modes, analyse=False)["heap_bytes"]
        budget.check(f"{_what(3 * n_nodes)} (its mesh, K and M, and its factorisation "
                     "before the factor's fill)", lower, ADVICE)
    else:
        lower = resident + held
        budget.check(f"{_what(3 * n_nodes)} (its mesh, K and M alone)", lower, ADVICE)
    plan = (factor_plan(sec, arc, n_modes) if coarse is None
            else two_level_plan(sec, arc, coarse, n_modes, held))
    # (read again: what the analysis itself left resident counts too, e.g. 1.78 -> 1.84
    # GB on the rectangle's rung 6 against a 1.78 GB peak; docs/resources.md)
    need = max(resident, resident_bytes()) + held + plan["heap_bytes"]
    entries = plan["factor_entries"]
    note = f", {entries / 1e6:.3g}M factor entries" if entries else ""
    budget.check(f"{_what(3 * n_nodes)} ({plan['factorization']}{note})", need, ADVICE,
                 mapped=native_mapped(need - resident_bytes()))
    return {**plan, "estimate_bytes": need, "held_bytes": held}


def factor_plan(sec: sp.csr_matrix, arc: sp.csr_matrix, n_modes: int,
                analyse: bool = True) -> dict:
    """The factorisation planned for the solid of node patterns ``sec`` and ``arc``
    solved for ``n_modes`` modes: ``factorization`` (what ``"auto"`` takes),
    ``factor_entries`` (None: no symbolic analysis could run), ``heap_bytes`` (the
    factorisation's and Lanczos's, beyond K − σM and M_s) [B], ``heap_terms`` (its
    parts), ``counts``. ``analyse=False``: the node graph's symbolic factorisation not
    run, the factor counted empty (a lower bound of the plan, from the counts alone)."""
    n_nodes = sec.shape[0] * arc.shape[0]
    n = 3 * n_nodes
    k_entries, _ = matrix_entries(n_nodes, sec.nnz * arc.nnz)
    name = planned_factorization(n)
    entries = None
    if n >= CHOLMOD_MIN_DOF and not analyse:
        entries = 0
    elif n >= CHOLMOD_MIN_DOF:  # (below it SuperLU's dense bound needs no analysis)
        graph = sp.tril(sp.kron(arc, sec, format="csr")).tocsc()
        entries = block_factor_entries(graph, 3)
        del graph
    terms = {"factorization": planned_heap(name, n, k_entries, entries),
             "lanczos": lanczos_bytes(n, n_modes)}
    return {"factorization": name, "factor_entries": entries,
            "heap_bytes": sum(terms.values()), "heap_terms": terms,
            "counts": {"dof": n, "lower_entries": k_entries}}


#: The two-level solve's smoother: bytes per entry of a station block's factor and per
#: block (rslab's LDLᵀ held for each of the n_stations blocks; fitted on the rectangle's
#: rung 5 and the L's rung 3, 13 B per entry and 0.29 MB per block, rounded up).
SMOOTHER_BYTES_PER_ENTRY = 16.0
SMOOTHER_BYTES_PER_BLOCK = 0.4e6

#: The two-level iteration's block vectors: DOF-long arrays per column of the block
#: (n_modes + GUARD columns, the null space's among them): X, M X, K X, the
#: preconditioned residuals W, the step D, the basis [X, W, D] and the temporaries of
#: the products; with :data:`COARSE_KEPT_BYTES_PER_ENTRY` and :data:`TWO_LEVEL_FIXED_BYTES`
#: fitted to the iteration's peak (:func:`two_level_plan`, docs/resources.md "The plan's
#: laws refitted": 10.5, rounded up; 24 counted before, 18 measured on the L's rung 3 by a
#: trace when the fine K was still assembled).
BLOCK_VECTOR_ARRAYS = 11

#: The coarse pencil's factor held through the iteration [B per factor entry] (its values
#: and indices and rslab's supernodal layout: 17.5 fitted, >= the 8 B of the values).
COARSE_KEPT_BYTES_PER_ENTRY = 17.5

#: The iteration's fixed share [B] (the fit's constant, 6.3 MB, rounded up).
TWO_LEVEL_FIXED_BYTES = 6.5e6

#: What the assembly leaves resident beyond K, M and the mesh, as a share of them: its
#: freed temporaries the allocator keeps (resident after the assembly over the arrays:
#: 1.12 on the L's rung 3, 1.05 on the rectangle's rung 6, rounded up). A direct solve's
#: factorisation reuses them; the two-level solve's smaller steps do not cover them.
ASSEMBLY_SLACK = 0.15

#: Bytes per DOF of the prolongation P and its transpose (CSR, 12 B per entry, at most
#: 2 × 9 entries per row: a fine node interpolated from the Q₂ cells around it).
PROLONGATION_BYTES_PER_DOF = 2 * 12.0 * 18


def coarse_counts(ring, spec, section_cells: np.ndarray, bc: str, **mesh_options):
    """The two-level solve's coarse mesh as :func:`mesh_size` counts it, or None where the
    fine mesh (of ``section_cells``, recipe ``spec``) has none and the direct solve runs
    (:func:`ringsuite.solid.two_level.applies`)."""
    from ringsuite.solid import two_level
    from ringsuite.solid.elements import section_cell_name

    if not two_level.applies_to(section_cell_name(section_cells.shape[1]), spec):
        return None
    return mesh_size(ring, two_level.coarse_spec(spec), bc, **mesh_options)


def two_level_plan(sec: sp.csr_matrix, arc: sp.csr_matrix, coarse: tuple,
                   n_modes: int, held: float = 0.0) -> dict:
    """What the two-level solve of the fine node patterns ``sec`` and ``arc`` holds beyond
    the fine mesh and its K and M, for ``n_modes`` modes (rigid ones included), with its
    coarse mesh ``coarse`` (:func:`mesh_size`'s counts) [B]: the coarse mesh, K and M
    (:func:`held_bytes`) and the larger of its two phases, (1) the coarse pencil's
    factorisation and Lanczos start (:func:`factor_plan` on its own patterns) and (2) the
    iteration: the coarse factor kept (:data:`COARSE_KEPT_BYTES_PER_ENTRY`), the
    prolongation, the smoother's station-block factors (each block's factor counted by
    the symbolic analysis of the section's node graph), the block vectors
    (:data:`BLOCK_VECTOR_ARRAYS`; the last step's long-double K columns, ``EXACT_CHUNK``
    entries of 16 B and their indices), :data:`ASSEMBLY_SLACK` of ``held`` (the fine mesh,
    K and M, :func:`held_bytes`) and :data:`TWO_LEVEL_FIXED_BYTES`. Same keys as
    :func:`factor_plan` (``factorization`` names the coarse pencil's)."""
    cells_c, m_c, layers_c, n_st_c = coarse
    sec_c, arc_c = sweep_patterns(cells_c, m_c, layers_c, n_st_c)
    n_c = 3 * m_c * n_st_c
    held_c = held_bytes(m_c * n_st_c, len(cells_c) * len(layers_c),
                        cells_c.shape[1] * layers_c.shape[1], sec_c.nnz * arc_c.nnz)
    start = factor_plan(sec_c, arc_c, min(n_modes + GUARD, n_c - 2))
    m, blocks = sec.shape[0], arc.shape[0]
    n = 3 * m * blocks
    entries = block_factor_entries(sp.tril(sec).tocsc(), 3)
    per_block = SMOOTHER_BYTES_PER_BLOCK + (SMOOTHER_BYTES_PER_ENTRY * entries if entries
                                            else 8.0 * (3 * m) ** 2)
    iteration = {"assembly_slack": ASSEMBLY_SLACK * held,
                 "coarse_kept": COARSE_KEPT_BYTES_PER_ENTRY * (start["factor_entries"] or 0),
                 "prolongation": PROLONGATION_BYTES_PER_DOF * n, "smoother": blocks * per_block,
                 "block_vectors": 8.0 * BLOCK_VECTOR_ARRAYS * n * (n_modes + GUARD),
                 "exact_chunk": 20.0 * EXACT_CHUNK, "fixed": TWO_LEVEL_FIXED_BYTES}
    terms = {"coarse_held": held_c, "coarse_factor": start["heap_bytes"],
             "iteration": sum(iteration.values()), **iteration}
    return {"factorization": f"two-level, coarse {start['factorization']}",
            "factor_entries": start["factor_entries"],
            "heap_bytes": held_c + max(start["heap_bytes"], terms["iteration"]),
            "heap_terms": terms}


class _Counted(Exception):
    """Raised by :func:`mesh_size`'s hook to stop a sweep once it is counted."""

    def __init__(self, cells: np.ndarray, n_section: int, layers: np.ndarray,
                 n_stations: int) -> None:
        super().__init__()
        self.args_ = (cells, n_section, layers, n_stations)


def _stop(cells, n_section, layers, n_stations):
    raise _Counted(cells, n_section, layers, n_stations)


def mesh_size(ring, spec, bc: str = "free-free", **mesh_options) -> tuple:
    """``(cells, n_section, layers, n_stations)`` of the mesh
    :func:`ringsuite.solid.mesh.build_mesh` makes of ``spec`` (``mesh_options``: ``n_arc``,
    ``cell``), without sweeping it: the section mesh and the arc layout alone, so a mesh
    of any size is counted in the time of its section."""
    from ringsuite.solid.mesh import build_mesh

    try:
        build_mesh(ring, spec, bc=bc, before_sweep=_stop, **mesh_options)
    except _Counted as counted:
        return counted.args_
    raise AssertionError("build_mesh did not call before_sweep")  # pragma: no cover


def mesh_dof(ring, spec, bc: str = "free-free", **mesh_options) -> int:
    """DOF of the mesh of ``spec`` before boundary conditions (3 per node), counted
    without sweeping it (:func:`mesh_size`)."""
    _, m, _, n_st = mesh_size(ring, spec, bc, **mesh_options)
    return 3 * m * n_st


def plan_solid(ring, spec, bc: str = "free-free", n_modes: int = 8,
               eigensolver: str = "direct", **mesh_options) -> dict:
    """:func:`check_solid`'s plan of the solid of ``spec`` without a budget (nothing
    refused, nothing swept): ``estimate_bytes`` the process's peak [B] from here, and
    ``n_dof`` (before boundary conditions)."""
    from ringsuite.solid.modes import rigid_body_count

    cells, m, layers, n_st = mesh_size(ring, spec, bc, **mesh_options)
    coarse = (coarse_counts(ring, spec, cells, bc, **mesh_options)
              if eigensolver == "two-level" else None)
    plan = check_solid(MemoryBudget(float("inf"), address_space=False), cells, m, layers, n_st,
                       n_modes + rigid_body_count(bc), coarse,
                       swept_share(ring, bc, layers, eigensolver) if coarse else 1.0)
    return {**plan, "n_dof": 3 * m * n_st}


def check_rungs(memory: MemoryBudget | None, ring, specs, bc: str, n_modes: int,
                eigensolver: str = "direct", **mesh_options) -> None:
    """Refuse, before any of them is solved, rungs ``specs`` (meshes solved one after the
    other, each released before the next) of which one's planned peak exceeds the budget:
    each is checked, so that a ladder's starting rungs are refused at once rather than
    after the ones that fit; ``eigensolver`` as :func:`ringsuite.solid.modes.solid_modes`'s."""
    from ringsuite.solid.modes import rigid_body_count

    budget = budget_or_default(memory)
    for spec in specs:
        cells, m, layers, n_st = mesh_size(ring, spec, bc, **mesh_options)
        coarse = (coarse_counts(ring, spec, cells, bc, **mesh_options)
                  if eigensolver == "two-level" else None)
        try:
            check_solid(budget, cells, m, layers, n_st, n_modes + rigid_body_count(bc), coarse,
                        swept_share(ring, bc, layers, eigensolver) if coarse else 1.0)
        except MemoryBudgetError as exc:
            raise MemoryBudgetError(f"{_rungs_named(specs, spec)}: {exc}", exc.estimate_bytes,
                                    exc.limit_bytes) from None


def _rungs_named(specs, refused) -> str:
    """``the error estimate solves the rungs coarse, medium, fine in turn; coarse``:
    which of ``specs`` the refusal is about (the first that does not fit, not the mesh
    asked for when that is the last)."""
    from ringsuite.solid.mesh import rung_name

    names = [f"({rung_name(s)})" if "," in rung_name(s) else rung_name(s) for s in specs]
    if len(specs) == 1:
        return f"the mesh {names[0]}"
    return (f"the error estimate solves the rungs {', '.join(names)} in turn; "
            f"{names[specs.index(refused)]}")
