"""A generic embedded Runge–Kutta–Nyström integrator for y'' = f(t, y).

Written in the style of :mod:`scipy.integrate`'s ``rk.py``: the method is a tableau held
as data (:class:`~ringsuite.dynamics.rkn12_tableau.RKNTableau`, by default the Dormand–El-Mikkawy–
Prince RKN12(10)17M pair) and one generic stepper, :func:`rkn_step`. The driver
:func:`solve_rkn` adds

* adaptive steps controlled by the embedded order-10 solution (``rtol``, ``atol``; the
  standard controller ``h_new = h · min(5, max(0.2, 0.9 · err^(-1/11)))``),
* a fixed-step mode (``step=h``: the span is cut into ``ceil(span / h)`` equal steps),
* output at requested times ``t_eval`` by **exact landing**: a step that would cross the
  next output time is shortened to end on it (the controller's proposal is kept for the
  step after, so landing does not shrink the step sequence). No interpolation is used, so
  every output has the method's full accuracy; the cost is up to one extra step per output
  point. For a dense output grid on a *linear* system use the exact RKN12 propagator of
  :mod:`ringsuite.dynamics.base_excitation` instead, which needs no per-sample evaluations.

``f`` is called as ``f(t, y)`` with ``y`` of shape ``(n,)`` and must return shape ``(n,)``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ringsuite.dynamics.rkn12_tableau import RKNTableau, rkn12_tableau
from ringsuite.errors import RingsuiteError

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 5.0


@dataclass(frozen=True)
class RKNResult:
    """Solution of ``y'' = f(t, y)``, shaped like :func:`scipy.integrate.solve_ivp`'s.

    Attributes
    ----------
    t : ndarray, shape (n_points,)
        Output times (s, or the unit of ``t``): ``t_eval`` if given, else every step end.
    y, yp : ndarray, shape (n, n_points)
        Solution and its derivative at ``t``.
    nfev : int
        Number of evaluations of ``f``.
    njev : int
        Always 0 (the method is explicit; no Jacobian).
    nsteps : int
        Accepted steps.
    nrejected : int
        Rejected steps (adaptive mode).
    status : int
        0 success, -1 failure (step-size underflow or step limit).
    message : str
        Reason for termination.
    success : bool
        ``status == 0``.
    """

    t: np.ndarray
    y: np.ndarray
    yp: np.ndarray
    nfev: int
    njev: int
    nsteps: int
    nrejected: int
    status: int
    message: str
    success: bool


def rkn_step(
    fun: Callable[[float, np.ndarray], np.ndarray],
    t: float,
    y: np.ndarray,
    yp: np.ndarray,
    h: float,
    tableau: RKNTableau,
    k0: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Take one step of an embedded RKN pair.

    Parameters
    ----------
    fun : callable
        ``f(t, y)``.
    t, y, yp : float, ndarray, ndarray
        State at the start of the step.
    h : float
        Step (may be negative).
    tableau : RKNTableau
        The pair.
    k0 : ndarray, optional
        ``f(t, y)`` if already known (saves one evaluation).

    Returns
    -------
    y_new, yp_new : ndarray
        High-order solution at ``t + h``.
    err_y, err_yp : ndarray
        Embedded error estimates (high minus low order) of position and velocity.
    """
    c, a = tableau.c, tableau.a
    s = tableau.stages
    k = np.empty((s, *np.shape(y)))
    k[0] = fun(t, y) if k0 is None else k0
    h2 = h * h
    for i in range(1, s):
        yi = y + (c[i] * h) * yp + h2 * np.tensordot(a[i, :i], k[:i], axes=1)
        k[i] = fun(t + c[i] * h, yi)
    y_new = y + h * yp + h2 * np.tensordot(tableau.b, k, axes=1)
    yp_new = yp + h * np.tensordot(tableau.bp, k, axes=1)
    err_y = h2 * np.tensordot(tableau.b - tableau.bhat, k, axes=1)
    err_yp = h * np.tensordot(tableau.bp - tableau.bphat, k, axes=1)
    return y_new, yp_new, err_y, err_yp


