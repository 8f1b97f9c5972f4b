"""The two-level block eigensolver: the lowest modes without a factor of K − σM.

:func:`ringsuite.modal.solve.solve_eigenproblem` takes this path when the caller passes a
:class:`TwoLevel` (the 3D solid's ``eigensolver="two-level"``): a block LOBPCG iteration
(Knyazev's locally optimal block preconditioned CG) on K φ = λ M φ whose preconditioner
needs the factor of a much smaller *coarse* pencil only, so the memory is K and M of the
problem plus that factor (docs/solid_fea.md, "A solve without the answer's factor").

* **Null space.** The caller's exact null space of K (the solid's six rigid motions, in
  closed form) is M-orthonormalised and projected out of every direction: the iteration
  works on the elastic modes alone.
* **Start.** The coarse pencil's own lowest modes (shift-invert Lanczos on its factor),
  interpolated by the prolongation P.
* **Preconditioner** T ≈ (K − σM)⁻¹, a symmetric two-grid cycle: a block-Jacobi step
  x = D⁻¹ r on contiguous diagonal blocks of K − σM (the solid's node stations: one
  section's DOFs at one arc point), the coarse correction x += P A_c⁻¹ Pᵀ (r − A x) with
  A_c = K_c − σ M_c factorised once, and the block-Jacobi step again.
* **Rayleigh–Ritz.** Each step the basis [X, T R, P] is M-orthonormalised through the
  eigen-decomposition of its (column-scaled) Gram matrix and K is applied to all of it,
  so the Ritz values are those of the pencil on that basis: upper bounds, no loss of
  M-orthogonality. It stops when the wanted Ritz values change by less than
  :data:`CHANGE_TOL` (relative) in a step.
* **The last step in extended precision.** A low mode of a slender structure is locally
  near-rigid: K x cancels terms of size |K||x| to a result ε|K||x|/λ₁ ≈ 1e-6 of λ₁ on the
  L section's meshes, so double-precision residuals and Rayleigh quotients wander by
  ±2e-6 of the frequency. One last step computes K's products with the long double of
  the platform (x87, 64-bit mantissa, on x86-64 Linux), K's rows a chunk at a time;
  its Ritz values agree to 1e-8 with the long-double Rayleigh quotients of the direct
  solve's own eigenvectors (measured; the direct solve's reported values are 1e-6 below
  those on that mesh).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.modal.factor import (
    _cholmod_fork_unsafe,
    cholmod_available,
    factorize,
    ldlt_available,
)
from ringsuite.modal.storage import KroneckerMass, release_arrays, shifted_lower

#: Relative change of the wanted eigenvalues in one step below which the iteration stops
#: (before its last, extended-precision step).
CHANGE_TOL = 1e-5

#: Most steps of the block iteration before it gives up.
MAX_STEPS = 30

#: Columns of the block beyond the modes wanted (they speed up the highest wanted one).
GUARD = 2

#: Entries of K converted to long double at a time in the last step.
EXACT_CHUNK = 2**19


@dataclass(frozen=True)
class TwoLevel:
    """What the two-level block solve needs besides K and M.

    Attributes
    ----------
    prolongation : scipy.sparse matrix, shape (n, n_c)
        Interpolation of a coarse field onto the problem's DOFs [-].
    coarse_k : scipy.sparse matrix, shape (n_c, n_c)
        The coarse stiffness's upper triangle in CSR (diagonal included) [N/m per DOF].
    coarse_m : KroneckerMass or scipy.sparse matrix
        The coarse mass [kg per DOF].
    block : int
        Size of the contiguous diagonal blocks of the smoother [DOF]; divides n.
    null_space : ndarray, shape (n, r)
        Exactly K's null space (r = ``rigid_modes`` of the solve) [-].
    """

    prolongation: sp.spmatrix
    coarse_k: sp.spmatrix
    coarse_m: object
    block: int
    null_space: np.ndarray


def _m_orthonormal(V: np.ndarray, MV: np.ndarray, drop: float = 1e-12):
    """(V S, M V S): M-orthonormal columns spanning V's (S: :func:`_orthonormalizer`)."""
    if V.shape[1] == 0:
        return V, MV
    S = _orthonormalizer(V, MV, drop)
    return V @ S, MV @ S


def _orthonormalizer(V: np.ndarray, MV: np.ndarray, drop: float = 1e-12) -> np.ndarray:
    """S such that V S has M-orthonormal columns spanning V's, from the eigen-decomposition
    of the Gram matrix of V's columns scaled to unit M-norm; directions whose Gram
    eigenvalue lies below ``drop`` of the largest are dropped."""
    d = 1.0 / np.sqrt(np.einsum("ij,ij->j", V, MV))
    G = d[:, None] * (V.T @ MV) * d[None, :]
    s, U = np.linalg.eigh(0.5 * (G + G.T))
    keep = s > drop * s[-1]
    return d[:, None] * U[:, keep] / np.sqrt(s[keep])


