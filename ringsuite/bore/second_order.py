"""The installed ring to second order: its twist with the installed pre-stress.

The installed ring carries the bending pre-stress of its closing (up to ~770 MPa). A
section turned by φ about the tangent meets it at second order: the moment's −M φ²/(2R)
against the eversion stiffness E I_yy φ²/(2R²) (the closed ring's twist is the linear one
over 1 − M R/(E I_yy)), the shear forces' work through the twist of a turning section, the
hoop force and the loads' own stiffness. The second-order state solves

    (K + K_σ) x + B_Aᵀ λ + M R₄ μ = f,   B_A x − C_AA λ = b₀_A,   (M R₄)ᵀ x = 0

on the linear solve's contact (its active multipliers A; C the elastic liner's compliance),
with K_σ = :func:`ringsuite.bore.modes.prestress_stiffness` of the linear state (the
in-bore modes' pre-stress, with their liner load: by default the liner's patch on the face,
judged on the face as it turns) and the rotation about the bore axis, the axial translation and
the two tilts held mass-orthogonally (the groove holds the mean plane; its reaction is μ).
One linear step is exact to the order kept (docs/bore.md, "The second-order twist").

Stability: the state exists while K + K_σ is positive definite on the contact's
constraints, i.e. while the installed pre-stress is below the ring's first eversion (or
buckling) load: the load factor Λ at which K + S + Λ K_σ (S the liner's springs) becomes
singular there must exceed 1 (:func:`eversion_load_factor`, the symmetric-definite pencil
−K_σ x = μ (K + S) x by Lanczos); Λ is reported, a ring with Λ ≤ 1 refused. Every saddle
solve is Jacobi-scaled (:func:`_kkt`): K's diagonal spans 26 decades, and the unscaled LU's
round-off had made Λ depend on the BLAS's threads (2.96 and 2.77 for one ring whose dense
reference is 2.60). Measured numbers and what was tried: docs/bore.md, "Stability".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.bore.face import DEFAULT_LINER_LOAD
from ringsuite.errors import RingsuiteError


@dataclass(frozen=True)
class KKT:
    """The saddle matrix [K, Cᵀ; C, −B] (CSC) and the SuperLU of its Jacobi-scaled form.

    Attributes
    ----------
    matrix : scipy.sparse.csc_matrix
        The unscaled matrix (the refinement's residuals are taken on it).
    lu : scipy.sparse.linalg.SuperLU
        The LU of diag(d) · matrix · diag(d).
    scale : numpy.ndarray
        d: 1/√K_ii on the DOFs, 1/‖(C diag(d))_i‖ on the constraint rows.

    The beam's K has diagonal entries from 3e-18 to 9e8 (SI: the quintic's second-derivative
    DOFs of the warping and shear fields against the displacements): unscaled, one solve
    was off by 2e-4…6e-4 in the energy norm (its residual 1e-15 relative) and by
    its own size in the Euclidean norm, with bits that change with the BLAS's threads;
    scaled, by 1e-10…2e-9 (docs/bore.md, "Stability").
    """

    matrix: sp.csc_matrix
    lu: spla.SuperLU
    scale: np.ndarray

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """matrix⁻¹ rhs (one or more columns), without refinement."""
        d = self.scale if rhs.ndim == 1 else self.scale[:, None]
        return d * self.lu.solve(d * rhs)


def _kkt(K: sp.spmatrix, rows: sp.spmatrix, block: sp.spmatrix | None) -> KKT:
    """:class:`KKT` of [K, Cᵀ; C, −B] (C = ``rows``, B = ``block``), scaled by K's diagonal."""
    A = sp.bmat([[K, rows.T], [rows, None if block is None else -block]], format="csc")
    dk = _inverse_root(np.abs(K.diagonal()))
    rs = sp.csr_matrix(rows) @ sp.diags(dk)
    dr = _inverse_root(np.asarray(rs.multiply(rs).sum(axis=1)).ravel())
    d = np.r_[dk, dr]
    As = A.copy()
    As.data *= d[As.indices] * np.repeat(d, np.diff(As.indptr))        # diag(d) A diag(d)
    # symmetric mode (an ordering of A + Aᵀ, diagonal pivots unless < 1e-6 of their
    # column): 3.5 ms and 1.5e5 nonzeros on the bench ring against SuperLU's default
    # 29 ms and 1.8e6; checked by one solve's residual, else the default's pivoting
    lu = spla.splu(As, diag_pivot_thresh=1e-6, options={"SymmetricMode": True})
    probe = np.cos(np.arange(As.shape[0], dtype=float))
    x = lu.solve(probe)
    if not np.linalg.norm(As @ x - probe) <= 1e-12 * np.linalg.norm(abs(As) @ abs(x)):
        lu = spla.splu(As)
    return KKT(A, lu, d)


