"""Base excitation of a clamped structure in relative coordinates, solved mode by mode.

Equation (derivation in ``docs/base_excitation.md``)::

    M q̈ + K q = −Σ_d (M r_d) a_d(t),      u = q + Σ_d r_d z_d(t)

``M, K`` are the mass and stiffness of the *clamped* structure's free DOFs, ``q`` the
displacement relative to the moving clamp, ``r_d`` the influence vector of clamp direction
d (the free DOFs' rigid-body displacement for a unit clamp translation, see
:func:`influence_vector`), ``z_d`` the clamp displacement and ``a_d = z̈_d``.

The system is reduced to its modes below ``cutoff_hz`` (generalised eigenproblem of (K, M),
mass-normalised shapes Φ) and each modal equation ``η̈ + ω² η = −Σ_d (Φᵀ M r_d) a_d(t)``
is advanced by the exact RKN12 propagator of :mod:`ringsuite.dynamics.propagator`: the clamp
acceleration is evaluated once, in one vectorised call, at every stage time of every step,
and the recurrence runs as a linear filter. Output is at the sample rate directly.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from ringsuite.dynamics.propagator import SUBSTEP_LADDER, per_step_drift, sample_matrices
from ringsuite.dynamics.rkn12_tableau import rkn12_tableau
from ringsuite.errors import RingsuiteError

#: Modes are processed in blocks of this many (bounds memory: samples × 2 × block floats).
MODE_BLOCK = 16


@dataclass(frozen=True)
class ModalBasis:
    """Mass-normalised modes of (K, M) below a cut-off.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (m,)
        Natural frequencies (Hz), ascending.
    shapes : ndarray, shape (n, m)
        Mode shapes with Φᵀ M Φ = I.
    cutoff_hz : float
        Cut-off used (Hz); ``inf`` keeps every mode.
    n_dof : int
        Size of the full model.
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    cutoff_hz: float
    n_dof: int

    @property
    def omega(self) -> np.ndarray:
        """Circular frequencies (rad/s)."""
        return 2 * np.pi * self.frequencies_hz


@dataclass(frozen=True)
class TruncationInfo:
    """What the modal reduction dropped and what it cost.

    Attributes
    ----------
    cutoff_hz : float
        Modes above this frequency (Hz) were dropped.
    n_modes_kept, n_dof : int
        Modes kept and size of the full model.
    window_s : float or None
        Length of the check window (s) if the truncation error was measured.
    relative_error : dict or None
        Per output: max |reduced − full| / max |full| of the relative displacement over
        the window (the full model solved through all its modes).
    static_correction : bool
        Whether the dropped modes' quasi-static response was added (mode-acceleration
        correction, see :func:`run_base_excitation`).
    """

    cutoff_hz: float
    n_modes_kept: int
    n_dof: int
    window_s: float | None = None
    relative_error: dict | None = None
    static_correction: bool = False


@dataclass(frozen=True)
class SweepResult:
    """Sampled response of a base-excited structure.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s), ``n / rate`` for n = 0..N−1.
    displacement, velocity : dict[str, ndarray]
        Absolute displacement (m) and velocity (m/s) of each output, shape (N,) for a
        selection vector or (k, N) for a k-row selection matrix.
    displacement_relative, velocity_relative : dict[str, ndarray]
        The same relative to the moving clamp.
    excitation : dict[str, ndarray]
        Clamp displacement z_d (m) at the samples, per direction.
    excitations : dict[str, object]
        The excitation objects, per direction.
    modal_frequencies_hz : ndarray
        Frequencies of the modes used (Hz).
    substeps : ndarray of int
        RKN12 steps per sample period, per mode.
    nfev : int
        Forcing evaluations: stage times at which the clamp accelerations were evaluated.
    nfev_model : int
        Evaluations of the model (K·y): always 0 for the propagator.
    nsteps : int
        RKN12 steps, summed over modes.
    wall_time_s : float
        Wall time of the solve (s), eigen solve excluded (see ``eigen_time_s``).
    eigen_time_s : float
        Wall time of the modal reduction (s).
    truncation : TruncationInfo
        Cut-off, modes kept and (optionally) the measured truncation error.
    """

    t: np.ndarray
    displacement: dict
    velocity: dict
    displacement_relative: dict
    velocity_relative: dict
    excitation: dict
    excitations: dict
    modal_frequencies_hz: np.ndarray
    substeps: np.ndarray
    nfev: int
    nfev_model: int
    nsteps: int
    wall_time_s: float
    eigen_time_s: float
    truncation: TruncationInfo = field(default_factory=lambda: TruncationInfo(np.inf, 0, 0))

    def summary(self) -> dict:
        """JSON-ready integrator statistics and reduction info (SI units)."""
        tr = self.truncation
        return {
            "n_samples": int(self.t.size),
            "sample_rate_hz": float(1.0 / (self.t[1] - self.t[0])) if self.t.size > 1 else None,
            "nfev": int(self.nfev),
            "nfev_model": int(self.nfev_model),
            "nsteps": int(self.nsteps),
            "substeps": {str(int(k)): int(c) for k, c in
                         zip(*np.unique(self.substeps, return_counts=True), strict=True)},
            "wall_time_s": float(self.wall_time_s),
            "eigen_time_s": float(self.eigen_time_s),
            "modal_frequencies_hz": [float(v) for v in self.modal_frequencies_hz],
            "cutoff_hz": float(tr.cutoff_hz),
            "n_modes_kept": int(tr.n_modes_kept),
            "n_dof": int(tr.n_dof),
            "static_correction": bool(tr.static_correction),
            "truncation_window_s": tr.window_s,
            "truncation_relative_error": tr.relative_error,
        }