def _initial_step(fun, t0, y0, yp0, f0, direction, rtol, atol, order) -> float:
    """Hairer–Wanner initial step estimate applied to the first-order form (y, y')."""
    x0 = np.concatenate([y0, yp0])
    dx0 = np.concatenate([yp0, f0])
    scale = atol + rtol * np.abs(x0)
    d0 = np.sqrt(np.mean((x0 / scale) ** 2))
    d1 = np.sqrt(np.mean((dx0 / scale) ** 2))
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    y1 = y0 + h0 * direction * yp0
    yp1 = yp0 + h0 * direction * f0
    f1 = fun(t0 + h0 * direction, y1)
    d2 = np.sqrt(np.mean((np.concatenate([yp1 - yp0, f1 - f0]) / scale) ** 2)) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (order + 1))
    return min(100 * h0, h1)


def _check_inputs(t_span, y0, yp0, t_eval):
    if len(t_span) != 2:
        raise RingsuiteError("t_span must be (t0, t1)")
    t0, t1 = (float(v) for v in t_span)
    if not np.isfinite(t0) or not np.isfinite(t1) or t0 == t1:
        raise RingsuiteError(f"t_span must be two different finite times, got {t_span!r}")
    y0 = np.atleast_1d(np.asarray(y0, dtype=float)).copy()
    yp0 = np.atleast_1d(np.asarray(yp0, dtype=float)).copy()
    if y0.ndim != 1 or y0.shape != yp0.shape:
        raise RingsuiteError(
            f"y0 and yp0 must be 1-D of the same shape, got {y0.shape} and {yp0.shape}")
    direction = 1.0 if t1 > t0 else -1.0
    if t_eval is not None:
        t_eval = np.asarray(t_eval, dtype=float)
        if t_eval.ndim != 1:
            raise RingsuiteError("t_eval must be 1-D")
        lo, hi = min(t0, t1), max(t0, t1)
        if np.any(t_eval < lo) or np.any(t_eval > hi):
            raise RingsuiteError("t_eval values must lie inside t_span")
        d = np.diff(t_eval) * direction
        if np.any(d <= 0):
            raise RingsuiteError("t_eval must be strictly monotonic in the direction of t_span")
    return t0, t1, y0, yp0, direction, t_eval


