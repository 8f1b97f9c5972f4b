"""The one eigensolver: K φ = ω² M φ for the beam, the solid and the sweep.

:func:`solve_eigenproblem` takes dense or sparse symmetric matrices (or, with the
two-level solver, K as products) and returns the lowest modes, a number of them or every
mode up to a cut-off frequency, mass-normalised (φᵀ M φ = 1), oriented by
:mod:`ringsuite.modal.signs`, with the rigid-body modes the caller expects split off and
checked (:data:`RIGID_RATIO`). Dense LAPACK up to :data:`DENSE_LIMIT` DOFs; above it
shift-invert Lanczos on one factorisation of K − σM (σ = −ω_s² < 0, the factorisations of
:mod:`ringsuite.modal.factor`), with mass-orthogonal constraints Cᵀφ = 0 by a saddle
system, or the block two-level iteration of :mod:`ringsuite.modal.block`.

Why each choice (the scaling, the storage forms, the factorisations, the shift policy,
the constraints, the repeatability, the rigid-body rule): docs/eigensolver.md.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.errors import RingsuiteError
from ringsuite.modal.block import StiffnessOperator, TwoLevel, two_level_modes
from ringsuite.modal.factor import (  # noqa: F401  (the factorisations' names, re-exported)
    CHOLMOD_MIN_DOF,
    FACTORIZATIONS,
    cholmod_available,
    factorize,
    ldlt_available,
)
from ringsuite.modal.signs import canonical_modes, mode_sets
from ringsuite.modal.storage import (
    K_TRIANGLES,
    KroneckerMass,
    check_lower,
    full_from_lower,
    lower,
    lower_csc,
    release_arrays,
    shifted_lower,
)

#: Largest problem (DOFs) solved dense. Above it the sparse shift-invert solver is the
#: faster one for the few lowest modes.
DENSE_LIMIT = 400

#: The expected rigid-body modes must lie below this fraction of the first elastic
#: frequency (|f_rigid| < RIGID_RATIO · f_1).
RIGID_RATIO = 0.05

#: First number of modes tried by a sparse solve by cut-off (doubled until the cut-off
#: is passed).
CUTOFF_START = 32


@dataclass(frozen=True)
class Eigenpairs:
    """Lowest modes of a pencil (K, M), elastic and rigid-body, lowest first.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (k,)
        Elastic natural frequencies, ascending [Hz].
    shapes : ndarray, shape (k, n)
        Elastic mode shapes, one per row, mass-normalised (φᵀ M φ = 1) [DOF units · kg^-1/2].
    rigid_frequencies_hz : ndarray, shape (r,)
        Frequencies of the rigid-body modes, signed √ω² (round-off around 0) [Hz].
    rigid_shapes : ndarray, shape (r, n)
        Rigid-body mode shapes, mass-normalised.
    cutoff_hz : float
        Frequency up to which the elastic modes are complete [Hz]: the cut-off of a solve
        by cut-off (``inf``: every mode), or the highest frequency of a solve by number.
    method : str
        ``"dense"`` (LAPACK) or ``"sparse"`` (shift-invert Lanczos).
    solver : dict
        How the sparse path ran (empty for the dense one): ``factorization``
        (``"cholmod"``, ``"ldlt"`` or ``"superlu"``), ``factor_entries`` (stored entries
        of rslab's L or of SuperLU's L and U [-]; None for CHOLMOD, whose count would
        need a copy),
        ``factor_s`` and ``lanczos_s`` (wall time of the factorisation and of the
        Lanczos iteration [s]), ``solves`` (applications of (K − σM)⁻¹ [-]).
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    rigid_frequencies_hz: np.ndarray
    rigid_shapes: np.ndarray
    cutoff_hz: float
    method: str
    solver: dict = field(default_factory=dict)

    @property
    def omega(self) -> np.ndarray:
        """Elastic circular frequencies ω = 2π f [rad/s]."""
        return 2 * np.pi * self.frequencies_hz

    @property
    def n_dof(self) -> int:
        """Size of the problem solved."""
        return int(self.shapes.shape[1])

    @property
    def rigid_body_modes(self) -> int:
        """Number of rigid-body modes split off."""
        return int(self.rigid_frequencies_hz.size)