# --------------------------------------------------------------------------- influence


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


# --------------------------------------------------------------------------- modes


def _as_dense_or_sparse(A, name):
    if scipy.sparse.issparse(A):
        A = A.tocsc()
    else:
        A = np.asarray(A, dtype=float)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise RingsuiteError(f"{name} must be a square matrix, got shape {A.shape}")
    return A


def modal_basis(M, K, cutoff_hz: float = 2000.0) -> ModalBasis:
    """Modes of ``K φ = ω² M φ`` up to ``cutoff_hz``, mass-normalised.

    Dense solve (``scipy.linalg.eigh`` with ``subset_by_value``) for dense input or sparse
    input up to 4000 DOFs; beyond that, sparse shift-invert Lanczos about 0 with a growing
    number of modes until the cut-off is passed.

    Raises
    ------
    RingsuiteError
        For shape mismatches, a mass matrix that is not positive definite, or a structure
        with rigid-body (zero-frequency) modes, which a clamped model must not have.
    """
    M = _as_dense_or_sparse(M, "M")
    K = _as_dense_or_sparse(K, "K")
    if M.shape != K.shape:
        raise RingsuiteError(f"M and K differ in shape: {M.shape} vs {K.shape}")
    for name, A in (("M", M), ("K", K)):
        if scipy.sparse.issparse(A):
            asym, size = scipy.sparse.linalg.norm(A - A.T, 1), scipy.sparse.linalg.norm(A, 1)
        else:
            asym, size = np.linalg.norm(A - A.T, 1), np.linalg.norm(A, 1)
        if asym > 1e-9 * size:
            raise RingsuiteError(f"{name} is not symmetric (|{name} - {name}^T| / |{name}| = "
                                 f"{asym / size:.2e})")
    if not cutoff_hz > 0:
        raise RingsuiteError(f"cutoff_hz must be positive, got {cutoff_hz}")
    n = M.shape[0]
    w2max = (2 * np.pi * cutoff_hz) ** 2
    if scipy.sparse.issparse(M) and n > 4000:
        k = min(n - 2, 32)
        while True:
            v0 = np.random.default_rng(0).standard_normal(n)  # repeatable start vector
            vals, vecs = scipy.sparse.linalg.eigsh(K, k=k, M=M, sigma=0.0, which="LM", v0=v0)
            order = np.argsort(vals)
            vals, vecs = vals[order], vecs[:, order]
            if vals[-1] > w2max or k >= n - 2:
                break
            k = min(n - 2, 2 * k)
        keep = vals <= w2max
        vals, vecs = vals[keep], vecs[:, keep]
    else:
        Md = M.toarray() if scipy.sparse.issparse(M) else M
        Kd = K.toarray() if scipy.sparse.issparse(K) else K
        # symmetric diagonal scaling by diag(M)^-1/2: DOFs of different kinds (Hermite
        # derivative DOFs scale as powers of h) otherwise cost LAPACK ~1e-8 in the low
        # frequencies, a visible phase drift over a 10 s sweep
        dg = np.diag(Md)
        if np.any(dg <= 0):
            raise RingsuiteError("mass matrix is not positive definite (non-positive diagonal)")
        d = 1.0 / np.sqrt(dg)
        Kd, Md = d[:, None] * Kd * d[None, :], d[:, None] * Md * d[None, :]
        try:
            if np.isinf(cutoff_hz):
                vals, vecs = scipy.linalg.eigh(Kd, Md)
            else:
                vals, vecs = scipy.linalg.eigh(Kd, Md, subset_by_value=(-np.inf, w2max))
        except np.linalg.LinAlgError as exc:
            raise RingsuiteError(f"generalised eigen solve failed (is M positive definite?): "
                                 f"{exc}") from exc
        vecs = d[:, None] * vecs
    if vals.size and vals[0] <= 1e-10 * max(1.0, abs(vals[-1])):
        raise RingsuiteError(
            f"the structure has a rigid-body or unstable mode (ω² = {vals[0]:.3e}); "
            "base excitation needs the clamped model")
    return ModalBasis(np.sqrt(vals) / (2 * np.pi), vecs, float(cutoff_hz), n)


