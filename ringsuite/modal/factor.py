"""The factorisations of K − σM the one eigensolver uses (:mod:`ringsuite.modal.solve`).

CHOLMOD's supernodal Cholesky (``scikit-sparse``, optional), rslab's supernodal LDLᵀ
(``rslab``, a dependency) and SuperLU's LU (SciPy), tried in that order by ``"auto"``
(the choice and its measurements: docs/eigensolver.md and docs/solid_fea.md).
:func:`factorize` takes the lower triangle of A = K − σM in CSC and returns a solve
x = A⁻¹ b, the name of the factorisation that ran and its factor's size.

**Memory before the numeric factorisation.** With a ``memory`` budget
(:class:`ringsuite.resources.memory.MemoryBudget`; None: the default share of the available memory)
the factorisation's peak is estimated before its numeric phase and refused above the
budget: the process's resident size now (which holds A, M and whatever the caller keeps)
plus the factorisation's own heap, plus the caller's ``workspace_bytes`` (the Lanczos
vectors). rslab's LDLᵀ: its symbolic analysis's ``memory_plan`` (the factor, its update
fronts, the copies of the pattern and matrix it keeps), exact before any numeric work.
CHOLMOD and SuperLU have no such plan: their estimate is the same analysis's factor
entries times a measured bound (:data:`SUPERLU_BYTES_PER_ENTRY`, :data:`CHOLMOD_PLAN_SHARE`;
docs/resources.md), and below :data:`CHOLMOD_MIN_DOF` the dense bound of an LU, 16 n² B.
"""

from __future__ import annotations

import os

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.errors import RingsuiteError
from ringsuite.modal.storage import full_from_lower, permuted_lower
from ringsuite.resources.memory import MemoryBudget, budget_or_default, format_bytes, resident_bytes

#: Bytes added to every estimate of a factorisation's peak: the allocator's and NumPy's
#: small temporaries no plan counts (the rectangle's 2 772-DOF rung peaked 2 MB above
#: rslab's plan; docs/resources.md).
ESTIMATE_SLACK = 16e6

#: Factorisations of K − σM the sparse path can use (see the module docstring).
FACTORIZATIONS = ("auto", "cholmod", "ldlt", "superlu")


def cholmod_available() -> bool:
    """Whether CHOLMOD (``scikit-sparse``) can be imported."""
    try:
        import sksparse.cholmod  # noqa: F401
    except ImportError:
        return False
    return True


def ldlt_available() -> bool:
    """Whether rslab's supernodal LDLᵀ (the ``rslab`` wheel, a dependency) can be imported."""
    try:
        import rslab  # noqa: F401
    except ImportError:
        return False
    return True


#: Smallest problem (DOFs) ``"auto"`` gives to CHOLMOD or rslab; below it SuperLU, whose
#: LU is as fast there. A rule by size, not by process history, so that a model (the
#: beam's, a few hundred to a few thousand DOFs) gets the same factorisation, and the same
#: last digits, in every executor of a study.
CHOLMOD_MIN_DOF = 2000

#: Process that first ran CHOLMOD or rslab (None: none yet). Neither is fork-safe (CHOLMOD's
#: OpenMP runtime and BLAS, rslab's thread pool): a process forked from one that has run
#: one of them hangs in its next factorisation (measured for both: a process-pool study run
#: after a CHOLMOD solve in the parent; an ``os.fork`` after an rslab factorisation).
#: ``"auto"`` therefore uses SuperLU in such a fork; spawned processes and forks of
#: processes that never ran either (the study runner's fork server) are unaffected.
_CHOLMOD_PID: int | None = None


def _cholmod_fork_unsafe() -> bool:
    """True in a process forked from one that has already run CHOLMOD or rslab."""
    return _CHOLMOD_PID is not None and _CHOLMOD_PID != os.getpid()


