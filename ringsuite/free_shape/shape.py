"""The free centroid line of a ring: :class:`FreeShape`.

A free ring is a plane curve of developed length L whose curvature κ(s), s ∈ [0, L] the
arc length from the first tip, is held as a Chebyshev series on [0, L]
(:mod:`ringsuite.free_shape.series`; why a Chebyshev series: docs/free_shape.md,
"Representation"). Everything else follows by exact integration of the series:
the tangent angle φ(s) = φ₀ + ∫κ, the centroid line (x, y) = ∫(cos φ, sin φ), the tip
positions and the free gap.

The frame is fixed by the shape alone: the tip chord (from the tip at s = L to the tip
at s = 0) points along +y and the centre of the least-squares circle through the
centroid line (Kåsa's fit, 128 points uniform in s) is the origin, so the gap faces +x.
A circle of radius R with a gap g is then exactly today's ring: its centroid at
R (cos θ, sin θ), θ = g/(2R) + s/R.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.free_shape import series


@dataclass(frozen=True, eq=False)
class FreeShape:
    """The free (unloaded) centroid line of a split ring.

    Attributes
    ----------
    length : float
        Developed length L of the centroid line [m].
    coefficients : numpy.ndarray
        Chebyshev coefficients of the curvature κ(s) [1/m], 0 ≤ s ≤ L (numpy's
        convention, domain [0, L]); read-only.
    source : str
        What the shape came from: ``circle``, ``design`` or ``contour`` (and a detail).
    """

    length: float
    coefficients: np.ndarray
    source: str = "circle"
    _frame: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        L = float(self.length)
        if not (math.isfinite(L) and L > 0.0):
            raise RingsuiteError(f"free shape length must be positive and finite, got "
                                 f"{self.length!r}")
        c = np.array(self.coefficients, dtype=float).ravel()
        if c.size == 0 or not np.all(np.isfinite(c)):
            raise RingsuiteError("free shape curvature coefficients must be finite numbers")
        c.flags.writeable = False
        object.__setattr__(self, "length", L)
        object.__setattr__(self, "coefficients", c)
        object.__setattr__(self, "_frame", _frame(L, c))
        if not self.turning > 0.0 or self.turning >= 2.0 * math.pi:
            raise RingsuiteError(
                f"free shape turns by {math.degrees(self.turning):.4g} deg from tip to tip: "
                "a split ring turns by more than 0 and less than 360 deg")

    # ---------------------------------------------------------------- construction
    @classmethod
    def circle(cls, radius: float, gap: float) -> FreeShape:
        """Today's ring: a circle of centroid radius ``radius`` with an arc gap ``gap``."""
        return cls(2.0 * math.pi * radius - gap, np.array([1.0 / radius]), "circle")

    @classmethod
    def from_curvature(cls, values: np.ndarray, length: float, source: str) -> FreeShape:
        """The shape whose curvature takes ``values`` [1/m] at the Chebyshev nodes of
        ``[0, length]`` (:func:`ringsuite.free_shape.series.nodes`)."""
        return cls(length, series.chop(series.interpolate(values)), source)

    # ---------------------------------------------------------------- the curve
    def kappa(self, s: np.ndarray | float) -> np.ndarray:
        """Curvature κ(s) [1/m] at arc length ``s`` [m] from the first tip."""
        return series.evaluate(self.coefficients, 0.0, self.length, s)

    def kappa_derivative(self, s: np.ndarray | float, order: int = 1) -> np.ndarray:
        """d^order κ / ds^order [1/m^(order+1)] at ``s`` (the series differentiated)."""
        return series.evaluate(series.derivative(self.coefficients, 0.0, self.length, order),
                               0.0, self.length, s)

    def tangent_angle(self, s: np.ndarray | float) -> np.ndarray:
        """Tangent angle φ(s) [rad] in the shape's frame (counter-clockwise from +x)."""
        phi, _, _, alpha, _ = self._frame
        return series.evaluate(phi, 0.0, self.length, s) + alpha

    def points(self, s: np.ndarray | float) -> np.ndarray:
        """Centroid-line points (x, y) [m] at ``s``, shape ``(..., 2)``."""
        _, cx, cy, alpha, centre = self._frame
        x = series.evaluate(cx, 0.0, self.length, s)
        y = series.evaluate(cy, 0.0, self.length, s)
        ca, sa = math.cos(alpha), math.sin(alpha)
        return np.stack([ca * x - sa * y, sa * x + ca * y], axis=-1) - centre

    def offset_points(self, s: np.ndarray | float, offset: float) -> np.ndarray:
        """Points [m] at distance ``offset`` [m] outward (away from the centre of
        curvature of a convex ring): the running face for the section's outer distance."""
        phi, cx, cy, alpha, centre = self._frame
        p, x, y = series.evaluate_many((phi, cx, cy), 0.0, self.length, s)
        p = p + alpha
        ca, sa = math.cos(alpha), math.sin(alpha)
        return np.stack([ca * x - sa * y + offset * np.sin(p),
                         sa * x + ca * y - offset * np.cos(p)], axis=-1) - centre

    def samples(self, n: int = 721) -> tuple[np.ndarray, np.ndarray]:
        """``n`` points uniform in s from tip to tip: (s [m], κ [1/m])."""
        s = np.linspace(0.0, self.length, n)
        return s, self.kappa(s)

    # ---------------------------------------------------------------- numbers
    @property
    def turning(self) -> float:
        """Total turning ∫κ ds of the tangent from tip to tip [rad]."""
        return series.at_end(self._frame[0])

    @property
    def equivalent_radius(self) -> float:
        """Radius of the circle with the same length and turning, L / ∫κ ds [m]."""
        return self.length / self.turning

    @property
    def equivalent_gap(self) -> float:
        """Arc gap of that circle, 2π R_eq − L [m]."""
        return 2.0 * math.pi * self.equivalent_radius - self.length

    def gap(self, offset: float = 0.0) -> float:
        """Straight distance between the tips [m], on the centroid line (``offset`` 0)
        or on the line ``offset`` [m] outward (the running face: the free gap m)."""
        ends = self.offset_points(np.array([0.0, self.length]), offset)
        return float(np.hypot(*(ends[0] - ends[1])))

    def to_dict(self) -> dict:
        """``length_m``, ``kappa_chebyshev_per_m`` (domain [0, L]), ``source``,
        ``equivalent_radius_m``, ``equivalent_gap_m``, ``centroid_gap_m``."""
        return {"length_m": self.length, "kappa_chebyshev_per_m": self.coefficients.tolist(),
                "source": self.source, "equivalent_radius_m": self.equivalent_radius,
                "equivalent_gap_m": self.equivalent_gap, "centroid_gap_m": self.gap()}

    @classmethod
    def from_dict(cls, data: dict) -> FreeShape:
        """The shape of :meth:`to_dict`'s ``length_m``, ``kappa_chebyshev_per_m`` and
        ``source`` (a study store or ``--json`` read back; the other keys are derived)."""
        try:
            return cls(float(data["length_m"]), np.asarray(data["kappa_chebyshev_per_m"],
                                                           dtype=float),
                       str(data.get("source", "stored")))
        except (KeyError, TypeError, ValueError) as exc:
            raise RingsuiteError(f"free shape: expected length_m and kappa_chebyshev_per_m "
                                 f"numbers ({exc})") from None

    # ---------------------------------------------------------------- identity
    def _key(self) -> tuple:
        return (self.length, self.coefficients.tobytes(), self.source)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, FreeShape) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def summary(self) -> str:
        """A few lines: length, curvature range, gap, equivalent circle (mm, 1/m)."""
        k = self.samples(361)[1]
        return (f"free shape {self.source}: developed length L {self.length * 1e3:.6g} mm, "
                f"centroid gap {self.gap() * 1e3:.5g} mm\n"
                f"  curvature {k.min():.5g}..{k.max():.5g} 1/m ({self.coefficients.size} "
                f"Chebyshev terms), equivalent circle R {self.equivalent_radius * 1e3:.6g} mm, "
                f"gap {self.equivalent_gap * 1e3:.5g} mm")

    def __repr__(self) -> str:
        k = self.samples(181)[1]
        return (f"FreeShape({self.source}: L = {self.length * 1e3:.4f} mm, κ "
                f"{k.min():.5g}..{k.max():.5g} 1/m, {self.coefficients.size} Chebyshev terms, "
                f"centroid gap {self.gap() * 1e3:.4f} mm)")