def solve_rkn(
    fun: Callable[[float, np.ndarray], np.ndarray],
    t_span: Sequence[float],
    y0: Sequence[float] | np.ndarray,
    yp0: Sequence[float] | np.ndarray,
    *,
    t_eval: Sequence[float] | np.ndarray | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    step: float | None = None,
    first_step: float | None = None,
    max_step: float = np.inf,
    max_steps: int = 10_000_000,
    tableau: RKNTableau | None = None,
) -> RKNResult:
    """Integrate ``y'' = f(t, y)`` with an embedded RKN pair (default RKN12(10)).

    Parameters
    ----------
    fun : callable
        ``f(t, y) -> y''``; ``y`` has shape ``(n,)``.
    t_span : (float, float)
        Start and end time (``t1 < t0`` integrates backwards).
    y0, yp0 : array_like, shape (n,)
        Initial position and velocity.
    t_eval : array_like, optional
        Output times inside ``t_span`` (monotonic), reached by exact landing.
        If omitted, every step end is returned.
    rtol, atol : float
        Tolerances of the adaptive mode, applied to both y and y' (error norm: RMS of
        ``err / (atol + rtol · max(|old|, |new|))`` over all components of y and y').
    step : float, optional
        Fixed-step mode: the nominal step; the span is cut into ``ceil(span/step)`` equal
        steps and no error control is done.
    first_step, max_step : float, optional
        Initial step and step bound of the adaptive mode.
    max_steps : int
        Abort (status -1) after this many step attempts.
    tableau : RKNTableau, optional
        Any embedded RKN pair; default :func:`~ringsuite.dynamics.rkn12_tableau.rkn12_tableau`.

    Returns
    -------
    RKNResult

    Raises
    ------
    RingsuiteError
        For bad spans, shapes, tolerances or steps.
    """
    tab = rkn12_tableau() if tableau is None else tableau
    t0, t1, y, yp, direction, t_eval = _check_inputs(t_span, y0, yp0, t_eval)
    if step is None and (not rtol > 0 or not atol >= 0):
        raise RingsuiteError(f"need rtol > 0 and atol >= 0, got rtol={rtol}, atol={atol}")
    if step is not None and not (np.isfinite(step) and step > 0):
        raise RingsuiteError(f"fixed step must be a positive finite number, got {step}")
    if not max_step > 0:
        raise RingsuiteError(f"max_step must be positive, got {max_step}")

    span = abs(t1 - t0)
    nfev = 0
    f0 = np.asarray(fun(t0, y), dtype=float)
    nfev += 1
    if f0.shape != y.shape:
        raise RingsuiteError(f"f(t, y) returned shape {f0.shape}, expected {y.shape}")

    if step is not None:
        n_fixed = max(1, int(np.ceil(span / step - 1e-12)))
        h_abs = span / n_fixed
        grid = t0 + direction * h_abs * np.arange(n_fixed + 1)
        grid[-1] = t1
    elif first_step is not None:
        if not first_step > 0:
            raise RingsuiteError(f"first_step must be positive, got {first_step}")
        h_abs = min(float(first_step), max_step, span)
    else:
        h_abs = _initial_step(fun, t0, y, yp, f0, direction, rtol, atol, tab.order_embedded)
        nfev += 1
        h_abs = min(h_abs, max_step, span)

    targets = [] if t_eval is None else list(t_eval)
    ts, ys, yps = [], [], []
    ti = 0
    if t_eval is None:
        ts.append(t0)
        ys.append(y.copy())
        yps.append(yp.copy())
    else:
        while ti < len(targets) and targets[ti] == t0:
            ts.append(t0)
            ys.append(y.copy())
            yps.append(yp.copy())
            ti += 1

    t = t0
    k0 = f0
    nsteps = nrej = attempts = 0
    status, message = 0, "The solver successfully reached the end of the integration interval."
    grid_i = 1
    exponent = -1.0 / (tab.order_embedded + 1)
    while direction * (t1 - t) > 0:
        if attempts >= max_steps:
            status, message = -1, f"Maximum number of steps ({max_steps}) reached."
            break
        attempts += 1
        # next natural end of the step
        if step is not None:
            t_end = grid[grid_i]
        else:
            t_end = t + direction * h_abs
            if direction * (t_end - t1) > 0 or abs(t1 - t_end) < 1e-12 * span:
                t_end = t1
        landed = False
        if ti < len(targets) and direction * (t_end - targets[ti]) >= 0:
            t_end = targets[ti]
            landed = True
        h = t_end - t
        if h == 0.0 or t + h == t:
            status, message = -1, f"Step size underflow at t = {t}."
            break
        y_new, yp_new, ey, eyp = rkn_step(fun, t, y, yp, h, tab, k0)
        nfev += tab.stages - 1
        if step is None:
            sy = atol + rtol * np.maximum(np.abs(y), np.abs(y_new))
            syp = atol + rtol * np.maximum(np.abs(yp), np.abs(yp_new))
            err = np.sqrt(0.5 * (np.mean((ey / sy) ** 2) + np.mean((eyp / syp) ** 2)))
            if not np.isfinite(err):
                err = np.inf
            if err > 1.0:
                nrej += 1
                h_abs = abs(h) * max(MIN_FACTOR, SAFETY * err**exponent)
                continue
            factor = MAX_FACTOR if err == 0 else min(MAX_FACTOR, SAFETY * err**exponent)
            if not (landed and abs(h) < h_abs):
                # a step shortened to land on an output keeps the controller's proposal
                h_abs = min(max_step, abs(h) * factor)
        t, y, yp = t_end, y_new, yp_new
        nsteps += 1
        if step is not None and grid_i < len(grid) and t == grid[grid_i]:
            grid_i += 1
        if direction * (t1 - t) > 0:
            k0 = np.asarray(fun(t, y), dtype=float)
            nfev += 1
        if t_eval is None:
            ts.append(t)
            ys.append(y.copy())
            yps.append(yp.copy())
        else:
            while ti < len(targets) and targets[ti] == t:
                ts.append(t)
                ys.append(y.copy())
                yps.append(yp.copy())
                ti += 1

    n = y.size
    return RKNResult(
        t=np.asarray(ts, dtype=float),
        y=np.array(ys, dtype=float).reshape(-1, n).T,
        yp=np.array(yps, dtype=float).reshape(-1, n).T,
        nfev=int(nfev),
        njev=0,
        nsteps=int(nsteps),
        nrejected=int(nrej),
        status=status,
        message=message,
        success=status == 0,
    )
