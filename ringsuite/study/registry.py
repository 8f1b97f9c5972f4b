"""The case-kind registry: what a study file's ``kind`` names.

A *case kind* is a plain function ``func(params: dict) -> CaseResult`` that runs
one case, plus the schema of its parameters. Register one with
:func:`register_case_kind`; studies (:mod:`ringsuite.study.file`) validate their
cases against the schema and the runner (:mod:`ringsuite.study.runner`) calls the
function once per case (possibly in another process, so ``func`` must be a
module-level function importable by name).

The built-in kinds are registered by importing the modules listed in
:mod:`ringsuite.study.kinds`; :func:`load_builtin_kinds` does that.

Example
-------
>>> from ringsuite.study.registry import Param, register_case_kind
>>> def square(params):
...     return CaseResult(attrs={"y": (params["x"] ** 2, "m^2")})
>>> register_case_kind("square", square, {"x": Param("float", unit="m")})  # doctest: +SKIP
"""

from __future__ import annotations

import difflib
import importlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from ringsuite.errors import RingsuiteError
from ringsuite.study.case_result import CaseResult, check_name

#: Parameter types a schema may declare.
PARAM_TYPES = ("float", "int", "str", "bool", "float[]", "int[]", "str[]")

_REQUIRED = object()


class ParamError(RingsuiteError):
    """A bad or unknown case parameter; ``key`` names it (None: the case as a whole)."""

    def __init__(self, message: str, key: str | None = None) -> None:
        super().__init__(message)
        self.key = key

    def __reduce__(self):
        return type(self), (str(self), self.key)


@dataclass(frozen=True)
class Param:
    """Schema of one case parameter.

    Parameters
    ----------
    type : str
        One of ``float, int, str, bool, float[], int[], str[]``. ``float``
        accepts integers (stored as float); ``int`` rejects floats and bools.
    unit : str
        SI unit of the value (recorded in the store); ``"1"`` dimensionless,
        ``""`` for labels.
    default : Any
        Default value; leave unset for a required parameter; ``None`` makes
        the parameter optional with no value (it is then omitted from the
        case's inputs and hash).
    doc : str
        One-line description.
    choices : tuple
        Allowed values (for ``str``/``int``), empty for any.
    min, max : float or None
        Inclusive bounds for numbers (element-wise for lists).
    positive : bool
        Require value > 0 (element-wise for lists).
    unused_with, unused_without : str
        The key of another parameter with which this one is not used (set, not None or
        ''), or without which it is not used: given with a value other than its default
        there, it is refused (a value the case would silently ignore).
    """

    type: str
    unit: str = ""
    default: Any = _REQUIRED
    doc: str = ""
    choices: tuple = ()
    min: float | None = None
    max: float | None = None
    positive: bool = False
    unused_with: str = ""
    unused_without: str = ""

    def __post_init__(self) -> None:
        if self.type not in PARAM_TYPES:
            raise RingsuiteError(f"unknown parameter type {self.type!r}; known: {PARAM_TYPES}")

    @property
    def required(self) -> bool:
        """True when the parameter has no default."""
        return self.default is _REQUIRED

    @property
    def is_list(self) -> bool:
        """True for the list types (``float[]`` ...)."""
        return self.type.endswith("[]")

    def normalise(self, name: str, value: Any) -> Any:
        """Return ``value`` coerced to this parameter's type, or raise :class:`ParamError`."""
        if self.is_list:
            if not isinstance(value, (list, tuple)):
                raise ParamError(f"parameter {name!r} must be a list of {self.type[:-2]}, "
                                 f"got {value!r}", name)
            return [self._scalar(name, v, self.type[:-2]) for v in value]
        return self._scalar(name, value, self.type)

    def _scalar(self, name: str, value: Any, typ: str) -> Any:
        # (the error is made only when raised: made for every value, it was a third of
        # the expansion of a 90,000-case grid)
        if typ == "float":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise _bad_type(name, value, typ)
            value = float(value)
            if not math.isfinite(value):
                raise ParamError(f"parameter {name!r} must be finite, got {value!r}", name)
        elif typ == "int":
            if isinstance(value, bool) or not isinstance(value, int):
                raise _bad_type(name, value, typ)
        elif typ == "str":
            if not isinstance(value, str):
                raise _bad_type(name, value, typ)
        elif typ == "bool" and not isinstance(value, bool):
            raise _bad_type(name, value, typ)
        if self.choices and value not in self.choices:
            raise ParamError(f"parameter {name!r} must be one of "
                             f"{', '.join(map(repr, self.choices))}; got {value!r}", name)
        if typ in ("float", "int"):
            if self.positive and not value > 0:
                raise ParamError(f"parameter {name!r} must be > 0, got {value!r}", name)
            if self.min is not None and value < self.min:
                raise ParamError(f"parameter {name!r} must be >= {self.min}, got {value!r}", name)
            if self.max is not None and value > self.max:
                raise ParamError(f"parameter {name!r} must be <= {self.max}, got {value!r}", name)
        return value


def _bad_type(name: str, value: Any, typ: str) -> ParamError:
    return ParamError(f"parameter {name!r} must be {_article(typ)}, got {value!r}", name)


def _article(typ: str) -> str:
    return {"float": "a number", "int": "an integer", "str": "a string",
            "bool": "true or false"}[typ]


