"""Argument parsing shared by sub-commands: lengths with units, key=value lists."""

from __future__ import annotations

import math
import re

from ringsuite.errors import RingsuiteError
from ringsuite.units import length_scale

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


def parse_key_values(text: str, what: str) -> dict[str, float]:
    """Parse ``'u=1e6,rot_z=inf'`` into ``{'u': 1e6, 'rot_z': inf}``."""
    out: dict[str, float] = {}
    for item in filter(None, (p.strip() for p in str(text).split(","))):
        key, sep, val = item.partition("=")
        if not sep:
            raise RingsuiteError(f"{what}: expected key=value, got {item!r}")
        try:
            out[key.strip()] = float(val)
        except ValueError:
            raise RingsuiteError(f"{what}: {key.strip()} must be a number, got {val!r}") from None
    return out