def native_factorization_ran() -> bool:
    """Whether this process (or one it was forked from) has run CHOLMOD or rslab: a
    process forked from it would hang in its next such factorisation (:data:`_CHOLMOD_PID`)."""
    return _CHOLMOD_PID is not None


def _mark_native_run() -> None:
    """Record this process as one that has run a native (not fork-safe) factorisation."""
    global _CHOLMOD_PID
    if _CHOLMOD_PID is None:
        _CHOLMOD_PID = os.getpid()


def _permuted_solve(solve, perm: np.ndarray):
    """x = A⁻¹ b from a solve with A(p, p): x[p] = A(p, p)⁻¹ b[p]."""
    def apply(b: np.ndarray) -> np.ndarray:
        x = np.empty_like(b)
        x[perm] = solve(b[perm])
        return x
    return apply


def _ordering(analyze, A: sp.csc_matrix) -> np.ndarray:
    """CHOLMOD's fill-reducing permutation of A: METIS's nested dissection when CHOLMOD
    was built with it (on the solid's meshes its factor is the smaller one: the L
    section's 72k-DOF rung peaks at 1.00 GB against 1.17 GB with CHOLMOD's default
    choice, AMD; docs/solid_fea.md), else CHOLMOD's default."""
    from sksparse.cholmod import CholmodError

    try:
        return analyze(A, mode="supernodal", ordering_method="metis").P()
    except (CholmodError, ValueError):  # a CHOLMOD built without METIS refuses the method
        return analyze(A, mode="supernodal").P()


def _cholmod_factor(held: list, insist: bool, check):
    """CHOLMOD's Cholesky of the lower triangle ``held[0]``: (solve, None), or (None, the
    permuted matrix) when CHOLMOD is missing or finds it not positive definite (``insist``:
    a :class:`RingsuiteError` instead). See :func:`factorize`; ``check(what, heap)`` gets
    rslab's plan for the same matrix as the bound on CHOLMOD's heap (CHOLMOD measured
    below it: 1.00 against 1.70 GB on the L's 72k-DOF rung, docs/solid_fea.md), when
    rslab can run."""
    A = held.pop()
    try:
        from sksparse.cholmod import CholmodNotPositiveDefiniteError, analyze, cholesky
    except ImportError:
        if insist:
            raise RingsuiteError("factorization 'cholmod' needs scikit-sparse (pip install "
                                 "scikit-sparse, with SuiteSparse's CHOLMOD); use 'auto', "
                                 "'ldlt' or 'superlu'") from None
        return None, A, None
    _mark_native_run()
    _cholmod_check(A, check)
    perm = _ordering(analyze, A)
    A = permuted_lower(A, perm, overwrite=True)  # (the former A is released here)
    try:
        F = cholesky(A, mode="supernodal", ordering_method="natural")
    except CholmodNotPositiveDefiniteError:
        if insist:
            raise RingsuiteError("K - sigma M is not positive definite: CHOLMOD's "
                                 "Cholesky needs a symmetric K >= 0 and M > 0 "
                                 "(use factorization='ldlt' or 'superlu')") from None
        return None, A, perm
    # (F.L() would copy the factor to count it: its size is not reported)
    return _permuted_solve(F.solve_A, perm), None, None


def _cholmod_check(A: sp.csc_matrix, check) -> None:
    """``check`` CHOLMOD's factorisation of ``A`` against rslab's plan (if rslab runs)."""
    try:
        import rslab
    except ImportError:
        return
    sym = _ldlt_analysis(rslab, A)
    check(f"CHOLMOD's Cholesky of {A.shape[0]:,} DOF ({sym.factor_nnz / 1e6:.3g}M factor "
          f"entries, {format_bytes(_plan_peak(sym))} planned by rslab's analysis)",
          _plan_peak(sym))
    del sym


