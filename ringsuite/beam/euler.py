r"""Closed-form bending frequencies of a straight Euler–Bernoulli beam.

This is the paper's "Euler ring model" of Table 4: the ring developed into a
straight beam of length L with bending stiffness E·I (I = Jyy, axial
bending). Separating variables in E I w'''' + ρ A ẅ = 0 gives
w = a cos βx + b sin βx + c cosh βx + d sinh βx with ω² = E I β⁴ / (ρ A).
The end conditions fix β through a characteristic equation:

* free-free (w'' = w''' = 0 at both ends): cos βL cosh βL = 1,
* clamped-free (w = w' = 0 at x = 0, w'' = w''' = 0 at x = L):
  cos βL cosh βL = −1,

so that

.. math:: f_n = \frac{(\beta_n L)^2}{2\pi L^2}\sqrt{\frac{E I}{\rho A}} .

The roots are found numerically (Brent's method) on the well-conditioned forms
cos x ∓ 1/cosh x = 0; the n-th free-free root lies in (nπ, (n+1)π) (the
double root at 0 is the pair of rigid-body modes and is excluded), the n-th
clamped-free root in ((n−1)π, nπ). On each bracket the function changes sign
once (its derivative −sin x ± sech x tanh x keeps one sign where cos x is
near ±sech x), so the bracketed root is the n-th one.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ringsuite.errors import RingsuiteError

#: Supported end conditions.
BOUNDARY_CONDITIONS = ("free-free", "clamped-free")


def _characteristic(x: float, bc: str) -> float:
    sech = 1.0 / math.cosh(x)
    return math.cos(x) - sech if bc == "free-free" else math.cos(x) + sech


def beta_l_roots(bc: str, n_modes: int) -> np.ndarray:
    """Return the first ``n_modes`` roots βₙL of the beam's characteristic equation.

    Parameters
    ----------
    bc : {"free-free", "clamped-free"}
        End conditions.
    n_modes : int
        Number of (elastic) modes, ≥ 1.

    Returns
    -------
    numpy.ndarray
        βₙL [1], increasing.
    """
    if bc not in BOUNDARY_CONDITIONS:
        raise RingsuiteError(f"unknown boundary condition {bc!r}; use one of {BOUNDARY_CONDITIONS}")
    if not (isinstance(n_modes, int) and n_modes >= 1):
        raise RingsuiteError(f"n_modes must be a positive integer, got {n_modes!r}")
    roots = []
    for n in range(1, n_modes + 1):
        lo, hi = (n * math.pi, (n + 1) * math.pi) if bc == "free-free" else (
            (n - 1) * math.pi, n * math.pi)
        roots.append(brentq(_characteristic, lo, hi, args=(bc,), xtol=1e-15, rtol=1e-15))
    return np.array(roots)


def _wave_speed(E: float, I: float, rho: float, A: float) -> float:
    for name, v in (("E", E), ("I", I), ("rho", rho), ("A", A)):
        if not (math.isfinite(v) and v > 0):
            raise RingsuiteError(f"{name} must be a positive finite number, got {v!r}")
    return math.sqrt(E * I / (rho * A))


def bending_frequencies(E: float, I: float, rho: float, A: float, L: float, bc: str,
                        n_modes: int) -> np.ndarray:
    """Natural bending frequencies fₙ [Hz] of a straight Euler–Bernoulli beam.

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    I : float
        Second moment of area about the bending axis [m⁴].
    rho : float
        Density [kg/m³].
    A : float
        Cross-section area [m²].
    L : float
        Length [m].
    bc : {"free-free", "clamped-free"}
        End conditions.
    n_modes : int
        Number of elastic modes.
    """
    c = _wave_speed(E, I, rho, A)
    if not (math.isfinite(L) and L > 0):
        raise RingsuiteError(f"beam length L must be a positive finite number, got {L!r}")
    return beta_l_roots(bc, n_modes) ** 2 / (2.0 * math.pi * L**2) * c


def length_for_frequency(f: float, mode: int, E: float, I: float, rho: float, A: float,
                         bc: str) -> float:
    """Return the length L [m] at which mode ``mode`` (1-based) has frequency ``f`` [Hz].

    Inverts fₙ = (βₙL)²/(2π L²)·√(EI/ρA): L = βₙL·(√(EI/ρA) / (2π f))^½.
    """
    if not (math.isfinite(f) and f > 0):
        raise RingsuiteError(f"target frequency must be a positive finite number, got {f!r}")
    beta = beta_l_roots(bc, mode)[mode - 1]
    return beta * math.sqrt(_wave_speed(E, I, rho, A) / (2.0 * math.pi * f))
