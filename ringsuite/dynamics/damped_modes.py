"""Damped modal oscillators under stage-time forcing, by the exact damped RKN12 map.

A self-contained driver of :func:`ringsuite.dynamics.propagator.sample_matrices` with
damping ratios: it solves ::

    η̈_m + 2ζ_m ω_m η̇_m + ω_m² η_m = −Σ_d P[m, d] a_d(t)

and returns ``C η`` and ``C η̇`` at ``t_n = n Δ``. It is the reference path for damped
sweeps until :func:`ringsuite.dynamics.base_excitation.propagate_modes` takes ζ (the
algorithm is the same: forcing evaluated once at the distinct stage times, each mode's
2×2 sample map diagonalised into a complex one-pole recurrence); the recurrence here is
run by :func:`scipy.signal.lfilter`, which needs no block size and so has no overflow
limit for strongly damped modes. Underdamped modes only (0 ≤ ζ < 1).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy.signal import lfilter

from ringsuite.dynamics.propagator import choose_substeps, sample_matrices
from ringsuite.dynamics.rkn12_tableau import rkn12_tableau
from ringsuite.errors import RingsuiteError

#: Stage nodes c_0..c_14 are distinct; c_15 = c_16 = 1 fall on the next step's c_0 = 0.
DISTINCT_STAGES = 15


def stage_times(n_steps: int, period: float, k: int) -> np.ndarray:
    """The ``15 k n_steps + 1`` distinct stage times (s) of ``n_steps`` samples of k sub-steps."""
    c = rkn12_tableau().c[:DISTINCT_STAGES]
    sub = (np.arange(k)[:, None] + c[None, :]).ravel() * (period / k)
    tau = (np.arange(n_steps)[:, None] * period + sub[None, :]).ravel()
    return np.append(tau, n_steps * period)


def fold_stages(F: np.ndarray, k: int) -> np.ndarray:
    """Fold forcing columns (…, 17k) onto the 15k + 1 distinct stage times of a sample."""
    s = rkn12_tableau().stages
    out = np.zeros((*F.shape[:-1], DISTINCT_STAGES * k + 1), dtype=F.dtype)
    for j in range(k):
        cols = F[..., j * s:(j + 1) * s]
        out[..., j * DISTINCT_STAGES:(j + 1) * DISTINCT_STAGES] += cols[..., :DISTINCT_STAGES]
        out[..., (j + 1) * DISTINCT_STAGES] += cols[..., DISTINCT_STAGES] + cols[..., -1]
    return out


def _windows(values: np.ndarray, n_steps: int, k: int) -> np.ndarray:
    """(n_steps, 15k + 1) read-only view: the stage values of each sample interval."""
    width = DISTINCT_STAGES * k + 1
    return np.lib.stride_tricks.as_strided(
        values, shape=(n_steps, width),
        strides=(values.strides[0] * DISTINCT_STAGES * k, values.strides[0]), writeable=False)


def propagate_damped_modes(omega, zeta, modal_load, accelerations: Sequence[Callable],
                           period: float, n_samples: int, output_shapes, q0=None, qd0=None,
                           substeps=None, drift_tol: float = 1e-10
                           ) -> tuple[np.ndarray, np.ndarray, dict]:
    """Sampled response of damped modal oscillators (exact damped RKN12 sample maps).

    Parameters
    ----------
    omega : ndarray, shape (m,)
        Undamped circular natural frequencies (rad/s), positive.
    zeta : float or ndarray, shape (m,)
        Modal damping ratios, 0 ≤ ζ < 1.
    modal_load : ndarray, shape (m, n_dir)
        Modal participation ``P = Φᵀ p_d`` of each direction.
    accelerations : sequence of callables
        ``a_d(t)`` (vectorised over 1-D arrays of times in s), one per direction.
    period : float
        Sample period Δ (s).
    n_samples : int
        Number of samples N.
    output_shapes : ndarray, shape (n_out, m)
        ``C``: output rows of the mode shapes.
    q0, qd0 : ndarray, shape (m,), optional
        Initial modal displacement and velocity (default 0).
    substeps : int or ndarray of int, optional
        RKN12 steps per sample per mode; default
        :func:`~ringsuite.dynamics.propagator.choose_substeps` with ``zeta`` at ``drift_tol``.
    drift_tol : float
        Accumulated drift budget of the sub-step choice (relative).

    Returns
    -------
    disp, vel : ndarray, shape (n_out, N)
        ``C η`` and ``C η̇`` at the samples.
    stats : dict
        ``nfev`` (stage times at which the accelerations were evaluated), ``substeps``.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    m = omega.size
    if m == 0 or np.any(~np.isfinite(omega)) or np.any(omega <= 0):
        raise RingsuiteError("modal frequencies must be positive and finite")
    z = np.broadcast_to(np.asarray(zeta, dtype=float), (m,)).copy()
    if not np.all(np.isfinite(z)) or np.any(z < 0) or np.any(z >= 1):
        raise RingsuiteError(f"damping ratios must be in [0, 1) (underdamped), got {z}")
    P = np.asarray(modal_load, dtype=float).reshape(m, -1)
    accs = list(accelerations)
    if P.shape[1] != len(accs):
        raise RingsuiteError("modal_load needs one column per acceleration")
    C = np.asarray(output_shapes, dtype=float).reshape(-1, m)
    x0 = np.stack([np.zeros(m) if q0 is None else np.asarray(q0, dtype=float),
                   np.zeros(m) if qd0 is None else np.asarray(qd0, dtype=float)], axis=1)
    n_samples = int(n_samples)
    if n_samples < 1:
        raise RingsuiteError("need at least one sample")
    n_steps = n_samples - 1
    ks = (choose_substeps(omega, period, max(n_steps, 1), drift_tol, zeta=z)
          if substeps is None else np.broadcast_to(np.asarray(substeps, dtype=int), (m,)))
    disp = np.zeros((C.shape[0], n_samples))
    vel = np.zeros((C.shape[0], n_samples))
    nfev = 0
    for k in np.unique(ks):
        b = np.flatnonzero(ks == k)
        k = int(k)
        Tk, Fk = sample_matrices(omega[b], period, k, z[b])
        D = np.stack([np.ones(b.size), 1.0 / omega[b]], axis=1)   # scaled state (η, η̇/ω)
        lam_all, V = np.linalg.eig(Tk * D[:, :, None] / D[:, None, :])
        pick = np.argmax(lam_all.imag, axis=1)
        idx = np.arange(b.size)
        lam = lam_all[idx, pick]
        if np.any(lam.imag <= 0) or np.any(np.abs(lam) > 1 + 1e-9):
            raise RingsuiteError("damped RKN12 map is not oscillatory/stable for a mode; "
                                 "increase the sub-steps")
        v = V[idx, :, pick]
        ell = np.linalg.inv(V)[idx, pick, :]
        zeta0 = np.einsum("bi,bi->b", ell, x0[b] * D)
        u = np.zeros((max(n_steps, 0), b.size), dtype=complex)
        if n_steps > 0:
            beta = fold_stages(np.einsum("bi,bij->bj", ell * D, Fk), k)   # (b, 15k+1)
            tau = stage_times(n_steps, period, k)
            nfev += tau.size
            for d, acc in enumerate(accs):
                if not np.any(P[b, d]):
                    continue
                g = np.asarray(acc(tau), dtype=float)
                u += _windows(g, n_steps, k) @ (beta * -P[b, d][:, None]).T
        Z = np.empty((n_samples, b.size), dtype=complex)
        Z[0] = zeta0
        for j in range(b.size):
            if n_steps > 0:
                Z[1:, j] = lfilter([1.0], [1.0, -lam[j]], u[:, j], zi=[lam[j] * zeta0[j]])[0]
        cd = C[:, b] * v[None, :, 0]
        cv = C[:, b] * (v[:, 1] * omega[b])[None, :]
        disp += 2.0 * (Z @ cd.T).real.T
        vel += 2.0 * (Z @ cv.T).real.T
    return disp, vel, {"nfev": int(nfev), "substeps": np.asarray(ks, dtype=int).copy()}