# --------------------------------------------------------------------------- propagation


#: Stages per RKN12 step at distinct times: c_0..c_14 are distinct and c_15 = c_16 = 1
#: coincide with the next step's c_0 = 0.
_DISTINCT = 15
#: Samples per block of the vectorised scan (bounds the growth of round-off in the
#: block-local cumulative sums).
SCAN_BLOCK = 2048


def _unique_stage_times(n_steps: int, period: float, k: int) -> np.ndarray:
    """Distinct stage times of ``n_steps`` samples of k sub-steps: n_steps·15k + 1 values."""
    c = rkn12_tableau().c[:_DISTINCT]
    sub = (np.arange(k)[:, None] + c[None, :]).ravel() * (period / k)
    tau = (np.arange(n_steps)[:, None] * period + sub[None, :]).ravel()
    return np.append(tau, n_steps * period)


def _fold_stages(F: np.ndarray, k: int) -> np.ndarray:
    """Fold forcing columns (…, 17k) onto the 15k + 1 distinct stage times of a sample."""
    s = rkn12_tableau().stages
    out = np.zeros((*F.shape[:-1], _DISTINCT * k + 1), dtype=F.dtype)
    for j in range(k):
        cols = F[..., j * s:(j + 1) * s]
        out[..., j * _DISTINCT:(j + 1) * _DISTINCT] += cols[..., :_DISTINCT]
        out[..., (j + 1) * _DISTINCT] += cols[..., _DISTINCT] + cols[..., _DISTINCT + 1]
    return out


def _scan(lam: np.ndarray, w: np.ndarray, z0: np.ndarray) -> np.ndarray:
    """Solve z_{n+1} = λ z_n + w_n for all modes at once (blocked cumulative-sum scan).

    Parameters: ``lam`` (m,), ``w`` (N−1, m) time-major, ``z0`` (m,). Returns z, (N, m).
    Inside a block of B samples ``z_{b+i} = λ^i (z_b + Σ_{j<i} λ^{−1−j} w_{b+j})``; |λ| ≈ 1
    for the stable modal maps, so the powers stay O(1) and round-off grows only within
    a block.
    """
    n1, m = w.shape
    z = np.empty((n1 + 1, m), dtype=complex)
    z[0] = z0
    B = SCAN_BLOCK
    i = np.arange(B + 1)[:, None]
    loglam = np.log(lam)[None, :]
    pw = np.exp(loglam * i[1:])            # λ^i, i = 1..B
    ipw = np.exp(-loglam * i[1:])          # λ^-(j+1), j = 0..B-1
    zb = np.asarray(z0, dtype=complex).copy()
    for b in range(0, n1, B):
        nb = min(B, n1 - b)
        acc = np.cumsum(w[b:b + nb] * ipw[:nb], axis=0)
        acc += zb
        acc *= pw[:nb]
        z[b + 1:b + nb + 1] = acc
        zb = acc[-1]
    return z


#: Points per chunk when evaluating the clamp accelerations (keeps temporaries in cache).
EVAL_CHUNK = 32768


