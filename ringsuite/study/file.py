"""Declarative study files (TOML): parse, validate, expand into cases.

A study file names the case kind(s) it runs and lists cases explicitly or as
parameter grids. Every value is SI; each kind's parameter schema
(:mod:`ringsuite.study.registry`) gives the units. Format::

    [study]
    name = "euler_check"          # required; the store is results/<name>.h5
    kind = "euler_beam"           # or: kinds = ["a", "b"] (then each case names its kind)
    description = "..."           # optional, shown in the report
    outputs = ["modes"]           # optional; checked against the kinds' declared outputs
    renderer = "euler_beam"       # optional; default: the renderer of each kind
    order = 40                    # optional int; report position (then by name)

    [defaults]                    # optional; shared parameters (a key must be known
    E = 180e9                     #   to at least one kind; applied where known)

    [[case]]                      # zero or more explicit cases
    id = "paper"                  # optional; default case-001, case-002, ...
    kind = "euler_beam"           # only needed when the study has several kinds
    L = 0.262

    [sweep]                       # or [[sweep]] (several grids); cartesian product
    id = "length"                 # optional id prefix; cases are length-001, ...
    L = [0.2, 0.25, 0.3]          # a list is swept; a scalar is held fixed
    bc = ["free-free", "clamped-free"]

A parameter may instead name a value stored by another study, read when the
study runs (the referenced study must have run first; ``ringsuite reproduce``
runs the studies in the order of ``studies/paper.toml``)::

    R = {from = "identify", case = "fit", output = "R"}   # a scalar output or input

Explicit cases and every sweep's cases are concatenated (a sweep is not
crossed with the ``[[case]]`` list; sweep ``kind`` too, to cross kinds). Grid
order: keys in file order, the last key varying fastest. For a list-typed
parameter (``float[]``) a sweep value is a list of lists.

Errors name the file and line: ``studies/x.toml:7: unknown parameter 'Lx' for
case kind 'euler_beam'; did you mean 'L'?``. :mod:`tomllib` reports positions
only for syntax errors, so semantic errors find the offending key's line with
a small scan of the text (:mod:`ringsuite.study.key_lines`).
"""

from __future__ import annotations

import hashlib
import itertools
import math
import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

from ringsuite.errors import RingsuiteError, read_text
from ringsuite.study.case_result import NAME_RE
from ringsuite.study.grid import (
    GRID_KEYS,
    MAX_CASES,
    Axis,
    bundle_axis,
    convert,
    list_axis,
    range_axis,
)
from ringsuite.study.key_lines import Locator
from ringsuite.study.registry import CaseKind, ParamError, _suggest, get_case_kind
from ringsuite.units import implausible_bare

if TYPE_CHECKING:
    from ringsuite.dynamics.base_excitation import ProgressHook

STUDY_KEYS = ("name", "kind", "kinds", "description", "outputs", "renderer", "order")
TOP_KEYS = ("study", "defaults", "case", "sweep", "grid")


@dataclass(frozen=True)
class CaseSpec:
    """One case of a study, validated.

    Attributes
    ----------
    case_id : str
        Unique id within the study (HDF5 group name).
    kind : str
        Registered case kind.
    params : Mapping[str, Any]
        Normalised parameters (defaults filled, SI), sorted by name.
    units : Mapping[str, str]
        Unit of each parameter.
    line : int
        Line of the ``[[case]]``/``[sweep]`` header that produced it.
    refs : Mapping[str, StoreRef]
        Parameters taken from another study's store, resolved by the runner
        (:func:`resolve_case`); while unresolved, ``params`` holds the other
        parameters checked one by one, without defaults.
    """

    case_id: str
    kind: str
    params: Mapping[str, Any]
    units: Mapping[str, str]
    line: int
    refs: Mapping[str, StoreRef] = field(default_factory=lambda: MappingProxyType({}))


