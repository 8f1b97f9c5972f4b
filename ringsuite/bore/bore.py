"""The bore: round or distorted, its liner's contact stiffness, the gas pressure behind the ring.

The bore's radius at the angle θ [rad] from the ring gap's centre (counter-clockwise, the
ring's frame: a gap elsewhere in the bore is a shift of every phase) is

    r_b(θ) = D/2 + Σₙ aₙ cos(n (θ − φₙ)),      n = 0 … 12,

aₙ [m] the amplitude of order n (n = 0 a uniform change of the radius, n = 1 a shift of the
bore's centre, which the ring follows by a rigid translation) and φₙ its phase [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.units import as_si

#: Fourier orders a distortion may carry.
DISTORTION_ORDERS = range(0, 13)


@dataclass(frozen=True)
class Bore:
    """A cylinder bore as the ring sees it (SI).

    Attributes
    ----------
    diameter : float
        Nominal bore diameter D [m].
    distortion : tuple of (int, float, float)
        Fourier orders (n, aₙ [m], φₙ [rad]) of the radius deviation; empty: round. aₙ ≥ 0
        for n ≥ 1 (a phase of 180°/n turns the sign); a₀ of either sign (the radius's
        uniform change).
    contact_stiffness : float or None
        Liner's radial contact stiffness per unit length of contact line [N/m²]
        (line load per radial penetration); None: a rigid liner.
    gas_pressure : float
        Gauge gas pressure behind the ring, on its inner face [Pa]; 0: none.
    """

    diameter: float
    distortion: tuple = ()
    contact_stiffness: float | None = None
    gas_pressure: float = 0.0

    def __post_init__(self) -> None:
        D = as_si(self.diameter, "length", "bore diameter")
        if not (math.isfinite(D) and D > 0.0):
            raise RingsuiteError(f"bore diameter must be positive and finite, got "
                                 f"{self.diameter!r}")
        object.__setattr__(self, "diameter", D)
        dist = self.distortion
        if isinstance(dist, str):         # the option's spelling, "2:10:0,4:3:45"
            dist = parse_distortion(dist) if dist.strip() else ()
        object.__setattr__(self, "distortion", checked_distortion(dist))
        k = self.contact_stiffness
        if k is not None:
            k = as_si(k, "pressure", "contact stiffness")
            if not (math.isfinite(k) and k > 0.0):
                raise RingsuiteError(f"contact stiffness must be positive and finite (N/m^2; "
                                     f"leave it out for a rigid liner), got {k!r}")
            object.__setattr__(self, "contact_stiffness", k)
        p = as_si(self.gas_pressure, "pressure", "gas pressure")
        if not (math.isfinite(p) and p >= 0.0):
            raise RingsuiteError(f"gas pressure must be >= 0 and finite (gauge, Pa), got "
                                 f"{self.gas_pressure!r}")
        object.__setattr__(self, "gas_pressure", p)

    def __repr__(self) -> str:
        liner = ("rigid liner" if self.contact_stiffness is None
                 else f"liner {self.contact_stiffness:.4g} N/m^2")
        return (f"Bore({self.diameter * 1e3:.6g} mm, distortion "
                f"{spelled_distortion(self.distortion)} (order:um:deg), {liner}, gas "
                f"{self.gas_pressure / 1e5:.4g} bar)")

    def deviation(self, theta: np.ndarray | float) -> np.ndarray:
        """r_b(θ) − D/2 [m] at ``theta`` [rad] from the gap's centre."""
        th = np.asarray(theta, dtype=float)
        out = np.zeros_like(th)
        for n, a, ph in self.distortion:
            out = out + a * np.cos(n * (th - ph))
        return out

    @property
    def round(self) -> bool:
        """True without distortion."""
        return not any(a for _, a, _ in self.distortion)

    def to_dict(self) -> dict:
        """``diameter_m``, ``distortion`` ([{order, amplitude_m, phase_deg}]),
        ``contact_stiffness_N_per_m2`` (None: rigid), ``gas_pressure_Pa``."""
        return {"diameter_m": self.diameter,
                "distortion": distortion_records(self.distortion),
                "contact_stiffness_N_per_m2": self.contact_stiffness,
                "gas_pressure_Pa": self.gas_pressure}



