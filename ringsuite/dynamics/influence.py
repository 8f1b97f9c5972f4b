"""Influence vector of a clamp translation: the free DOFs' rigid-body displacement.

For a structure clamped at some DOFs, a unit translation of the clamp moves the
clamped DOFs by ``e`` and, statically, the free DOFs by ``r = −K_ff⁻¹ K_fc e``. In the
relative coordinates of :mod:`ringsuite.dynamics.base_excitation` this is only valid
when ``[r; e]`` is a zero-energy motion of the unconstrained structure, which
:func:`influence_vector` checks.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from ringsuite.errors import RingsuiteError


def influence_vector(K_full, fixed_dofs, fixed_motion=None, M_full=None, rtol=1e-8):
    """Influence vector of a clamp translation, checked to be a rigid-body motion.

    Parameters
    ----------
    K_full : (n, n) array or sparse matrix
        Stiffness of the *unconstrained* structure (clamp DOFs included).
    fixed_dofs : sequence of int
        Indices of the clamped DOFs.
    fixed_motion : array_like, optional
        Displacement of the clamped DOFs for a unit clamp translation (default: all ones,
        i.e. every clamped DOF moves along with the translation).
    M_full : (n, n) array or sparse matrix, optional
        Mass of the unconstrained structure; if given, the effective load vector
        ``M_ff r + M_fc e`` is returned too (it differs from ``M_ff r`` for consistent mass).
    rtol : float
        Tolerance of the rigid-body check ``‖K_full [r; e]‖ ≤ rtol ‖K_full‖ ‖[r; e]‖``.

    Returns
    -------
    r : ndarray, shape (n_free,)
        ``r = −K_ff⁻¹ K_fc e`` on the free DOFs (in increasing index order).
    load : ndarray, shape (n_free,), only if ``M_full`` is given.

    Raises
    ------
    RingsuiteError
        If the clamp motion is not a zero-energy (rigid-body) motion of the structure,
        i.e. ``K_full [r; e] ≠ 0``: then the relative-coordinate formulation is invalid.
    """
    K = scipy.sparse.csr_matrix(K_full) if scipy.sparse.issparse(K_full) else np.asarray(K_full)
    n = K.shape[0]
    fixed = np.unique(np.asarray(fixed_dofs, dtype=int))
    if fixed.size == 0 or fixed.min() < 0 or fixed.max() >= n:
        raise RingsuiteError(f"fixed_dofs must be indices in 0..{n - 1}")
    free = np.setdiff1d(np.arange(n), fixed)
    e = np.ones(fixed.size) if fixed_motion is None else np.asarray(fixed_motion, float)
    if e.shape != (fixed.size,):
        raise RingsuiteError(f"fixed_motion must have {fixed.size} entries, got {e.shape}")
    if scipy.sparse.issparse(K):
        Kff = K[free][:, free].tocsc()
        Kfc = K[free][:, fixed]
        r = -scipy.sparse.linalg.spsolve(Kff, Kfc @ e)
        knorm = scipy.sparse.linalg.norm(K, 1)
    else:
        r = -np.linalg.solve(K[np.ix_(free, free)], K[np.ix_(free, fixed)] @ e)
        knorm = np.linalg.norm(K, 1)
    full = np.zeros(n)
    full[free], full[fixed] = r, e
    residual = np.linalg.norm(K @ full, 1)
    if residual > rtol * knorm * np.linalg.norm(full, 1):
        raise RingsuiteError(
            "the clamp motion is not a rigid-body motion of the structure: "
            f"|K [r; e]| = {residual:.3e} vs |K||[r; e]| = {knorm * np.linalg.norm(full, 1):.3e}"
            " (check fixed_dofs / fixed_motion; relative coordinates need K r_full = 0)")
    if M_full is None:
        return r
    Mm = M_full.tocsr() if scipy.sparse.issparse(M_full) else np.asarray(M_full)
    load = (Mm @ full)[free]
    return r, load
