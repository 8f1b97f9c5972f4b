"""An option's value read, with the option and its value in front of every error.

A quantity with units (:func:`option_quantity`, :func:`quantity_option`: ``44.5mm``,
``180GPa``; a bare number is SI, warned about once when no ring has it), a
``key=value`` list (:func:`parse_key_values`), and :func:`naming`, which puts the option
in front of an error a library reader raises on its value.
"""

from __future__ import annotations

import argparse
from contextlib import contextmanager

from ringsuite.errors import RingsuiteError
from ringsuite.units import implausible_bare, parse_quantity


def quantity_option(args: argparse.Namespace, option: str, dimension: str, *,
                    positive: bool = True, minimum: float | None = None) -> float | None:
    """The value [SI] of ``--option`` read with units of ``dimension`` (``10s``, ``2kHz``,
    ``44.5mm``; a bare number is SI), None when not given; the error names the option.
    ``positive``: refuse values <= 0; ``minimum`` (with ``positive=False``): refuse values
    below it."""
    text = getattr(args, option.lstrip("-").replace("-", "_"))
    if text is None:
        return None
    value = option_quantity(option, text, dimension)
    if positive and not value > 0:
        raise RingsuiteError(f"{option} must be positive, got {text!r}")
    if minimum is not None and value < minimum:
        raise RingsuiteError(f"{option} must be >= {minimum:g}, got {text!r}")
    return value


@contextmanager
def naming(option: str, text: str):
    """Re-raise a :class:`RingsuiteError` of reading ``option``'s value ``text`` with the
    option in front (``--pattern fourier:c0=1: ...``), unless the message names it."""
    try:
        yield
    except RingsuiteError as exc:
        if option in str(exc):
            raise
        raise RingsuiteError(f"{option} {text}: {exc}") from None


#: The SI unit of each dimension a bare number may be implausible in
#: (:func:`ringsuite.units.implausible_bare`).
_SI_UNIT = {"length": "m", "pressure": "Pa", "density": "kg/m^3"}


#: The (option, text) pairs warned about in this run (``cli.main`` clears it).
WARNED: set[tuple[str, str]] = set()


def option_quantity(option: str, text: str, dimension: str) -> float:
    """``text`` of ``option`` read as a quantity of ``dimension`` [SI]; the error names the
    option and its value (``--radius 44,5mm: cannot read ...``). A bare number that no
    piston ring has in SI (``--radius 44.5``: 44.5 m; ``--E 180``: 180 Pa; ``--rho 7.85``)
    is used as given, with one ``warning:`` line on stderr saying how it was read."""
    try:
        value = parse_quantity(text, dimension)
    except RingsuiteError as exc:
        raise RingsuiteError(f"{option} {text}: {exc}") from None
    unit = _SI_UNIT.get(dimension)
    hint = implausible_bare(value, unit) if unit else None
    if hint and _is_bare(text) and (option, str(text)) not in WARNED:
        import sys

        WARNED.add((option, str(text)))
        print(f"warning: {option} {text} has no units: read as {value:g} {unit} (bare "
              f"numbers are SI); if other units were meant, write them ({hint})",
              file=sys.stderr)
    return value


def _is_bare(text) -> bool:
    """True for a number written without units (``44.5``, ``1e3``)."""
    try:
        float(str(text))
    except ValueError:
        return False
    return True


def parse_key_values(text: str, what: str) -> dict[str, float]:
    """Parse ``'u=1e6,rot_z=inf'`` into ``{'u': 1e6, 'rot_z': inf}``."""
    out: dict[str, float] = {}
    for item in filter(None, (p.strip() for p in str(text).split(","))):
        key, sep, val = item.partition("=")
        if not sep:
            raise RingsuiteError(f"{what}: expected key=value, got {item!r}")
        if key.strip() in out:
            raise RingsuiteError(f"{what} {text}: {key.strip()} is given twice: which value "
                                 "is meant? give it once")
        try:
            out[key.strip()] = float(val)
        except ValueError:
            raise RingsuiteError(f"{what}: {key.strip()} must be a number, got {val!r}") from None
    return out