# a misspelt keyword of Bore(...) named with the nearest field (a notebook's call)
Bore.__init__ = checked_call(Bore.__init__)


def checked_distortion(items) -> tuple:
    """The distortion ``items`` ((n, aₙ [m], φₙ [rad]), ...) checked (orders 0..12, each
    once; amplitudes finite and ≥ 0 but order 0's; phases finite) and sorted by order; the
    one check of :class:`Bore` and :func:`parse_distortion` (a study file's string is
    refused when it is read, not when its case runs)."""
    orders = []
    for item in items:
        try:
            n, a, ph = item
        except (TypeError, ValueError):
            raise RingsuiteError(f"distortion item {item!r}: expected (order, amplitude [m], "
                                 "phase [rad]), or the string '2:10:0,4:3:45' (um, deg)") \
                from None
        if int(n) != n or int(n) not in DISTORTION_ORDERS:
            raise RingsuiteError(f"distortion order {n!r} is not in 0..12")
        a, ph = float(a), float(ph)
        if not (math.isfinite(a) and math.isfinite(ph)):
            raise RingsuiteError(f"distortion order {n}: amplitude and phase must be "
                                 "finite")
        if a < 0.0 and int(n) != 0:
            raise RingsuiteError(f"distortion order {n}: amplitude {a * 1e6:g} um must be "
                                 ">= 0 (a phase of 180/n deg turns the sign)")
        orders.append((int(n), a, ph))
    ns = [n for n, _, _ in orders]
    if len(set(ns)) != len(ns):
        raise RingsuiteError(f"distortion orders repeat: {sorted(ns)}")
    return tuple(sorted(orders))


def parse_distortion(text: str) -> tuple:
    """``"2:10:0,4:3:45"`` (order : amplitude in µm : phase in degrees, comma-separated)
    → ((n, aₙ [m], φₙ [rad]), ...). The phase may be left out (0)."""
    out = []
    for item in filter(None, (p.strip() for p in str(text).split(","))):
        parts = item.split(":")
        if len(parts) not in (2, 3):
            raise RingsuiteError(f"distortion {item!r}: expected order:amplitude_um[:phase_deg], "
                                 "e.g. 2:10:0")
        try:
            n = int(parts[0])
            a = float(parts[1]) * 1e-6
            ph = math.radians(float(parts[2])) if len(parts) == 3 else 0.0
        except ValueError:
            raise RingsuiteError(f"distortion {item!r}: order must be an integer and amplitude, "
                                 "phase numbers (e.g. 2:10:0)") from None
        out.append((n, a, ph))
    if not out:
        raise RingsuiteError(f"distortion {text!r}: no orders (e.g. 2:10:0,4:3:45)")
    return checked_distortion(out)


def distortion_records(distortion) -> list[dict]:
    """The orders as JSON records: ``[{order, amplitude_m, phase_deg}]``."""
    return [{"order": n, "amplitude_m": a, "phase_deg": math.degrees(ph)}
            for n, a, ph in distortion]


def spelled_distortion(distortion) -> str:
    """A bore distortion as its option spells it (``2:10:0,4:3:45``; ``none``), or, for a
    measured profile's many orders, their count and the largest (a line, not a dump)."""
    if len(distortion) > 4:
        n, a, _ = max(distortion, key=lambda d: abs(d[1]))
        return (f"of {len(distortion)} orders (the largest order {n}, {a * 1e6:.4g} um; "
                "a measured profile?)")
    return ",".join(f"{n}:{a * 1e6:g}:{math.degrees(ph):g}" for n, a, ph in distortion) \
        or "none"