def _frame(L: float, coef: np.ndarray) -> tuple:
    """(φ series with φ(0) = 0, raw x and y series, rotation α, centre): the exact
    integrals of the curvature series and the rigid motion into the shape's frame."""
    phi = series.integral(coef, 0.0, L)
    n = int(min(1024, max(96, 2 * coef.size + 48)))
    p = series.at_nodes(phi, n)
    cx = series.integral(series.chop(series.interpolate(np.cos(p))), 0.0, L)
    cy = series.integral(series.chop(series.interpolate(np.sin(p))), 0.0, L)
    x1, y1 = series.at_end(cx), series.at_end(cy)
    chord = math.hypot(x1, y1)
    if chord > 1e-9 * L:      # the chord from the tip at L to the tip at 0 along +y
        alpha = math.pi / 2 - math.atan2(-y1, -x1)
    else:                      # closed: the tangent at s = 0 along +y
        alpha = math.pi / 2
    su = np.linspace(0.0, L, 128)
    x, y = series.evaluate(cx, 0.0, L, su), series.evaluate(cy, 0.0, L, su)
    ca, sa = math.cos(alpha), math.sin(alpha)
    xr, yr = ca * x - sa * y, sa * x + ca * y
    A = np.column_stack([2 * xr, 2 * yr, np.ones_like(xr)])   # Kåsa: x²+y² = 2ax+2by+c
    sol = np.linalg.lstsq(A, xr**2 + yr**2, rcond=None)[0]
    return phi, cx, cy, alpha, np.array(sol[:2])
