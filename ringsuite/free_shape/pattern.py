"""Pressure patterns: how the installed ring's line load varies with the angle from the gap.

Three kinds (:class:`PressurePattern`):

* ``uniform`` -- q(θ) = q̄;
* ``fourier`` -- q(θ)/q̄ = 1 + Σ cₙ cos nθ, n = 2…24 (RDT_CBM's "usual" ring is
  ``fourier:c2=-0.336``); c₁ is refused: a cos θ load is a net force on the ring, not
  a pattern (the design removes the first harmonic anyway, docs/free_shape.md);
* ``table`` -- a file of line load [N/m] against angle from the gap (CSV, ``# units:
  deg, N/m``; a table that ends at 180° is mirrored), interpolated by a shape-preserving
  cubic (PCHIP: no overshoot below a non-negative table).

The line load is per unit length of the bore (the liner's circumference): the contact
pressure times the axial contact height. θ is measured from the gap's centre, the
ring's material spanning [θ_tip, 2π − θ_tip].
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ringsuite.errors import RingsuiteError, read_text

#: Fourier orders a pattern may carry.
FOURIER_ORDERS = range(2, 25)

_ANGLE_UNITS = {"deg": math.pi / 180.0, "rad": 1.0}
_LOAD_UNITS = {"n/m": 1.0, "n/mm": 1e3}


@dataclass(frozen=True, eq=False)
class PressurePattern:
    """A pattern of the installed line load.

    Attributes
    ----------
    kind : str
        ``uniform``, ``fourier`` or ``table``.
    coefficients : tuple of (int, float)
        Fourier (n, cₙ) pairs [-] (``fourier`` only).
    angles : numpy.ndarray or None
        Table angles from the gap [rad], increasing, over [0, 2π] (``table`` only).
    loads : numpy.ndarray or None
        Table line loads [N/m] (``table`` only).
    name : str
        How it was given (``uniform``, ``fourier:c2=-0.336``, a file name).
    """

    kind: str
    coefficients: tuple = ()
    angles: np.ndarray | None = None
    loads: np.ndarray | None = None
    name: str = ""

    @property
    def has_level(self) -> bool:
        """True for a table: its loads [N/m] carry their own level."""
        return self.kind == "table"

    def values(self, theta: np.ndarray) -> np.ndarray:
        """q(θ)/q̄ (uniform, Fourier) or q(θ) [N/m] (table) at ``theta`` [rad]."""
        th = np.asarray(theta, dtype=float)
        if self.kind == "uniform":
            return np.ones_like(th)
        if self.kind == "fourier":
            out = np.ones_like(th)
            for n, c in self.coefficients:
                out = out + c * np.cos(n * th)
            return out
        from scipy.interpolate import PchipInterpolator

        f = PchipInterpolator(self.angles, self.loads, extrapolate=False)
        return f(np.clip(th, self.angles[0], self.angles[-1]))

    def check(self, a: float, b: float) -> None:
        """Refuse a pattern negative somewhere on the material arc from a to b [rad], or a
        table that does not reach within 10° of both tips."""
        if self.kind == "table" and (self.angles[0] > a + math.radians(10)
                                     or self.angles[-1] < b - math.radians(10)):
            raise RingsuiteError(
                f"pattern {self.name}: the table covers {math.degrees(self.angles[0]):.4g}"
                f"..{math.degrees(self.angles[-1]):.4g} deg, the ring's material "
                f"{math.degrees(a):.4g}..{math.degrees(b):.4g} deg: extend it to within 10 "
                "deg of both tips")
        th = np.linspace(a, b, 1441)
        v = self.values(th)
        if v.min() < 0.0:
            i = int(np.argmin(v))
            raise RingsuiteError(
                f"pattern {self.name} is negative at {math.degrees(th[i]):.4g} deg from the gap "
                f"({v[i]:.4g}{' N/m' if self.has_level else ' of the mean'}): a ring presses "
                "on the liner, it cannot pull")

    def __repr__(self) -> str:
        return f"PressurePattern({self.kind}: {self.name})"

    def to_dict(self) -> dict:
        """``kind``, ``name`` and ``coefficients`` ({"c2": ...}) or the table
        (``angle_deg``, ``line_load_N_per_m``)."""
        out: dict = {"kind": self.kind, "name": self.name}
        if self.kind == "fourier":
            out["coefficients"] = {f"c{n}": c for n, c in self.coefficients}
        if self.kind == "table":
            out["angle_deg"] = np.degrees(self.angles).tolist()
            out["line_load_N_per_m"] = self.loads.tolist()
        return out


UNIFORM = PressurePattern("uniform", name="uniform")


def fourier_pattern(coefficients: dict[int, float]) -> PressurePattern:
    """q/q̄ = 1 + Σ cₙ cos nθ for ``{n: cₙ}``, n in 2…24."""
    pairs = []
    for n, c in sorted(coefficients.items()):
        if int(n) not in FOURIER_ORDERS:
            raise RingsuiteError(
                f"pattern: Fourier order c{n} is not in c2..c24"
                + (" (c1 cos θ is a net force on the ring, not a pressure pattern)"
                   if int(n) == 1 else ""))
        c = float(c)
        if not math.isfinite(c):
            raise RingsuiteError(f"pattern: c{n} must be finite, got {c!r}")
        pairs.append((int(n), c))
    name = "fourier:" + ",".join(f"c{n}={c:g}" for n, c in pairs)
    return PressurePattern("fourier", tuple(pairs), name=name)


def parse_pattern(text: str) -> PressurePattern:
    """``uniform``, ``fourier:c2=-0.336,c4=0.05`` or a table file (:func:`read_table`); the
    names in any case (``FOURIER:C2=...``, ``Uniform``), read before a file of that name."""
    t = str(text).strip()
    kind = t.lower()
    if kind == "uniform":
        return UNIFORM
    if kind == "fourier" or kind.startswith("fourier:"):
        coef: dict[int, float] = {}
        for item in filter(None, (p.strip() for p in t[len("fourier:"):].split(","))):
            key, sep, val = item.partition("=")
            key = key.strip().lower()
            if not sep or not key.startswith("c") or not key[1:].isdigit():
                raise RingsuiteError(f"pattern {t!r}: expected cN=value items, e.g. "
                                     f"fourier:c2=-0.336,c4=0.05, got {item!r}")
            if int(key[1:]) in coef:
                raise RingsuiteError(f"pattern {t!r}: c{int(key[1:])} is given twice: which "
                                     "value is meant? give it once")
            try:
                coef[int(key[1:])] = float(val)
            except ValueError:
                raise RingsuiteError(f"pattern {t!r}: {key} must be a number, "
                                     f"got {val!r}") from None
        if not coef:
            raise RingsuiteError(f"pattern {t!r}: no coefficients (e.g. fourier:c2=-0.336)")
        try:
            return fourier_pattern(coef)
        except RingsuiteError as exc:
            raise RingsuiteError(str(exc).replace("pattern:", f"pattern {t!r}:", 1)) from None
    path = Path(t)
    if path.exists():
        return read_table(path)
    raise RingsuiteError(f"pattern {t!r}: not a pattern name (uniform, fourier:c2=...,c4=...) "
                         f"and no such table file (looked for {path.resolve()})")


def read_table(path: str | Path) -> PressurePattern:
    """A table of line load against angle from the gap: CSV ``angle, load`` per line,
    ``#`` comments, ``# units: deg, N/m`` (angle deg|rad, load N/m|N/mm) required, an
    optional header line. Angles increasing in [0, 360] deg; a table ending at or below
    180° is mirrored (a symmetric ring); loads finite and ≥ 0."""
    path = Path(path)
    rows, units = _table_rows(path)
    if units is None:
        raise RingsuiteError(f"{path.name}: no '# units: deg, N/m' line (the angle and "
                             "load units)")
    a = np.array([r[0] for r in rows]) * units[0]
    q = np.array([r[1] for r in rows]) * units[1]
    if a.size < 3:
        raise RingsuiteError(f"{path.name}: a table needs at least 3 rows, got {a.size}")
    if np.any(np.diff(a) <= 0):
        raise RingsuiteError(f"{path.name}: angles must increase strictly")
    if a[0] < 0 or a[-1] > 2 * math.pi + 1e-12:
        raise RingsuiteError(f"{path.name}: angles must lie in 0..360 deg from the gap, got "
                             f"{math.degrees(a[0]):.6g}..{math.degrees(a[-1]):.6g} deg")
    if not np.all(np.isfinite(q)) or q.min() < 0:
        i = int(np.argmin(np.where(np.isfinite(q), q, -np.inf)))
        raise RingsuiteError(f"{path.name}: line load {q[i]:.6g} N/m at "
                             f"{math.degrees(a[i]):.6g} deg: loads must be finite and >= 0")
    if not q.max() > 0:       # the pattern is the loads' shape: relative to their mean
        raise RingsuiteError(f"{path.name}: every line load is 0: a pattern needs a "
                             "positive load somewhere (its level is --ft, --p0 or --free-gap)")
    if a[-1] <= math.pi + 1e-12:                       # half table: mirror about 180°
        keep = a < math.pi - 1e-12
        a = np.concatenate([a, 2 * math.pi - a[keep][::-1]])
        q = np.concatenate([q, q[keep][::-1]])
    return PressurePattern("table", angles=a, loads=q, name=path.name)


def _table_rows(path: Path) -> tuple[list[tuple[float, float]], tuple[float, float] | None]:
    rows: list[tuple[float, float]] = []
    units, header = None, None
    for lineno, row in enumerate(csv.reader(io.StringIO(read_text(path, "pattern table"))), 1):
        cells = [c.strip() for c in row if c.strip() != ""]
        if not cells:
            continue
        if cells[0].startswith("#"):
            comment = ",".join(cells).lstrip("#").strip()
            if comment.lower().startswith("format:"):   # read_contour's files declare it
                raise RingsuiteError(
                    f"{path.name}: a measured contour ('# {comment}'), not a pattern table "
                    "(line load against angle, '# units: deg, N/m'): a contour gives the "
                    "free shape itself (free-shape --contour, or --free-shape FILE of the "
                    "ring commands)")
            if comment.lower().startswith("units:"):
                units = _units(path, comment.split(":", 1)[1])
            continue
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            if not rows and header is None:             # one header line
                header = lineno
                continue
            raise RingsuiteError(f"{path.name}, line {lineno}: expected 'angle, load', "
                                 f"got {row!r}") from None
        if len(vals) != 2:
            raise RingsuiteError(f"{path.name}, line {lineno}: expected 2 numbers, "
                                 f"got {len(vals)}")
        rows.append((vals[0], vals[1]))
    return rows, units


def _units(path: Path, text: str) -> tuple[float, float]:
    parts = [p.strip().lower() for p in text.replace(",", " ").split()]
    if len(parts) != 2 or parts[0] not in _ANGLE_UNITS or parts[1] not in _LOAD_UNITS:
        raise RingsuiteError(f"{path.name}: units {text.strip()!r}: expected an angle unit "
                             f"({', '.join(_ANGLE_UNITS)}) and a line-load unit (N/m, N/mm), "
                             "e.g. '# units: deg, N/m'")
    return _ANGLE_UNITS[parts[0]], _LOAD_UNITS[parts[1]]