#: β₁L of the first Euler–Bernoulli bending mode of a uniform beam, by its supports.
BETA1_L: dict[str, float] = {"free-free": 4.730040745, "clamped-free": 1.875104069}


def first_bending_omega2(E: float, rho: float, area: float, second_moment: float,
                         length: float, supports: str = "free-free") -> float:
    """ω² of the first Euler–Bernoulli bending mode of a uniform beam [rad²/s²].

    ``(β₁L)⁴ E I / (ρ A L⁴)`` for a beam of length ``length`` [m], section ``area`` [m²],
    second moment ``second_moment`` [m⁴] (the smaller one), Young's modulus ``E`` [Pa]
    and density ``rho`` [kg/m³], with β₁L of its ``supports`` (:data:`BETA1_L`). The
    shift scale of a ring model: the developed ring as a straight beam.
    """
    vals = (E, rho, area, second_moment, length)
    if not all(isinstance(v, (int, float, np.floating)) and math.isfinite(v) and v > 0
               for v in vals):
        raise RingsuiteError(f"the first bending mode needs positive, finite E, rho, area, "
                             f"second moment and length; got {vals}")
    if supports not in BETA1_L:
        raise RingsuiteError(f"supports must be one of {', '.join(BETA1_L)}, got {supports!r}")
    return BETA1_L[supports] ** 4 * E * second_moment / (rho * area * length**4)


def highest_frequency_hz(K, M) -> float:
    """The highest natural frequency of the pencil (K, M) [Hz], alone: LAPACK's top
    eigenvalue for a small or dense pencil, one Lanczos eigenvalue from the top (no
    shift, M factorised) for a sparse one; what sets a full model's sub-steps in a time
    integration, and so its cost, before the integration is spent."""
    K, M = as_square_matrix(K, "K"), as_square_matrix(M, "M")
    n = K.shape[0]
    if n == 0:
        raise RingsuiteError("an empty pencil has no natural frequency")
    if n < 64 or not (sp.issparse(K) and sp.issparse(M)):
        dense = [A.toarray() if sp.issparse(A) else A for A in (K, M)]
        lam = la.eigh(*dense, eigvals_only=True, subset_by_index=[n - 1, n - 1])[0]
    else:
        lam = spla.eigsh(K.tocsc(), k=1, M=M.tocsc(), which="LA",
                         return_eigenvectors=False)[0]
    return math.sqrt(max(float(lam), 0.0)) / (2.0 * math.pi)


def as_square_matrix(A, name: str):
    """``A`` as a CSR/CSC sparse matrix or a float array, checked to be square."""
    A = (A if A.format in ("csr", "csc") else A.tocsc()) if sp.issparse(A) \
        else np.asarray(A, dtype=float)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise RingsuiteError(f"{name} must be a square matrix, got shape {A.shape}")
    return A


#: Largest relative asymmetry accepted (:func:`_check_pencil`).
SYMMETRY_TOL = 1e-9


def _check_pencil(K, M, k_lower: bool = False) -> None:
    """Same shapes; K and M symmetric to :data:`SYMMETRY_TOL`.

    Dense: the 1-norm of A − Aᵀ against that of A. Sparse: |(A − Aᵀ) X|₁ / Σ|a_ij| on
    two fixed probe vectors X with entries ±[1/2, 1] — a product with A and one with
    its transpose (a view), so a matrix of 10⁸ entries is checked without forming
    A − Aᵀ (two copies of it). An asymmetric pair of entries is seen unless the probes
    cancel it exactly. A :class:`KroneckerMass` is checked by its scalar part (an
    upper one is symmetric by its form); with
    ``k_lower`` K is a lower triangle in CSC (symmetric by construction), checked to
    have no entry above the diagonal.
    """
    if M.shape != K.shape:
        raise RingsuiteError(f"M and K differ in shape: {M.shape} vs {K.shape}")
    if k_lower and sp.issparse(K):
        check_lower(K, "K")
    for name, A in (("M", None if isinstance(M, KroneckerMass) and M.upper  # (by form)
                     else M.scalar if isinstance(M, KroneckerMass) else M),
                    ("K", None if k_lower else K)):
        if A is None:
            continue
        if sp.issparse(A):
            rng = np.random.default_rng(1)
            n = A.shape[0]
            X = rng.choice([-1.0, 1.0], size=(n, 2)) * rng.uniform(0.5, 1.0, size=(n, 2))
            asym = np.abs(A @ X - A.T @ X).sum()
            size = sum(float(np.abs(A.data[i:i + 2**20]).sum())  # in chunks: no copy of A
                       for i in range(0, A.nnz, 2**20))
        else:
            asym, size = np.linalg.norm(A - A.T, 1), np.linalg.norm(A, 1)
        if asym > SYMMETRY_TOL * size:
            raise RingsuiteError(f"{name} is not symmetric (|{name} - {name}^T| / |{name}| = "
                                 f"{asym / size:.2e})")