def _evaluate(fun, tau: np.ndarray) -> np.ndarray:
    """``fun(tau)`` evaluated chunk by chunk (1-D ``tau``)."""
    out = np.empty_like(tau)
    for i in range(0, tau.size, EVAL_CHUNK):
        out[i:i + EVAL_CHUNK] = fun(tau[i:i + EVAL_CHUNK])
    return out


class _StageForcing:
    """Stage-time clamp accelerations per sub-step count, evaluated once and cached."""

    def __init__(self, accelerations, period, n_steps):
        # identical excitation objects (e.g. one sweep for both directions) share evaluations
        self.funcs = list(accelerations)
        self.period, self.n_steps = period, n_steps
        self.cache: dict[int, list[np.ndarray]] = {}
        self.nfev = 0

    def windows(self, k: int) -> list[np.ndarray]:
        if k not in self.cache:
            tau = _unique_stage_times(self.n_steps, self.period, k)
            self.nfev += tau.size
            width = _DISTINCT * k + 1
            evaluated: list[tuple] = []
            out = []
            for f in self.funcs:
                g = next((val for other, val in evaluated if _same_function(other, f)), None)
                if g is None:
                    g = _evaluate(f, tau)
                    evaluated.append((f, g))
                out.append(np.lib.stride_tricks.as_strided(
                    g, shape=(self.n_steps, width),
                    strides=(g.strides[0] * _DISTINCT * k, g.strides[0]), writeable=False))
            self.cache[k] = out
        return self.cache[k]


def _same_function(f, g) -> bool:
    """True for bound methods of equal (frozen, comparable) excitation objects."""
    if f is g:
        return True
    fs, gs = getattr(f, "__self__", None), getattr(g, "__self__", None)
    if fs is None or gs is None or getattr(f, "__func__", None) is not getattr(g, "__func__", 0):
        return False
    try:
        return bool(fs == gs)
    except Exception:  # pragma: no cover - incomparable objects
        return False


def _propagate_block(omega, k, forcing, P, C, q0, qd0, period, n_steps):
    """Propagate modes sharing sub-step count k; return output contributions and amplitudes."""
    w = omega
    Tk, Fk = sample_matrices(w, period, k)
    D = np.stack([np.ones_like(w), 1.0 / w], axis=1)  # scaled state (q, q'/ω)
    Ts = Tk * D[:, :, None] / D[:, None, :]
    lam_all, V = np.linalg.eig(Ts)
    pick = np.argmax(lam_all.imag, axis=1)
    idx = np.arange(w.size)
    lam = lam_all[idx, pick]
    if np.any(lam.imag <= 0) or np.any(np.abs(lam) > 1 + 1e-9):
        raise RingsuiteError("RKN12 propagator is not oscillatory/stable for a mode; "
                             "increase the sub-steps")
    v = V[idx, :, pick]                       # (b, 2) right eigenvectors
    ell = np.linalg.inv(V)[idx, pick, :]      # (b, 2) left eigenvectors, ell v = 1
    z0 = np.einsum("bi,bi->b", ell, np.stack([q0, qd0], axis=1) * D)
    wz = np.zeros((n_steps, w.size), dtype=complex)
    if n_steps > 0:
        beta = _fold_stages(np.einsum("bi,bij->bj", ell * D, Fk), k)  # (b, 15k+1)
        for d, g in enumerate(forcing.windows(k)):
            coef = -P[:, d]
            if not np.any(coef):
                continue
            bd = beta * coef[:, None]
            # interleave (Re, Im) columns so the real product is a complex array in memory
            inter = np.empty((bd.shape[1], 2 * w.size))
            inter[:, 0::2] = bd.real.T
            inter[:, 1::2] = bd.imag.T
            wz += (g @ inter).view(np.complex128)     # (N-1, b)
    Z = _scan(lam, wz, z0)                            # (N, b)
    cd = C * v[None, :, 0]
    cv = C * (v[:, 1] * w)[None, :]
    zmax = np.abs(Z).max(axis=0)
    amp_d = 2.0 * np.abs(cd) * zmax[None, :]   # (n_out, b) bound of each mode's share
    amp_v = 2.0 * np.abs(cv) * zmax[None, :]
    return 2.0 * (Z @ cd.T).real.T, 2.0 * (Z @ cv.T).real.T, amp_d, amp_v