@dataclass(frozen=True)
class CaseKind:
    """A registered case kind.

    Attributes
    ----------
    name : str
        The name study files use (``kind = "..."``).
    func : Callable[[dict], CaseResult]
        Runs one case from its normalised parameters.
    params : Mapping[str, Param]
        Parameter schema.
    outputs : tuple of str
        Names of the arrays/tables/attributes the kind produces (study files'
        ``outputs`` are checked against it; empty = not checked).
    validate : Callable[[dict], None] or None
        Cross-parameter check on the normalised parameters; raises
        :class:`ParamError`.
    version : str
        Extra string mixed into the case hash (bump to invalidate old results).
    doc : str
        One-line description.
    """

    name: str
    func: Callable[[dict], CaseResult]
    params: Mapping[str, Param]
    outputs: tuple[str, ...] = ()
    validate: Callable[[dict], None] | None = None
    version: str = ""
    doc: str = ""

    def normalise(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """Validate ``params`` against the schema; fill defaults; return a new dict.

        Raises
        ------
        ParamError
            For an unknown key (with a suggestion), a missing required key,
            or a bad value; ``.key`` names the offending key.
        """
        out: dict[str, Any] = {}
        for key, value in params.items():
            if key not in self.params:
                raise ParamError(f"unknown parameter {key!r} for case kind {self.name!r}"
                                 f"{_suggest(key, self.params)}", key)
            out[key] = self.params[key].normalise(key, value)
        for key, p in self.params.items():
            if key in out:
                continue
            if p.required:
                raise ParamError(f"case kind {self.name!r} needs parameter {key!r}"
                                 f"{' (' + p.doc + ')' if p.doc else ''}", None)
            if p.default is not None:
                out[key] = p.normalise(key, p.default)
        for key in params:
            _refuse_unused(key, self.params[key], out)
        if self.validate is not None:
            self.validate(out)
        return {k: out[k] for k in sorted(out)}

    def units(self, params: Mapping[str, Any]) -> dict[str, str]:
        """Units of the given (normalised) parameters."""
        return {k: self.params[k].unit for k in params}


def _refuse_unused(key: str, p: Param, out: Mapping[str, Any]) -> None:
    """Refuse ``key``, given, when ``p``'s relation says the case would not use it."""
    if not (p.unused_with or p.unused_without):
        return
    default = None if p.required or p.default is None else p.normalise(key, p.default)
    if out[key] == default:       # the default: as if not given (shipped [defaults])
        return
    if p.unused_with and out.get(p.unused_with) not in (None, ""):
        raise ParamError(f"parameter {key!r} is not used with {p.unused_with!r} (given "
                         f"{out[p.unused_with]!r}): leave {key!r} out", key)
    if p.unused_without and out.get(p.unused_without) in (None, ""):
        raise ParamError(f"parameter {key!r} is used only with {p.unused_without!r}: give "
                         f"{p.unused_without!r} or leave {key!r} out", key)


def _suggest(key: str, known: Mapping[str, Any] | list[str]) -> str:
    close = difflib.get_close_matches(key, list(known), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"{hint} (known: {', '.join(sorted(known))})"


_KINDS: dict[str, CaseKind] = {}


def register_case_kind(
    name: str,
    func: Callable[[dict], CaseResult],
    params_schema: Mapping[str, Param],
    *,
    outputs: tuple[str, ...] = (),
    validate: Callable[[dict], None] | None = None,
    version: str = "",
    doc: str = "",
    replace: bool = False,
) -> CaseKind:
    """Register a case kind and return it.

    Parameters
    ----------
    name : str
        Kind name used by study files.
    func : callable
        ``func(params: dict) -> CaseResult``; module-level (picklable) so a
        process executor can run it.
    params_schema : Mapping[str, Param]
        The parameters the kind accepts.
    outputs, validate, version, doc
        See :class:`CaseKind`.
    replace : bool
        Allow replacing an existing registration with a different function.

    Raises
    ------
    RingsuiteError
        If ``name`` is taken by another function (and not ``replace``), or the
        schema is malformed.
    """
    check_name(name, "case kind")
    qualname = getattr(func, "__qualname__", "")
    if not callable(func) or "<" in qualname or not getattr(func, "__module__", None):
        raise RingsuiteError(f"case kind {name!r}: the case function must be a module-level "
                             f"function (process pools send it by reference), got {func!r}")
    for key, p in params_schema.items():
        check_name(key, "parameter")
        if key in ("id", "kind"):
            raise RingsuiteError(f"parameter name {key!r} is reserved by study files")
        if not isinstance(p, Param):
            raise RingsuiteError(f"schema entry {key!r} must be a Param")
    old = _KINDS.get(name)
    if old is not None and old.func is not func and not replace:
        raise RingsuiteError(f"case kind {name!r} is already registered")
    kind = CaseKind(name, func, MappingProxyType(dict(params_schema)), tuple(outputs),
                    validate, version, doc)
    _KINDS[name] = kind
    return kind


def get_case_kind(name: str) -> CaseKind:
    """Return the registered kind ``name`` (loading the built-in kinds first)."""
    load_builtin_kinds()
    try:
        return _KINDS[name]
    except KeyError:
        raise ParamError(f"unknown case kind {name!r}{_suggest(name, _KINDS)}", "kind") from None


def case_kinds() -> Mapping[str, CaseKind]:
    """All registered kinds (built-ins loaded), read-only."""
    load_builtin_kinds()
    return MappingProxyType(_KINDS)


#: Set once every built-in kind module is imported (:func:`load_builtin_kinds`).
_BUILTINS_LOADED: list[bool] = []


def load_builtin_kinds() -> None:
    """Import every module listed in :data:`ringsuite.study.kinds.KIND_MODULES` (once: a
    grid of 90,000 cases asks twice per case, and the eleven ``import_module`` look-ups
    took 3.5 s CPU of its expansion, docs/resources.md)."""
    if _BUILTINS_LOADED:
        return
    from ringsuite.study.kinds import KIND_MODULES

    for mod in KIND_MODULES:
        importlib.import_module(mod)
    _BUILTINS_LOADED.append(True)
