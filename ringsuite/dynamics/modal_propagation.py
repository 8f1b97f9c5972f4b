"""Modal propagation: undamped modal oscillators advanced by the exact RKN12 propagator.

:func:`propagate_modes` samples ``η̈_m + ω_m² η_m = −Σ_d P[m, d] a_d(t)`` at a fixed
rate. Each mode's sample map (:func:`ringsuite.dynamics.propagator.sample_matrices`) is
diagonalised in its scaled state; the clamp accelerations are evaluated once, in one
vectorised call, at every distinct stage time of every step (:class:`_StageForcing`),
folded onto the modes' forcing rows, and the recurrence runs as a blocked
cumulative-sum scan (:func:`_scan`).

A long propagation (the truncation check runs every mode of the full model) reports how
far it is through ``progress(fraction)``: the share of its work done, counted in RKN12
steps per sample (a block of b modes at k sub-steps costs b·k of them: its forcing
product and its stage times both grow as k), monotone, ending at 1.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ringsuite.dynamics.propagator import (
    SUBSTEP_LADDER,
    accumulated_drift,
    sample_matrices,
    stable_substeps,
)
from ringsuite.dynamics.rkn12_tableau import rkn12_tableau
from ringsuite.errors import RingsuiteError

#: Modes are processed in blocks of this many (bounds memory: samples × 2 × block floats).
MODE_BLOCK = 16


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
    # damped modes decay (|λ| < 1): keep λ^-B finite (e^300) within a block
    decay = float(np.max(-np.log(np.abs(lam)))) if lam.size else 0.0
    B = int(min(SCAN_BLOCK, max(1, 300.0 / max(decay, 1e-300))))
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

    def release_below(self, k: int) -> None:
        """Drop the windows of sub-step counts below ``k`` (no later block asks for them:
        blocks come in ascending frequency, and a mode only ever moves to a larger k). The
        windows of one k hold 15k + 1 floats per sample: keeping them all made the
        truncation check of a 1 s window pass 3.4 GB (docs/resources.md)."""
        for old in [j for j in self.cache if j < k]:
            del self.cache[old]


def stage_forcing_floats(omega_max: float, period: float, n_samples: int,
                         n_functions: int = 1) -> int:
    """Most floats :func:`propagate_modes` holds in its stage forcing (:class:`_StageForcing`)
    for modes up to ``omega_max`` [rad/s] over ``n_samples`` samples of ``period`` [s]:
    while the windows of the top sub-step count k (:func:`stable_substeps`) are evaluated,
    its stage times and values (15k + 1 per sample each) coexist with the windows of the
    ladder's step below, not yet released; ``n_functions`` distinct accelerations each
    have their own. Their sum dominates a propagation of a full model (the truncation
    check: 2.83 GB at a 1 s window, docs/resources.md)."""
    k = int(stable_substeps(omega_max, period)[0])
    i = SUBSTEP_LADDER.index(k)
    below = SUBSTEP_LADDER[i - 1] if i else 0
    per_sample = _DISTINCT * (2 * k + below) + 3
    return int(n_functions * max(n_samples - 1, 0) * per_sample)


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


def _propagate_block(omega, k, forcing, P, C, q0, qd0, period, n_steps, zeta):
    """Propagate modes sharing sub-step count k; return output contributions and amplitudes."""
    w = omega
    Tk, Fk = sample_matrices(w, period, k, zeta)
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


class _Work:
    """Share of a propagation done, reported to ``progress(fraction)``: RKN12 steps per
    sample spent over those spent plus those still planned; monotone, 1 at the end."""

    def __init__(self, progress: Callable[[float], None] | None, planned: float) -> None:
        self.progress, self.spent, self.planned, self.last = progress, 0.0, planned, 0.0
        self.report(0.0)

    def report(self, fraction: float) -> None:
        self.last = max(self.last, min(1.0, fraction))
        if self.progress is not None:
            self.progress(self.last)

    def spend(self, steps: float, still_planned: float) -> None:
        """``steps`` more done (b·k of a block); ``still_planned`` left (Σ k of the rest)."""
        self.spent += steps
        total = self.spent + still_planned
        self.report(self.spent / total if total > 0 else 1.0)


def propagate_modes(omega, modal_load, accelerations, period, n_samples, output_shapes,
                    q0=None, qd0=None, substeps=None, drift_tol=1e-9, zeta=None,
                    progress: Callable[[float], None] | None = None):
    """Sampled response of modal oscillators by the exact (damped) RKN12 propagator.

    Solves ``η̈_m + 2ζ_m ω_m η̇_m + ω_m² η_m = −Σ_d P[m, d] a_d(t)`` from
    ``η(0) = q0, η̇(0) = qd0`` (``docs/damping.md``: the damped step is the RKN12 step of
    ``y = e^{ζωs} η``, full order; ζ = 0 is the undamped map bit for bit) and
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
    zeta : float or ndarray, shape (m,), optional
        Modal damping ratios, 0 ≤ ζ < 1 (default 0: undamped).
    progress : callable(float), optional
        Called with the share of the work done (0 first, then after every block of
        modes, 1 last; monotone; see the module docstring).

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
    zeta = np.zeros(m) if zeta is None else np.broadcast_to(
        np.asarray(zeta, dtype=float), (m,)).copy()
    if not np.all(np.isfinite(zeta)) or np.any(zeta < 0) or np.any(zeta >= 1):
        raise RingsuiteError("modal damping ratios must lie in [0, 1): the propagator follows "
                             "oscillating modes (an overdamped mode has no natural frequency)")
    q0 = np.zeros(m) if q0 is None else np.asarray(q0, dtype=float)
    qd0 = np.zeros(m) if qd0 is None else np.asarray(qd0, dtype=float)
    n_steps = n_samples - 1
    forcing = _StageForcing(accelerations, period, n_steps)
    disp = np.zeros((C.shape[0], n_samples))
    vel = np.zeros((C.shape[0], n_samples))

    def run(b: np.ndarray, k: int) -> tuple:
        return _propagate_block(omega[b], k, forcing, P[b], C[:, b], q0[b], qd0[b], period,
                                n_steps, zeta[b])

    if substeps is not None:
        ks = np.broadcast_to(np.asarray(substeps, dtype=int), (m,)).copy()
        _run_fixed(run, forcing, ks, disp, vel, _Work(progress, float(np.sum(ks))))
    else:
        # smallest k with ω_dΔ/k <= 2 (inside the periodicity interval, e(2) ~ 1e-10)
        k_stable = stable_substeps(omega * np.sqrt(1.0 - zeta**2), period)

        def drift_of(b: np.ndarray, k: int) -> np.ndarray:
            return accumulated_drift(omega[b], zeta[b], period / k, max(n_steps, 1) * k)

        ks = _run_adaptive(run, forcing, np.argsort(omega), k_stable, drift_of, drift_tol,
                           disp, vel, _Work(progress, float(np.sum(k_stable))))
    stats = {"nfev": int(forcing.nfev), "nsteps": int(np.sum(ks) * max(n_steps, 0)),
             "substeps": ks}
    return disp, vel, stats


