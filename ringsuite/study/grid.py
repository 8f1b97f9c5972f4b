"""Parameter grids of study files: quantities with units, ranges, lists, bundles, readable ids.

A ``[[grid]]`` table of a study file (:mod:`ringsuite.study.file`) is expanded into
the cartesian product of its *axes*; every other key is held fixed::

    [[grid]]
    id = "chart"                                       # id prefix
    kind = "beam_modes"                                # or a list: an axis of kinds
    section = ["paper_rectangle", "keystone"]          # a list: an axis
    R = {from = "30mm", to = "150mm", steps = 25}      # a range: an axis
    gap = {from = "6.5mm", to = "32.5mm", steps = 25}
    wall_ratio = {from = 20, to = 30, steps = 3, spacing = "log"}
    material = [{name = "steel", E = "180GPa", G = "69.8GPa", rho = "7850kg/m^3"},
                {name = "iron", E = "110GPa", G = "43.65GPa", rho = "7200kg/m^3"}]
    zip = [["R", "gap"]]                               # these axes advance together
    radius_is = "outer"                                # a scalar: held fixed

Quantities
----------
A number is SI in the parameter's unit (:class:`ringsuite.study.registry.Param`
``unit``). A string is a number followed by a unit, converted to the
parameter's SI unit; a string without a unit, or in a unit of another
dimension, is an error. Lengths are read by :func:`ringsuite.units.parse_length`,
pressures, densities, frequencies and times by :func:`ringsuite.units.parse_quantity`
(units in any case), areas and second moments by :data:`SECTION_UNITS`.

Ranges
------
``{from, to, steps}`` gives ``steps`` ≥ 2 values from ``from`` to ``to`` inclusive,
evenly spaced (``spacing = "linear"``, the default) or in geometric progression
(``spacing = "log"``, both ends > 0). For an ``int`` parameter every value must
be a whole number.

Bundles
-------
A list of tables is an axis of parameter *bundles*: each table sets several
parameters at once and has a ``name`` (used in case ids); the axis key (here
``material``) is only a label.

Case ids
--------
``<id>-<token>-<token>...``: one token per axis with more than one value, in
file order (for a zip group, its first axis only): a string value as it is, a
bundle by its name, a number as ``<key><value><unit>`` in the unit the file
wrote it in, zero-padded and with as many decimals (at least one, for a float,
and two significant digits) as keep the values of the axis apart, e.g.
``chart-paper_rectangle-R030.0mm``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ringsuite.errors import RingsuiteError
from ringsuite.study.registry import Param, ParamError
from ringsuite.units import QUANTITY_UNITS as BORDER_UNITS
from ringsuite.units import parse_length, spelt, unit_key
from ringsuite.units import parse_quantity as parse_border

#: The dimension of :func:`ringsuite.units.parse_quantity` that reads each parameter unit.
DIMENSIONS: Mapping[str, str] = {"m": "length", "Pa": "pressure", "kg/m^3": "density",
                                 "Hz": "frequency", "s": "time"}

#: Units of the section-property parameters, which :mod:`ringsuite.units` does not read:
#: ``{si_unit: {written unit, lower case: factor to SI}}``.
SECTION_UNITS: Mapping[str, Mapping[str, float]] = {
    "m^2": {"m^2": 1.0, "m2": 1.0, "cm^2": 1e-4, "cm2": 1e-4, "mm^2": 1e-6, "mm2": 1e-6},
    "m^4": {"m^4": 1.0, "m4": 1.0, "cm^4": 1e-8, "cm4": 1e-8, "mm^4": 1e-12, "mm4": 1e-12},
}

#: Keys of a ``[[grid]]`` table that are not parameters.
GRID_KEYS = ("id", "kind", "zip")
RANGE_KEYS = ("from", "to", "steps", "spacing")

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S.*?)?\s*$")
_ID_UNSAFE = re.compile(r"[^A-Za-z0-9_.\-]")


@dataclass(frozen=True)
class Quantity:
    """A number with a unit read from a study file.

    Attributes
    ----------
    value : float
        The value in ``si_unit``.
    si_unit : str
        The SI unit it was converted to (a :class:`Param` unit, e.g. ``"m"``, ``"Pa"``).
    number : float
        The number as written.
    unit : str
        The unit as written (e.g. ``"mm"``).
    """

    value: float
    si_unit: str
    number: float
    unit: str


def parse_quantity(text: str, key: str = "") -> Quantity:
    """Read ``"30mm"``, ``"180 GPa"``, ``"7.2 g/cm^3"`` into a :class:`Quantity`.

    Raises
    ------
    ParamError
        For a string that is not a number followed by a known unit (``key`` is
        the parameter it was given for).
    """
    m = _QUANTITY.match(str(text))
    what = f"parameter {key!r}: " if key else ""
    if not m:
        raise ParamError(f"{what}cannot read the quantity {text!r}: expected a number and a "
                         "unit, e.g. '30mm' or '180GPa'", key or None)
    number, unit = float(m.group(1)), (m.group(2) or "")
    if not unit:
        raise ParamError(f"{what}the quantity {text!r} has no unit: write it with one "
                         "(e.g. '30mm') or as a plain number in SI", key or None)
    try:             # as the command line reads it: µ/μ, ² ³ ⁴, a milli/mega prefix's case
        low = unit_key(unit)
    except RingsuiteError as exc:
        raise ParamError(f"{what}{exc}", key or None) from None
    for si, dimension in DIMENSIONS.items():
        if low in BORDER_UNITS[dimension]:
            try:
                value = parse_length(text) if dimension == "length" else \
                    parse_border(text, dimension)
            except RingsuiteError as exc:
                raise ParamError(f"{what}{exc}", key or None) from None
            return Quantity(value, si, number, unit)
    for si, table in SECTION_UNITS.items():
        if low in table:
            value = number * table[low]
            if not math.isfinite(value):
                raise ParamError(f"{what}the quantity {text!r} is not finite", key or None)
            return Quantity(value, si, number, unit)
    known = sorted({*(spelt(u) for d in DIMENSIONS.values() for u in BORDER_UNITS[d] if u),
                    *(u for t in SECTION_UNITS.values() for u in t)}, key=str.lower)
    raise ParamError(f"{what}unknown unit {unit!r} in {text!r}; known units (any case): "
                     f"{', '.join(known)}", key or None)


def convert(value: Any, param: Param, key: str) -> Any:
    """``value`` with quantity strings converted to ``param``'s SI unit (others unchanged).

    Only ``float`` and ``float[]`` parameters read quantity strings; a string
    for any other type is left for the schema to judge.

    Raises
    ------
    ParamError
        For a bad quantity or one whose unit is not of the parameter's dimension.
    """
    if param.type == "float[]" and isinstance(value, list):
        return [convert_scalar(v, param, key) for v in value]
    if param.type == "float":
        return convert_scalar(value, param, key)
    return value


def convert_scalar(value: Any, param: Param, key: str) -> Any:
    """One value of a ``float`` parameter: a quantity string becomes SI; others unchanged."""
    if isinstance(value, Quantity):
        q = value
    elif isinstance(value, str):
        q = parse_quantity(value, key)
    else:
        return value
    if q.si_unit != param.unit:
        raise ParamError(f"parameter {key!r} is in {param.unit or 'no unit'}, but "
                         f"{q.number:g} {q.unit} is in {q.si_unit}", key)
    return q.value


@dataclass(frozen=True)
class Axis:
    """One axis of a grid.

    Attributes
    ----------
    key : str
        The grid key (a parameter name, ``kind``, or a bundle label).
    values : tuple of dict
        Per point of the axis, the parameters it sets (one for a plain axis,
        several for a bundle; ``{"kind": name}`` for the kind axis).
    tokens : tuple of str
        Per point, its part of the case id.
    """

    key: str
    values: tuple[dict[str, Any], ...]
    tokens: tuple[str, ...]


def _number_or_quantity(value: Any, key: str, what: str) -> float | Quantity:
    if isinstance(value, str):
        return parse_quantity(value, key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(
            value):
        raise ParamError(f"{what} of {key!r} must be a number or a quantity string like "
                         f"'30mm', got {value!r}", key)
    return float(value)


#: Most cases one study may expand to (a grid's product, a range's steps): the cases are
#: held in memory and each becomes a row of the store. studies/design_chart.toml, the
#: largest shipped study, has 1,100.
MAX_CASES = 100_000


def range_axis(key: str, spec: Mapping[str, Any], params: Sequence[Param]) -> Axis:
    """The axis of a range ``{from, to, steps[, spacing]}`` for parameter ``key``.

    Parameters
    ----------
    key : str
        Parameter name.
    spec : Mapping
        The range table.
    params : sequence of Param
        The parameter's schema in each kind of the grid that knows it (units
        and types must agree with the range).

    Raises
    ------
    ParamError
        For a malformed range (naming ``key``).
    """
    unknown = [k for k in spec if k not in RANGE_KEYS]
    missing = [k for k in ("from", "to", "steps") if k not in spec]
    if unknown or missing:
        raise ParamError(f"the range of {key!r} must be {{from = ..., to = ..., steps = N"
                         f"[, spacing = \"linear\" | \"log\"]}}"
                         + (f"; unknown key(s) {', '.join(map(repr, unknown))}" if unknown
                            else f"; missing {', '.join(map(repr, missing))}"), key)
    types = {p.type for p in params}
    if not types <= {"float", "int"}:
        raise ParamError(f"a range needs a numeric parameter; {key!r} is "
                         f"{', '.join(sorted(types))}", key)
    steps = spec["steps"]
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 2:
        raise ParamError(f"the range of {key!r}: steps must be an integer >= 2 (the number "
                         f"of values, both ends included), got {steps!r}", key)
    if steps > MAX_CASES:
        raise ParamError(f"the range of {key!r}: {steps:,} steps is above the "
                         f"{MAX_CASES:,} cases a study may hold", key)
    spacing = spec.get("spacing", "linear")
    if spacing not in ("linear", "log"):
        raise ParamError(f"the range of {key!r}: spacing must be 'linear' or 'log', got "
                         f"{spacing!r}", key)
    lo = _number_or_quantity(spec["from"], key, "'from'")
    hi = _number_or_quantity(spec["to"], key, "'to'")
    si = [convert_scalar(v, p, key) for v in (lo, hi) for p in params]
    a, b = si[0], si[-1]
    if spacing == "log" and not (a > 0 and b > 0):
        raise ParamError(f"the range of {key!r}: spacing = 'log' needs from and to > 0", key)
    if a == b:      # else: the same case `steps` times, refused as duplicate case ids
        raise ParamError(f"the range of {key!r}: from and to are the same value ({a:g} SI): "
                         f"a range needs two ends; for one value write {key} = "
                         f"[{spec['from']!r}]", key)
    same_unit = isinstance(lo, Quantity) and isinstance(hi, Quantity) and lo.unit == hi.unit
    if same_unit:   # step in the written unit: a grid point hashes like the same value written
        values = [parse_quantity(f"{n!r}{lo.unit}").value
                  for n in _spaced(lo.number, hi.number, steps, spacing)]
    else:
        values = _spaced(a, b, steps, spacing)
    values[0], values[-1] = a, b            # the ends exactly as written
    if "int" in types:
        if any(abs(v - round(v)) > 1e-9 * max(1.0, abs(v)) for v in values):
            raise ParamError(f"the range of {key!r} gives non-integer values for an integer "
                             f"parameter: {', '.join(f'{v:g}' for v in values)}", key)
        values = [round(v) for v in values]
    shown = lo if isinstance(lo, Quantity) else None
    tokens = number_tokens(key, values, shown, is_int="int" in types)
    return Axis(key, tuple({key: v} for v in values), tokens)


def _spaced(a: float, b: float, steps: int, spacing: str) -> list[float]:
    if spacing == "log":
        return [a * (b / a) ** (i / (steps - 1)) for i in range(steps)]
    return [a + (b - a) * i / (steps - 1) for i in range(steps)]


def list_axis(key: str, items: Sequence[Any], params: Sequence[Param]) -> Axis:
    """The axis of a list of values of parameter ``key`` (quantity strings converted)."""
    if not items:
        raise ParamError(f"grid axis {key!r} has no values", key)
    is_list = any(p.is_list for p in params)
    numeric = bool(params) and all(p.type in ("float", "int") for p in params)
    values = []
    for v in items:
        for p in params:
            v = convert(v, p, key)
        values.append(v)
    if numeric and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       for v in values):
        shown = next((parse_quantity(v, key) for v in items if isinstance(v, str)), None)
        tokens = number_tokens(key, values, shown,
                               is_int=all(p.type == "int" for p in params))
    elif is_list:
        width = len(str(len(values)))
        tokens = tuple(f"{key}{i:0{width}d}" for i in range(1, len(values) + 1))
    else:
        tokens = tuple(_safe(f"{key}_{str(v).lower()}" if isinstance(v, bool) else str(v))
                       for v in values)
    return Axis(key, tuple({key: v} for v in values), tokens)


def bundle_axis(key: str, items: Sequence[Mapping[str, Any]]) -> Axis:
    """The axis of a list of parameter bundles (tables with a ``name``); values as written."""
    values, tokens = [], []
    for item in items:
        name = item.get("name")
        if not isinstance(name, str) or not name or _ID_UNSAFE.search(name):
            raise ParamError(f"each bundle of {key!r} needs a name = \"...\" of letters, digits, "
                             f"'_', '.', '-' (it goes into the case ids), got {name!r}", key)
        values.append({k: v for k, v in item.items() if k != "name"})
        tokens.append(name)
    if len(set(tokens)) != len(tokens):
        raise ParamError(f"the bundles of {key!r} need distinct names, got {tokens}", key)
    return Axis(key, tuple(values), tuple(tokens))


def number_tokens(key: str, values: Sequence[float], shown: Quantity | None,
                  is_int: bool = False) -> tuple[str, ...]:
    """Id tokens ``<key><value><unit>`` of a numeric axis, distinct and sortable.

    Values are shown in the unit of ``shown`` (the first quantity the file
    wrote for the axis; SI when None), zero-padded to a common width, with the
    fewest decimals (at least one for a float, and two significant digits of
    the smallest value) that keep them apart.
    """
    scale = shown.number / shown.value if shown is not None and shown.value != 0 else None
    if shown is not None and scale is None:   # "0mm": derive the scale from the unit alone
        scale = 1.0 / parse_quantity(f"1{shown.unit}").value
    unit = _safe(shown.unit.replace("µ", "u")) if shown is not None else ""
    nums = [v * scale for v in values] if scale is not None else list(values)
    if is_int and scale is None:
        texts = [str(int(v)) for v in nums]
    else:
        small = min((abs(v) for v in nums if v != 0), default=1.0)
        start = max(1, 1 - math.floor(math.log10(small)))   # two significant digits at least
        for decimals in range(start, start + 10):
            texts = [f"{v:.{decimals}f}" for v in nums]
            if len(set(texts)) == len(texts):
                break
    width = max(len(t.lstrip("-").split(".")[0]) for t in texts)
    padded = []
    for t in texts:
        sign, body = ("-", t[1:]) if t.startswith("-") else ("", t)
        whole, _, frac = body.partition(".")
        padded.append(f"{sign}{whole.zfill(width)}{'.' + frac if frac else ''}")
    return tuple(_safe(f"{key}{t}{unit}") for t in padded)


def _safe(token: str) -> str:
    return _ID_UNSAFE.sub("_", token)