def propagate_modes(omega, modal_load, accelerations, period, n_samples, output_shapes,
                    q0=None, qd0=None, substeps=None, drift_tol=1e-9):
    """Sampled response of undamped modal oscillators by the exact RKN12 propagator.

    Solves ``η̈_m + ω_m² η_m = −Σ_d P[m, d] a_d(t)`` from ``η(0) = q0, η̇(0) = qd0`` and
    returns ``C η`` and ``C η̇`` at ``t_n = n · period``.

    Each mode's sample map ``x ↦ Tₖ x + Fₖ G``
    (:func:`~ringsuite.dynamics.propagator.sample_matrices`) is diagonalised in the scaled
    state ``(η, η̇/ω)``: with the eigenvalue λ (Im λ > 0),
    right eigenvector v and left eigenvector ℓ (ℓ v = 1), the state is ``x = 2 Re(v ζ)``
    with ``ζ_{n+1} = λ ζ_n + ℓ Fₖ G_n``. The forcing of a block of modes comes from one matrix
    product of the stage-time accelerations with the folded ``ℓ Fₖ`` rows, and the
    recurrence runs as a vectorised blocked scan (:func:`_scan`).

    Sub-steps (if not given): modes are processed in ascending frequency with the smallest
    stable k (ωΔ/k ≤ 2); a mode is recomputed with the next k of the ladder while its
    accumulated drift bound, ``share · N k e(ωΔ/k)``, exceeds ``drift_tol · S / √m`` for any
    output (``share``: bound of the mode's contribution to that output, ``S``: running
    maximum of the output, m: number of modes), for displacement and velocity alike.

    Parameters
    ----------
    omega : ndarray, shape (m,)
        Circular frequencies (rad/s), positive.
    modal_load : ndarray, shape (m, n_dir)
        Modal participation ``P = Φᵀ M r_d`` of each direction.
    accelerations : sequence of callables
        ``a_d(t)`` (vectorised over 1-D arrays), one per direction.
    period : float
        Sample period (s).
    n_samples : int
        Number of samples N.
    output_shapes : ndarray, shape (n_out, m)
        ``C = S Φ``: selected rows of the mode shapes.
    q0, qd0 : ndarray, shape (m,), optional
        Initial modal displacement and velocity (default 0).
    substeps : int or ndarray of int, shape (m,), optional
        RKN12 steps per sample per mode (fixed); default: chosen as described above.
    drift_tol : float
        Relative error budget of the sub-step choice.

    Returns
    -------
    disp, vel : ndarray, shape (n_out, N)
    stats : dict
        ``nfev`` (distinct stage times at which the accelerations were evaluated; each
        evaluation gives every direction), ``nsteps`` (RKN12 steps summed over modes),
        ``substeps`` (per mode).
    """
    omega = np.asarray(omega, dtype=float)
    m = omega.size
    if m == 0:
        raise RingsuiteError("no modes to propagate (is the cut-off below the first mode?)")
    if np.any(~np.isfinite(omega)) or np.any(omega <= 0):
        raise RingsuiteError("modal frequencies must be positive and finite")
    P = np.asarray(modal_load, dtype=float).reshape(m, -1)
    if P.shape[1] != len(accelerations):
        raise RingsuiteError("modal_load needs one column per acceleration")
    C = np.asarray(output_shapes, dtype=float).reshape(-1, m)
    q0 = np.zeros(m) if q0 is None else np.asarray(q0, dtype=float)
    qd0 = np.zeros(m) if qd0 is None else np.asarray(qd0, dtype=float)
    n_steps = n_samples - 1
    forcing = _StageForcing(accelerations, period, n_steps)
    disp = np.zeros((C.shape[0], n_samples))
    vel = np.zeros((C.shape[0], n_samples))
    ladder = np.array(SUBSTEP_LADDER)

    if substeps is not None:
        ks = np.broadcast_to(np.asarray(substeps, dtype=int), (m,)).copy()
        for k in np.unique(ks):
            modes = np.flatnonzero(ks == k)
            for start in range(0, modes.size, MODE_BLOCK):
                b = modes[start:start + MODE_BLOCK]
                d, v, _, _ = _propagate_block(omega[b], int(k), forcing, P[b], C[:, b], q0[b],
                                              qd0[b], period, n_steps)
                disp += d
                vel += v
    else:
        ks = np.empty(m, dtype=int)
        order = np.argsort(omega)
        # smallest k with ωΔ/k <= 2 (inside the periodicity interval, e(2) ~ 1e-10)
        k_stable = ladder[np.argmax(omega[:, None] * period / ladder[None, :] <= 2.0, axis=1)]
        for start in range(0, m, MODE_BLOCK):
            blk = order[start:start + MODE_BLOCK]
            kb = k_stable[blk].copy()
            todo = np.ones(blk.size, dtype=bool)
            while np.any(todo):
                for k in np.unique(kb[todo]):
                    sel = np.flatnonzero(todo & (kb == k))
                    b = blk[sel]
                    d, v, ad, av = _propagate_block(omega[b], int(k), forcing, P[b], C[:, b],
                                                    q0[b], qd0[b], period, n_steps)
                    s_d = np.maximum(np.abs(disp).max(axis=1), np.abs(d).max(axis=1))
                    s_v = np.maximum(np.abs(vel).max(axis=1), np.abs(v).max(axis=1))
                    drift = per_step_drift(omega[b] * period / k) * max(n_steps, 1) * k
                    bad = (np.any(ad * drift > drift_tol * s_d[:, None] / np.sqrt(m), axis=0)
                           | np.any(av * drift > drift_tol * s_v[:, None] / np.sqrt(m), axis=0))
                    bad &= k < ladder[-1]
                    good = ~bad
                    if np.any(good):
                        # contributions are linear per mode: recompute only the accepted ones
                        if np.all(good):
                            disp += d
                            vel += v
                        else:
                            g = b[good]
                            dg, vg, _, _ = _propagate_block(omega[g], int(k), forcing, P[g],
                                                            C[:, g], q0[g], qd0[g], period,
                                                            n_steps)
                            disp += dg
                            vel += vg
                        ks[b[good]] = k
                        todo[sel[good]] = False
                    nxt = np.searchsorted(ladder, k, side="right")
                    kb[sel[bad]] = ladder[min(nxt, ladder.size - 1)]
    stats = {"nfev": int(forcing.nfev), "nsteps": int(np.sum(ks) * max(n_steps, 0)),
             "substeps": ks}
    return disp, vel, stats