def lower_product(L: sp.csc_matrix):
    """X ↦ K X for the symmetric K held as its lower triangle L (CSC): L X + Lᵀ X − diag."""
    d = L.diagonal()
    U = L.T  # (a CSR view of the same arrays)

    def apply(X: np.ndarray) -> np.ndarray:
        return L @ X + U @ X - d[:, None] * X
    return apply


def exact_lower_product(L: sp.csc_matrix, chunk: int = EXACT_CHUNK, rounded: bool = True):
    """X ↦ K X accumulated in long double (no long-double copy of K: its columns are
    converted ``chunk`` entries at a time); rounded to double once, or (``rounded``
    False) returned in long double for a caller that sums such products further."""
    n = L.shape[0]
    d = L.diagonal().astype(np.longdouble)

    def apply(X: np.ndarray) -> np.ndarray:
        Xl = X.astype(np.longdouble)
        Y = -d[:, None] * Xl
        c0 = 0
        while c0 < n:
            c1 = int(np.searchsorted(L.indptr, L.indptr[c0] + chunk, side="right")) - 1
            c1 = min(max(c1, c0 + 1), n)
            B = L[:, c0:c1].astype(np.longdouble)  # columns c0..c1 of L: K's rows there
            Y[:, :] += B @ Xl[c0:c1]
            Y[c0:c1] += B.T @ Xl
            c0 = c1
        return Y.astype(float) if rounded else Y
    return apply


class StiffnessOperator:
    """What the two-level solve reads of the symmetric K: its products and diagonal blocks.

    :class:`LowerTriangle` is the assembled K (its lower triangle in CSC); a caller that
    can apply K without assembling it (the 3D solid's sweep,
    :class:`ringsuite.solid.swept_stiffness.SweptStiffness`) subclasses this and passes it
    to :func:`ringsuite.modal.solve.solve_eigenproblem` as K with a :class:`TwoLevel`.

    Attributes
    ----------
    shape : tuple of int
        (n, n) [DOF].
    """

    shape: tuple[int, int]

    def __matmul__(self, X: np.ndarray) -> np.ndarray:
        """K X in double, X of shape (n, k) [N/m per DOF times X's unit]."""
        raise NotImplementedError

    def exact_product(self, X: np.ndarray) -> np.ndarray:
        """K X accumulated in long double and rounded to double once."""
        raise NotImplementedError

    def diagonal(self) -> np.ndarray:
        """diag(K) (n,)."""
        raise NotImplementedError

    def diagonal_block(self, start: int, stop: int) -> sp.csc_matrix:
        """The lower triangle (diagonal included, CSC) of K[start:stop, start:stop]."""
        raise NotImplementedError

    def block_frames(self, block: int):
        """Diagonal blocks of ``block`` DOFs equal up to a change of frame, or None.

        None (the default): every block is its own. Otherwise (classes, frame_block,
        to_frame, from_frame): block j of K is T_j B_c T_jᵀ, c = ``classes[j]``, B_c =
        ``frame_block(c)`` (its lower triangle, CSC), T_j orthogonal and commuting with
        M's block j, so that (K − σM)_jj⁻¹ r = T_j (B_c − σ M_jj)⁻¹ T_jᵀ r: one factor
        per class. ``to_frame(X, j)`` is T_jᵀ X and ``from_frame(Y, j)`` is T_j Y.
        """
        return None


class LowerTriangle(StiffnessOperator):
    """The assembled symmetric K held as its lower triangle ``L`` (CSC)."""

    def __init__(self, L: sp.csc_matrix):
        self.L, self.shape = L, L.shape
        self._product = lower_product(L)

    def __matmul__(self, X: np.ndarray) -> np.ndarray:
        return self._product(X)

    def exact_product(self, X: np.ndarray) -> np.ndarray:
        return exact_lower_product(self.L)(X)

    def diagonal(self) -> np.ndarray:
        return self.L.diagonal()

    def diagonal_block(self, start: int, stop: int) -> sp.csc_matrix:
        return self.L[start:stop, start:stop].tocsc()