@dataclass(frozen=True)
class StoreRef:
    """A parameter value read from another study's store.

    Written in a study file as ``R = {from = "identify", case = "fit", output = "R"}``:
    the scalar output (or input) ``output`` of case ``case`` in
    ``<results>/<from>.h5``. Its unit must equal the parameter's unit.

    Attributes
    ----------
    study, case, output : str
        Where the value comes from.
    line : int
        Line of the reference in the study file.
    """

    study: str
    case: str
    output: str
    line: int


@dataclass(frozen=True)
class StudySpec:
    """A parsed, validated study file.

    Attributes
    ----------
    path : str
        File the study came from (as given).
    text : str
        The file's full text (stored in the HDF5 store).
    sha256 : str
        SHA-256 of ``text`` (hex).
    name, description, renderer : str
        From ``[study]`` (renderer ``""``: use each kind's renderer).
    kinds : tuple of str
        Case kinds the study runs.
    outputs : tuple of str
        Outputs the study asks for.
    order : int
        Report position.
    cases : tuple of CaseSpec
        Expanded cases, in file order.
    """

    path: str
    text: str
    sha256: str
    name: str
    kinds: tuple[str, ...]
    description: str
    outputs: tuple[str, ...]
    renderer: str
    order: int
    cases: tuple[CaseSpec, ...]


# --------------------------------------------------------------------------- parsing


def load_study(path: str | Path, progress: ProgressHook | None = None) -> StudySpec:
    """Read, validate and expand the study file at ``path``; ``progress(phase, fraction)``
    (:func:`ringsuite.study.progress.phase_bars`) is told each grid's expansion.

    Raises
    ------
    RingsuiteError
        ``<file>:<line>: <problem>`` for a TOML syntax error, an unknown key,
        a bad value, an unknown kind or a duplicate case id.
    FileNotFoundError
        If the file does not exist.
    """
    path = Path(path)
    text = read_text(path, "study file")
    return parse_study(text, str(path), progress)