def _threads() -> int | None:
    """rslab's worker count: ``OMP_NUM_THREADS`` when set (the CLI sets 1), else its own."""
    value = os.environ.get("OMP_NUM_THREADS", "")
    return int(value) if value.isdigit() and int(value) > 0 else None


def _ldlt_analysis(rslab, A: sp.csc_matrix):
    """rslab's symbolic LDLᵀ of the sorted lower triangle A (METIS ordering), through its
    public ``rslab.analyze``. (Handing its binding's private core the 64-bit indices
    directly saved a copy, 608 -> 399 MB above A on the rectangle's rung 5, but crashed the
    process -- a segmentation fault in the analysis -- when the solve ran in the CLI's
    interruptible worker thread: measured, so the public call is the one used.)"""
    return rslab.analyze(A, path="ldlt", ordering="metis", threads=_threads())


def return_free_heap() -> None:
    """Give the C heap's free pages back to the system (glibc's ``malloc_trim(0)``; a
    no-op where the C library has none).

    rslab allocates its analysis and factor outside glibc's heap, so it cannot reuse the
    free heap an assembly leaves behind, which would otherwise stay resident beside it
    in every later peak (measured: docs/solid_fea.md, "The two-level solve's peak").
    Called before an rslab analysis and its numeric factorisation.
    """
    import ctypes

    try:
        trim = ctypes.CDLL(None).malloc_trim
    except (OSError, AttributeError, TypeError):  # not glibc (TypeError: Windows)
        return
    trim(0)


def _ldlt_factor(held: list, insist: bool, check):
    """rslab's supernodal LDLᵀ (Bunch–Kaufman pivoting: indefinite A too, METIS ordering)
    of the lower triangle ``held[0]``: (solve, factor entries), or None (A left in
    ``held``) when rslab is missing and not ``insist``-ed on.

    The analysis copies A's pattern, so A's index arrays are released before the
    numeric factorisation, which reads the values alone (A is a sorted lower triangle in
    CSC: the order rslab's analysis keeps). Between the two, ``check(what, heap)`` gets
    the analysis's ``memory_plan`` peak [B] (the module docstring). A singular A (a zero
    pivot) is an error: SuperLU would find it singular too.
    """
    try:
        import rslab
    except ImportError:
        if insist:
            raise RingsuiteError("factorization 'ldlt' needs rslab (pip install rslab); use "
                                 "'auto' or 'superlu'") from None
        return None
    _mark_native_run()
    A = held.pop()
    A.sum_duplicates()  # sorted, canonical (a no-op on the solid's triangles)
    data = A.data
    return_free_heap()
    try:
        # (the analysis's transient is the whole solve's peak where K is dense for its
        # fill: the rectangle's rungs 3-6, docs/resources.md)
        check(f"rslab's symbolic analysis of {A.shape[0]:,} DOF ({A.nnz / 1e6:.3g}M "
              "entries)", analysis_heap(A.nnz))
        sym = _ldlt_analysis(rslab, A)
        check(f"rslab's LDLt factorisation of {A.shape[0]:,} DOF "
              f"({sym.factor_nnz / 1e6:.3g}M factor entries)", _plan_peak(sym))
        del A  # its index arrays go before the numeric factorisation (-83 MB on the L's
        # 72k-DOF rung: peak 1 783 -> 1 700 MB, docs/solid_fea.md)
        return_free_heap()
        F = sym.factor(data)
    except RuntimeError as exc:  # a numerically zero pivot
        raise RingsuiteError(f"K - sigma M is singular (rslab's LDLt: {exc}); is M positive "
                             "definite?") from None
    return F.solve, int(F.factor_nnz)


def _plan_peak(sym) -> float:
    """rslab's predicted heap peak [B] through a factorisation and a solve of the analysed
    pattern ``sym`` (its ``memory_plan``, at the worker count the factorisation uses)."""
    threads = _threads()
    plan = sym.memory_plan(**({} if threads is None else {"threads": threads}))
    return float(plan["peak_bytes"])


