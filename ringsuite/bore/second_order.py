"""The installed ring to second order: its twist with the installed pre-stress.

The installed ring carries the bending pre-stress of its closing (up to ~770 MPa). A
section turned by φ about the tangent meets it at second order: the moment's −M φ²/(2R)
against the eversion stiffness E I_yy φ²/(2R²) (the closed ring's twist is the linear one
over 1 − M R/(E I_yy)), the shear forces' work through the twist of a turning section, the
hoop force and the loads' own stiffness. The second-order state solves

    (K + K_σ) x + B_Aᵀ λ + M R₄ μ = f,   B_A x − C_AA λ = b₀_A,   (M R₄)ᵀ x = 0

on the linear solve's contact (its active multipliers A; C the elastic liner's compliance),
with K_σ = :func:`ringsuite.bore.modes.prestress_stiffness` of the linear state (the
in-bore modes' pre-stress) and the rotation about the bore axis, the axial translation and
the two tilts held mass-orthogonally (the groove holds the mean plane; its reaction is μ).
One linear step is exact to the order kept (docs/bore.md, "The second-order twist").

Stability: K + K_σ on the contact's constraints is positive definite exactly when the KKT
matrix has as many negative eigenvalues as constraint rows (Sylvester; the liner's
−C block and the held rows each add theirs). The LU's determinant gives that count's
parity: a pre-stress past the first eversion (or buckling) load flips it and is refused.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.errors import RingsuiteError


def _permutation_sign(p: np.ndarray) -> int:
    """+1 or −1: the parity of the permutation ``p`` (cycles of even length flip it)."""
    p = np.asarray(p)
    seen = np.zeros(p.size, dtype=bool)
    sign = 1
    for i in range(p.size):
        if seen[i]:
            continue
        j, n = i, 0
        while not seen[j]:
            seen[j], j, n = True, p[j], n + 1
        if n % 2 == 0:
            sign = -sign
    return sign


def constrained_solve(K: sp.spmatrix, rows: sp.spmatrix, block: sp.spmatrix | None,
                      f: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
    """x, the multipliers and whether K is positive definite on the constraints, of

        [K  Cᵀ] [x]   [f]
        [C  −B] [μ] = [c]      (C = ``rows``, B = ``block``: positive semi-definite, or None)

    by SuperLU. K is positive definite on C's null space (B = 0; with B > 0 on
    K + Cᵀ B⁻¹ C's) exactly when the matrix has ``rows.shape[0]`` negative eigenvalues;
    the determinant's sign gives that count's parity (the third value)."""
    m = rows.shape[0]
    lower = None if block is None else -block
    A = sp.bmat([[K, rows.T], [rows, lower]], format="csc")
    lu = spla.splu(A)
    z = lu.solve(np.r_[f, c])
    for _ in range(2):                     # iterative refinement on the system's residual
        z += lu.solve(np.r_[f, c] - A @ z)
    sign = np.prod(np.sign(lu.U.diagonal())) * _permutation_sign(lu.perm_r) * \
        _permutation_sign(lu.perm_c)
    n = K.shape[0]
    return z[:n], z[n:], bool(sign == (-1) ** m)


def second_order_displacement(inst, installed, active: np.ndarray, f: np.ndarray,
                              b0: np.ndarray, compliance: np.ndarray | None) -> np.ndarray:
    """x₂ [m, rad per DOF]: the installed state with K + K_σ(installed) on the contact
    ``active`` of the linear solve (``f`` the loads, ``b0`` the weighted initial gaps,
    ``compliance`` the elastic liner's, None on a rigid one; :meth:`Installation.solve`).

    Raises
    ------
    RingsuiteError
        When the installed pre-stress has passed the ring's first eversion (or buckling)
        load: K + K_σ is not positive definite on the contact.
    """
    from ringsuite.bore.modes import prestress_stiffness

    ia = np.flatnonzero(active)
    B = sp.csr_matrix(inst.mult.B)[ia]
    rows = sp.vstack([B, sp.csr_matrix(inst.MR4.T)]).tocsr()
    h = inst.MR4.shape[1]
    block = None
    if compliance is not None:
        block = sp.block_diag([sp.csr_matrix(compliance[np.ix_(ia, ia)]),
                               sp.csr_matrix((h, h))]).tocsr()
    K2 = (inst.ref.model.K + prestress_stiffness(inst, installed)).tocsr()
    x, _, stable = constrained_solve(K2, rows, block, f, np.r_[b0[ia], np.zeros(h)])
    if not stable:
        raise RingsuiteError(
            "the installed ring is unstable in its bore: its installed pre-stress (the "
            "closing moments, the hoop force) has passed its first eversion load (K + K_sigma "
            "on its contact is not positive definite), so it has no second-order twist; give "
            "a lower tangential force (a smaller free gap) or a section stiffer against "
            "eversion (larger I_yy)")
    return x


__all__ = ["constrained_solve", "second_order_displacement"]
