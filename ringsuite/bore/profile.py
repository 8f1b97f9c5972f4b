"""A measured bore profile: radius (or its deviation) against angle, fitted to orders 0…12.

The file is CSV text with ``#`` comment lines, like the section and contour readers'::

    # units: mm            (length units of the second column; or the ``units`` argument)
    # values: radius       (radius, or deviation: r_b − D/2)
    # angle in degrees from the ring gap's centre, counter-clockwise (the ring's frame)
    0.0, 44.50312
    7.5, 44.50290
    ...

A first row that is not numbers (a header such as ``angle_deg, radius_mm``) is skipped.
Angles must be finite and strictly increasing within [0°, 360°), with no gap between
neighbours (the last one wrapping to the first) wider than :data:`MAX_SPACING_DEG` (so
order 12 is resolved), and at least :data:`MIN_POINTS` of them (the 25 unknowns); radii
positive and finite. The deviation d(θ) = r(θ) − D/2 is fitted by least squares,

    d(θ) ≈ c₀ + Σₙ (aₙ cos nθ + bₙ sin nθ),   n = 1 … 12,

and returned as the :class:`~ringsuite.bore.bore.Bore` distortion (n, √(aₙ² + bₙ²),
atan2(bₙ, aₙ)/n), order 0 with the sign of c₀ (a uniform change of the radius).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ringsuite.bore.bore import DISTORTION_ORDERS, distortion_records
from ringsuite.errors import RingsuiteError, read_text
from ringsuite.units import length_scale

#: Highest order fitted, the least number of points and the widest angular spacing [deg].
MAX_ORDER = max(DISTORTION_ORDERS)
MIN_POINTS = 2 * MAX_ORDER + 1
MAX_SPACING_DEG = 180.0 / MAX_ORDER
#: Fitted orders below this fraction of the largest deviation are round-off, left out.
ROUND_OFF = 1e-12


@dataclass(frozen=True)
class BoreProfile:
    """A measured bore and its Fourier fit.

    Attributes
    ----------
    source : str
        The file's name.
    angle : numpy.ndarray
        Measured angles θ [rad] from the gap's centre.
    deviation : numpy.ndarray
        r_b(θ) − D/2 [m] at them.
    distortion : tuple of (int, float, float)
        Fitted orders (n, amplitude [m], phase [rad]), n = 0 … 12 (the :class:`Bore`
        field; order 0 may be negative).
    rms_residual : float
        Root-mean-square residual of the fit [m] (orders above 12 and noise).
    """

    source: str
    angle: np.ndarray
    deviation: np.ndarray
    distortion: tuple
    rms_residual: float

    def summary(self) -> str:
        """The fit: points, residual, and the orders (µm, degrees from the gap's centre)."""
        orders = ", ".join(f"{n}: {a * 1e6:.4g} um at {math.degrees(ph):.4g} deg"
                           for n, a, ph in self.distortion)
        return (f"bore profile {self.source}: {self.angle.size} points, orders 0..12 fitted "
                f"(residual RMS {self.rms_residual * 1e6:.3g} um)\n  {orders}")

    def __repr__(self) -> str:
        n, a, _ = max(self.distortion, key=lambda d: abs(d[1]), default=(0, 0.0, 0.0))
        return (f"BoreProfile({self.source}: {self.angle.size} points, largest order {n} "
                f"{a * 1e6:.4g} um, residual RMS {self.rms_residual * 1e6:.3g} um)")

    def to_dict(self) -> dict:
        """``source``, ``distortion`` ([{order, amplitude_m, phase_deg}]), ``rms_residual_m``
        and the measured ``angle_deg``, ``deviation_m``."""
        return {"source": self.source,
                "distortion": distortion_records(self.distortion),
                "rms_residual_m": self.rms_residual,
                "angle_deg": np.degrees(self.angle).tolist(),
                "deviation_m": self.deviation.tolist()}


def fourier_fit(theta: np.ndarray, d: np.ndarray, max_order: int = MAX_ORDER):
    """Least-squares orders 0 … ``max_order`` of ``d(θ)``: (distortion tuple, rms residual);
    orders below :data:`ROUND_OFF` × max |d| are left out."""
    n = np.arange(1, max_order + 1)
    X = np.column_stack([np.ones_like(theta), np.cos(np.outer(theta, n)),
                         np.sin(np.outer(theta, n))])
    coef, *_ = np.linalg.lstsq(X, d, rcond=None)
    a, b = coef[1:max_order + 1], coef[max_order + 1:]
    floor = ROUND_OFF * float(np.abs(d).max(initial=0.0))
    out = [(0, float(coef[0]), 0.0)] if abs(coef[0]) > floor else []
    out += [(int(k), float(math.hypot(ak, bk)), float(math.atan2(bk, ak) / k))
            for k, ak, bk in zip(n, a, b, strict=True) if math.hypot(ak, bk) > floor]
    rms = float(np.sqrt(np.mean((X @ coef - d) ** 2)))
    return tuple(out), rms


def _rows(path: Path, text: str):
    """(line numbers, angle [deg], value) and the declared units and values."""
    lines, rows, meta, header = [], [], {}, None
    for lineno, row in enumerate(csv.reader(io.StringIO(text)), 1):
        cells = [c.strip() for c in row if c.strip() != ""]
        if not cells:
            continue
        if cells[0].startswith("#"):
            key, _, val = ",".join(cells).lstrip("#").partition(":")
            if key.strip().lower() in ("units", "values") and val.strip():
                meta[key.strip().lower()] = val.strip().split()[0].lower()
            continue
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            if not rows and header is None:       # one header row
                header = lineno
                continue
            raise RingsuiteError(f"{path.name}, line {lineno}: expected two numbers 'angle_deg, "
                                 f"value', got {row!r}") from None
        if len(vals) != 2 or not all(map(math.isfinite, vals)):
            raise RingsuiteError(f"{path.name}, line {lineno}: expected two finite numbers "
                                 f"'angle_deg, value', got {row!r}")
        lines.append(lineno)
        rows.append(vals)
    return lines, np.array(rows).reshape(-1, 2), meta


def _check_angles(path: Path, lines: list[int], deg: np.ndarray) -> None:
    if deg.size < MIN_POINTS:
        raise RingsuiteError(f"{path.name}: {deg.size} points; fitting orders 0..{MAX_ORDER} "
                             f"needs at least {MIN_POINTS}")
    bad = np.flatnonzero((deg < 0.0) | (deg >= 360.0))
    if bad.size:
        raise RingsuiteError(f"{path.name}, line {lines[bad[0]]}: angle {deg[bad[0]]:g} deg is "
                             "outside [0, 360)")
    step = np.diff(deg)
    if np.any(step <= 0.0):
        i = int(np.flatnonzero(step <= 0.0)[0]) + 1
        raise RingsuiteError(f"{path.name}, line {lines[i]}: angle {deg[i]:g} deg does not "
                             f"increase (previous {deg[i - 1]:g} deg)")
    wide = np.r_[step, deg[0] + 360.0 - deg[-1]]
    i = int(np.argmax(wide))
    if wide[i] > MAX_SPACING_DEG:
        j = (i + 1) % deg.size
        raise RingsuiteError(f"{path.name}, lines {lines[i]} and {lines[j]}: {wide[i]:g} deg "
                             f"between {deg[i]:g} and {deg[j]:g} deg; order {MAX_ORDER} needs "
                             f"points at most {MAX_SPACING_DEG:g} deg apart all round")


def _radians_hint(deg: np.ndarray) -> str:
    """A hint for angles that look like radians: all within ±2π, where degrees spaced at
    most :data:`MAX_SPACING_DEG` all round must span at least 345° (so a file the hint is
    given on is refused in any case)."""
    if deg.size and np.abs(deg).max() <= 2.0 * math.pi:
        return (f" (its angles all lie within ±2π, {deg.min():g}..{deg.max():g}: are the "
                "angles in radians? the file's angles are degrees from the gap's centre)")
    return ""


def read_bore_profile(path: str | Path, diameter: float,
                      units: str | None = None) -> BoreProfile:
    """The measured bore of ``path`` about the nominal ``diameter`` [m] (module docstring)."""
    path = Path(path)
    if not path.exists():          # a directory: read_text names it
        raise RingsuiteError(f"bore profile {path}: no such file")
    lines, rows, meta = _rows(path, read_text(path, "bore profile"))
    values = meta.get("values", "radius")
    if values not in ("radius", "deviation"):
        raise RingsuiteError(f"{path.name}: '# values: {values}' is neither radius nor "
                             "deviation")
    unit = units if units is not None else meta.get("units")
    if unit is None:
        raise RingsuiteError(f"{path.name}: no length units: add '# units: mm' or give them")
    try:
        k = length_scale(unit)
    except RingsuiteError as exc:
        raise RingsuiteError(f"{path.name}: {exc}") from None
    try:
        _check_angles(path, lines, rows[:, 0])
    except RingsuiteError as exc:
        raise RingsuiteError(f"{exc}{_radians_hint(rows[:, 0])}") from None
    v = k * rows[:, 1]
    if values == "radius":
        bad = np.flatnonzero(v <= 0.0)
        if bad.size:
            raise RingsuiteError(f"{path.name}, line {lines[bad[0]]}: radius "
                                 f"{rows[bad[0], 1]:g} {unit} is not positive")
        v = v - 0.5 * diameter
    elif np.any(v <= -0.5 * diameter):
        i = int(np.flatnonzero(v <= -0.5 * diameter)[0])
        raise RingsuiteError(f"{path.name}, line {lines[i]}: deviation {rows[i, 1]:g} {unit} "
                             "leaves no bore (radius <= 0)")
    theta = np.radians(rows[:, 0])
    dist, rms = fourier_fit(theta, v)
    return BoreProfile(path.name, theta, v, dist, rms)


__all__ = ["BoreProfile", "fourier_fit", "read_bore_profile"]
