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

Stability: the state exists while K + K_σ is positive definite on the contact's
constraints, i.e. while the installed pre-stress is below the ring's first eversion (or
buckling) load: the load factor Λ at which K + Λ K_σ becomes singular there must exceed 1
(:func:`eversion_load_factor`); Λ is reported, a ring with Λ ≤ 1 refused.
(Tried first: the parity of the KKT matrix's negative eigenvalues, from its LU's
determinant, missed a designed bevel at Ft = 30 and 40 N, past two such loads; the pencil
K_c⁻¹ K_σ was erratic, K being near-singular in the warping and shear fields'
second-derivative DOFs; the in-bore modes' eigensolver on the constraints eliminated
reported 64 Hz for a bevel at Ft = 20 N whose second-order twist had turned sign, past
its first load: it seeks modes above a positive shift.)
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.errors import RingsuiteError


def _kkt(K: sp.spmatrix, rows: sp.spmatrix, block: sp.spmatrix | None):
    """[K, Cᵀ; C, −B] (CSC) and its SuperLU."""
    A = sp.bmat([[K, rows.T], [rows, None if block is None else -block]], format="csc")
    return A, spla.splu(A)


def constrained_solve(K: sp.spmatrix, rows: sp.spmatrix, block: sp.spmatrix | None,
                      f: np.ndarray, c: np.ndarray, factored=None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """x and the multipliers μ of

        [K  Cᵀ] [x]   [f]
        [C  −B] [μ] = [c]      (C = ``rows``, B = ``block``: positive semi-definite, or None)

    by SuperLU and two steps of iterative refinement on the system's own residual
    (``factored``: the matrix and its LU from :func:`_kkt`, when made before)."""
    A, lu = factored or _kkt(K, rows, block)
    rhs = np.r_[f, c]
    z = lu.solve(rhs)
    for _ in range(2):
        z += lu.solve(rhs - A @ z)
    n = K.shape[0]
    return z[:n], z[n:]


def eversion_load_factor(K: sp.spmatrix, K2: sp.spmatrix, rows: sp.spmatrix,
                         block: sp.spmatrix | None, start: np.ndarray, k: int = 4,
                         factored=None, liner: tuple[sp.spmatrix, np.ndarray] | None = None
                         ) -> float:
    """Λ [-]: the least factor on the pre-stress at which K + Λ K_σ (K_σ = K2 − K) is
    singular on the constraints (``rows``, ``block`` as :func:`constrained_solve`): the
    first eversion (or out-of-plane buckling) load over the installed one; ≤ 1 when the
    installed ring has passed it; inf when the pre-stress stiffens every mode.

    From the ``k`` largest |1/κ| of K2 x = κ K x (ARPACK on x ↦ K2_c⁻¹ K x, K2_c⁻¹ the
    constrained solve by the KKT matrix's LU, started from ``start``): a mode with κ → 0
    is near its critical load, κ < 0 past it, and Λ = 1/(1 − κ_min). K is only applied,
    never inverted: its near-null directions (the warping and shear fields'
    second-derivative DOFs at the tips, 1e-16 of its scale after Jacobi scaling) map to
    1/κ ≈ 0, out of the way; the pencil the other way round, K_c⁻¹ K_σ, was erratic on
    them. On an elastic liner (``liner``: the active contact rows B and their compliance C,
    the first rows of ``rows`` and block of ``block``) the KKT solve carries the liner's
    springs S = Bᵀ C⁻¹ B, and so must the other side: the pencil is (K2 + S, K + S), the
    load factor that of K + S + Λ K_σ (without S on the right, as before, the quotient
    of a mode that moves the liner came out low: a stable ring could be refused)."""
    n, m = K.shape[0], rows.shape[0]
    _, lu = factored or _kkt(K2, rows, block)
    if liner is not None:
        B, C = liner
        # C⁺: where C is singular B x = C λ holds B x in C's range, and there the springs
        # act (the rest of B x is held at zero by the KKT solve)
        Cinv = np.linalg.pinv(np.asarray(C, dtype=float), hermitian=True)

        def springs(X: np.ndarray) -> np.ndarray:
            return B.T @ (Cinv @ (B @ X))
    else:
        def springs(X: np.ndarray) -> np.ndarray:
            return np.zeros_like(X)

    def apply(v: np.ndarray) -> np.ndarray:
        return lu.solve(np.r_[K @ v + springs(v), np.zeros(m)])[:n]

    op = spla.LinearOperator((n, n), matvec=apply, dtype=float)
    v0 = apply(np.asarray(start, dtype=float) + 1e-3 * np.linspace(-1.0, 1.0, n))
    _, vec = spla.eigs(op, k=k, which="LM", v0=v0, ncv=max(2 * k + 1, 20), tol=1e-8,
                       maxiter=5000)
    # κ of each Ritz vector by its Rayleigh quotient xᵀ K2 x / xᵀ K x: the vectors lie on
    # the constraints (the operator's range), so a negative quotient is a certificate of
    # instability whatever ARPACK's own (slightly non-normal, round-off) eigenvalue says
    # (one such value, −1.59, came with a quotient of +0.2)
    X = np.column_stack([vec.real, vec.imag])
    X = X[:, np.linalg.norm(X, axis=0) > 0.0]
    SX = springs(X)
    kappa = float(np.min(np.einsum("ij,ij->j", X, K2 @ X + SX)
                         / np.einsum("ij,ij->j", X, K @ X + SX)))
    return 1.0 / (1.0 - kappa) if kappa < 1.0 else math.inf


def second_order_displacement(inst, installed, active: np.ndarray, f: np.ndarray,
                              b0: np.ndarray, compliance: np.ndarray | None,
                              groove_stiffness: float = 0.0) -> tuple[np.ndarray, float]:
    """x₂ [m, rad per DOF] and the eversion load factor Λ (:func:`eversion_load_factor`,
    > 1): the installed state with K + K_σ(installed) on the contact
    ``active`` of the linear solve (``f`` the loads, ``b0`` the weighted initial gaps,
    ``compliance`` the elastic liner's, None on a rigid one; :meth:`Installation.solve`);
    ``groove_stiffness`` [N/m²] the groove's axial support (0: the groove holds the mean
    plane; else it is a spring on the flank and only the rotation about the axis is held,
    as in the in-bore modes).

    Raises
    ------
    RingsuiteError
        When the installed pre-stress has passed the ring's first eversion (or buckling)
        load: K + K_σ is not positive definite on the contact.
    """
    from ringsuite.bore.modes import groove_support, prestress_stiffness

    ia = np.flatnonzero(active)
    B = sp.csr_matrix(inst.mult.B)[ia]
    held = inst.MR4 if groove_stiffness == 0.0 else inst.MR4[:, :1]
    rows = sp.vstack([B, sp.csr_matrix(held.T)]).tocsr()
    h = held.shape[1]
    block = None
    if compliance is not None:
        block = sp.block_diag([sp.csr_matrix(compliance[np.ix_(ia, ia)]),
                               sp.csr_matrix((h, h))]).tocsr()
    K = inst.ref.model.K.tocsr()
    if groove_stiffness > 0.0:
        K = (K + groove_support(inst, groove_stiffness)).tocsr()
    K2 = (K + prestress_stiffness(inst, installed)).tocsr()
    factored = _kkt(K2, rows, block)
    liner = None if compliance is None else (B, compliance[np.ix_(ia, ia)])
    load_factor = eversion_load_factor(K, K2, rows, block, installed.displacement,
                                       factored=factored, liner=liner)
    if not load_factor > 1.0:
        raise RingsuiteError(
            f"the installed ring is unstable in the bore: its installed pre-stress (the "
            f"closing moments, the hoop force) is {1.0 / load_factor:.3g} times its first "
            f"eversion (or out-of-plane buckling) load (K + K_sigma on its contact is not "
            f"positive definite), so it has no second-order twist; give the groove's axial "
            f"support (--groove-stiffness of bore and modes --in-bore, study key "
            f"groove_stiffness), a lower tangential force (a smaller free gap) or a section "
            f"stiffer against eversion (larger I_yy)")
    x, _ = constrained_solve(K2, rows, block, f, np.r_[b0[ia], np.zeros(h)], factored)
    return x, load_factor


def dead_load_displacement(inst, installed, prestress: bool = True) -> np.ndarray:
    """x [m, rad per DOF] of the installed loads held fixed: the linear state's contact
    forces as dead loads (fixed direction, at material points of the face: K x₀ of the
    linear state x₀), with K + K_σ (``liner="dead"``: no central-direction term, the load
    point twisting with the section) or K alone, the six rigid motions held
    mass-orthogonally: the problem the 3D solid check solves
    (:func:`ringsuite.bore.solid_check.prestressed_check`)."""
    from ringsuite.bore.modes import prestress_stiffness

    ref = inst.ref
    K = ref.model.K.tocsr()
    f = K @ installed.displacement
    if prestress:
        K = K + prestress_stiffness(inst, installed, liner="dead")
    R6 = np.column_stack(list(ref.rigid.values()))
    rows = sp.csr_matrix((ref.model.M @ R6).T)
    x, _ = constrained_solve(K.tocsr(), rows, None, f, np.zeros(R6.shape[1]))
    return x


__all__ = ["constrained_solve", "dead_load_displacement", "eversion_load_factor",
           "second_order_displacement"]