def _block_smoother(K: StiffnessOperator, M, sigma: float, block: int, factorization: str,
                    memory=None):
    """R ↦ D⁻¹ R, D the diagonal blocks (``block`` DOFs each) of K − σM, each factorised
    (one factor per class of :meth:`StiffnessOperator.block_frames`)."""
    n = K.shape[0]
    if block <= 0 or n % block:
        raise RingsuiteError(f"the two-level smoother's block ({block} DOF) must divide the "
                             f"problem's {n} DOF")
    frames = K.block_frames(block)
    if frames is None:
        classes = np.arange(n // block)
        frames = (classes, lambda c: K.diagonal_block(c * block, (c + 1) * block),
                  lambda X, j: X, lambda Y, j: Y)
    classes, frame_block, to_frame, from_frame = frames
    solves = {}
    for j, c in enumerate(classes):
        if c in solves:
            continue
        a = j * block
        Mj = (M.station_block(a // M.block, (a + block) // M.block)
              if isinstance(M, KroneckerMass) else M[a:a + block, a:a + block])
        Aj = shifted_lower(frame_block(c), Mj, sigma, True, True)
        solves[c] = _columns(factorize([Aj], _block_factorization(factorization), memory)[0])

    def apply(R: np.ndarray) -> np.ndarray:
        out = np.empty_like(R)
        for j, c in enumerate(classes):
            s = slice(j * block, (j + 1) * block)
            out[s] = from_frame(solves[c](to_frame(R[s], j)), j)
        return out
    return apply


def _block_factorization(factorization: str) -> str:
    """The smoother blocks' factorisation: ``auto`` takes CHOLMOD or rslab's LDLᵀ however
    small the block (``factorize``'s SuperLU below CHOLMOD_MIN_DOF keeps the beam's last
    digits, which a smoother does not need; its LU held the L's 25 blocks of 1 755 DOF
    in 171 MB), SuperLU in a fork of a process that ran either (neither is fork-safe)."""
    if factorization != "auto" or _cholmod_fork_unsafe():
        return factorization if factorization != "auto" else "superlu"
    return "cholmod" if cholmod_available() else "ldlt" if ldlt_available() else "superlu"


def _columns(solve):
    """A factor's solve applied to each column of a block (rslab's takes one vector)."""
    def apply(R: np.ndarray) -> np.ndarray:
        return np.column_stack([solve(np.ascontiguousarray(r)) for r in R.T])
    return apply


def _deflation(Z: np.ndarray, M):
    """V ↦ V − Z (Zᵀ M V) for M-orthonormal Z: V made M-orthogonal to K's null space."""
    MZ = M @ Z

    def apply(V: np.ndarray) -> np.ndarray:
        return V - Z @ (MZ.T @ V)
    return apply


def _ritz(V: np.ndarray, KV: np.ndarray, b: int):
    """The b lowest Ritz pairs of the pencil on the M-orthonormal basis V (KV = K V)."""
    H = V.T @ KV
    mu, Y = np.linalg.eigh(0.5 * (H + H.T))
    return mu[:b], Y[:, :b]


def _coarse_pencil(tl: TwoLevel, sigma: float, overwrite: bool) -> sp.csc_matrix:
    """The lower triangle (CSC) of the coarse K_c − σ M_c; ``overwrite``: formed in the
    arrays of ``tl.coarse_k`` (an upper triangle in CSR is read in place), which is left
    an all-zero matrix, so that nothing but the factorisation holds them."""
    Kc = tl.coarse_k
    A = shifted_lower(sp.csr_matrix(Kc).T, tl.coarse_m, sigma, True, overwrite)
    if overwrite and np.shares_memory(A.data, Kc.data):
        release_arrays(Kc)
    return A


def two_level_modes(K, M, k: int, sigma: float, tl: TwoLevel,
                    factorization: str, lanczos, memory=None, overwrite_coarse: bool = False
                    ) -> tuple[np.ndarray, np.ndarray, dict]:
    """The ``k`` lowest modes beyond ``tl.null_space`` of K and M.

    K is a :class:`StiffnessOperator` or the lower triangle of K in CSC. With
    ``overwrite_coarse`` the coarse pencil is formed in ``tl.coarse_k``'s arrays and
    released once factorised (``tl.coarse_k`` is left an all-zero matrix), so the coarse
    K is not held beside its factor.

    ``lanczos(solve, n, M, kk, sigma)`` is the solve's shift-invert Lanczos (the coarse
    start). Returns (λ, X, report): the null space's Rayleigh quotients and vectors
    first, then the k elastic pairs, M-orthonormal. Each factorisation (the coarse pencil,
    the smoother's blocks) is checked against the ``memory`` budget before its numeric
    phase (:func:`ringsuite.modal.factor.factorize`).
    """
    t0 = time.perf_counter()
    K = K if isinstance(K, StiffnessOperator) else LowerTriangle(K)
    n, r = K.shape[0], tl.null_space.shape[1]
    b = min(k + GUARD, n - r)
    n_c = tl.coarse_k.shape[0]
    held = [_coarse_pencil(tl, sigma, overwrite_coarse)]  # (factorize releases it)
    solve_c, name, entries = factorize(held, factorization, memory)
    _, Xc = lanczos(solve_c, n_c, tl.coarse_m, min(r + b, n_c - 2), sigma)
    coarse = _columns(solve_c)
    P, PT = tl.prolongation, tl.prolongation.T.tocsr()
    Kx = K.__matmul__
    smooth = _block_smoother(K, M, sigma, tl.block, factorization, memory)
    Z, _ = _m_orthonormal(np.asarray(tl.null_space, dtype=float), M @ tl.null_space)
    deflate = _deflation(Z, M)
    t1 = time.perf_counter()

    def precondition(R: np.ndarray) -> np.ndarray:
        X = smooth(R)
        X += P @ coarse(PT @ (R - Kx(X) + sigma * (M @ X)))
        X += smooth(R - Kx(X) + sigma * (M @ X))
        return X

    X0 = deflate(P @ Xc[:, r:r + b])
    X, MX = _m_orthonormal(X0, M @ X0)
    if X.shape[1] < b:
        raise RingsuiteError(f"the two-level eigensolver's start: the coarse pencil ({n_c} "
                             f"DOF) gives {X.shape[1]} independent modes beyond the null "
                             f"space, {b} needed; use the direct eigensolver")
    lam, X, steps = _iterate(X, MX, Kx, M, precondition, deflate, k, b)
    t2 = time.perf_counter()
    lam, X, last = _exact_step(K, M, X[:, :k], lam[:k], precondition, deflate)
    KZ = Kx(Z)
    rigid = np.einsum("ij,ij->j", Z, KZ)
    info = {"eigensolver": "two-level", "factorization": name, "factor_entries": entries,
            "coarse_dof": int(n_c), "factor_s": t1 - t0, "block_s": t2 - t1,
            "exact_s": time.perf_counter() - t2,
            "steps": steps, "last_step_change": last}
    return np.concatenate([rigid, lam]), np.column_stack([Z, X]), info


def _iterate(X, MX, Kx, M, precondition, deflate, k: int, b: int):
    """LOBPCG steps from the M-orthonormal block X until the k wanted Ritz values change
    by less than CHANGE_TOL in a step: (λ (b,), X, steps taken)."""
    KX = Kx(X)
    lam, Y = _ritz(X, KX, b)
    X, MX, KX = X @ Y, MX @ Y, KX @ Y
    D, steps, change = None, 0, np.inf
    while change >= CHANGE_TOL:
        steps += 1
        if steps > MAX_STEPS:
            raise RingsuiteError(f"the two-level eigensolver did not converge in {MAX_STEPS} "
                                 f"steps on {X.shape[0]} DOF (change {change:.2g}); use the "
                                 "direct eigensolver")
        W = deflate(precondition(KX - MX * lam[None, :]))
        del KX  # (the step's blocks go as soon as they are used: they set its peak)
        V = np.column_stack([X, W] if D is None else [X, W, D])
        del W, D
        MV = M @ V
        S = _orthonormalizer(V, MV)
        V = V @ S
        MV = MV @ S
        V = deflate(V)
        KV = Kx(V)
        mu, Y = _ritz(V, KV, b)
        Xn = V @ Y
        D = Xn - X @ (MX.T @ Xn)  # the step's new directions (LOBPCG's P block)
        X, MX, KX = Xn, MV @ Y, KV @ Y
        del V, MV, KV, Xn
        change = float(np.max(np.abs(mu[:k] / lam[:k] - 1)))
        lam = mu
    return lam, X, steps


def _exact_step(K: StiffnessOperator, M, X, lam, precondition, deflate):
    """One Rayleigh–Ritz step on [X, W], W = T R, with K X in long double: (λ, X, the
    largest relative change of λ in it). Only K X needs it: W's coefficient in the new
    modes is of the size of their error (≈ 1e-3 after the double steps), so W's own
    block Wᵀ K W, in double, moves λ by ≈ 1e-6 · (1e-3)² of it."""
    KX = K.exact_product(X)
    W = deflate(precondition(KX - (M @ X) * lam[None, :]))
    W = W - X @ ((M @ X).T @ W)
    W, _ = _m_orthonormal(W, M @ W)
    W = deflate(W)
    C = KX.T @ W  # Xᵀ K W by symmetry, from the exact K X
    H = np.block([[X.T @ KX, C], [C.T, W.T @ (K @ W)]])
    mu, Y = np.linalg.eigh(0.5 * (H + H.T))
    b = X.shape[1]
    return mu[:b], np.column_stack([X, W]) @ Y[:, :b], float(np.max(np.abs(mu[:b] / lam - 1)))
