"""Free shape → the line load it presses on a round bore with (:func:`installed_pattern`,
the inverse of :func:`ringsuite.free_shape.design.design_free_shape`).

The same thin-ring statics (docs/free_shape.md): M = E Izz (1/R − κ_f) and
q = (M'' + M) / (R D/2) in θ on the material arc, Chebyshev series throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.free_shape import series
from ringsuite.free_shape.design import (
    DesignSection,
    _Arc,
    _gap_functional,
    _modulus,
    pattern_moments,
)
from ringsuite.free_shape.pattern import PressurePattern
from ringsuite.free_shape.shape import FreeShape


@dataclass(frozen=True, eq=False)
class InstalledPattern:
    """The line load a free shape presses on a round bore with (thin-ring statics, SI).

    Attributes
    ----------
    bore : float
        Bore diameter D [m].
    radius : float
        Centroid radius when closed, D/2 − e [m].
    theta_tip : float
        First tip's angle from the gap's centre when closed, (2π − L/R)/2 [rad].
    closed_gap : float
        Closed gap at the running face, D sin θ_t [m].
    q_coefficients, moment_coefficients : numpy.ndarray
        Chebyshev series on [θ_t, 2π − θ_t] of q [N/m of bore] and M [N·m].
    tip_moments : tuple of float
        M at the two tips [N·m]: 0 for a free shape that a smooth pattern closes; else
        the bore needs a concentrated moment there (the pattern is not a line load).
    tangential_force : float
        Ft of the flexible band closing the free shape to the same closed gap [N].
    p0 : float
        2 Ft / (D h₁) [Pa].
    """

    bore: float
    radius: float
    theta_tip: float
    closed_gap: float
    q_coefficients: np.ndarray
    moment_coefficients: np.ndarray
    tip_moments: tuple
    tangential_force: float
    p0: float

    def line_load(self, theta: np.ndarray | float) -> np.ndarray:
        """q(θ) [N/m of bore]."""
        return series.evaluate(self.q_coefficients, self.theta_tip,
                               2 * math.pi - self.theta_tip, theta)

    def moment(self, theta: np.ndarray | float) -> np.ndarray:
        """M(θ) [N·m]."""
        return series.evaluate(self.moment_coefficients, self.theta_tip,
                               2 * math.pi - self.theta_tip, theta)

    @property
    def mean_line_load(self) -> float:
        """Mean q over the material arc [N/m]."""
        b = 2 * math.pi - self.theta_tip
        return series.at_end(series.integral(self.q_coefficients, self.theta_tip, b)) / (
            b - self.theta_tip)

    def to_dict(self, step_deg: float = 1.0) -> dict:
        """Scalars (SI) and q, M sampled every ``step_deg`` over the material arc."""
        a, b = self.theta_tip, 2 * math.pi - self.theta_tip
        th = np.linspace(a, b, max(3, round(math.degrees(b - a) / step_deg) + 1))
        q = self.line_load(th)
        return {"bore_m": self.bore, "radius_closed_m": self.radius,
                "theta_tip_deg": math.degrees(a), "closed_gap_m": self.closed_gap,
                "mean_line_load_N_per_m": self.mean_line_load,
                "min_line_load_N_per_m": float(q.min()),
                "tip_moments_Nm": list(self.tip_moments),
                "tangential_force_N": self.tangential_force, "p0_Pa": self.p0,
                "installed": {"angle_deg": np.degrees(th).tolist(),
                              "line_load_N_per_m": q.tolist(),
                              "moment_Nm": self.moment(th).tolist()}}

    def __repr__(self) -> str:
        q = self.line_load(np.linspace(self.theta_tip, 2 * math.pi - self.theta_tip, 361))
        return (f"InstalledPattern({self.bore * 1e3:.4g} mm bore, closed gap "
                f"{self.closed_gap * 1e3:.4g} mm: q {q.min():.4g}..{q.max():.4g} N/m, mean "
                f"{self.mean_line_load:.4g} N/m, Ft {self.tangential_force:.4g} N, tip moments "
                f"{self.tip_moments[0]:.3g}, "
                f"{self.tip_moments[1]:.3g} N m)")


def installed_pattern(shape: FreeShape, bore: float, section: DesignSection,
                      E: float) -> InstalledPattern:
    """The inverse: the line load that closes ``shape`` into a round bore of diameter
    ``bore`` [m], M = E Izz (1/R − κ_f), q = (M'' + M)/(R D/2) (θ-derivatives).

    A negative q somewhere means this free shape lifts off there (it needs a pull the
    liner cannot give); it is reported, not refused (an installed ring is issue 22's).

    Raises
    ------
    RingsuiteError
        If the bore is too small for the section or the free shape is too long to close
        into it (its tips would overlap).
    """
    _modulus(E)
    R = 0.5 * bore - section.outer
    if not (math.isfinite(bore) and R > section.inner):
        raise RingsuiteError(f"bore {bore * 1e3:.4g} mm is too small for the section")
    a = 0.5 * (2 * math.pi - shape.length / R)
    if a <= 0:
        raise RingsuiteError(
            f"the free shape (developed length {shape.length * 1e3:.5g} mm) does not close into "
            f"a {bore * 1e3:.5g} mm bore: its centroid circle there is "
            f"{2e3 * math.pi * R:.5g} mm long, the tips would overlap")
    b = 2 * math.pi - a
    EI = E * section.Izz
    M = -EI * np.asarray(shape.coefficients, dtype=float)   # same series: θ ↔ s is linear
    M[0] += EI / R
    q = _add(series.derivative(M, a, b, 2), M) / (R * 0.5 * bore)
    ends = series.evaluate(M, a, b, np.array([a, b]))
    arc = _Arc(bore, R, a, b)
    n = max(series.NODES, M.size)
    _, Mu, _ = pattern_moments(PressurePattern("uniform", name="uniform"), arc, n)
    qb = _gap_functional(series.at_nodes(M, n), arc) / _gap_functional(Mu, arc)
    ft = 0.5 * qb * bore
    return InstalledPattern(bore, R, a, bore * math.sin(a), series.chop(q), series.chop(M),
                            (float(ends[0]), float(ends[1])), ft,
                            2 * ft / (bore * section.axial_height))


def _add(c1: np.ndarray, c2: np.ndarray) -> np.ndarray:
    out = np.zeros(max(c1.size, c2.size))
    out[: c1.size] += c1
    out[: c2.size] += c2
    return out