#: SuperLU's heap beyond the whole matrix it is given, per entry of the METIS-ordered
#: Cholesky factor of the same matrix [B] (rslab's symbolic analysis counts those
#: entries; SuperLU's COLAMD LU, two triangles with partial pivoting, fills more):
#: the largest ratio measured on the solid's rungs, rounded up (docs/resources.md).
SUPERLU_BYTES_PER_ENTRY = 50.0


#: rslab's (and CHOLMOD's) planned peak heap from counts [B], the larger of two phases,
#: above what the process holds when the plan is made (after the node graph's analysis):
#:
#: * the symbolic analysis of A (``rslab.analyze`` copies A's pattern with 64-bit indices
#:   and METIS works on it): ``PLAN_ANALYSIS`` = (a, c): a·(entries of A's lower
#:   triangle) + c; the peak of the rectangle's rungs 3-6, where K is dense for its fill;
#: * the numeric factorisation and its Lanczos solves: ``PLAN_FACTOR`` = (f, b, d, c):
#:   f·(factor entries) + b·(entries of A's lower triangle) + d·n + c, f held at 8 B (the
#:   factor's values, a floor no fit may go below), the peak of the sections with more
#:   fill (the L, the triangulated sections).
#:
#: Fitted together (a linear programme: the worst plan/peak as small as it can be with
#: every plan at least 1.10 of its peak, the run-to-run spread of one solve's peak, 3-10 %)
#: to the peaks (VmHWM) of 24 direct solves: the rectangle's rungs 2-6, the L's 1-3, the
#: keystone's and the paper section's 1-3, the directions ladder's meshes (section order
#: 2-5 on 4 arc elements), clamped-free rungs; the plan from the mesh 1.10-1.26 of each
#: (was 1.12-1.47 with the law before, 1.3 x two phases fitted by least squares;
#: docs/resources.md, "The plan's laws refitted"). :data:`PLAN_MARGIN` is 1: the margin is
#: the fit's.
PLAN_ANALYSIS = (57.6, 22.4e6)
PLAN_FACTOR = (8.0, 32.7, 2480.0, 24.8e6)
PLAN_MARGIN = 1.0


#: Address space a native (rslab, CHOLMOD) solve maps beyond the resident bytes it adds
#: [B]: a fixed part and a share of its planned resident growth. rslab's import maps
#: 1.09 GB and keeps 20 MB resident; from the solid's plan on (rslab imported, the node
#: graph analysed), VmPeak rose 0.03-1.8 GB in 40 solves planned to add 7-1 897 MB
#: (thread arenas, buffers reserved and partly touched), at most 0.83 GB above 1.2 x
#: their plan (rectangle, L, keystone, paper section; direct and two-level; rungs 1-6,
#: the directions ladder's meshes, clamped-free; docs/resources.md, "Under an
#: address-space limit"), rounded up.
NATIVE_MAPPED_BYTES = 0.9e9
NATIVE_MAPPED_PER_RESIDENT = 0.2
RSLAB_IMPORT_MAPPED_BYTES = 1.1e9


def native_mapped(added: float, whole_solve: bool = True) -> float:
    """The address space [B] a native solve that adds ``added`` [B] resident maps beyond
    it, for :func:`ringsuite.resources.memory.check_address_space`: the share
    :data:`NATIVE_MAPPED_PER_RESIDENT`, rslab's import's while it is not imported, and
    for a whole solve planned before it starts (``whole_solve``: the solid's plan from its
    mesh) :data:`NATIVE_MAPPED_BYTES`; a step inside a solve (:func:`factorize`'s checks)
    finds most of that mapped already, in the size it starts from."""
    import sys

    return ((NATIVE_MAPPED_BYTES if whole_solve else 0.0)
            + NATIVE_MAPPED_PER_RESIDENT * max(added, 0.0)
            + (RSLAB_IMPORT_MAPPED_BYTES if "rslab" not in sys.modules else 0.0))



