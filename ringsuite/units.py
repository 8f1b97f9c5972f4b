"""Units accepted at the border (drawings, CLI flags, study files); SI inside.

:func:`parse_length` reads ``"44.5mm"``; :func:`parse_quantity` reads any quantity of a
known dimension (``"180GPa"``, ``"7850kg/m3"``, ``"2kHz"``, ``"10s"``), a bare number
being in the dimension's SI unit.
"""

import math
import numbers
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


#: Letters that look alike and mean the same unit: the Greek small mu (U+03BC, what a
#: Greek keyboard and NFKC give) is the micro sign (U+00B5) of ``µm``, ``µs``; the
#: superscripts ², ³ and ⁴ (``kg/m³``, ``N/mm²``, ``mm⁴``, as the tables print units) are
#: 2, 3 and 4.
_LOOKALIKES = str.maketrans({"\u03bc": "\u00b5", "\u00b2": "2", "\u00b3": "3", "\u2074": "4"})


#: Units whose first letter's case is a prefix, milli or mega, as they are spelt: the
#: tables are read in any case ("MM", "mpa"), but not "mHz" as MHz or "Mm" as mm.
_PREFIX_CASE = {k.lower(): k for k in ("mm", "ms", "mbar", "MPa", "MHz")}


def unit_key(units: str) -> str:
    """``units`` as the unit tables spell it: stripped, lower case, the look-alike letters
    read as the table's (:data:`_LOOKALIKES`: ``"μm"`` was refused as unknown beside a
    ``known: ... µm`` that looks the same; ``kg/m³``).

    Raises
    ------
    RingsuiteError
        For a milli/mega prefix in the other case of a mixed-case unit (``"mHz"``,
        ``"Mm"``, ``"mPa"``): read in any case it would be 10⁹ off. One case throughout
        (``"MM"``, ``"mpa"``) is read as the table spells it.
    """
    text = str(units).strip()
    key = text.lower().translate(_LOOKALIKES)
    spelt = _PREFIX_CASE.get(key)
    if spelt and text not in (text.upper(), text.lower()) and text[0] != spelt[0]:
        meant = "milli" if text[0] == "m" else "mega"
        raise RingsuiteError(f"units {text!r}: {text[0]} is {meant}; write {spelt} ("
                             f"{'mega' if meant == 'milli' else 'milli'}) if that is meant "
                             f"(mixed case is read as spelt: "
                             f"{', '.join(_PREFIX_CASE.values())})")
    return key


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
    key = unit_key(units) if units is not None else ""
    if key not in LENGTH_UNITS:
        known = ", ".join(sorted(set(LENGTH_UNITS)))
        raise RingsuiteError(f"unknown length units {units!r}; known units: {known}")
    return LENGTH_UNITS[key]


_LENGTH = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Zµμ]*)\s*$")


def parse_length(text: str, default_units: str = "m") -> float:
    """Parse ``'44.5mm'``, ``'0.0445'`` or ``'1e-2 m'`` into metres.

    A bare number is in ``default_units``.
    """
    m = _LENGTH.match(str(text))
    if not m:
        raise RingsuiteError(f"cannot read the length {text!r}: {_unread(text, 'length')}")
    value = float(m.group(1)) * length_scale(m.group(2) or default_units)
    if not math.isfinite(value):
        raise RingsuiteError(f"length {text!r} is not finite")
    return value


#: Units of each dimension the border reads, as factors to the SI unit (first entry).
QUANTITY_UNITS: dict[str, dict[str, float]] = {
    "length": LENGTH_UNITS,
    "pressure": {"pa": 1.0, "kpa": 1e3, "mpa": 1e6, "gpa": 1e9, "n/m2": 1.0, "n/m^2": 1.0,
                 "n/mm2": 1e6, "n/mm^2": 1e6, "bar": 1e5, "mbar": 1e2},
    "density": {"kg/m3": 1.0, "kg/m^3": 1.0, "g/cm3": 1e3, "g/cm^3": 1e3},
    "frequency": {"hz": 1.0, "khz": 1e3, "mhz": 1e6},
    "time": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0},
    "force": {"n": 1.0, "kn": 1e3},
    "dimensionless": {"": 1.0},
}

#: The unit tables' keys as they are written (the tables are read in any case; the
#: message of an unknown unit lists these, not "mpa" for MPa).
_SPELT = {"pa": "Pa", "kpa": "kPa", "mpa": "MPa", "gpa": "GPa", "n/m2": "N/m2",
          "n/m^2": "N/m^2", "n/mm2": "N/mm2", "n/mm^2": "N/mm^2", "hz": "Hz", "khz": "kHz",
          "mhz": "MHz", "n": "N", "kn": "kN"}


def spelt(key: str) -> str:
    """A unit table's key as it is written (``"mpa"`` → ``"MPa"``; others as they are)."""
    return _SPELT.get(key, key)


_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([^\s\d+-][^\s]*)?\s*$")


