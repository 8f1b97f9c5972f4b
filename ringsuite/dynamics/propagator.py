"""The exact RKN12 step map of a (damped) modal oscillator, used as a linear filter.

For one mode ``q'' = −ω² q + g(t)`` an RKN step of length h is *linear* in the state and
in the 17 stage forcings ``G_i = g(t_n + c_i h)``: with the stage matrix ``A`` (17×17,
strictly lower triangular) the stage equations ``k = −ω²(1 q + h c q') − ω² h² A k + G``
give ``k = S⁻¹(G − ω²(1 q + h c q'))`` with ``S = I + ω² h² A``, so::

    [q, q']ₙ₊₁ = T [q, q']ₙ + F Gₙ
    F = [h² bᵀ; h b'ᵀ] S⁻¹                        (2×17)
    T = [[1, h], [0, 1]] − ω² F [1, h c]           (2×2)

``k`` sub-steps per output sample of period Δ = k h compose to
``Tₖ = Tᵏ`` and ``Fₖ = [Tᵏ⁻¹F, Tᵏ⁻²F, …, F]`` (2×17k), so the sampled response obeys the
first-order recurrence ``xₙ₊₁ = Tₖ xₙ + Fₖ Gₙ``. It is diagonalised (in the scaled state
``(q, q'/ω)``): ``x = 2 Re(v ζ)`` with the complex one-pole recurrence
``ζₙ₊₁ = λ ζₙ + ℓ Fₖ Gₙ``, which
:func:`ringsuite.dynamics.modal_propagation.propagate_modes` runs for all modes at once
as a blocked scan (equal to :func:`scipy.signal.lfilter`, tested).
The result is *exactly* what the RKN12 stepper would produce (up to round-off), with
no evaluation of the model and no per-sample evaluation of the forcing beyond the stage
times.

Sub-step choice: the homogeneous map has eigenvalues ``λ = |λ| e^{±iθ}``; its error per
step in phase and amplitude, ``e(x) = |θ − x| + ||λ| − 1|`` with ``x = ωh``, grows like x¹³
(RKN12's interval of periodicity ends near x ≈ 3.4). :func:`choose_substeps` is the a-priori
rule: per mode the smallest k (from 1, 2, 3, 4, 6, 8, 12, 16, …) whose accumulated drift over
the run, ``(n_steps) · e(ωΔ/k)``, stays below a tolerance. ``propagate_modes`` uses the
a-posteriori form, which weights the drift by each mode's share of the output.

Damping (``zeta=`` on :func:`step_matrices`, :func:`sample_matrices`, :func:`choose_substeps`):
``η̈ + 2ζω η̇ + ω² η = g`` is, over one step and with ``y(s) = e^{ζωs} η(t_n + s)``, the
undamped equation ``y'' = −ω²(1 − ζ²) y + e^{ζωs} g`` (no y' term, so RKN12 keeps its order);
the damped map is that equation's RKN12 step mapped back, still linear in the state and in
the same 17 stage forcings, and equal to the undamped map at ζ = 0 bit for bit. Derivation
in ``docs/damping.md``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ringsuite.dynamics.rkn12_tableau import rkn12_tableau
from ringsuite.errors import RingsuiteError

#: Candidate sub-step counts (k h = sample period).
SUBSTEP_LADDER: tuple[int, ...] = tuple(
    sorted({round(b * 2**e) for e in range(0, 16) for b in (1, 1.5)} - {0}))


def _check_zeta(omega: np.ndarray, zeta) -> np.ndarray:
    """Damping ratios broadcast to ``omega``'s shape, checked finite and ≥ 0."""
    if zeta is None:
        return np.zeros_like(omega)
    z = np.broadcast_to(np.asarray(zeta, dtype=float), omega.shape).copy()
    if not np.all(np.isfinite(z)) or np.any(z < 0):
        raise RingsuiteError(f"damping ratios must be finite and >= 0, got {np.asarray(zeta)}")
    return z