def planned_factorization(n: int) -> str:
    """The factorisation ``"auto"`` takes for a matrix of ``n`` DOF in this process."""
    if n < CHOLMOD_MIN_DOF or _cholmod_fork_unsafe():
        return "superlu"
    if cholmod_available():
        return "cholmod"
    return "ldlt" if ldlt_available() else "superlu"


def block_factor_entries(graph: sp.csc_matrix, block: int) -> int | None:
    """Entries of the Cholesky/LDLᵀ factor (lower, diagonal included) of a matrix of
    ``block`` × ``block`` blocks on the pattern ``graph`` (its lower triangle, the
    diagonal included), from rslab's symbolic analysis of ``graph`` (METIS): a node
    factor of f entries over n nodes has b²(f − n) + b(b + 1) n / 2 entries at block size
    b. None where rslab cannot run (missing, or a fork of a process that ran it)."""
    try:
        import rslab
    except ImportError:
        return None
    if _cholmod_fork_unsafe():
        return None
    _mark_native_run()
    A = graph.astype(float)
    A.data[:] = 1.0
    A.setdiag(float(A.shape[0]))  # (any symmetric values: the analysis reads the pattern)
    A.sort_indices()
    f, n = int(_ldlt_analysis(rslab, A).factor_nnz), A.shape[0]
    return block * block * (f - n) + block * (block + 1) * n // 2


def planned_heap(factorization: str, n: int, lower_entries: int,
                 factor_entries: int | None) -> float:
    """The factorisation's heap [B] beyond the matrix it is given, planned from counts
    alone: ``n`` DOF, ``lower_entries`` entries of its lower triangle, the factor's
    ``factor_entries`` (:func:`block_factor_entries`; None: not known). rslab's LDLᵀ and
    CHOLMOD: :data:`PLAN_ANALYSIS` and :data:`PLAN_FACTOR`; SuperLU: :func:`_lu_bound`'s."""
    if factorization == "superlu" or factor_entries is None:
        whole = 12.0 * (2 * lower_entries - n) + 8.0 * n
        if n < CHOLMOD_MIN_DOF:
            return whole + 16.0 * n * n
        return whole + SUPERLU_BYTES_PER_ENTRY * (factor_entries or 0)
    f, b, d, e = PLAN_FACTOR
    return max(analysis_heap(lower_entries),
               PLAN_MARGIN * (f * factor_entries + b * lower_entries + d * n + e))


def analysis_heap(lower_entries: int) -> float:
    """The heap [B] of rslab's symbolic analysis of a lower triangle of ``lower_entries``
    entries (:data:`PLAN_ANALYSIS`, times :data:`PLAN_MARGIN`): the pattern copied with
    64-bit indices and METIS's work on it."""
    a, c = PLAN_ANALYSIS
    return PLAN_MARGIN * (a * lower_entries + c)


def _lu_bound(A: sp.csc_matrix) -> tuple[float, str]:
    """An upper estimate of SuperLU's heap [B] for the lower triangle ``A``, beyond A: the
    whole matrix it reads (12 B per entry) and its factors. Below :data:`CHOLMOD_MIN_DOF`
    the factors' dense bound (L and U full, 16 n² B); else
    :data:`SUPERLU_BYTES_PER_ENTRY` per entry of rslab's symbolic Cholesky factor of A;
    where rslab cannot run (missing, or a fork of a process that ran it) the whole
    matrix alone, a lower bound (said in the words returned)."""
    n = A.shape[0]
    if n < CHOLMOD_MIN_DOF:
        return planned_heap("superlu", n, A.nnz, None), "the dense bound"
    try:
        import rslab
    except ImportError:
        return planned_heap("superlu", n, A.nnz, None), \
            "its matrix alone: no symbolic analysis without rslab"
    if _cholmod_fork_unsafe():
        return planned_heap("superlu", n, A.nnz, None), \
            "its matrix alone: no symbolic analysis in this fork"
    _mark_native_run()
    entries = int(_ldlt_analysis(rslab, A).factor_nnz)
    return planned_heap("superlu", n, A.nnz, entries), \
        f"{entries / 1e6:.3g}M Cholesky entries"


