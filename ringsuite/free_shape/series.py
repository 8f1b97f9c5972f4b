"""Chebyshev series on an interval: the one smooth representation of the free-shape room.

A function on ``[a, b]`` is held as the coefficients ``c`` of ``Σ c_k T_k(x)``,
``x = (2t − a − b)/(b − a)``, numpy's convention (:class:`numpy.polynomial.Chebyshev`
with ``domain=[a, b]``). Interpolation at the first-kind nodes is exact for degree
``n − 1`` and converges spectrally for smooth functions; integrals and derivatives of a
series are series (exact), which is what the statics below needs:
``M(θ) = c ∫ q(α) sin(θ − α) dα`` is ``c (sin θ C(θ) − cos θ S(θ))`` with the cumulative
integrals ``C = ∫ q cos``, ``S = ∫ q sin``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev as C

#: Nodes of the default grid (interpolation degree NODES − 1). Degree 255 resolves a
#: pattern cos nθ with n ≤ 24 over the ring to round-off and a cubic-spline table to
#: ~1e-10 of its mean (docs/free_shape.md, "Representation").
NODES = 256


@lru_cache(maxsize=8)
def _basis(n: int) -> tuple[np.ndarray, np.ndarray]:
    """First-kind nodes x_j (ascending) and the matrix mapping values to coefficients."""
    j = np.arange(n)
    theta = np.pi * (n - 1 - j + 0.5) / n          # ascending x = cos(theta)
    k = np.arange(n)
    T = np.cos(np.outer(k, theta))                 # T_k(x_j)
    W = (2.0 / n) * T
    W[0] *= 0.5
    W.flags.writeable = False
    x = np.cos(theta)
    x.flags.writeable = False
    return x, W


def nodes(a: float, b: float, n: int = NODES) -> np.ndarray:
    """The ``n`` first-kind Chebyshev nodes on ``[a, b]``, ascending."""
    x, _ = _basis(n)
    return 0.5 * (a + b) + 0.5 * (b - a) * x


def interpolate(values: np.ndarray) -> np.ndarray:
    """Coefficients of the interpolant of ``values`` at :func:`nodes` (last axis)."""
    v = np.asarray(values, dtype=float)
    _, W = _basis(v.shape[-1])
    return v @ W.T


def evaluate(coef: np.ndarray, a: float, b: float, t: np.ndarray | float) -> np.ndarray:
    """The series ``coef`` on ``[a, b]`` at ``t`` (T_k(x) = cos(k arccos x), one array
    operation, for small problems; numpy's Clenshaw recurrence for large ones)."""
    x = (2.0 * np.asarray(t, dtype=float) - a - b) / (b - a)
    c = np.asarray(coef, dtype=float)
    if x.size * c.size > 4000 or np.any(np.abs(x) > 1.0 + 1e-12):
        return C.chebval(x, c)
    ang = np.arccos(np.clip(x, -1.0, 1.0))
    return np.cos(np.multiply.outer(ang, np.arange(c.size))) @ c


def evaluate_many(coefs: tuple[np.ndarray, ...], a: float, b: float,
                  t: np.ndarray) -> np.ndarray:
    """Several series on ``[a, b]`` at ``t`` at once, shape ``(len(coefs),) + t.shape``."""
    k = max(c.size for c in coefs)
    stacked = np.zeros((k, len(coefs)))
    for j, c in enumerate(coefs):
        stacked[: c.size, j] = c
    x = (2.0 * np.asarray(t, dtype=float) - a - b) / (b - a)
    if x.size * k > 20000 or np.any(np.abs(x) > 1.0 + 1e-12):
        return np.stack([C.chebval(x, c) for c in coefs])
    ang = np.arccos(np.clip(x, -1.0, 1.0))
    return np.moveaxis(np.cos(np.multiply.outer(ang, np.arange(k))) @ stacked, -1, 0)


def at_nodes(coef: np.ndarray, n: int) -> np.ndarray:
    """The series at the ``n`` nodes of its interval (a cached matrix product)."""
    c = np.asarray(coef, dtype=float)
    return _node_matrix(n, c.size) @ c


@lru_cache(maxsize=32)
def _node_matrix(n: int, k: int) -> np.ndarray:
    theta = np.pi * (n - 1 - np.arange(n) + 0.5) / n
    T = np.cos(np.outer(theta, np.arange(k)))
    T.flags.writeable = False
    return T


def at_end(coef: np.ndarray) -> float:
    """The series at the right end of its interval (T_k(1) = 1)."""
    return float(np.sum(coef))


def integral(coef: np.ndarray, a: float, b: float) -> np.ndarray:
    """Coefficients of ``∫_a^t f`` (zero at ``t = a``), on the same interval.

    ∫T_k = T_{k+1}/(2(k+1)) − T_{k−1}/(2(k−1)) (k ≥ 2), ∫T_0 = T_1, ∫T_1 = T_2/4; the
    constant makes the value at x = −1 zero (T_k(−1) = (−1)^k)."""
    c = np.asarray(coef, dtype=float)
    n = c.size
    ext = np.zeros(n + 2)
    ext[:n] = c
    out = np.zeros(n + 1)
    k = np.arange(1, n + 1)
    out[1:] = (ext[k - 1] - ext[k + 1]) / (2.0 * k)
    out[1] += 0.5 * ext[0]            # ∫T_0 = T_1: the k = 1 formula counts c_0 / 2
    out[0] = np.sum(out[2::2]) * -1.0 + np.sum(out[1::2])   # −Σ_k≥1 out_k (−1)^k
    return out * (0.5 * (b - a))


def derivative(coef: np.ndarray, a: float, b: float, order: int = 1) -> np.ndarray:
    """Coefficients of the ``order``-th derivative d/dt, on the same interval."""
    return C.chebder(coef, m=order, scl=2.0 / (b - a))


def sine_convolution(values: np.ndarray, a: float, b: float,
                     t: np.ndarray | None = None) -> tuple[np.ndarray, float, float]:
    """``F(θ) = ∫_a^θ f(α) sin(θ − α) dα`` at the nodes (or at ``t``), from ``f`` at the
    nodes of ``[a, b]``; also ``∫_a^b f cos`` and ``∫_a^b f sin`` (the resultant).

    ``F`` solves ``F'' + F = f``, ``F(a) = F'(a) = 0``: the bending moment of a ring
    arc loaded radially from a free tip, and the radial deflection of a curvature change.
    """
    th = nodes(a, b, np.shape(values)[-1])
    cc = integral(interpolate(values * np.cos(th)), a, b)
    cs = integral(interpolate(values * np.sin(th)), a, b)
    if t is None:
        at, Cv, Sv = th, at_nodes(cc, th.size), at_nodes(cs, th.size)
    else:
        at = np.asarray(t, dtype=float)
        Cv, Sv = evaluate(cc, a, b, at), evaluate(cs, a, b, at)
    F = np.sin(at) * Cv - np.cos(at) * Sv
    return F, at_end(cc), at_end(cs)


def chop(coef: np.ndarray, tol: float = 1e-14) -> np.ndarray:
    """``coef`` without its trailing terms below ``tol`` times the largest (≥ 1 kept)."""
    c = np.asarray(coef, dtype=float)
    big = np.abs(c).max() if c.size else 0.0
    keep = np.nonzero(np.abs(c) > tol * big)[0]
    return c[: (keep[-1] + 1 if keep.size else 1)].copy()
