"""The Dormand–El-Mikkawy–Prince RKN12(10)17M tableau, loaded from the package data.

The package ships its own copy of the verified tableau (``ringsuite/dynamics/rkn12_tableau.json``:
exact rationals plus 50-digit decimals, with its provenance). This module reads it with
:mod:`importlib.resources` into a frozen dataclass of float arrays
(:func:`rkn12_tableau`) and of exact :class:`fractions.Fraction` values
(:func:`rkn12_rationals`).

Step formulas for y'' = f(t, y) (no y' in f), stage i = 0..16::

    Y_i  = y_n + c_i h y'_n + h² Σ_j a_ij k_j ,   k_i = f(t_n + c_i h, Y_i)
    y_{n+1}  = y_n + h y'_n + h² Σ b_i k_i        (order 12)
    y'_{n+1} = y'_n + h Σ bp_i k_i                 (order 12)
    ŷ, ŷ' with bhat, bphat                          (embedded order 10)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from importlib import resources

import numpy as np

#: Number of stages of RKN12(10)17M.
N_STAGES = 17


@dataclass(frozen=True)
class RKNTableau:
    """Float64 coefficients of an embedded Runge–Kutta–Nyström pair.

    Attributes
    ----------
    name : str
        Name of the pair.
    order, order_embedded : int
        Orders of the propagating and the embedded solution.
    c : ndarray, shape (s,)
        Nodes (fractions of the step).
    a : ndarray, shape (s, s)
        Strictly lower-triangular stage matrix (position increments, scaled by h²).
    b, bp : ndarray, shape (s,)
        Position and velocity weights of the order-12 solution.
    bhat, bphat : ndarray, shape (s,)
        Position and velocity weights of the embedded order-10 solution.
    """

    name: str
    order: int
    order_embedded: int
    c: np.ndarray
    a: np.ndarray
    b: np.ndarray
    bp: np.ndarray
    bhat: np.ndarray
    bphat: np.ndarray

    @property
    def stages(self) -> int:
        """Number of stages (function evaluations per step)."""
        return int(self.c.size)


@dataclass(frozen=True)
class RKNRationals:
    """Exact rational coefficients (tuples of :class:`fractions.Fraction`).

    ``a[i]`` is the ragged row i with i entries ``a[i][0..i-1]``.
    """

    c: tuple[Fraction, ...]
    a: tuple[tuple[Fraction, ...], ...]
    b: tuple[Fraction, ...]
    bp: tuple[Fraction, ...]
    bhat: tuple[Fraction, ...]
    bphat: tuple[Fraction, ...]


@lru_cache(maxsize=1)
def _raw() -> dict:
    text = resources.files("ringsuite.dynamics").joinpath("rkn12_tableau.json").read_text("utf-8")
    return json.loads(text)


def _frozen(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr, dtype=float)
    arr.setflags(write=False)
    return arr


@lru_cache(maxsize=1)
def rkn12_tableau() -> RKNTableau:
    """Return the RKN12(10)17M tableau as float64 arrays (read-only).

    The floats are parsed from the 50-digit decimals of the data file, i.e. correctly
    rounded to float64.
    """
    raw = _raw()
    s = int(raw["stages"])
    a = np.zeros((s, s))
    for i, row in enumerate(raw["a"]):
        a[i, : len(row)] = [float(v) for v in row]
    return RKNTableau(
        name=str(raw["name"]),
        order=12,
        order_embedded=10,
        c=_frozen([float(v) for v in raw["c"]]),
        a=_frozen(a),
        b=_frozen([float(v) for v in raw["b"]]),
        bp=_frozen([float(v) for v in raw["bp"]]),
        bhat=_frozen([float(v) for v in raw["bhat"]]),
        bphat=_frozen([float(v) for v in raw["bphat"]]),
    )


@lru_cache(maxsize=1)
def rkn12_rationals() -> RKNRationals:
    """Return the exact rational coefficients of RKN12(10)17M."""
    rat = _raw()["rational"]

    def vec(key: str) -> tuple[Fraction, ...]:
        return tuple(Fraction(v) for v in rat[key])

    return RKNRationals(
        c=vec("c"),
        a=tuple(tuple(Fraction(v) for v in row) for row in rat["a"]),
        b=vec("b"),
        bp=vec("bp"),
        bhat=vec("bhat"),
        bphat=vec("bphat"),
    )