def _undamped_step(w2: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """RKN12 step matrices of ``y'' = −w2 y + g`` for signed ``w2`` (m,): T (m,2,2), F (m,2,17)."""
    tab = rkn12_tableau()
    w2 = np.asarray(w2, dtype=float)[:, None, None]
    s = tab.stages
    S = np.eye(s)[None] + w2 * h * h * tab.a[None]
    rhs = np.stack([h * h * tab.b, h * tab.bp], axis=1)  # (17, 2)
    # F = rhs^T S^-1  <=>  F^T = S^-T rhs
    Ft = np.linalg.solve(np.swapaxes(S, 1, 2), np.broadcast_to(rhs, (w2.shape[0], s, 2)))
    F = np.swapaxes(Ft, 1, 2)  # (m, 2, 17)
    basis = np.stack([np.ones(s), h * tab.c], axis=1)  # (17, 2)
    T = np.array([[1.0, h], [0.0, 1.0]])[None] - w2 * (F @ basis)
    return T, F


def step_matrices(omega: np.ndarray, h: float, zeta=None) -> tuple[np.ndarray, np.ndarray]:
    """RKN12 single-step transfer ``T`` (m, 2, 2) and forcing ``F`` (m, 2, 17) matrices.

    Without damping, one RKN12 step of ``η̈ = −ω² η + g``. With damping ratios ``zeta``,
    one step of ``η̈ + 2ζω η̇ + ω² η = g``, taken as the RKN12 step of the undamped
    equation that ``y(s) = e^{σs} η(t_n + s)`` (σ = ζω) satisfies over the step,
    ``y'' = −ω²(1 − ζ²) y + e^{σs} g(t_n + s)``, mapped back (derivation in
    ``docs/damping.md``)::

        T = e^{−σh} L⁻¹ T₀ L,   F = L⁻¹ F₀ diag(e^{−σ(1 − c_i)h}),   L = [[1, 0], [σ, 1]]

    with T₀, F₀ the undamped matrices at ω_d² = ω²(1 − ζ²) (negative when ζ > 1).
    ζ = 0 gives the undamped matrices bit for bit.

    Parameters
    ----------
    omega : ndarray, shape (m,)
        Circular natural frequencies (rad/s).
    h : float
        Step (s).
    zeta : float or ndarray, shape (m,), optional
        Modal damping ratios (dimensionless, ≥ 0); default 0.
    """
    omega = np.asarray(omega, dtype=float)
    z = _check_zeta(omega, zeta)
    sigma = z * omega
    T0, F0 = _undamped_step(omega**2 * (1.0 - z * z), h)
    L = np.zeros((omega.size, 2, 2))
    L[:, 0, 0] = L[:, 1, 1] = 1.0
    Linv = L.copy()
    L[:, 1, 0] = sigma
    Linv[:, 1, 0] = -sigma
    T = np.exp(-sigma * h)[:, None, None] * (Linv @ T0 @ L)
    c = rkn12_tableau().c
    F = (Linv @ F0) * np.exp(-sigma[:, None] * ((1.0 - c)[None, :] * h))[:, None, :]
    return T, F


def sample_matrices(omega: np.ndarray, period: float, k: int,
                    zeta=None) -> tuple[np.ndarray, np.ndarray]:
    """Transfer ``Tᵏ`` (m, 2, 2) and forcing (m, 2, 17k) over one sample of k sub-steps.

    The forcing columns are ordered sub-step by sub-step, stage by stage, matching stage
    times ``t_n + (j + c_i) Δ/k`` for j = 0..k−1, i = 0..16.

    Parameters
    ----------
    omega : ndarray, shape (m,)
        Circular natural frequencies (rad/s).
    period : float
        Sample period Δ (s).
    k : int
        RKN12 steps per sample.
    zeta : float or ndarray, shape (m,), optional
        Modal damping ratios (≥ 0); see :func:`step_matrices`. Default 0 (undamped).
    """
    T, F = step_matrices(omega, period / k, zeta)
    blocks = [F]
    Tk = T.copy()
    for _ in range(k - 1):
        blocks.append(Tk @ F)
        Tk = T @ Tk
    # Tk = T^k; forcing of sub-step j is T^(k-1-j) F
    return Tk, np.concatenate(blocks[::-1], axis=2)


X_FIT = 1.2  # below this the per-step error is extrapolated as C x^13 (round-off hides it)


@lru_cache(maxsize=1)
def _drift_table() -> tuple[np.ndarray, np.ndarray]:
    """Per-step phase+amplitude error e(x) of the homogeneous RKN12 map on a grid of x = ωh.

    Computed from the eigenvalues of T for x ≥ X_FIT; below, where float64 round-off
    (~1e-16) swamps it, the leading term C x¹³ is used with C fitted at X_FIT.
    """
    x = np.linspace(X_FIT, 3.3, 2101)
    T, _ = step_matrices(x, 1.0)
    lam = np.linalg.eigvals(T)
    lam = lam[np.arange(x.size), np.argmax(lam.imag, axis=1)]
    err = np.abs(np.abs(np.angle(lam)) - x) + np.abs(np.abs(lam) - 1.0)
    return x, np.maximum.accumulate(err)  # monotone envelope


def per_step_drift(x: np.ndarray) -> np.ndarray:
    """Per-step error e(x) of the homogeneous RKN12 map at ``x = ωh`` (inf beyond 3.3)."""
    grid, err = _drift_table()
    x = np.asarray(x, dtype=float)
    small = err[0] * (np.minimum(x, X_FIT) / X_FIT) ** 13
    out = np.where(x < X_FIT, small, np.interp(x, grid, err))
    return np.where(x > grid[-1], np.inf, out)


def damped_step_error(omega, zeta, h) -> np.ndarray:
    """Per-step error of the homogeneous damped RKN12 map, relative to an undamped amplitude.

    Underdamped (ζ < 1): the map's eigenvalues are ``e^{−σh} λ₀(ω_d h)``, those of the exact
    flow ``e^{(−σ ± iω_d)h}``, so the error is ``e^{−σh} e(ω_d h)`` with
    :func:`per_step_drift` (exactly ``e(ωh)`` at ζ = 0). Critically and overdamped (ζ ≥ 1):
    ``e^{−σh} ‖D⁻¹(T₀ − E₀)D‖_max`` with the exact flow ``E₀`` of ``y'' = κ² y``
    (κ = ω√(ζ² − 1)) in the state ``(y, h y')``.

    Parameters
    ----------
    omega, zeta, h : array_like, broadcastable
        Circular frequency (rad/s), damping ratio (≥ 0) and step (s).
    """
    omega, zeta, h = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                           for v in (omega, zeta, h)))
    shape = omega.shape
    omega, zeta, h = omega.ravel(), zeta.ravel(), h.ravel()
    sigma_h = zeta * omega * h
    out = np.empty(omega.size)
    under = zeta < 1.0
    out[under] = np.exp(-sigma_h[under]) * per_step_drift(
        omega[under] * np.sqrt(1.0 - zeta[under] ** 2) * h[under])
    over = np.flatnonzero(~under)
    for j in over:  # few modes, if any
        kap = omega[j] * np.sqrt(zeta[j] ** 2 - 1.0)
        x = kap * h[j]
        T0, _ = _undamped_step(np.array([-(kap**2)]), float(h[j]))
        shx = np.sinh(x) / x if x > 0 else 1.0
        E0 = np.array([[np.cosh(x), h[j] * shx], [x * x * shx / h[j], np.cosh(x)]])
        D = np.array([1.0, h[j]])
        err = (T0[0] - E0) * D[None, :] / D[:, None]
        out[j] = np.exp(-sigma_h[j]) * np.abs(err).max()
    return out.reshape(shape)


