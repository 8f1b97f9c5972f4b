"""A measured free-shape contour (the running face) → :class:`FreeShape`.

File: CSV, one point of the free ring's running face per line, ordered or not, the tips
included (the first and last points along the ring are taken as the tips); ``#``
comments; ``# units: mm`` (or the ``units`` argument) and ``# format: polar`` (angle
[deg], radius) or ``# format: cartesian`` (x, y) are required; an optional header line.

Smoothing (docs/free_shape.md, "A measured contour"): the points are put in polar form
r(ψ) about their least-squares circle's centre, the gap is the largest angular interval
without points, and r(ψ) is fitted over the material by a least-squares Chebyshev series
whose degree minimises the Bayesian information criterion N ln(RSS/N) + (n + 1) ln N
(degrees 4…min(40, N/4)): a degree that adds terms only to follow the noise costs more
than it gains. The face's curvature and arc length follow from the series exactly; the
centroid line is the face offset inward by the section's outer distance e
(κ_c = κ_face / (1 − e κ_face), ds_c = (1 − e κ_face) ds_face).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.polynomial import chebyshev as C

from ringsuite.errors import RingsuiteError, read_text
from ringsuite.free_shape import series
from ringsuite.free_shape.shape import FreeShape
from ringsuite.units import length_scale

#: Highest degree the fit may choose (and at most a quarter of the points).
MAX_DEGREE = 40


@dataclass(frozen=True)
class ContourFit:
    """How a measured contour was smoothed.

    Attributes
    ----------
    free_shape : FreeShape
        The centroid line.
    degree : int
        Degree of the Chebyshev series of r(ψ) the criterion chose.
    points : int
        Points read.
    residual_rms : float
        RMS of the radial residuals of the fit [m] (an estimate of the noise).
    centre : tuple of float
        Centre of the polar description, in the file's frame [m].
    angles : tuple of float
        ψ of the first and last tip about that centre [rad] (ψ₁ > ψ₀).
    """

    free_shape: FreeShape
    degree: int
    points: int
    residual_rms: float
    centre: tuple
    angles: tuple

    def summary(self) -> str:
        """Two lines: the fit, and the free shape it gives (mm)."""
        fs = self.free_shape
        return (f"contour {fs.source}: {self.points} points, fitted r(psi) of degree "
                f"{self.degree}, residual RMS {self.residual_rms * 1e6:.3g} um\n"
                f"  developed length L {fs.length * 1e3:.6g} mm, centroid gap "
                f"{fs.gap() * 1e3:.5g} mm, equivalent circle R {fs.equivalent_radius * 1e3:.6g}"
                " mm")

    def __repr__(self) -> str:
        return (f"ContourFit({self.free_shape.source}: {self.points} points, degree "
                f"{self.degree}, residual RMS {self.residual_rms * 1e6:.3g} um)")

    def to_dict(self) -> dict:
        """``degree``, ``points``, ``residual_rms_m``, ``free_shape``."""
        return {"degree": self.degree, "points": self.points,
                "residual_rms_m": self.residual_rms, "free_shape": self.free_shape.to_dict()}


def read_contour(path: str | Path, units: str | None = None) -> np.ndarray:
    """The running-face points (x, y) [m] of a contour file (see the module docstring)."""
    path = Path(path)
    rows, declared, fmt, header = [], None, None, None
    for lineno, row in enumerate(csv.reader(io.StringIO(read_text(path, "contour file"))), 1):
        cells = [c.strip() for c in row if c.strip() != ""]
        if not cells:
            continue
        if cells[0].startswith("#"):
            key, _, val = ",".join(cells).lstrip("#").partition(":")
            if key.strip().lower() == "units":
                declared = val.strip().split()[0] if val.strip() else None
            elif key.strip().lower() == "format":
                fmt = val.strip().lower()
            continue
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            if not rows and header is None:       # one header line
                header = lineno
                continue
            raise RingsuiteError(f"{path.name}, line {lineno}: expected two numbers, "
                                 f"got {row!r}") from None
        if len(vals) != 2 or not all(map(math.isfinite, vals)):
            raise RingsuiteError(f"{path.name}, line {lineno}: expected two finite numbers")
        rows.append(vals)
    if fmt not in ("polar", "cartesian"):
        raise RingsuiteError(f"{path.name}: needs '# format: polar' (angle [deg], radius) or "
                             f"'# format: cartesian' (x, y), got {fmt!r}")
    if units is None and declared is None:
        raise RingsuiteError(f"{path.name}: no length units: add '# units: mm' or give units")
    if len(rows) < 24:
        raise RingsuiteError(f"{path.name}: {len(rows)} points; a contour needs at least 24")
    a = np.array(rows)
    k = length_scale(units if units is not None else declared)
    if fmt == "polar":
        t = np.radians(a[:, 0])
        return k * np.column_stack([a[:, 1] * np.cos(t), a[:, 1] * np.sin(t)])
    return k * a


def contour_free_shape(points: np.ndarray, outer: float, *, name: str = "contour",
                       degree: int | None = None) -> ContourFit:
    """Smooth the running-face ``points`` [m] and offset them to the centroid line.

    Parameters
    ----------
    points : (N, 2) array
        Running-face points [m], the tips included.
    outer : float
        Centroid to running face, radially [m] (the section's outer distance).
    degree : int, optional
        Force the degree of the fit (default: the information criterion's choice).
    """
    p = np.asarray(points, dtype=float)
    centre = _circle_centre(p)
    try:                                  # its errors named by the file it came from
        psi, r = _polar(p, centre)
        a, b = float(psi[0]), float(psi[-1])
        x = (2 * psi - a - b) / (b - a)
        n, coef, rss = _fit(x, r, degree)
        shape = _centroid_line(coef, a, b, outer, f"contour {name}")
    except RingsuiteError as exc:
        raise RingsuiteError(str(exc).replace("contour:", f"contour {name}:", 1)) from None
    return ContourFit(shape, n, int(p.shape[0]), math.sqrt(rss / p.shape[0]),
                      (float(centre[0]), float(centre[1])), (a, b))


def _circle_centre(p: np.ndarray) -> np.ndarray:
    A = np.column_stack([2 * p[:, 0], 2 * p[:, 1], np.ones(p.shape[0])])
    return np.linalg.lstsq(A, (p**2).sum(axis=1), rcond=None)[0][:2]


def _polar(p: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ψ (increasing, unwrapped from the tip after the largest empty interval) and r."""
    d = p - centre
    psi = np.arctan2(d[:, 1], d[:, 0])
    order = np.argsort(psi)
    psi, r = psi[order], np.hypot(d[order, 0], d[order, 1])
    steps = np.diff(np.concatenate([psi, psi[:1] + 2 * math.pi]))
    i = int(np.argmax(steps))                     # the gap: after point i
    if steps[i] < 3 * np.median(steps):
        raise RingsuiteError("contour: no gap found (the largest angular interval without "
                             "points is not larger than the sampling)")
    k = (np.arange(psi.size) + i + 1) % psi.size
    return np.unwrap(psi[k]), r[k]


def _fit(x: np.ndarray, r: np.ndarray, degree: int | None) -> tuple[int, np.ndarray, float]:
    N = x.size
    top = min(MAX_DEGREE, N // 4)
    choices = [degree] if degree is not None else range(4, top + 1)
    best = None
    for n in choices:
        V = C.chebvander(x, n)
        coef, *_ = np.linalg.lstsq(V, r, rcond=None)
        rss = float(np.sum((V @ coef - r) ** 2))
        bic = N * math.log(max(rss, 1e-300) / N) + (n + 1) * math.log(N)
        if best is None or bic < best[0]:
            best = (bic, n, coef, rss)
    return best[1], best[2], best[3]


def _centroid_line(coef: np.ndarray, a: float, b: float, e: float, source: str) -> FreeShape:
    """κ(s) of the centroid line at the Chebyshev nodes in s, from r(ψ) on [a, b]."""
    m = series.NODES
    psi = series.nodes(a, b, m)
    r, r1, r2 = (series.evaluate(c, a, b, psi) for c in
                 (coef, series.derivative(coef, a, b), series.derivative(coef, a, b, 2)))
    speed = np.hypot(r, r1)
    k_face = (r**2 + 2 * r1**2 - r * r2) / speed**3
    if np.any(e * k_face >= 1):
        raise RingsuiteError("contour: the running face is curved more tightly than the "
                             "section's outer distance allows (check the units)")
    ds = series.interpolate((1 - e * k_face) * speed)
    s_of = series.integral(ds, a, b)
    L = series.at_end(s_of)
    target = series.nodes(0.0, L, m)
    grid = np.linspace(a, b, 4 * m)
    at = np.interp(target, series.evaluate(s_of, a, b, grid), grid)
    for _ in range(3):                            # Newton on s(ψ) = target
        at -= (series.evaluate(s_of, a, b, at) - target) / series.evaluate(ds, a, b, at)
    rr, rr1, rr2 = (series.evaluate(c, a, b, at) for c in
                    (coef, series.derivative(coef, a, b), series.derivative(coef, a, b, 2)))
    kf = (rr**2 + 2 * rr1**2 - rr * rr2) / np.hypot(rr, rr1) ** 3
    return FreeShape.from_curvature(kf / (1 - e * kf), L, source)


#: Results of the inverse below this share of the ring's own scale are round-off: of
#: E Izz / R² for Ft, E Izz / R³ for q, E Izz / R for M (the bore's ``FT_ROUND_OFF``).
ROUND_OFF = 1e-8
#: Standard deviations of the contour's noise, propagated, that a result must exceed.
NOISE_SIGMAS = 3.0


@dataclass(frozen=True)
class InstalledResolution:
    """What the inverse of a measured contour resolves: a result smaller than its
    resolution is not determined by the contour (it is 0 within it).

    Attributes
    ----------
    tangential_force : float
        Ft [N].
    line_load : float
        q, anywhere on the arc [N/m].
    tip_moment : float
        The moments at the tips [N·m].
    """

    tangential_force: float
    line_load: float
    tip_moment: float

    def to_dict(self) -> dict:
        """The three resolutions, SI keys."""
        return {"tangential_force_N": self.tangential_force,
                "line_load_N_per_m": self.line_load, "tip_moment_Nm": self.tip_moment}


def installed_resolution(points: np.ndarray, fit: ContourFit, inst, section, E: float,
                         ) -> InstalledResolution:
    """The resolution of ``inst``, the installed pattern of ``fit`` (from ``points`` [m]).

    The contour's noise, white with the fit's residual RMS σ (at least round-off of the
    radius), gives the fitted coefficients the covariance σ² (VᵀV)⁻¹ (V the Chebyshev
    matrix at the points); each independent direction of it (its Cholesky columns) is
    installed in the same bore, and the root sum of squares of the changes is the
    standard deviation of Ft, of q (its largest over the arc) and of the tip moments
    (linear in the coefficients to first order). The resolution is :data:`NOISE_SIGMAS`
    of them, floored at :data:`ROUND_OFF` of the ring's own scale. docs/free_shape.md,
    "What the inverse resolves" (a circle of the bore's radius written to 1 nm gave Ft
    −1.5e-08 N, q up to 2.5e-04 N/m and "the ring lifts off there").
    """
    from ringsuite.free_shape.installed import installed_pattern

    p = np.asarray(points, dtype=float)
    psi, r = _polar(p, np.asarray(fit.centre))
    a, b = fit.angles
    V = C.chebvander((2 * psi - a - b) / (b - a), fit.degree)
    coef = np.linalg.lstsq(V, r, rcond=None)[0]
    sigma = max(fit.residual_rms, 16 * np.finfo(float).eps * float(r.max()))
    L = sigma * np.linalg.cholesky(np.linalg.inv(V.T @ V))
    th = np.linspace(inst.theta_tip, 2 * math.pi - inst.theta_tip, 721)
    q0 = inst.line_load(th)
    changes = []
    for k in range(L.shape[1]):
        other = installed_pattern(_centroid_line(coef + L[:, k], a, b, section.outer, "noise"),
                                  inst.bore, section, E)
        changes.append([other.tangential_force - inst.tangential_force,
                        *(other.line_load(th) - q0),
                        *np.subtract(other.tip_moments, inst.tip_moments)])
    std = np.sqrt(np.sum(np.square(changes), axis=0))
    scale = E * section.Izz / inst.radius
    return InstalledResolution(
        float(max(NOISE_SIGMAS * std[0], ROUND_OFF * scale / inst.radius)),
        float(max(NOISE_SIGMAS * std[1:-2].max(), ROUND_OFF * scale / inst.radius**2)),
        float(max(NOISE_SIGMAS * std[-2:].max(), ROUND_OFF * scale)))