def factorize(held: list, factorization: str, memory: MemoryBudget | None = None,
              workspace_bytes: float = 0.0, report: dict | None = None):
    """(solve, name, factor entries) of the symmetric A = K − σM given by its lower triangle.

    ``held`` is a one-element list holding A, taken out here so that A's memory goes
    as soon as it is no longer needed (see :func:`ringsuite.modal.solve._sparse`).
    ``"auto"`` tries CHOLMOD, then rslab's LDLᵀ, then SuperLU (:mod:`ringsuite.modal.solve`).
    CHOLMOD: its fill-reducing
    ordering p is found first (``analyze``, METIS, :func:`_ordering`), A is permuted to
    A(p, p) here and A released, and A(p, p) is factorised with the natural ordering,
    the one case in which CHOLMOD's supernodal factorisation reads the lower triangle in
    place; with its own ordering it would copy A(p, p)ᵀ next to A (the factor is the
    same, bit for bit). rslab: the lower triangle's pattern to its analysis, then the
    values alone (:func:`_ldlt_factor`). SuperLU: A mirrored to the whole matrix, COLAMD.

    Before each numeric factorisation the process's peak is estimated and checked against
    ``memory`` (None: :func:`ringsuite.resources.memory.default_budget`): the resident size now, the
    factorisation's heap (the module docstring) and the caller's ``workspace_bytes`` [B];
    above it a :class:`ringsuite.resources.memory.MemoryBudgetError`. ``report`` (a dict) gets
    that estimate, ``memory_estimate_bytes`` [B].
    """
    budget = budget_or_default(memory)

    def check(what: str, heap: float, native: bool = True) -> None:
        # (native: rslab's or CHOLMOD's, which map more than they make resident)
        added = heap + workspace_bytes + ESTIMATE_SLACK
        estimate = resident_bytes() + added
        if report is not None:   # (the largest of the checks: the analysis's, the factor's)
            report["memory_estimate_bytes"] = max(estimate,
                                                  report.get("memory_estimate_bytes", 0.0))
        budget.check(what, estimate, "a coarser mesh (fewer DOF)",
                     mapped=native_mapped(added, whole_solve=False) if native else 0.0)

    perm = None
    if factorization == "auto" and (held[0].shape[0] < CHOLMOD_MIN_DOF
                                    or _cholmod_fork_unsafe()):
        factorization = "superlu"
    if factorization in ("auto", "cholmod"):
        solve, A, perm = _cholmod_factor(held, factorization == "cholmod", check)
        if solve is not None:
            return solve, "cholmod", None
        held.append(A)  # (CHOLMOD missing, or A(p, p) not positive definite)
        del A
    if factorization in ("auto", "ldlt"):
        done = _ldlt_factor(held, factorization == "ldlt", check)
        if done is not None:
            solve, entries = done
            return (solve if perm is None else _permuted_solve(solve, perm)), "ldlt", entries
    heap, how = _lu_bound(held[0])
    check(f"SuperLU's LU of {held[0].shape[0]:,} DOF (bound from {how})", heap, native=False)
    full = full_from_lower(held.pop())  # SuperLU's LU reads the whole matrix
    lu = spla.splu(full)
    del full
    solve = lu.solve if perm is None else _permuted_solve(lu.solve, perm)
    # (its stored entries, not lu.L.nnz + lu.U.nnz: those build copies of both factors,
    # which raised the L's 33 660-DOF rung's peak from 1.3 to 2.2 GB; docs/resources.md)
    return solve, "superlu", int(lu.nnz)
