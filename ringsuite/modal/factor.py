"""The factorisations of K − σM the one eigensolver uses (:mod:`ringsuite.modal.solve`).

CHOLMOD's supernodal Cholesky (``scikit-sparse``, optional), rslab's supernodal LDLᵀ
(``rslab``, a dependency) and SuperLU's LU (SciPy), tried in that order by ``"auto"``
(the choice and its measurements: :mod:`ringsuite.modal.solve` and docs/solid_fea.md).
:func:`factorize` takes the lower triangle of A = K − σM in CSC and returns a solve
x = A⁻¹ b, the name of the factorisation that ran and its factor's size.
"""

from __future__ import annotations

import os

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.errors import RingsuiteError
from ringsuite.modal.storage import full_from_lower, permuted_lower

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


def _cholmod_factor(held: list, insist: bool):
    """CHOLMOD's Cholesky of the lower triangle ``held[0]``: (solve, None), or (None, the
    permuted matrix) when CHOLMOD is missing or finds it not positive definite (``insist``:
    a :class:`RingsuiteError` instead). See :func:`_factorize`."""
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


def _ldlt_factor(held: list, insist: bool):
    """rslab's supernodal LDLᵀ (Bunch–Kaufman pivoting: indefinite A too, METIS ordering)
    of the lower triangle ``held[0]``: (solve, factor entries), or None (A left in
    ``held``) when rslab is missing and not ``insist``-ed on.

    The analysis copies A's pattern, so A's index arrays are released before the
    numeric factorisation, which reads the values alone (A is a sorted lower triangle in
    CSC: the order rslab's analysis keeps). A singular A (a zero pivot) is an error:
    SuperLU would find it singular too.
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
    try:
        sym = _ldlt_analysis(rslab, A)
        del A  # its index arrays go before the numeric factorisation (-83 MB on the L's
        # 72k-DOF rung: peak 1 783 -> 1 700 MB, docs/solid_fea.md)
        F = sym.factor(data)
    except RuntimeError as exc:  # a numerically zero pivot
        raise RingsuiteError(f"K - sigma M is singular (rslab's LDLt: {exc}); is M positive "
                             "definite?") from None
    return F.solve, int(F.factor_nnz)


def factorize(held: list, factorization: str):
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
    """
    perm = None
    if factorization == "auto" and (held[0].shape[0] < CHOLMOD_MIN_DOF
                                    or _cholmod_fork_unsafe()):
        factorization = "superlu"
    if factorization in ("auto", "cholmod"):
        solve, A, perm = _cholmod_factor(held, factorization == "cholmod")
        if solve is not None:
            return solve, "cholmod", None
        held.append(A)  # (CHOLMOD missing, or A(p, p) not positive definite)
        del A
    if factorization in ("auto", "ldlt"):
        done = _ldlt_factor(held, factorization == "ldlt")
        if done is not None:
            solve, entries = done
            return (solve if perm is None else _permuted_solve(solve, perm)), "ldlt", entries
    full = full_from_lower(held.pop())  # SuperLU's LU reads the whole matrix
    lu = spla.splu(full)
    del full
    solve = lu.solve if perm is None else _permuted_solve(lu.solve, perm)
    return solve, "superlu", int(lu.L.nnz + lu.U.nnz)
