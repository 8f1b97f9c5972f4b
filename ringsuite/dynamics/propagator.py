"""The exact RKN12 step map of an undamped modal oscillator, used as a linear filter.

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
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ringsuite.dynamics.rkn12_tableau import rkn12_tableau

#: Candidate sub-step counts (k h = sample period).
SUBSTEP_LADDER: tuple[int, ...] = tuple(
    sorted({round(b * 2**e) for e in range(0, 16) for b in (1, 1.5)} - {0}))


def step_matrices(omega: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """RKN12 single-step transfer ``T`` (m, 2, 2) and forcing ``F`` (m, 2, 17) matrices.

    Parameters
    ----------
    omega : ndarray, shape (m,)
        Circular natural frequencies (rad/s).
    h : float
        Step (s).
    """
    tab = rkn12_tableau()
    w2 = np.asarray(omega, dtype=float)[:, None, None] ** 2
    s = tab.stages
    S = np.eye(s)[None] + w2 * h * h * tab.a[None]
    rhs = np.stack([h * h * tab.b, h * tab.bp], axis=1)  # (17, 2)
    # F = rhs^T S^-1  <=>  F^T = S^-T rhs
    Ft = np.linalg.solve(np.swapaxes(S, 1, 2), np.broadcast_to(rhs, (w2.shape[0], s, 2)))
    F = np.swapaxes(Ft, 1, 2)  # (m, 2, 17)
    basis = np.stack([np.ones(s), h * tab.c], axis=1)  # (17, 2)
    T = np.array([[1.0, h], [0.0, 1.0]])[None] - w2 * (F @ basis)
    return T, F


def sample_matrices(omega: np.ndarray, period: float, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Transfer ``Tᵏ`` (m, 2, 2) and forcing (m, 2, 17k) over one sample of k sub-steps.

    The forcing columns are ordered sub-step by sub-step, stage by stage, matching stage
    times ``t_n + (j + c_i) Δ/k`` for j = 0..k−1, i = 0..16.
    """
    T, F = step_matrices(omega, period / k)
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


def choose_substeps(omega: np.ndarray, period: float, n_samples: int,
                    tol: float = 1e-10) -> np.ndarray:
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
    """
    omega = np.asarray(omega, dtype=float)
    ks = np.array(SUBSTEP_LADDER)
    x = omega[:, None] * period / ks[None, :]
    drift = per_step_drift(x) * (n_samples * ks[None, :])
    ok = drift <= tol
    ok[:, -1] = True
    return ks[np.argmax(ok, axis=1)]