def _inverse_root(a: np.ndarray) -> np.ndarray:
    """1/√a, and 1 where a is 0 (a DOF or row the scaling cannot measure)."""
    return 1.0 / np.sqrt(np.where(a > 0.0, a, 1.0))


def constrained_solve(K: sp.spmatrix, rows: sp.spmatrix, block: sp.spmatrix | None,
                      f: np.ndarray, c: np.ndarray, factored: KKT | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """x and the multipliers μ of

        [K  Cᵀ] [x]   [f]
        [C  −B] [μ] = [c]      (C = ``rows``, B = ``block``: positive semi-definite, or None)

    by the scaled SuperLU of :func:`_kkt` and two steps of iterative refinement on the
    system's own residual (``factored``: the :class:`KKT`, when made before)."""
    kkt = factored or _kkt(K, rows, block)
    rhs = np.r_[f, c]
    z = kkt.solve(rhs)
    for _ in range(2):
        z += kkt.solve(rhs - kkt.matrix @ z)
    n = K.shape[0]
    return z[:n], z[n:]


def liner_springs(liner: tuple[sp.spmatrix, np.ndarray] | None):
    """X ↦ S X, S = Bᵀ C⁺ B the elastic liner's springs (``liner``: its active rows B and
    their compliance C; None: a rigid liner, S = 0). Where C is singular (the tips' rigid
    contacts) B x = C λ holds B x in C's range, and there the springs act (the rest of B x
    is held at zero by the saddle solve)."""
    if liner is None:
        return np.zeros_like
    B, C = liner
    Cinv = np.linalg.pinv(np.asarray(C, dtype=float), hermitian=True)
    return lambda X: B.T @ (Cinv @ (B @ X))


def _largest_ritz(op, mprod, v0: np.ndarray, steps: int, tol: float,
                  check: int = 4) -> tuple[float, float, np.ndarray]:
    """(θ, r, y): the largest Ritz value of the operator ``op``, self-adjoint in the inner
    product of ``mprod`` (positive definite on the space ``op`` maps into, which holds
    ``v0``), by Lanczos with full reorthogonalisation, the Rayleigh–Ritz of the pencil on
    the basis; r = ‖op y − θ y‖_M its residual (an eigenvalue lies within r of θ), y its
    vector. Stops when r ≤ ``tol`` × the Ritz values' spread, or after ``steps``."""
    n = v0.size
    V, AV, MV = (np.empty((n, steps)) for _ in range(3))
    v, Mv = v0, mprod(v0)
    first = math.sqrt(max(float(v @ Mv), 0.0))
    j = 0                                                 # the basis' size
    while j < steps:
        norm = math.sqrt(max(float(v @ Mv), 0.0))
        if not norm > 1e-14 * first:                      # an invariant subspace
            break
        V[:, j], MV[:, j] = v / norm, Mv / norm
        AV[:, j] = op(V[:, j])
        w = AV[:, j].copy()
        for _ in range(2):                                # full reorthogonalisation
            w -= V[:, :j + 1] @ (MV[:, :j + 1].T @ w)
        v, Mv = w, mprod(w)
        j += 1
        if j % check == 0 and j < steps:
            theta, r, _ = _ritz(V[:, :j], AV[:, :j], MV[:, :j], mprod)
            if r <= tol * max(abs(theta), 1e-300):
                break
    return _ritz(V[:, :j], AV[:, :j], MV[:, :j], mprod)


def _ritz(V, AV, MV, mprod):
    """The largest Ritz pair on the M-orthonormal basis V (AV = op V) and its residual."""
    G = MV.T @ AV
    t, s = np.linalg.eigh(0.5 * (G + G.T))
    y, Ay = V @ s[:, -1], AV @ s[:, -1]
    d = Ay - t[-1] * y
    return float(t[-1]), math.sqrt(max(float(d @ mprod(d)), 0.0)), y


def eversion_load_factor(K: sp.spmatrix, Ks: sp.spmatrix, rows: sp.spmatrix,
                         block: sp.spmatrix | None, start: np.ndarray | None = None,
                         factored: KKT | None = None,
                         liner: tuple[sp.spmatrix, np.ndarray] | None = None,
                         steps: int = 80, tol: float = 1e-8) -> float:
    """Λ [-]: the least factor on the pre-stress at which K + S + Λ K_σ (K_σ = ``Ks``, S the
    elastic liner's springs, :func:`liner_springs`) is singular on the constraints
    (``rows``, ``block`` as :func:`constrained_solve`): the first eversion (or out-of-plane
    buckling) load over the installed one; < 1 when the installed ring has passed it; inf
    when the pre-stress stiffens every mode.

    Λ = 1/μ_max of the symmetric-definite pencil −K_σ x = μ (K + S) x on the constraints:
    K + S is positive definite there whatever the pre-stress (the elastic ring held
    against its rigid motions), so this is Lanczos on x ↦ (K + S)_c⁻¹ (−K_σ) x in the
    (K + S) inner product, for which it is self-adjoint (:func:`_largest_ritz`, at most
    ``steps`` solves, to ``tol``). The largest μ is the least Λ even past the first
    critical load (μ > 1 there, however far), so a ring with Λ ≤ 1 cannot hide behind a
    stable mode. (K + S)_c⁻¹ is the saddle solve of K with the liner's compliance on its
    rows (``factored``: the :class:`KKT` of K from :func:`_kkt`; S is what it carries),
    Jacobi-scaled: unscaled, its round-off had made Λ depend on the BLAS's threads. The
    start (``start``, or a fixed random vector) has a share of every mode: the installed
    displacement alone is symmetric, a closed ring's axisymmetric, and its Krylov space
    misses the eversion modes. Where a μ_max ≪ the spectrum's spread is not resolved in
    ``steps`` (a closed ring under gas, Λ ≈ 2e6), Λ = 1/(μ + r), μ the Ritz vector's
    quotient and r its residual: docs/bore.md, "Stability".
    """
    n, m = K.shape[0], rows.shape[0]
    kkt = factored or _kkt(K, rows, block)
    springs = liner_springs(liner)

    def solve(v: np.ndarray) -> np.ndarray:
        return kkt.solve(np.r_[v, np.zeros(m)])[:n]

    def stiffness(v: np.ndarray) -> np.ndarray:
        return K @ v + springs(v)

    v0 = np.random.default_rng(0).standard_normal(n) if start is None else start
    theta, r, y = _largest_ritz(lambda v: solve(-(Ks @ v)), stiffness,
                                solve(stiffness(np.asarray(v0, dtype=float))), steps, tol)
    # μ as the Rayleigh quotient of the Ritz vector put back on the constraints by
    # (K + S)_c⁻¹ (K + S): that drops any round-off along the held rigid motions, which
    # K + S does not see and K_σ does (a quotient of a vector on them is ≤ μ_max)
    y = solve(stiffness(y))
    mu = -float(y @ (Ks @ y)) / float(y @ stiffness(y))
    if r > tol * abs(theta):
        mu += r
    return 1.0 / mu if mu > 0.0 else math.inf


@dataclass(frozen=True)
class SecondOrderSystem:
    """The second-order state's matrices on one contact (SI per DOF).

    Attributes
    ----------
    K, Ks, K2 : scipy.sparse.csr_matrix
        The beam's stiffness (with the groove's support when given), the installed
        pre-stress's K_σ and K + K_σ.
    rows : scipy.sparse.csr_matrix
        The constraints: the active contact rows B_A, then the held rigid motions (M R)ᵀ.
    block : scipy.sparse.csr_matrix or None
        The constraints' compliance (the liner's C_AA, zero on the held rows); None on a
        rigid liner.
    liner : tuple or None
        (B_A, C_AA) of an elastic liner (:func:`liner_springs`), None on a rigid one.
    active : numpy.ndarray
        Indices of the active multipliers.
    """

    K: sp.csr_matrix
    Ks: sp.csr_matrix
    K2: sp.csr_matrix
    rows: sp.csr_matrix
    block: sp.csr_matrix | None
    liner: tuple | None
    active: np.ndarray


def second_order_system(inst, installed, active: np.ndarray, compliance: np.ndarray | None,
                        groove_stiffness: float = 0.0,
                        liner_load: str = DEFAULT_LINER_LOAD,
                        twist: tuple[np.ndarray, np.ndarray] | None = None
                        ) -> SecondOrderSystem:
    """:class:`SecondOrderSystem` of ``installed`` on the contact ``active`` (arguments as
    :func:`second_order_displacement`; ``twist``: the face's turn where the liner's patch is
    judged, :func:`ringsuite.bore.modes.prestress_stiffness`)."""
    from ringsuite.bore.modes import groove_support, prestress_stiffness

    ia = np.flatnonzero(active)
    B = sp.csr_matrix(inst.mult.B)[ia]
    held = inst.MR4 if groove_stiffness == 0.0 else inst.MR4[:, :1]
    rows = sp.vstack([B, sp.csr_matrix(held.T)]).tocsr()
    h = held.shape[1]
    block = liner = None
    if compliance is not None:
        CA = compliance[np.ix_(ia, ia)]
        block = sp.block_diag([sp.csr_matrix(CA), sp.csr_matrix((h, h))]).tocsr()
        liner = (B, CA)
    K = inst.ref.model.K.tocsr()
    if groove_stiffness > 0.0:
        K = (K + groove_support(inst, groove_stiffness)).tocsr()
    Ks = prestress_stiffness(inst, installed, liner=liner_load, twist=twist).tocsr()
    return SecondOrderSystem(K, Ks, (K + Ks).tocsr(), rows, block, liner, ia)


def second_order_displacement(inst, installed, active: np.ndarray, f: np.ndarray,
                              b0: np.ndarray, compliance: np.ndarray | None,
                              groove_stiffness: float = 0.0,
                              liner_load: str = DEFAULT_LINER_LOAD
                              ) -> tuple[np.ndarray, float]:
    """x₂ [m, rad per DOF] and the eversion load factor Λ (:func:`eversion_load_factor`,
    > 1): the installed state with K + K_σ(installed) on the contact
    ``active`` of the linear solve (``f`` the loads, ``b0`` the weighted initial gaps,
    ``compliance`` the elastic liner's, None on a rigid one; :meth:`Installation.solve`);
    ``groove_stiffness`` [N/m²] the groove's axial support (0: the groove holds the mean
    plane; else it is a spring on the flank and only the rotation about the axis is held,
    as in the in-bore modes); ``liner_load`` the in-bore modes' liner load
    (:func:`ringsuite.bore.modes.prestress_stiffness`). With ``"patch"`` the patch is judged
    on the face as it turns: from the flush face, each pass's twist says where the face keeps
    its patch, until that no longer changes (:data:`PATCH_PASSES`).

    Raises
    ------
    RingsuiteError
        When the installed pre-stress has passed the ring's first eversion (or buckling)
        load: K + K_σ is not positive definite on the contact.
    """
    twist = None
    if liner_load == "patch":               # the patch judged on the face as it turns
        flush = (np.zeros(inst.mult.quad_s.size), np.zeros(2))
        twist, held = flush, _patch_held(inst, installed, flush)
    for _ in range(PATCH_PASSES):
        sy = second_order_system(inst, installed, active, compliance, groove_stiffness,
                                 liner_load, twist)
        load_factor = eversion_load_factor(sy.K, sy.Ks, sy.rows, sy.block, liner=sy.liner)
        if not load_factor > 1.0:
            raise RingsuiteError(
                f"the installed ring is unstable in the bore: its installed pre-stress (the "
                f"closing moments, the hoop force) is {1.0 / load_factor:.3g} times its first "
                f"eversion (or out-of-plane buckling) load (K + K_sigma on its contact is not "
                f"positive definite), so it has no second-order twist; give the groove's "
                f"axial support (--groove-stiffness of bore and modes --in-bore, study key "
                f"groove_stiffness), a lower tangential force (a smaller free gap) or a "
                f"section stiffer against eversion (larger I_yy)")
        c = np.r_[b0[sy.active], np.zeros(sy.rows.shape[0] - sy.active.size)]
        x, _ = constrained_solve(sy.K2, sy.rows, sy.block, f, c)
        if twist is None:
            break
        twist = _face_twist(inst, x)
        now = _patch_held(inst, installed, twist)
        if all(np.array_equal(a, b) for a, b in zip(now, held, strict=True)):
            break
        held = now
    return x, load_factor


#: Passes of the second-order solve at most that judge the liner's patch on the face's turn
#: (docs/bore.md, "The liner's patch in the statics"): one and a check where nothing lifts;
#: past them the last pass's state is taken.
PATCH_PASSES = 8


def _face_twist(inst, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """φ [rad] of ``x`` at the contact quadrature points and at the two tips."""
    from ringsuite.bore.prestress import point_motion

    ref = inst.ref
    ends = np.array([0.0, ref.model.ring.length])
    return (point_motion(ref, inst.mult.quad_s, 0.0, 0.0, 0).phi @ x,
            point_motion(ref, ends, 0.0, 0.0, 0).phi @ x)


def _patch_held(inst, installed, twist) -> tuple[np.ndarray, np.ndarray]:
    """Where the liner's patch holds the turned face (its K_t and the tips' P ρ > 0)."""
    from ringsuite.bore.modes import liner_patch

    Kt, tips = liner_patch(inst, installed, twist=twist)
    return Kt > 0.0, tips > 0.0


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


__all__ = ["KKT", "SecondOrderSystem", "constrained_solve", "dead_load_displacement",
           "eversion_load_factor", "liner_springs", "second_order_displacement",
           "second_order_system"]
