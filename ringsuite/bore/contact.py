"""The unilateral contact as the complementarity problem it is.

Unknowns: the multipliers λ ≥ 0 (line-load coefficients and tip forces) and the rigid
in-plane translation t of the ring (free). With the compliance H (weighted gaps per unit
multiplier; the liner's own compliance added), the gaps are

    g = H λ + b − Q t ≥ 0,     λ ≥ 0,     λ·g = 0,     Qᵀ λ = e

(the last: the contact forces balance the load along the two translations). On an active
set A (g_A = 0, λ outside A = 0) that is one symmetric linear system. The set is found by
the primal–dual active-set method (block principal pivoting, Júdice & Pires 1994: swap
every infeasible index at once). No penalty, no tolerance to tune: the answer is exact for
the discrete problem (up to round-off, :data:`ROUND_OFF`). Murty's single-swap safeguard
was tried and made things worse here (hundreds to thousands of swaps, or none found, where
the block swaps converge in 34–42 on the default multipliers): the cycles seen came from
too fine a multiplier grid (mortar.py), not from the pivoting rule.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from ringsuite.errors import RingsuiteError

#: Block swaps before the pivoting is taken to cycle (the cold circular ring needs 42).
MAX_SWAPS = 200
#: Relative size of a violation that is round-off (the compliance's condition is ~1e13).
ROUND_OFF = 1e-9


@dataclass(frozen=True)
class ContactSolution:
    """A solution of the mixed complementarity problem.

    Attributes
    ----------
    lam : numpy.ndarray
        Multipliers (≥ 0) [N/m for the line load's coefficients, N for tip forces].
    gap : numpy.ndarray
        Weighted gaps (≥ 0) [m², m for tip points].
    translation : numpy.ndarray
        Rigid in-plane translation amplitudes of the ring [m].
    swaps : int
        Principal pivots taken.
    polished : bool
        False when the answer is the interior point's (the pivoting cycled from both
        starts): the caller recovers the displacement from λ and t.
    """

    lam: np.ndarray
    gap: np.ndarray
    translation: np.ndarray
    swaps: int
    polished: bool = True


def _bordered(H, Q):
    """[[H, −Q], [Qᵀ, 0]]: the active-set systems are its principal submatrices."""
    k = Q.shape[1]
    return np.block([[H, -Q], [Q.T, np.zeros((k, k))]])


def _solve_active(H, b, Q, e, act, S=None):
    """λ, g, t on the active set ``act`` (``S``: :func:`_bordered`, built once per solve)."""
    ia = np.flatnonzero(act)
    k = Q.shape[1]
    S = _bordered(H, Q) if S is None else S
    idx = np.r_[ia, b.size + np.arange(k)]
    rhs = np.r_[-b[ia], e]
    z, info = _gesv(S[np.ix_(idx, idx)], rhs)
    if info != 0:                     # singular (ill-conditioning is expected; polished)
        z = np.linalg.lstsq(S[np.ix_(idx, idx)], rhs, rcond=None)[0]
    lam = np.zeros(b.size)
    lam[ia] = z[:-k]
    t = z[-k:]
    return lam, H @ lam + b - Q @ t, t


def _gesv(A, rhs):
    """LAPACK's dgesv (LU with partial pivoting) without scipy.linalg.solve's checks."""
    _, _, z, info = la.lapack.dgesv(A, rhs, overwrite_a=True, overwrite_b=True)
    return z, info


def _infeasible(act, lam, g, b, scale):
    """Indices that break complementarity beyond round-off (:data:`ROUND_OFF` of the
    largest multiplier or weighted gap, both in the units of g/√diag H = λ √diag H)."""
    tol_g = ROUND_OFF * np.abs(b / scale).max(initial=0.0)
    tol_l = ROUND_OFF * np.abs(lam * scale).max(initial=0.0)
    return np.flatnonzero(np.where(act, lam * scale < -tol_l, g / scale < -tol_g))


def _pivot(H, b, Q, e, act, scale, limit):
    """Block pivoting from ``act``: (the feasible active set, swaps) or None if it cycles."""
    act = act.copy()
    S = _bordered(H, Q)
    for swaps in range(limit):
        lam, g, _ = _solve_active(H, b, Q, e, act, S)
        bad = _infeasible(act, lam, g, b, scale)
        if bad.size == 0:
            return act, swaps
        act[bad] = ~act[bad]
    return None


def _interior_point(H, b, Q, e, scale):
    """(λ, t) of the QP min ½ λᵀHλ + bᵀλ, Qᵀλ = e, λ ≥ 0 by Clarabel's interior point
    method on the unit-diagonal scaling of H; λ below 1e-6 of the largest set to 0."""
    try:
        import clarabel
    except ImportError:
        raise RingsuiteError(f"the contact problem found no active set in {MAX_SWAPS} pivots "
                             "(install clarabel for the interior-point fallback)") from None
    import scipy.sparse as sp

    d = 1.0 / scale
    Hs = d[:, None] * H * d[None, :]
    Qs = Q * d[:, None]
    row = np.linalg.norm(Qs, axis=0)
    A = sp.vstack([sp.csc_matrix((Qs / row).T), -sp.identity(b.size)]).tocsc()
    rhs = np.r_[e / row, np.zeros(b.size)]
    cones = [clarabel.ZeroConeT(Q.shape[1]), clarabel.NonnegativeConeT(b.size)]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    sol = clarabel.DefaultSolver(sp.triu(sp.csc_matrix(Hs)).tocsc(), b * d, A, rhs, cones,
                                 settings).solve()
    mu = np.asarray(sol.x)
    lam = np.where(mu > 1e-6 * np.abs(mu).max(initial=0.0), mu, 0.0) * d
    # the equality's multipliers are the translations (Clarabel: z of the zero cone)
    t = -np.asarray(sol.z)[:Q.shape[1]] / row
    return lam, t


def solve_contact(H: np.ndarray, b: np.ndarray, Q: np.ndarray, e: np.ndarray,
                  active: np.ndarray | None = None, polish=None) -> ContactSolution:
    """Solve the mixed LCP above; ``active`` is the starting set (default: all in contact).

    Primal–dual active-set (block principal pivoting): every infeasible index is swapped at
    once until none is. When that cycles (:data:`MAX_SWAPS` swaps), Clarabel's interior point
    method (a convex QP solver from PyPI) gives an approximate active set and the pivoting
    restarts from it. ``polish(active) -> (lam, g, t)``, optional, re-solves the final set
    more accurately (the installed ring's sparse primal system: the compliance H loses
    digits to its condition, ~1e13 on the paper ring).

    Raises
    ------
    RingsuiteError
        If neither start reaches a feasible active set (not seen in the tests).
    """
    act = np.ones(b.size, bool) if active is None else np.asarray(active, bool).copy()
    scale = np.sqrt(np.maximum(np.diag(H), 1e-300))
    found, total = _pivot(H, b, Q, e, act, scale, MAX_SWAPS), 0
    if found is None:               # cycled: an interior-point guess, then pivot again
        total = MAX_SWAPS
        lam, _ = _interior_point(H, b, Q, e, scale)
        found = _pivot(H, b, Q, e, lam > 0.0, scale, MAX_SWAPS)
    if found is None:               # still cycling: the interior point's own answer
        lam, t = _interior_point(H, b, Q, e, scale)
        return ContactSolution(lam, H @ lam + b - Q @ t, t, 2 * MAX_SWAPS, polished=False)
    act, swaps = found
    lam, g, t = polish(act) if polish is not None else _solve_active(H, b, Q, e, act)
    return ContactSolution(np.where(act, np.maximum(lam, 0.0), 0.0), np.where(act, 0.0, g), t,
                           total + swaps)
