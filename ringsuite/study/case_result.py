"""What one study case produces: scalars, arrays and tables, each with a unit.

A case function (see :mod:`ringsuite.study.registry`) returns a :class:`CaseResult`;
the store (:mod:`ringsuite.study.store`) writes it to HDF5 and reads it back as an
equal :class:`CaseResult`. Every quantity carries a unit string (SI names such
as ``"Hz"``, ``"m"``, ``"Pa"``, ``"m^4"``; ``"1"`` for dimensionless numbers
and ``""`` for labels/strings).

All containers are read-only: mappings are :class:`types.MappingProxyType` and
arrays are copies with ``writeable=False``, so a result cannot be altered after
it has been hashed or stored.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material

#: Names of stored quantities: letters, digits, ``_ . -``; not starting with ``_``
#: (reserved for store bookkeeping) and not ending in ``__unit`` (unit siblings).
NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_.\-]*$")

#: Python types allowed as scalar values (inputs and scalar outputs).
SCALAR_TYPES = (bool, int, float, str)


class Quantity(NamedTuple):
    """A value with its unit.

    Attributes
    ----------
    value : bool | int | float | str | list | numpy.ndarray
        The value (SI).
    unit : str
        Unit name, e.g. ``"Hz"``; ``"1"`` dimensionless, ``""`` for labels.
    """

    value: Any
    unit: str


def check_name(name: str, what: str) -> str:
    """Return ``name`` if it is a valid stored-quantity name, else raise."""
    if not isinstance(name, str) or not NAME_RE.match(name) or name.endswith("__unit"):
        raise RingsuiteError(
            f"invalid {what} name {name!r}: use letters, digits, '_', '.', '-', "
            "start with a letter and do not end in '__unit'"
        )
    return name


def _check_unit(unit: Any, what: str) -> str:
    if not isinstance(unit, str):
        raise RingsuiteError(f"unit of {what} must be a string, got {unit!r}")
    return unit


def normalise_scalar(value: Any, what: str) -> Any:
    """Return ``value`` as a plain Python scalar or list of scalars.

    numpy scalars become Python ``bool``/``int``/``float``/``str``; a list or
    tuple becomes a list of such scalars (one level, same type). Anything else
    raises :class:`RingsuiteError`.
    """
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bytes):
        value = value.decode("utf-8")
    if isinstance(value, SCALAR_TYPES):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        items = [normalise_scalar(v, what) for v in list(value)]
        if any(isinstance(v, list) for v in items):
            raise RingsuiteError(f"{what}: nested lists are not storable as attributes")
        kinds = {_scalar_family(v) for v in items}
        if len(kinds) > 1:
            if kinds <= {"int", "float"}:
                return [float(v) for v in items]
            raise RingsuiteError(f"{what}: a list must hold values of one type, got {value!r}")
        return items
    raise RingsuiteError(f"{what}: unsupported value {value!r} of type {type(value).__name__}")


def _scalar_family(v: Any) -> str:
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, int):
        return "int"
    if isinstance(v, float):
        return "float"
    return "str"


def _as_array(value: Any, what: str) -> np.ndarray:
    arr = np.asarray(value)
    if arr.dtype.kind == "O":
        if all(isinstance(v, str) for v in arr.ravel()):
            arr = arr.astype(str)
        else:
            raise RingsuiteError(f"{what}: object arrays are not storable (dtype {arr.dtype})")
    if arr.dtype.kind not in "biufcU":
        raise RingsuiteError(f"{what}: unsupported array dtype {arr.dtype}")
    arr = np.array(arr, copy=True)
    arr.setflags(write=False)
    return arr


def _values_equal(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
            return False
        if a.dtype.kind in "fc":
            return bool(np.array_equal(a, b, equal_nan=True))
        return bool(np.array_equal(a, b))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


@dataclass(frozen=True, eq=False)
class Table:
    """A named-column table: every column is a 1-D array of the same length.

    Build it with :meth:`from_columns` or :meth:`from_rows`.

    Attributes
    ----------
    columns : tuple of str
        Column names, in order.
    data : Mapping[str, numpy.ndarray]
        Column arrays (read-only), keyed by name.
    units : Mapping[str, str]
        Unit of each column.
    """

    columns: tuple[str, ...]
    data: Mapping[str, np.ndarray]
    units: Mapping[str, str]

    @classmethod
    def from_columns(cls, columns: Mapping[str, tuple[Any, str]] | Iterable) -> Table:
        """Build from ``{name: (values, unit)}`` (order kept) or ``[(name, values, unit)]``."""
        items = (
            [(k, *v) for k, v in columns.items()] if isinstance(columns, Mapping) else list(columns)
        )
        names, data, units = [], {}, {}
        for item in items:
            if len(item) != 3:
                raise RingsuiteError(f"table column must be (name, values, unit), got {item!r}")
            name, values, unit = item
            check_name(name, "table column")
            if name in data:
                raise RingsuiteError(f"duplicate table column {name!r}")
            arr = _as_array(values, f"column {name!r}")
            if arr.ndim != 1:
                raise RingsuiteError(f"table column {name!r} must be 1-D, got shape {arr.shape}")
            names.append(name)
            data[name] = arr
            units[name] = _check_unit(unit, f"column {name!r}")
        lengths = {len(a) for a in data.values()}
        if len(lengths) > 1:
            raise RingsuiteError(f"table columns have different lengths: {sorted(lengths)}")
        return cls(tuple(names), MappingProxyType(data), MappingProxyType(units))

    @classmethod
    def from_rows(cls, rows: Iterable[Mapping[str, Any]], units: Mapping[str, str]) -> Table:
        """Build from row dicts; ``units`` gives every column (in column order)."""
        rows = list(rows)
        return cls.from_columns(
            [(name, [r[name] for r in rows], unit) for name, unit in units.items()]
        )

    def __post_init__(self) -> None:
        if set(self.columns) != set(self.data) or set(self.columns) != set(self.units):
            raise RingsuiteError("table columns, data and units must name the same columns")

    def __reduce__(self):  # mapping proxies do not pickle: rebuild from plain columns
        return (Table.from_columns,
                ([(c, np.asarray(self.data[c]), self.units[c]) for c in self.columns],))

    def __len__(self) -> int:
        return len(self.data[self.columns[0]]) if self.columns else 0

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[name]
        except KeyError:
            raise RingsuiteError(
                f"table has no column {name!r}; columns: {', '.join(self.columns)}"
            ) from None

    def rows(self) -> Iterator[dict[str, Any]]:
        """Yield each row as ``{column: python value}``."""
        for i in range(len(self)):
            yield {c: self.data[c][i].item() for c in self.columns}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Table):
            return NotImplemented
        return (
            self.columns == other.columns
            and dict(self.units) == dict(other.units)
            and all(_values_equal(self.data[c], other.data[c]) for c in self.columns)
        )

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True, eq=False)
class CaseResult:
    """Everything one case computed.

    Parameters
    ----------
    attrs : Mapping[str, tuple]
        Scalar outputs ``{name: (value, unit)}``; value a bool/int/float/str or
        a flat list of them.
    arrays : Mapping[str, tuple]
        Array outputs ``{name: (array_like, unit)}``; any shape; dtypes bool,
        int, unsigned, float, complex or str.
    tables : Mapping[str, Table]
        Named tables.

    Notes
    -----
    After construction each mapping is read-only and every value is a
    :class:`Quantity` (``.value``, ``.unit``).
    """

    attrs: Mapping[str, Quantity] = field(default_factory=dict)
    arrays: Mapping[str, Quantity] = field(default_factory=dict)
    tables: Mapping[str, Table] = field(default_factory=dict)

    def __post_init__(self) -> None:
        attrs, arrays, tables = {}, {}, {}
        for name, q in dict(self.attrs).items():
            check_name(name, "output attribute")
            value, unit = _split(q, f"attribute {name!r}")
            attrs[name] = Quantity(normalise_scalar(value, f"attribute {name!r}"), unit)
        for name, q in dict(self.arrays).items():
            check_name(name, "array")
            value, unit = _split(q, f"array {name!r}")
            arrays[name] = Quantity(_as_array(value, f"array {name!r}"), unit)
        for name, t in dict(self.tables).items():
            check_name(name, "table")
            if not isinstance(t, Table):
                raise RingsuiteError(f"table {name!r} must be a Table, got {type(t).__name__}")
            tables[name] = t
        object.__setattr__(self, "attrs", MappingProxyType(attrs))
        object.__setattr__(self, "arrays", MappingProxyType(arrays))
        object.__setattr__(self, "tables", MappingProxyType(tables))

    def __reduce__(self):  # mapping proxies do not pickle: rebuild from plain dicts
        return (CaseResult, (dict(self.attrs), dict(self.arrays), dict(self.tables)))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CaseResult):
            return NotImplemented
        if set(self.attrs) != set(other.attrs) or set(self.arrays) != set(other.arrays):
            return False
        if set(self.tables) != set(other.tables):
            return False
        for k, q in self.attrs.items():
            o = other.attrs[k]
            if q.unit != o.unit or not _values_equal(q.value, o.value):
                return False
        for k, q in self.arrays.items():
            o = other.arrays[k]
            if q.unit != o.unit or not _values_equal(q.value, o.value):
                return False
        return all(self.tables[k] == other.tables[k] for k in self.tables)

    __hash__ = None  # type: ignore[assignment]


def _split(q: Any, what: str) -> tuple[Any, str]:
    if not (isinstance(q, tuple) and len(q) == 2):
        raise RingsuiteError(f"{what} must be given as (value, unit), got {q!r}")
    value, unit = q
    return value, _check_unit(unit, what)


def stored_material(result: CaseResult) -> Material | None:
    """The material a stored case recorded (the attributes ``material``, ``material_E``,
    ``_G``, ``_rho``, ``_nu`` of :func:`ringsuite.study.kinds.beam.material_attrs`), or None
    without one."""
    at = result.attrs
    if "material_E" not in at:
        return None
    return Material.from_dict({"name": at["material"].value, **{
        k: at[f"material_{k}"].value for k in ("E", "G", "rho", "nu")}})