# --------------------------------------------------------------------------- driver


def _normalise_directions(r, excitation, n):
    if isinstance(r, Mapping):
        if not isinstance(excitation, Mapping):
            excitation = {d: excitation for d in r}
        missing = set(r) - set(excitation)
        if missing:
            raise RingsuiteError(f"no excitation given for direction(s) {sorted(missing)}")
        names = list(r)
    else:
        if isinstance(excitation, Mapping):
            raise RingsuiteError("excitation is a dict of directions but r is a single vector")
        names = ["base"]
        r, excitation = {"base": r}, {"base": excitation}
    vecs = {}
    for d in names:
        v = np.asarray(r[d], dtype=float).ravel()
        if v.shape != (n,):
            raise RingsuiteError(f"influence vector {d!r} has {v.size} entries, model has {n}")
        if not np.all(np.isfinite(v)) or not np.any(v):
            raise RingsuiteError(f"influence vector {d!r} must be finite and non-zero")
        ex = excitation[d]
        for meth in ("displacement", "velocity", "acceleration"):
            if not callable(getattr(ex, meth, None)):
                raise RingsuiteError(f"excitation {d!r} has no {meth}(t) method")
        vecs[d] = v
    return names, vecs, {d: excitation[d] for d in names}


def _normalise_outputs(outputs, n):
    if not isinstance(outputs, Mapping) or not outputs:
        raise RingsuiteError("outputs must be a non-empty dict name -> selection vector/matrix")
    sel = {}
    for name, S in outputs.items():
        S = np.asarray(S.toarray() if scipy.sparse.issparse(S) else S, dtype=float)
        if S.shape[-1] != n or S.ndim > 2:
            raise RingsuiteError(f"output {name!r} must have {n} columns, got shape {S.shape}")
        sel[name] = S
    return sel


