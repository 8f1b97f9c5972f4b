"""The unilateral contact as the complementarity problem it is.

Unknowns: the multipliers λ ≥ 0 (line-load coefficients and tip forces) and the rigid
in-plane translation t of the ring (free). With the compliance H (weighted gaps per unit
multiplier; the liner's own compliance added), the gaps are

    g = H λ + b − Q t ≥ 0,     λ ≥ 0,     λ·g = 0,     Qᵀ λ = e

(the last: the contact forces balance the load along the two translations). On an active
set A (g_A = 0, λ outside A = 0) that is one symmetric linear system. The set is found by
the primal–dual active-set method (block principal pivoting, Júdice & Pires 1994: swap
every infeasible index at once). No penalty, no tolerance to tune: the answer is exact for
the discrete problem (up to round-off, :data:`ROUND_OFF`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from ringsuite.errors import RingsuiteError

#: Swaps allowed in all (a safeguard; Murty's rule terminates long before on these sizes).
MAX_SWAPS = 500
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
    """

    lam: np.ndarray
    gap: np.ndarray
    translation: np.ndarray
    swaps: int


def _solve_active(H, b, Q, e, act):
    ia = np.flatnonzero(act)
    k = Q.shape[1]
    S = np.block([[H[np.ix_(ia, ia)], -Q[ia]], [Q[ia].T, np.zeros((k, k))]])
    rhs = np.r_[-b[ia], e]
    try:
        with warnings.catch_warnings():   # expected (the compliance's condition); polished
            warnings.simplefilter("ignore", la.LinAlgWarning)
            z = la.solve(S, rhs, check_finite=False)
    except la.LinAlgError:
        z = np.linalg.lstsq(S, rhs, rcond=None)[0]
    lam = np.zeros(b.size)
    lam[ia] = z[:-k]
    t = z[-k:]
    return lam, H @ lam + b - Q @ t, t


def _infeasible(act, lam, g, b, scale):
    """Indices that break complementarity beyond round-off (:data:`ROUND_OFF` of the
    largest multiplier or weighted gap, both in the units of g/√diag H = λ √diag H)."""
    tol_g = ROUND_OFF * np.abs(b / scale).max(initial=0.0)
    tol_l = ROUND_OFF * np.abs(lam * scale).max(initial=0.0)
    return np.flatnonzero(np.where(act, lam * scale < -tol_l, g / scale < -tol_g))


def solve_contact(H: np.ndarray, b: np.ndarray, Q: np.ndarray, e: np.ndarray,
                  active: np.ndarray | None = None, polish=None) -> ContactSolution:
    """Solve the mixed LCP above; ``active`` is the starting set (default: all in contact).

    Primal–dual active-set (block principal pivoting): every infeasible index is swapped at
    once until none is. ``polish(active) -> (lam, g, t)``, optional, re-solves the final
    set more accurately (the installed ring's sparse primal system: the compliance H loses
    digits to its condition, ~1e13 on the paper ring).

    Raises
    ------
    RingsuiteError
        If no active set is found within :data:`MAX_SWAPS` pivots (reported, not seen in
        the tests).
    """
    act = np.ones(b.size, bool) if active is None else np.asarray(active, bool).copy()
    scale = np.sqrt(np.maximum(np.diag(H), 1e-300))
    for swaps in range(MAX_SWAPS):
        lam, g, t = _solve_active(H, b, Q, e, act)
        bad = _infeasible(act, lam, g, b, scale)
        if bad.size == 0:
            if polish is not None:
                lam, g, t = polish(act)
            return ContactSolution(np.where(act, np.maximum(lam, 0.0), 0.0),
                                   np.where(act, 0.0, g), t, swaps)
        act[bad] = ~act[bad]
    raise RingsuiteError(f"the contact problem found no active set in {MAX_SWAPS} pivots")