def parse_study(text: str, path: str = "<study>", progress: ProgressHook | None = None
                ) -> StudySpec:
    """Validate and expand a study given as TOML ``text`` (``path`` names it in errors);
    ``progress(phase, fraction)``, when given, is told each grid's expansion (a grid of
    90,000 cases takes about 2 s CPU)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc)
        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        where = f"{m.group(1)}:{m.group(2)}" if m else str(text.count("\n") + 1)
        msg = re.sub(r"\s*\(at (line \d+, column \d+|end of document)\)", "", msg)
        raise RingsuiteError(f"{path}:{where}: TOML syntax error: {msg}") from None
    loc = Locator(path, text)

    for key in data:
        if key not in TOP_KEYS:
            raise loc.error((key,), f"unknown top-level key {key!r}{_suggest(key, TOP_KEYS)}")
    study = data.get("study")
    if not isinstance(study, dict):
        raise loc.error((), "missing [study] table (with at least name and kind)")
    for key in study:
        if key not in STUDY_KEYS:
            raise loc.error(("study", key), f"unknown key {key!r} in [study]"
                            f"{_suggest(key, STUDY_KEYS)}")
    name = study.get("name")
    if not isinstance(name, str) or not NAME_RE.match(name):
        raise loc.error(("study", "name"), "[study] name must be a name of letters, digits, "
                        f"'_', '.', '-' starting with a letter, got {name!r}")
    kinds = _study_kinds(study, loc)
    description = _opt_str(study, "description", loc)
    renderer = _opt_str(study, "renderer", loc)
    order = study.get("order", 100)
    if isinstance(order, bool) or not isinstance(order, int):
        raise loc.error(("study", "order"), f"[study] order must be an integer, got {order!r}")
    outputs = study.get("outputs", [])
    if not (isinstance(outputs, list) and all(isinstance(o, str) for o in outputs)):
        raise loc.error(("study", "outputs"), "[study] outputs must be a list of strings")
    known_outputs = {o for k in kinds.values() for o in k.outputs}
    if all(k.outputs for k in kinds.values()):
        for o in outputs:
            if o not in known_outputs:
                raise loc.error(("study", "outputs"), f"unknown output {o!r}"
                                f"{_suggest(o, sorted(known_outputs))}")

    defaults = data.get("defaults", {})
    if not isinstance(defaults, dict):
        raise loc.error(("defaults",), "[defaults] must be a table")
    for key in defaults:
        if not any(key in k.params for k in kinds.values()):
            known = sorted({p for k in kinds.values() for p in k.params})
            raise loc.error(("defaults", key), f"unknown parameter {key!r} in [defaults] "
                            f"for kind(s) {', '.join(kinds)}{_suggest(key, known)}")

    cases: list[CaseSpec] = []
    raw_cases = data.get("case", [])
    if not (isinstance(raw_cases, list) and all(isinstance(c, dict) for c in raw_cases)):
        raise loc.error(("case",), "'case' must be written as [[case]] tables")
    for i, table in enumerate(raw_cases):
        cid = table.get("id", f"case-{i + 1:03d}")
        kind = _case_kind(table.get("kind"), kinds, loc, ("case", i, "kind"))
        params = {k: v for k, v in table.items() if k not in ("id", "kind")}
        sources = {k: ("case", i, k) for k in params}
        cases.append(_make_case(cid, kind, params, sources, defaults, loc, ("case", i), ""))

    raw_sweeps = data.get("sweep", [])
    if isinstance(raw_sweeps, dict):
        raw_sweeps = [raw_sweeps]
    if not (isinstance(raw_sweeps, list) and all(isinstance(s, dict) for s in raw_sweeps)):
        raise loc.error(("sweep",), "'sweep' must be a [sweep] table or [[sweep]] tables")
    for j, sweep in enumerate(raw_sweeps):
        prefix = sweep.get("id", "sweep" if len(raw_sweeps) == 1 else f"sweep{j + 1}")
        cases.extend(_expand_sweep(sweep, j, prefix, kinds, defaults, loc))

    raw_grids = data.get("grid", [])
    if isinstance(raw_grids, dict):
        raw_grids = [raw_grids]
    if not (isinstance(raw_grids, list) and all(isinstance(g, dict) for g in raw_grids)):
        raise loc.error(("grid",), "'grid' must be a [grid] table or [[grid]] tables")
    for j, grid in enumerate(raw_grids):
        prefix = grid.get("id", "grid" if len(raw_grids) == 1 else f"grid{j + 1}")
        cases.extend(_expand_grid(grid, j, prefix, kinds, defaults, loc, progress))

    if not cases:
        raise loc.error(("study",), "the study has no cases: add [[case]] tables, a [sweep] "
                        "or a [[grid]]")
    seen: dict[str, int] = {}
    for c in cases:
        if c.case_id in seen:
            raise RingsuiteError(f"{path}:{c.line}: duplicate case id {c.case_id!r} "
                                 f"(first at line {seen[c.case_id]})")
        seen[c.case_id] = c.line
    return StudySpec(
        path=path, text=text, sha256=hashlib.sha256(text.encode("utf-8")).hexdigest(),
        name=name, kinds=tuple(kinds), description=description, outputs=tuple(outputs),
        renderer=renderer, order=order, cases=tuple(cases),
    )


def _opt_str(study: dict, key: str, loc: Locator) -> str:
    value = study.get(key, "")
    if not isinstance(value, str):
        raise loc.error(("study", key), f"[study] {key} must be a string, got {value!r}")
    return value


def _study_kinds(study: dict, loc: Locator) -> dict[str, CaseKind]:
    if ("kind" in study) == ("kinds" in study):
        raise loc.error(("study",), "[study] needs exactly one of 'kind' or 'kinds'")
    key = "kind" if "kind" in study else "kinds"
    names = study[key]
    if key == "kind":
        names = [names]
    if not (isinstance(names, list) and names and all(isinstance(n, str) for n in names)):
        raise loc.error(("study", key), f"[study] {key} must be a kind name "
                        f"{'' if key == 'kind' else 'list '}(string), got {study[key]!r}")
    out = {}
    for n in names:
        try:
            out[n] = get_case_kind(n)
        except ParamError as exc:
            raise loc.error(("study", key), str(exc)) from None
    return out


def _case_kind(value: Any, kinds: Mapping[str, CaseKind], loc: Locator, keys: tuple) -> str:
    if value is None:
        if len(kinds) > 1:
            raise loc.error(keys, f"this study has several kinds ({', '.join(kinds)}): "
                            "the case must say kind = \"...\"")
        return next(iter(kinds))
    if value not in kinds:
        raise loc.error(keys, f"case kind {value!r} is not one of the study's kinds "
                        f"({', '.join(kinds)})")
    return value


def _make_case(cid: Any, kind_name: str, params: dict, sources: dict, defaults: dict,
               loc: Locator, header: tuple, context: str) -> CaseSpec:
    if not isinstance(cid, str) or not NAME_RE.match(cid):
        raise loc.error((*header, "id"), f"case id must be a name of letters, digits, '_', "
                        f"'.', '-' starting with a letter, got {cid!r}")
    kind = get_case_kind(kind_name)
    merged = {k: v for k, v in defaults.items() if k in kind.params}
    src = {k: ("defaults", k) for k in merged}
    merged.update(params)
    src.update(sources)
    refs = {}
    for k, v in merged.items():
        if isinstance(v, dict):
            if set(v) != {"from", "case", "output"} or not all(isinstance(x, str)
                                                              for x in v.values()):
                raise loc.error(src[k], f"{context}a table value of parameter {k!r} must be a "
                                "reference {from = \"<study>\", case = \"<id>\", output = "
                                f"\"<name>\"}}, got {v!r}")
            refs[k] = StoreRef(v["from"], v["case"], v["output"], loc.line(*src[k]))
        elif k in kind.params:
            try:
                merged[k] = convert(v, kind.params[k], k)
            except ParamError as exc:
                raise loc.error(src[k], f"{context}{exc}") from None
            _warn_implausible(v, kind.params[k].unit, k, loc, src[k])
    try:
        if refs:   # check what can be checked now; the runner resolves the rest
            norm = {}
            for k, v in merged.items():
                if k not in kind.params:
                    kind.normalise({k: v})          # raises the unknown-key error
                if k not in refs:
                    norm[k] = kind.params[k].normalise(k, v)
        else:
            norm = kind.normalise(merged)
    except ParamError as exc:
        keys = src.get(exc.key, header) if exc.key else header
        raise loc.error(keys, f"{context}{exc}") from None
    units = kind.units({**norm, **refs})
    return CaseSpec(cid, kind_name, MappingProxyType(norm), MappingProxyType(units),
                    loc.line(*header), MappingProxyType(refs))


def _warn_implausible(value: Any, unit: str, key: str, loc: Locator, keys: tuple) -> None:
    """One warning for a plain number no piston ring has in SI (``R = 44.5``: 44.5 m; as
    the command line's bare numbers, :func:`ringsuite.units.implausible_bare`)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return
    hint = implausible_bare(float(value), unit)
    if hint:
        loc.warn(keys, f"{key} = {value!r} has no unit: read as {value:g} {unit} (plain "
                       f"numbers are SI); if other units were meant, write them as a "
                       f"string ({hint})")


def resolve_case(case: CaseSpec, values: Mapping[str, Any], path: str) -> CaseSpec:
    """Return ``case`` with its references replaced by ``values`` and fully validated.

    Parameters
    ----------
    case : CaseSpec
        A case with ``refs``.
    values : Mapping[str, Any]
        The referenced values, by parameter name.
    path : str
        Study file name for error messages.

    Raises
    ------
    RingsuiteError
        ``<path>:<line>: ...`` naming the reference's line for a bad value.
    """
    kind = get_case_kind(case.kind)
    try:
        norm = kind.normalise({**case.params, **values})
    except ParamError as exc:
        ref = case.refs.get(exc.key) if exc.key else None
        line = ref.line if ref else case.line
        raise RingsuiteError(f"{path}:{line}: case {case.case_id!r}: {exc}"
                             + (f" (value read from {ref.study}/{ref.case}/{ref.output})"
                                if ref else "")) from None
    return CaseSpec(case.case_id, case.kind, MappingProxyType(norm),
                    MappingProxyType(kind.units(norm)), case.line)


def _expand_sweep(sweep: dict, j: int, prefix: Any, kinds: Mapping[str, CaseKind],
                  defaults: dict, loc: Locator) -> list[CaseSpec]:
    header = ("sweep", j)
    kind_value = sweep.get("kind")
    kind_names = kind_value if isinstance(kind_value, list) else [kind_value]
    if not kind_names:
        raise loc.error((*header, "kind"), "sweep over 'kind' has no values")
    kind_names = [_case_kind(k, kinds, loc, (*header, "kind")) for k in kind_names]
    axes: list[tuple[str, list]] = [("kind", kind_names)]
    for key, value in sweep.items():
        if key in ("id", "kind"):
            continue
        params = [kinds[k].params.get(key) for k in kind_names]
        is_list_param = any(p is not None and p.is_list for p in params)
        swept = isinstance(value, list) and (
            not is_list_param or (bool(value) and all(isinstance(v, list) for v in value)))
        if swept and not value:
            raise loc.error((*header, key), f"sweep over {key!r} has no values")
        axes.append((key, value if swept else [value]))
    names = [a[0] for a in axes]
    cases = []
    for n, combo in enumerate(itertools.product(*(a[1] for a in axes)), start=1):
        values = dict(zip(names, combo, strict=True))
        kind_name = values.pop("kind")
        cid = f"{prefix}-{n:03d}" if isinstance(prefix, str) else prefix
        context = "sweep case " + ", ".join(f"{k}={v!r}" for k, v in values.items()) + ": "
        sources = {k: (*header, k) for k in values}
        cases.append(_make_case(cid, kind_name, values, sources, defaults, loc, header, context))
    return cases


def _is_ref(value: Any) -> bool:
    return isinstance(value, dict) and set(value) == {"from", "case", "output"}


#: Cases expanded between two reports to a progress hook.
REPORT_EVERY = 1000


def _expand_grid(grid: dict, j: int, prefix: Any, kinds: Mapping[str, CaseKind],
                 defaults: dict, loc: Locator, progress: ProgressHook | None = None
                 ) -> list[CaseSpec]:
    """The cases of one ``[[grid]]`` table (see :mod:`ringsuite.study.grid`)."""
    header = ("grid", j)
    if not isinstance(prefix, str) or not NAME_RE.match(prefix):
        raise loc.error((*header, "id"), f"grid id must be a name of letters, digits, '_', "
                        f"'.', '-' starting with a letter, got {prefix!r}")
    kind_value = grid.get("kind")
    kind_names = kind_value if isinstance(kind_value, list) else [kind_value]
    if not kind_names:
        raise loc.error((*header, "kind"), "grid over 'kind' has no values")
    kind_names = [_case_kind(k, kinds, loc, (*header, "kind")) for k in kind_names]
    known = sorted({p for k in kinds.values() for p in k.params})

    def check_known(key: str, where: tuple) -> None:   # as [defaults]: some kind knows it
        if key not in known:
            raise loc.error(where, f"unknown parameter {key!r} in grid {prefix!r} for kind(s) "
                            f"{', '.join(kinds)}{_suggest(key, known)}")

    axes: list[Axis] = [Axis("kind", tuple({"kind": k} for k in kind_names),
                             tuple(kind_names))]
    fixed: dict[str, Any] = {}
    sources: dict[str, tuple] = {}
    for key, value in grid.items():
        if key in GRID_KEYS:
            continue
        where = (*header, key)
        params = [kinds[k].params[key] for k in kind_names if key in kinds[k].params]
        try:
            if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
                axis = bundle_axis(key, value)
                for bundle in axis.values:
                    for k in bundle:
                        check_known(k, where)
                        sources[k] = where
            else:
                check_known(key, where)
                sources[key] = where
                is_list_param = any(p.is_list for p in params)
                if isinstance(value, dict) and not _is_ref(value):
                    axis = range_axis(key, value, params)
                elif isinstance(value, list) and (not is_list_param or (
                        bool(value) and all(isinstance(v, list) for v in value))):
                    axis = list_axis(key, value, params)
                else:
                    fixed[key] = value
                    continue
        except ParamError as exc:
            raise loc.error(where, f"grid {prefix!r}: {exc}") from None
        axes.append(axis)

    groups = _zip_groups(grid.get("zip", []), axes, prefix, loc, (*header, "zip"))
    count = math.prod(len(g[0].values) for g in groups)
    if count > MAX_CASES:
        raise loc.error(header, f"grid {prefix!r} expands to {count:,} cases, above the "
                        f"{MAX_CASES:,} a study may hold (nothing was run): fewer steps or "
                        "values, or split it into several grids or studies")
    cases = []
    phase = f"expanding grid {prefix!r} ({count:,} cases)"
    for n, combo in enumerate(itertools.product(*(range(len(g[0].values)) for g in groups))):
        if progress is not None and n % REPORT_EVERY == 0:
            progress(phase, n / count)
        values: dict[str, Any] = {}
        tokens = [prefix]
        for group, i in zip(groups, combo, strict=True):
            for axis in group:
                values.update(axis.values[i])
            if len(group[0].values) > 1:
                tokens.append(group[0].tokens[i])
        kind_name = values.pop("kind")
        params = {k: v for k, v in {**fixed, **values}.items() if k in kinds[kind_name].params}
        cid = "-".join(tokens)
        cases.append(_make_case(cid, kind_name, params, {k: sources[k] for k in params},
                                defaults, loc, header, f"grid case {cid!r}: "))
    if progress is not None:
        progress(phase, 1.0)
    return cases


def _zip_groups(spec: Any, axes: list[Axis], prefix: str, loc: Locator,
                where: tuple) -> list[list[Axis]]:
    """The axes grouped by ``zip = [["a", "b"], ...]``, each group at its first axis's place."""
    by_key = {a.key: a for a in axes}
    if not (isinstance(spec, list) and all(isinstance(g, list) and len(g) >= 2
                                           and all(isinstance(k, str) for k in g)
                                           for g in spec)):
        raise loc.error(where, f"grid {prefix!r}: zip must be a list of lists of two or more "
                        f"axis names, e.g. zip = [[\"R\", \"gap\"]], got {spec!r}")
    group_of: dict[str, int] = {}
    for n, group in enumerate(spec):
        for k in group:
            if k not in by_key or k == "kind":
                raise loc.error(where, f"grid {prefix!r}: zip names {k!r}, which is not a "
                                f"list, range or bundle axis of the grid (axes: "
                                f"{', '.join(a.key for a in axes[1:]) or 'none'})")
            if k in group_of:
                raise loc.error(where, f"grid {prefix!r}: axis {k!r} is zipped twice")
            group_of[k] = n
        sizes = {k: len(by_key[k].values) for k in group}
        if len(set(sizes.values())) != 1:
            raise loc.error(where, f"grid {prefix!r}: zipped axes need equal lengths, got "
                            + ", ".join(f"{k}: {v}" for k, v in sizes.items()))
    groups: list[list[Axis]] = []
    placed: dict[int, list[Axis]] = {}
    for axis in axes:
        n = group_of.get(axis.key)
        if n is None:
            groups.append([axis])
        elif n not in placed:
            placed[n] = [by_key[k] for k in spec[n]]
            groups.append(placed[n])
    return groups