def run_base_excitation(M, K, r, outputs, excitation, duration: float = 10.0,
                        rate: float = 8000.0, cutoff_hz: float = 2000.0, *, loads=None,
                        initial: str = "relative_rest", drift_tol: float = 1e-9,
                        truncation_window: float | None = None,
                        static_correction: bool = False,
                        basis: ModalBasis | None = None) -> SweepResult:
    """Response of a clamped structure to prescribed clamp motion, sampled at ``rate``.

    Parameters
    ----------
    M, K : (n, n) arrays or sparse matrices
        Mass and stiffness of the clamped structure's free DOFs (SI).
    r : ndarray (n,) or dict[str, ndarray]
        Influence vector(s): free-DOF rigid-body displacement per unit clamp translation
        (see :func:`influence_vector`). A dict gives several directions, e.g.
        ``{"axial": r_ax, "radial": r_rad}``, each with its own excitation.
    outputs : dict[str, ndarray]
        Output name → selection vector (n,) or matrix (k, n), e.g. ``{"axial": e_w_tip}``.
    excitation : object or dict[str, object]
        Clamp motion with vectorised ``displacement(t)``, ``velocity(t)``,
        ``acceleration(t)`` (see :mod:`ringsuite.dynamics.excitation`); a dict keyed like ``r``,
        or one object used for every direction.
    duration, rate : float
        Length (s) and sample rate (Hz); samples at ``n / rate``, n = 0..N−1 with
        ``N = round(duration · rate)``.
    cutoff_hz : float
        Modes above this frequency are dropped (``inf`` keeps all).
    loads : dict[str, ndarray], optional
        Effective load vectors per direction replacing ``M r_d`` (consistent-mass models:
        ``M_ff r + M_fc e`` from :func:`influence_vector`).
    initial : {"relative_rest", "absolute_rest"}
        ``relative_rest``: q = q̇ = 0 at t = 0 (the structure moves with the clamp);
        ``absolute_rest``: q = 0, q̇ = −Σ r_d ż_d(0) (the structure is at rest).
    drift_tol : float
        Per-mode accumulated phase/amplitude drift allowed when choosing sub-steps.
    truncation_window : float, optional
        If given (s), measure the truncation error over ``[0, window]`` against the full
        model solved through all of its modes.
    static_correction : bool
        Add the dropped modes' quasi-static response (mode-acceleration method):
        ``q += −(K⁻¹ − Φ Ω⁻² Φᵀ) Σ_d p_d a_d(t)`` and its rate with the jerk ``ȧ_d``
        (the excitation needs a ``jerk(t)`` method). Exact for modes far above the forcing.
    basis : ModalBasis, optional
        Pre-computed modes (skips the eigen solve).

    Returns
    -------
    SweepResult
    """
    t_wall = time.perf_counter()
    Mc = _as_dense_or_sparse(M, "M")
    Kc = _as_dense_or_sparse(K, "K")
    n = Mc.shape[0]
    names, rvec, exc = _normalise_directions(r, excitation, n)
    sel = _normalise_outputs(outputs, n)
    if not (duration > 0 and np.isfinite(duration)):
        raise RingsuiteError(f"duration must be positive, got {duration}")
    if not (rate > 0 and np.isfinite(rate)):
        raise RingsuiteError(f"rate must be positive, got {rate}")
    if initial not in ("relative_rest", "absolute_rest"):
        raise RingsuiteError(f"initial must be 'relative_rest' or 'absolute_rest', got {initial!r}")
    n_samples = round(duration * rate)
    if n_samples < 1:
        raise RingsuiteError("duration * rate gives no samples")
    period = 1.0 / rate
    load = {}
    for d in names:
        if loads is not None and d in loads:
            load[d] = np.asarray(loads[d], dtype=float).ravel()
            if load[d].shape != (n,):
                raise RingsuiteError(f"load vector {d!r} must have {n} entries")
        else:
            load[d] = np.asarray(Mc @ rvec[d]).ravel()

    t_eig = time.perf_counter()
    if basis is None:
        basis = modal_basis(Mc, Kc, cutoff_hz)
    eigen_time = time.perf_counter() - t_eig
    t_solve = time.perf_counter()

    t = np.arange(n_samples) * period
    rows = {name: S.reshape(-1, n) for name, S in sel.items()}
    C_all = np.concatenate([rows[name] for name in sel], axis=0)
    disp, vel, stats = _solve_modes(basis, load, exc, names, rvec, C_all, period, n_samples,
                                    initial, drift_tol)
    if static_correction:
        _add_static_correction(Kc, basis, load, exc, names, C_all, t, disp, vel)
    zs = {d: np.asarray(exc[d].displacement(t), dtype=float) for d in names}
    vs = {d: np.asarray(exc[d].velocity(t), dtype=float) for d in names}
    out = {}
    i0 = 0
    for name, S in sel.items():
        k = rows[name].shape[0]
        rd, rv = disp[i0:i0 + k], vel[i0:i0 + k]
        ad, av = rd.copy(), rv.copy()
        for d in names:
            rs = rows[name] @ rvec[d]
            ad += np.outer(rs, zs[d])
            av += np.outer(rs, vs[d])
        shape = (n_samples,) if S.ndim == 1 else (k, n_samples)
        out[name] = tuple(x.reshape(shape) for x in (ad, av, rd, rv))
        i0 += k
    wall = time.perf_counter() - t_solve

    trunc = TruncationInfo(float(cutoff_hz), int(basis.frequencies_hz.size), n)
    if truncation_window is not None:
        trunc = _truncation(Mc, Kc, basis, load, exc, names, rvec, C_all, sel, rows, period,
                            truncation_window, initial, drift_tol, disp, static_correction)
    elif static_correction:
        trunc = TruncationInfo(float(cutoff_hz), int(basis.frequencies_hz.size), n,
                               static_correction=True)
    del t_wall
    return SweepResult(
        t=t,
        displacement={k_: v[0] for k_, v in out.items()},
        velocity={k_: v[1] for k_, v in out.items()},
        displacement_relative={k_: v[2] for k_, v in out.items()},
        velocity_relative={k_: v[3] for k_, v in out.items()},
        excitation=zs,
        excitations=dict(exc),
        modal_frequencies_hz=basis.frequencies_hz.copy(),
        substeps=stats["substeps"],
        nfev=stats["nfev"],
        nfev_model=0,
        nsteps=stats["nsteps"],
        wall_time_s=wall,
        eigen_time_s=eigen_time,
        truncation=trunc,
    )