def _symmetric_csc(A) -> sp.csc_matrix:
    """A symmetric sparse matrix in CSC without a transposing copy.

    The CSR arrays of a matrix are the CSC arrays of its transpose, which is the matrix
    itself once :func:`_check_pencil` has found it symmetric.
    """
    if A.format == "csr":
        return sp.csc_matrix((A.data, A.indices, A.indptr), shape=A.shape)
    return A.tocsc()


def _check_constraints(C, n: int) -> np.ndarray | None:
    """The constraints as a finite (n, c) array of full column rank, or None."""
    if C is None:
        return None
    C = np.asarray(C, dtype=float)
    if C.ndim != 2 or C.shape[0] != n or not C.shape[1] or not np.all(np.isfinite(C)):
        raise RingsuiteError(f"constraints must be a finite ({n}, c) array, c >= 1, got "
                             f"shape {C.shape}")
    s = np.linalg.svd(C, compute_uv=False)
    if s[-1] <= 1e-12 * s[0]:
        raise RingsuiteError("the constraints are linearly dependent")
    return C


def _dense(K, M, k: int | None, w2max: float | None,
           C: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Dense LAPACK solve of the diagonally scaled pencil: k lowest, or all ω² ≤ w2max;
    with constraints Cᵀ φ = 0, on an orthonormal basis Z of their null space."""
    Kd = K.toarray() if sp.issparse(K) else K
    Md = M.toarray() if sp.issparse(M) else M
    if C is not None:
        Z = la.null_space(C.T)
        lam, Y = _dense(Z.T @ Kd @ Z, Z.T @ Md @ Z, k, w2max)
        return lam, Z @ Y
    dg = np.diag(Md)
    if np.any(dg <= 0):
        raise RingsuiteError("mass matrix is not positive definite (non-positive diagonal)")
    d = 1.0 / np.sqrt(dg)
    Ks = d[:, None] * Kd * d[None, :]
    Ms = d[:, None] * Md * d[None, :]
    try:
        if k is not None:
            lam, X = la.eigh(Ks, Ms, subset_by_index=[0, k - 1])
        elif np.isinf(w2max):
            lam, X = la.eigh(Ks, Ms)
        else:
            lam, X = la.eigh(Ks, Ms, subset_by_value=(-np.inf, w2max))
    except np.linalg.LinAlgError as exc:
        raise RingsuiteError(f"generalised eigen solve failed (is M positive definite?): "
                             f"{exc}") from exc
    return lam, d[:, None] * X


def lanczos_bytes(n: int, k: int, constraints: int = 0) -> float:
    """Shift-invert Lanczos's arrays for ``k`` modes of ``n`` DOF [B]: ARPACK's basis of
    ncv = max(2k + 1, 20) vectors and its work vectors, the k eigenvectors twice (sorted
    into a copy) and, with ``constraints`` c, Y = (K − σM)⁻¹ C."""
    ncv = min(n, max(2 * k + 1, 20))
    return 8.0 * n * (ncv + 2 * k + 8 + constraints)


def _sparse(held: list, M, k: int | None, w2max: float | None, sigma: float,
            k_min: int, factorization: str = "auto", k_lower: bool = False,
            overwrite_k: bool = False, C: np.ndarray | None = None,
            memory=None) -> tuple[np.ndarray, np.ndarray, dict]:
    """Shift-invert Lanczos about σ: k lowest, or (growing k) all ω² ≤ w2max.

    K itself is not needed once K − σM is factorised (the shift-invert iteration
    applies only (K − σM)⁻¹ and M): ARPACK gets an operator of K's shape. K comes in
    ``held``, a one-element list, so that no frame keeps it alive: K − σM (in K's own
    arrays with ``overwrite_k``) is released as soon as it is factorised.
    """
    K = held.pop()
    n = K.shape[0]
    t0 = time.perf_counter()
    held.append(shifted_lower(K, M, sigma, k_lower, overwrite_k))
    del K  # (with overwrite_k the only reference left to K's arrays is in held)
    kk = min(k, n - 2) if k is not None else min(n - 2, k_min + CUTOFF_START)
    work = lanczos_bytes(n, kk, 0 if C is None else C.shape[1])
    plan: dict = {}
    solve, name, entries = factorize(held, factorization, memory, work, plan)
    t1 = time.perf_counter()
    count = [0]
    if C is not None:        # the saddle system's solve: A⁻¹ − Y (Cᵀ Y)⁻¹ Yᵀ, Y = A⁻¹ C
        Y = np.column_stack([solve(np.ascontiguousarray(c)) for c in C.T])
        S = C.T @ Y

    def apply(x: np.ndarray) -> np.ndarray:
        count[0] += 1
        z = solve(x)
        return z if C is None else z - Y @ np.linalg.solve(S, C.T @ z)

    while True:
        lam, X = _lanczos(apply, n, M, kk, sigma, C)
        if k is not None or lam[-1] > w2max or kk >= n - 2:
            break
        kk = min(n - 2, 2 * kk)
    if k is None:
        keep = lam <= w2max
        lam, X = lam[keep], X[:, keep]
    info = {"factorization": name, "factor_entries": entries, "factor_s": t1 - t0,
            "lanczos_s": time.perf_counter() - t1, "solves": count[0], **plan}
    return lam, X, info


def _lanczos(solve, n: int, M, kk: int, sigma: float, C: np.ndarray | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
    """The ``kk`` eigenpairs of (K, M) nearest σ by ARPACK's shift-invert Lanczos, given
    ``solve`` = (K − σM)⁻¹ (the constrained one with C), ascending."""
    opinv = spla.LinearOperator((n, n), matvec=solve, dtype=float)
    shape_only = spla.LinearOperator((n, n), matvec=_not_used, dtype=float)
    m_op = spla.LinearOperator((n, n), matvec=M.__matmul__, dtype=float) \
        if isinstance(M, KroneckerMass) else M
    v0 = np.random.default_rng(0).standard_normal(n)  # repeatable, unlike ARPACK's own
    if C is not None:    # in the constrained space
        v0 = v0 - C @ np.linalg.lstsq(C, v0, rcond=None)[0]
    try:
        lam, X = spla.eigsh(shape_only, k=kk, M=m_op, sigma=sigma, which="LM",
                            OPinv=opinv, v0=v0)
    except spla.ArpackNoConvergence as exc:
        raise RingsuiteError(f"the sparse eigen solver did not converge for {kk} modes on "
                             f"{n} DOF; ask for fewer modes") from exc
    order = np.argsort(lam)
    return lam[order], X[:, order]


def _check_two_level(tl, K, r: int, k: int | None, C, balance) -> None:
    """The two-level solve's conditions: by number, unconstrained, unbalanced, and a
    null space of ``r`` vectors and a prolongation of K's size."""
    if not isinstance(tl, TwoLevel):
        raise RingsuiteError(f"two_level must be a TwoLevel, got {type(tl).__name__}")
    if k is None or C is not None or balance is not None:
        raise RingsuiteError("the two-level eigensolver solves by number of modes, without "
                             "constraints, on a balanced pencil (use the direct one)")
    n = K.shape[0]
    if tl.null_space.shape != (n, r) or tl.prolongation.shape[0] != n:
        raise RingsuiteError(f"two_level: a null space of ({n}, {r}) and a prolongation of "
                             f"{n} rows expected, got {tl.null_space.shape} and "
                             f"{tl.prolongation.shape}")


def _not_used(x: np.ndarray) -> np.ndarray:
    """K's product, which shift-invert Lanczos never asks for."""
    raise AssertionError("shift-invert Lanczos applied K")


def solve_eigenproblem(K, M, *, n_modes: int | None = None, cutoff_hz: float | None = None,
                       rigid_modes: int = 0,
                       shift_scale: float | None = None,
                       factorization: str = "auto", k_triangle: str = "full",
                       overwrite_k: bool = False,
                       constraints: np.ndarray | None = None,
                       two_level: TwoLevel | None = None,
                       memory=None) -> Eigenpairs:
    """Lowest modes of K φ = ω² M φ (see the module docstring for the method).

    Parameters
    ----------
    K : (n, n) array, sparse matrix or StiffnessOperator
        Symmetric stiffness [N/m per DOF], whole or (sparse, ``k_triangle``) one triangle;
        with ``two_level``, also a :class:`~ringsuite.modal.block.StiffnessOperator` (K's
        products and diagonal blocks without the assembled matrix; ``k_triangle`` and
        ``overwrite_k`` do not apply to it).
    M : (n, n) array, sparse matrix or KroneckerMass
        Symmetric positive-definite mass [kg per DOF]; a :class:`KroneckerMass` holds
        M = M_s ⊗ I_b by its scalar part M_s.
    n_modes : int, optional
        Number of elastic modes wanted (beyond the rigid-body ones).
    cutoff_hz : float, optional
        Instead of ``n_modes``: every elastic mode up to this frequency [Hz]
        (``inf``: all modes). Exactly one of ``n_modes`` and ``cutoff_hz`` is given.
    rigid_modes : int
        Rigid-body modes the structure has (6 free-free, 0 clamped).
    shift_scale : float, optional
        Estimate ω_s² of the first elastic ω² [rad²/s²], which places the shift of the
        sparse path, σ = −ω_s² (e.g. :func:`first_bending_omega2`). Needed for a sparse
        solve by number of modes; defaults to (2π ``cutoff_hz``)² for a solve by cut-off.
    factorization : {"auto", "cholmod", "ldlt", "superlu"}
        Factorisation of K − σM on the sparse path (module docstring): the first
        available of CHOLMOD's Cholesky, rslab's LDLᵀ and SuperLU's LU; or one of them.
    k_triangle : {"full", "lower", "upper"}
        K is the whole matrix, or (sparse only) its lower or upper triangle, diagonal
        included, standing for the symmetric matrix. An upper triangle in CSR (or a
        lower one in CSC) is read without a copy: its arrays are the lower triangle in
        CSC that CHOLMOD reads; half the memory of the whole K.
    overwrite_k : bool
        With a triangle K: the solve takes K's arrays over (no second matrix of K's
        size): K − σM is formed in them and released once it is factorised. When K is
        an upper triangle in CSR or a lower one in CSC (the layouts read in place), K
        itself is left an all-zero matrix of its shape, so that it does not keep them
        alive; otherwise K is left unchanged.
    constraints : (n, c) array, optional
        Modes sought with Cᵀ φ = 0 (e.g. C = M R: mass-orthogonal to motions R the caller
        holds). Dense path: on a basis of Cᵀ's null space; sparse path: each shift-invert
        step solves the saddle system [K − σM, C; Cᵀ, 0], (K − σM)⁻¹ with the rank-c
        correction −Y (Cᵀ Y)⁻¹ Cᵀ (K − σM)⁻¹, Y = (K − σM)⁻¹ C, which is symmetric, so
        the Lanczos iteration in the M inner product stays exact.
    two_level : TwoLevel, optional
        Sparse path, by number of modes, no constraints: the lowest modes by the
        two-level block iteration of :mod:`ringsuite.modal.block` instead of shift-invert
        Lanczos on K − σM's factor (only a coarse pencil and diagonal blocks are
        factorised, with ``factorization``; K is kept, not overwritten; with
        ``overwrite_k`` the coarse pencil is formed in the arrays of its ``coarse_k``,
        which is left an all-zero matrix). Its ``null_space`` holds the ``rigid_modes``
        motions, which it deflates exactly.
    memory : ringsuite.resources.memory.MemoryBudget, optional
        Sparse path: the budget each factorisation's estimated peak is checked against
        before its numeric phase (:func:`ringsuite.modal.factor.factorize`; None: the
        default share of the available memory).

    Returns
    -------
    Eigenpairs

    Raises
    ------
    RingsuiteError
        For bad matrices (not square, not symmetric, M not positive definite), bad
        requests, or rigid-body modes that do not come out as the caller expects;
        :class:`ringsuite.resources.memory.MemoryBudgetError` when the factorisation's estimated
        peak exceeds ``memory``.
    """
    if factorization not in FACTORIZATIONS:
        raise RingsuiteError(f"factorization must be one of {', '.join(FACTORIZATIONS)}, "
                             f"got {factorization!r}")
    if k_triangle not in K_TRIANGLES:
        raise RingsuiteError(f"k_triangle must be one of {', '.join(K_TRIANGLES)}, "
                             f"got {k_triangle!r}")
    operator = isinstance(K, StiffnessOperator)  # K applied, not held (two-level only)
    if operator and two_level is None:
        raise RingsuiteError("K as an operator needs the two-level eigensolver (two_level)")
    K = K if operator else as_square_matrix(K, "K")
    if isinstance(M, KroneckerMass):
        as_square_matrix(M.scalar, "M's scalar part")
        if not sp.issparse(M.scalar):
            M = KroneckerMass(sp.csr_matrix(M.scalar), M.block, M.upper)
    else:
        M = as_square_matrix(M, "M")
    k_lower = k_triangle != "full" or operator
    if k_lower and not operator:
        if not sp.issparse(K):
            raise RingsuiteError("k_triangle 'lower' or 'upper' needs a sparse K")
        given, K = K, lower_csc(K, k_triangle)
        if overwrite_k and np.shares_memory(K.data, given.data):  # read in place: consume K
            release_arrays(given)
        del given
    _check_pencil(K, M, k_lower)
    if sp.issparse(K) and not k_lower:
        K = _symmetric_csc(K)
    if sp.issparse(M):
        M = _symmetric_csc(M)
    n = K.shape[0]
    r = int(rigid_modes)
    if r < 0 or r >= n:
        raise RingsuiteError(f"rigid_modes must be in 0..{n - 1}, got {rigid_modes}")
    if (n_modes is None) == (cutoff_hz is None):
        raise RingsuiteError("give either n_modes or cutoff_hz (exactly one)")
    if n_modes is not None:
        if not (isinstance(n_modes, (int, np.integer)) and n_modes >= 1):
            raise RingsuiteError(f"number of modes must be a positive integer, got {n_modes!r}")
        k = min(int(n_modes) + r, n)
        w2max = None
    else:
        if not (isinstance(cutoff_hz, (int, float, np.floating)) and cutoff_hz > 0):
            raise RingsuiteError(f"cutoff_hz must be positive, got {cutoff_hz!r}")
        k = None
        w2max = (2 * np.pi * cutoff_hz) ** 2
    C = _check_constraints(constraints, n)
    if C is not None and k is not None:
        k = min(k, n - C.shape[1])
    every_mode = k >= n - 1 if k is not None else np.isinf(w2max)
    floor_hz = _roundoff_floor_hz(K, M)
    if not operator and (not sp.issparse(K) or n <= DENSE_LIMIT or every_mode):
        lam, X = _dense(full_from_lower(K) if k_lower else K,
                        M.tocsr() if isinstance(M, KroneckerMass) else M, k, w2max, C)
        method, info = "dense", {}
    else:
        scale = shift_scale if shift_scale is not None else w2max
        if scale is None:
            raise RingsuiteError("a sparse solve by number of modes needs shift_scale (an "
                                 "estimate of the first elastic ω², rad²/s²) to place its "
                                 "shift")
        if not (math.isfinite(scale) and scale > 0):
            raise RingsuiteError(f"shift_scale must be positive and finite, got {scale!r}")
        balance = _balancing(K, M, k_lower)
        if balance is not None:
            K, M = balance @ K @ balance, balance @ M @ balance
            C = None if C is None else balance @ C
        if two_level is not None:
            _check_two_level(two_level, K, r, k, C, balance)
            lam, X, info = two_level_modes(K if k_lower else lower(K), M, k - r, -scale,
                                           two_level, factorization, _lanczos, memory,
                                           overwrite_coarse=overwrite_k)
            del K
        else:
            held = [K]
            del K  # the solve releases K − σM (K's arrays, with overwrite_k) once factorised
            lam, X, info = _sparse(held, M, k, w2max, -scale, r, factorization, k_lower,
                                   overwrite_k, C, memory)
        if balance is not None:
            X = balance @ X
        method = "sparse"
    freqs = np.sign(lam) * np.sqrt(np.abs(lam)) / (2.0 * np.pi)
    _check_rigid(freqs, r, floor_hz)
    X = canonical_modes(X, mode_sets(freqs, r))   # signs (and degenerate bases) fixed
    shapes = X.T  # mode index first (a view: the arithmetic on it is that of X)
    if cutoff_hz is not None:
        complete = float(cutoff_hz)
    else:  # by number: complete to the highest mode found (or beyond, with every mode)
        complete = np.inf if k == n else float(freqs[-1]) if freqs.size > r else 0.0
    return Eigenpairs(frequencies_hz=freqs[r:], shapes=shapes[r:],
                      rigid_frequencies_hz=freqs[:r], rigid_shapes=shapes[:r],
                      cutoff_hz=complete, method=method, solver=info)


#: Mass diagonals spanning more than this ratio are balanced before a sparse solve.
BALANCE_RATIO = 1e6


def _balancing(K, M, k_lower: bool) -> sp.dia_matrix | None:
    """The diagonal D = diag(M)^(-1/2) that balances a badly scaled pencil, or None.

    A beam's mass diagonal spans many orders (the warping and shear fields' DOFs, a soft
    clamp foundation: 1e-36 to 1e-4 kg on the L section); unbalanced, the shift-invert
    Lanczos loses digits there (measured: 3 % on a foundation clamp), as the dense path's
    same scaling does not. The solid's pencil (a KroneckerMass, K as one triangle) is
    balanced by construction and passes through untouched, without a copy.
    """
    if k_lower or isinstance(M, KroneckerMass) or not sp.issparse(M):
        return None
    dg = M.diagonal()
    if np.any(dg <= 0):
        raise RingsuiteError("mass matrix is not positive definite (non-positive diagonal)")
    if dg.max() <= BALANCE_RATIO * dg.min():
        return None
    return sp.diags(1.0 / np.sqrt(dg))


def _roundoff_floor_hz(K, M) -> float:
    """The lowest frequency double precision resolves for this pencil [Hz]: √(ε λ) / 2π with
    λ = max K_ii / M_ii, a lower bound of the largest eigenvalue (an eigensolver's error is
    about ε times it; the rigid-body modes of a free structure come out at that level)."""
    kd = np.asarray(K.diagonal(), dtype=float)
    if isinstance(M, KroneckerMass):
        md = np.repeat(np.asarray(M.scalar.diagonal(), dtype=float), M.block)
    else:
        md = np.asarray(M.diagonal() if sp.issparse(M) else np.diag(M), dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(md > 0, kd / md, 0.0)
    lam = float(np.max(ratio)) if ratio.size else 0.0
    return math.sqrt(np.finfo(float).eps * max(lam, 0.0)) / (2.0 * np.pi)


def _check_rigid(freqs: np.ndarray, r: int, floor_hz: float = 0.0) -> None:
    """The one rigid-body rule: the ``r`` lowest modes lie near 0, below the first elastic.

    A failure is explained by round-off when the rigid-body frequencies lie at the
    precision floor ``floor_hz`` (:func:`_roundoff_floor_hz`) and the first elastic mode
    is not far above it; by the model (a grid that cannot represent rigid motion)
    otherwise."""
    if freqs.size < r:
        raise RingsuiteError(f"{r} rigid-body modes expected but only {freqs.size} modes lie "
                             "below the cut-off")
    if freqs.size == r:
        return
    first = freqs[r]
    if r and np.max(np.abs(freqs[:r])) > RIGID_RATIO * first:
        largest = np.max(np.abs(freqs[:r]))
        if largest <= 10.0 * floor_hz:
            raise RingsuiteError(
                f"the {r} rigid-body modes (largest {largest:.3g} Hz) cannot be told from the "
                f"first elastic mode at {first:.3g} Hz: for this stiffness double precision "
                f"resolves frequencies only down to about {floor_hz:.2g} Hz, and the lowest "
                "modes lie near that floor. The structure is too flexible for its stiffest "
                "part (a very slender one, such as a ring of metres' radius with a millimetre "
                "section) or the grid too fine; refining does not help")
        raise RingsuiteError(
            f"rigid-body modes not separated: {r} expected, but the largest is at "
            f"{np.max(np.abs(freqs[:r])):.3g} Hz against the first elastic mode at "
            f"{first:.3g} Hz"
            + (f", far above the {floor_hz:.2g} Hz round-off floor of this pencil" if floor_hz
               else "") + ": a grid too coarse to represent rigid motion "
            "(refine it), a grid so fine that round-off in its highest modes lifts the "
            "rigid ones (coarsen it: a finer grid makes this worse), or a broken model")
