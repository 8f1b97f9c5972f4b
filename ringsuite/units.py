"""Length units accepted at the border (drawings, CLI flags, study files); SI inside."""

import math
import re

from ringsuite.errors import RingsuiteError

LENGTH_UNITS: dict[str, float] = {
    "m": 1.0,
    "cm": 1e-2,
    "mm": 1e-3,
    "um": 1e-6,
    "µm": 1e-6,
    "in": 0.0254,
    "inch": 0.0254,
}


def length_scale(units: str) -> float:
    """Return the factor that converts a length in ``units`` to metres.

    Parameters
    ----------
    units : str
        One of ``m, cm, mm, um, µm, in, inch`` (case-insensitive).

    Raises
    ------
    RingsuiteError
        For an unknown unit name.
    """
    key = str(units).strip().lower() if units is not None else ""
    if key not in LENGTH_UNITS:
        known = ", ".join(sorted(set(LENGTH_UNITS)))
        raise RingsuiteError(f"unknown length units {units!r}; known units: {known}")
    return LENGTH_UNITS[key]


_LENGTH = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Zµ]*)\s*$")


def parse_length(text: str, default_units: str = "m") -> float:
    """Parse ``'44.5mm'``, ``'0.0445'`` or ``'1e-2 m'`` into metres.

    A bare number is in ``default_units``.
    """
    m = _LENGTH.match(str(text))
    if not m:
        raise RingsuiteError(f"cannot read the length {text!r}: expected a number with optional "
                             "units, e.g. 44.5mm")
    value = float(m.group(1)) * length_scale(m.group(2) or default_units)
    if not math.isfinite(value):
        raise RingsuiteError(f"length {text!r} is not finite")
    return value