def _run_fixed(run, forcing: _StageForcing, ks: np.ndarray, disp: np.ndarray,
               vel: np.ndarray, work: _Work) -> None:
    """Propagate every mode at its given sub-step count, adding into ``disp``, ``vel``."""
    left = float(np.sum(ks))
    for k in np.unique(ks):
        forcing.release_below(int(k))
        modes = np.flatnonzero(ks == k)
        for start in range(0, modes.size, MODE_BLOCK):
            b = modes[start:start + MODE_BLOCK]
            d, v, _, _ = run(b, int(k))
            disp += d
            vel += v
            left -= b.size * k
            work.spend(b.size * k, left)
    work.report(1.0)


def _run_adaptive(run, forcing: _StageForcing, order: np.ndarray, k_stable: np.ndarray,
                  drift_of, drift_tol: float, disp: np.ndarray, vel: np.ndarray,
                  work: _Work) -> np.ndarray:
    """Propagate the modes in ``order`` by blocks, each at the smallest sub-step count of
    the ladder whose drift bound meets ``drift_tol`` (see :func:`propagate_modes`), adding
    into ``disp``, ``vel``; the sub-step count of each mode."""
    ladder = np.array(SUBSTEP_LADDER)
    m = order.size
    ks = np.empty(m, dtype=int)
    # the smallest k any mode from here on starts at (damping can reorder ω_d against ω)
    k_floor = np.minimum.accumulate(k_stable[order][::-1])[::-1]
    for start in range(0, m, MODE_BLOCK):
        blk = order[start:start + MODE_BLOCK]
        later = float(np.sum(k_stable[order[start + MODE_BLOCK:]]))
        kb = k_stable[blk].copy()
        forcing.release_below(int(k_floor[start]))
        todo = np.ones(blk.size, dtype=bool)
        while np.any(todo):
            for k in np.unique(kb[todo]):
                sel = np.flatnonzero(todo & (kb == k))
                b = blk[sel]
                d, v, ad, av = run(b, int(k))
                spent = b.size * k
                s_d = np.maximum(np.abs(disp).max(axis=1), np.abs(d).max(axis=1))
                s_v = np.maximum(np.abs(vel).max(axis=1), np.abs(v).max(axis=1))
                drift = drift_of(b, k)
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
                        dg, vg, _, _ = run(b[good], int(k))
                        disp += dg
                        vel += vg
                        spent += np.count_nonzero(good) * k
                    ks[b[good]] = k
                    todo[sel[good]] = False
                nxt = np.searchsorted(ladder, k, side="right")
                kb[sel[bad]] = ladder[min(nxt, ladder.size - 1)]
                work.spend(spent, later + float(np.sum(kb[todo])))
    work.report(1.0)
    return ks