def parse_quantity(text: str | float, dimension: str) -> float:
    """Parse a number with optional units of ``dimension`` into SI.

    Parameters
    ----------
    text : str or float
        E.g. ``"180GPa"``, ``"7.85 g/cm3"``, ``"2kHz"``; a bare number is SI
        (Pa, kg/m³, Hz, s, m).
    dimension : str
        A key of :data:`QUANTITY_UNITS`.

    Raises
    ------
    RingsuiteError
        For text that is not a number with units, units of another dimension, or a
        non-finite value.
    """
    if dimension not in QUANTITY_UNITS:
        raise RingsuiteError(f"unknown dimension {dimension!r}; known: "
                             f"{', '.join(QUANTITY_UNITS)}")
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        value = float(text)
    else:
        m = _QUANTITY.match(str(text))
        if not m:
            raise RingsuiteError(f"cannot read {text!r} as a {dimension}: "
                                 f"{_unread(text, dimension)}")
        units = (m.group(2) or "").strip()
        if units[:1] == "," and units[1:2].isdigit():
            raise RingsuiteError(f"cannot read {text!r} as a {dimension}: a decimal comma? "
                                 f"write a decimal point, e.g. {_EXAMPLE[dimension]}")
        table = QUANTITY_UNITS[dimension]
        if units and unit_key(units) not in table:
            known = ", ".join(spelt(k) for k in table if k) or "none (a bare number)"
            other = next((d for d, t in QUANTITY_UNITS.items() if unit_key(units) in t), None)
            if other is not None:       # a unit of another dimension: say whose it is
                want = ("a bare number (no units)" if dimension == "dimensionless" else
                        f"a {dimension} (known units: {known})")
                raise RingsuiteError(f"{units!r} in {text!r} is a {other} unit; the value "
                                     f"is {want}")
            raise RingsuiteError(f"unknown {dimension} units {units!r} in {text!r}; known: {known}")
        value = float(m.group(1)) * (table[unit_key(units)] if units else 1.0)
    if not math.isfinite(value):
        raise RingsuiteError(f"{dimension} {text!r} is not finite")
    return value


def as_si(value: object, dimension: str, what: str) -> float:
    """``value`` in SI: a number as it is, a string with units of ``dimension`` parsed
    (:func:`parse_quantity`: ``"89mm"``, ``"5bar"``); anything else (None, a list, a
    bool) refused. The error names ``what`` (the argument). The front door's and the
    library's inputs that take units."""
    if isinstance(value, str):
        try:
            return parse_quantity(value, dimension)
        except RingsuiteError as exc:
            raise RingsuiteError(f"{what}: {exc}") from None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise RingsuiteError(f"{what} must be a number (SI) or a {dimension} with units "
                             f"(e.g. {_EXAMPLE.get(dimension, '1')!r}), got {value!r}")
    return float(value)


#: Dashes that look like a minus sign (copied from a document or typed by a keyboard map).
_DASHES = {"\u2212": "U+2212 MINUS SIGN", "\u2013": "U+2013 EN DASH", "\u2014": "U+2014 EM DASH",
           "\u2010": "U+2010 HYPHEN", "\u2011": "U+2011 NON-BREAKING HYPHEN"}


def _unread(text: object, dimension: str) -> str:
    """Why ``text`` is not a number with units, said in the reader's words."""
    s = str(text)
    dash = next((c for c in s if c in _DASHES), None)
    if dash:
        return (f"{dash!r} ({_DASHES[dash]}) is not the minus sign: type '-' (e.g. "
                f"{s.replace(dash, '-')})")
    if s.strip().lower().lstrip("+-") in ("nan", "inf", "infinity"):
        return f"not a finite number (e.g. {_EXAMPLE[dimension]})"
    return f"expected a number with optional units, e.g. {_EXAMPLE[dimension]}"


_EXAMPLE = {"length": "44.5mm", "pressure": "180GPa", "density": "7850kg/m3",
            "frequency": "2kHz", "time": "10s", "dimensionless": "0.3", "force": "20N"}


#: Numbers written without units (SI) that no piston ring has, so that other units were
#: likely meant: SI unit -> (is the value implausible, how to write other units). The
#: largest rings are about 1 m across; no ring material or gas load is below 1 kPa, no
#: ring material lighter than 100 kg/m^3.
IMPLAUSIBLE_BARE = {
    "m": (lambda v: v > 2.0, "e.g. 44.5mm"),
    "Pa": (lambda v: 0 < v < 1e3, "e.g. 180GPa, 5bar"),
    "kg/m^3": (lambda v: 0 < v < 100.0, "e.g. 7.85g/cm3"),
}


def implausible_bare(value: float, si_unit: str) -> str | None:
    """How to write other units (``"e.g. 44.5mm"``) when ``value`` [``si_unit``], given
    without units, is one no piston ring has (``44.5`` m, ``180`` Pa, ``7.85`` kg/m^3);
    None when it is plausible (or negative: its own check refuses it)."""
    rule = IMPLAUSIBLE_BARE.get(si_unit)
    return rule[1] if rule and rule[0](value) else None