def _solve_modes(basis, load, exc, names, rvec, C_all, period, n_samples, initial, drift_tol):
    Phi = basis.shapes
    P = np.stack([Phi.T @ load[d] for d in names], axis=1)
    qd0 = None
    if initial == "absolute_rest":
        # q̇(0) = -Σ r_d ż_d(0) -> modal: Φᵀ M q̇(0) = -Σ P_d ż_d(0)
        qd0 = -sum(P[:, i] * float(exc[d].velocity(0.0)) for i, d in enumerate(names))
    accs = [exc[d].acceleration for d in names]
    return propagate_modes(basis.omega, P, accs, period, n_samples, C_all @ Phi,
                           qd0=qd0, drift_tol=drift_tol)


def _add_static_correction(Kc, basis, load, exc, names, C_all, t, disp, vel):
    """Add −C (K⁻¹ − Φ Ω⁻² Φᵀ) p_d a_d(t) (and the jerk term) in place."""
    for d in names:
        if not callable(getattr(exc[d], "jerk", None)):
            raise RingsuiteError(f"static_correction needs a jerk(t) method on excitation {d!r}")
        p = load[d]
        if scipy.sparse.issparse(Kc):
            kp = scipy.sparse.linalg.spsolve(Kc.tocsc(), p)
        else:
            kp = np.linalg.solve(Kc, p)
        Phi = basis.shapes
        resid = kp - Phi @ ((Phi.T @ p) / basis.omega**2)
        row = C_all @ resid
        disp -= np.outer(row, exc[d].acceleration(t))
        vel -= np.outer(row, exc[d].jerk(t))


def _truncation(Mc, Kc, basis, load, exc, names, rvec, C_all, sel, rows, period, window,
                initial, drift_tol, disp_reduced, static_correction=False):
    if not window > 0:
        raise RingsuiteError(f"truncation_window must be positive, got {window}")
    n_w = min(disp_reduced.shape[1], max(2, round(window / period)))
    full = modal_basis(Mc, Kc, np.inf)
    d_full, _, _ = _solve_modes(full, load, exc, names, rvec, C_all, period, n_w, initial,
                                drift_tol)
    errs = {}
    i0 = 0
    for name in sel:
        k = rows[name].shape[0]
        ref = d_full[i0:i0 + k]
        diff = disp_reduced[i0:i0 + k, :n_w] - ref
        scale = np.abs(ref).max()
        errs[name] = float(np.abs(diff).max() / scale) if scale > 0 else float(np.abs(diff).max())
        i0 += k
    return TruncationInfo(float(basis.cutoff_hz), int(basis.frequencies_hz.size),
                          int(Mc.shape[0]), float(n_w * period), errs, bool(static_correction))