def accumulated_drift(omega, zeta, h, n_steps) -> np.ndarray:
    """Bound of the drift accumulated over ``n_steps`` steps, relative to the output scale.

    ``damped_step_error · min(n_steps, 1 / (1 − r))`` with r the modulus of the map's
    dominant eigenvalue: a per-step error δ grows like ``n rⁿ δ`` in a mode that decays
    like ``rⁿ``, which never exceeds ``δ / (1 − r)``. At ζ = 0 this is
    ``per_step_drift(ωh) · n_steps``.
    """
    omega, zeta, h, n = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                              for v in (omega, zeta, h, n_steps)))
    rate = zeta * omega - omega * np.sqrt(np.maximum(zeta * zeta - 1.0, 0.0))
    one_minus_r = -np.expm1(-rate * h)
    with np.errstate(divide="ignore"):
        n_eff = np.where(one_minus_r > 0, np.minimum(n, 1.0 / one_minus_r), n)
    return damped_step_error(omega, zeta, h) * n_eff


def stable_substeps(omega, period: float) -> np.ndarray:
    """The smallest sub-step count of :data:`SUBSTEP_LADDER` per mode with ωΔ/k ≤ 2 (inside
    RKN12's interval of periodicity, e(2) ≈ 1e-10 per step): where
    :func:`~ringsuite.dynamics.modal_propagation.propagate_modes` starts each mode; the
    ladder's top for a mode above its reach.

    Parameters
    ----------
    omega : float or ndarray, shape (m,)
        Circular frequencies (rad/s); damped ones (ω√(1 − ζ²)) for damped modes.
    period : float
        Output sample period Δ (s).
    """
    ladder = np.array(SUBSTEP_LADDER)
    x = np.atleast_1d(np.asarray(omega, dtype=float))[:, None] * period / ladder[None, :]
    ok = x <= 2.0
    ok[:, -1] = True
    return ladder[np.argmax(ok, axis=1)]


def choose_substeps(omega: np.ndarray, period: float, n_samples: int,
                    tol: float = 1e-10, zeta=None) -> np.ndarray:
    """Smallest sub-step count per mode with accumulated drift ≤ ``tol`` over the run.

    Parameters
    ----------
    omega : ndarray, shape (m,)
        Circular frequencies (rad/s).
    period : float
        Output sample period Δ (s).
    n_samples : int
        Number of output samples (the run has ``n_samples · k`` steps).
    tol : float
        Allowed accumulated relative drift of each mode's free oscillation.
    zeta : float or ndarray, shape (m,), optional
        Damping ratios; the drift is then :func:`accumulated_drift` (default: undamped).
    """
    omega = np.asarray(omega, dtype=float)
    ks = np.array(SUBSTEP_LADDER)
    if zeta is None:
        x = omega[:, None] * period / ks[None, :]
        drift = per_step_drift(x) * (n_samples * ks[None, :])
    else:
        z = _check_zeta(omega, zeta)
        drift = accumulated_drift(omega[:, None], z[:, None], period / ks[None, :],
                                  n_samples * ks[None, :])
    ok = drift <= tol
    ok[:, -1] = True
    return ks[np.argmax(ok, axis=1)]
