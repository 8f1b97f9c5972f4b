"""The HDF5 study store: one file per study, written atomically, read back frozen.

The layout is :mod:`ringsuite.study.schema` (also ``docs/hdf5_schema.md``).

Atomicity: :func:`write_store` writes the whole file to a temporary file in the
same directory (``.<name>.h5.<random>.tmp``), closes (flushes) it, fsyncs it,
then ``os.replace``-s it over the target and fsyncs the directory. An exception
while writing removes the temporary file and leaves any previous store untouched.
(A process killed with SIGKILL can leave a stale ``*.tmp``; it is never read.)
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import functools
import os
import platform
import socket
import subprocess
import sys
import tempfile
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import h5py
import numpy as np

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.study.case_result import CaseResult, Quantity, Table, check_name, normalise_scalar
from ringsuite.study.schema import (
    SCHEMA_VERSION,
    UNIT_SUFFIX,
    to_str,
    validate_store,
)

_STR = h5py.string_dtype("utf-8")


# --------------------------------------------------------------------------- records


@dataclass(frozen=True)
class StudyHeader:
    """Study-level metadata stored as root attributes.

    Attributes
    ----------
    name : str
        Study name (the store is ``<name>.h5``).
    kinds : tuple of str
        Case kinds of the study.
    description, renderer, study_file, study_text, study_sha256 : str
        From the study file (``study_text`` is the file's full text).
    outputs : tuple of str
        Outputs the study asked for.
    order : int
        Position in the report.
    """

    name: str
    kinds: tuple[str, ...]
    description: str = ""
    outputs: tuple[str, ...] = ()
    renderer: str = ""
    order: int = 100
    study_file: str = ""
    study_text: str = ""
    study_sha256: str = ""


@dataclass(frozen=True, eq=False)
class StoredCase:
    """One stored case: its inputs (with units), bookkeeping and result.

    Attributes
    ----------
    case_id : str
        Group name under ``/cases``.
    kind : str
        Case kind that produced it.
    input_hash : str
        Content hash of (kind, inputs, code version); decides reuse.
    code_version : str
        Hash of the ringsuite sources that computed it.
    inputs : Mapping[str, Any]
        Normalised inputs (SI).
    input_units : Mapping[str, str]
        Unit of each input.
    result : CaseResult
        What the case computed.
    elapsed_s : float
        Wall time of the computation [s].
    """

    case_id: str
    kind: str
    input_hash: str
    code_version: str
    inputs: Mapping[str, Any]
    input_units: Mapping[str, str]
    result: CaseResult
    elapsed_s: float = 0.0

    def __post_init__(self) -> None:
        check_name(self.case_id, "case id")
        inputs = {check_name(k, "input"): normalise_scalar(v, f"input {k!r}")
                  for k, v in dict(self.inputs).items()}
        if set(self.input_units) != set(inputs):
            raise RingsuiteError(f"case {self.case_id!r}: every input needs a unit "
                                 f"(inputs {sorted(inputs)}, units {sorted(self.input_units)})")
        object.__setattr__(self, "inputs", MappingProxyType(inputs))
        object.__setattr__(self, "input_units", MappingProxyType(dict(self.input_units)))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, StoredCase):
            return NotImplemented
        return (self.case_id == other.case_id and self.kind == other.kind
                and self.input_hash == other.input_hash
                and self.code_version == other.code_version
                and dict(self.inputs) == dict(other.inputs)
                and dict(self.input_units) == dict(other.input_units)
                and self.result == other.result)

    __hash__ = None  # type: ignore[assignment]


# --------------------------------------------------------------------------- provenance


@functools.lru_cache(maxsize=1)
def _git_info() -> tuple[str, str]:
    root = Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                                text=True, timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                ".", ":(exclude)results"],  # generated outputs do not count
                               cwd=root, capture_output=True, text=True, timeout=5,
                               check=True).stdout.strip()
        return commit or "unknown", "true" if dirty else "false"
    except (OSError, subprocess.SubprocessError):
        return "unknown", "unknown"


def provenance() -> dict[str, str]:
    """Return the provenance record written to every store (all strings)."""
    import scipy

    from ringsuite import __version__
    from ringsuite.study.code_version import code_version

    commit, dirty = _git_info()
    return {
        "ringsuite_version": __version__,
        "code_version": code_version(),
        "git_commit": commit,
        "git_dirty": dirty,
        "python_version": platform.python_version(),
        "numpy_version": np.__version__,
        "scipy_version": scipy.__version__,
        "h5py_version": h5py.__version__,
        "hdf5_version": h5py.version.hdf5_version,
        "date_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "host": socket.gethostname(),
        "platform": sys.platform,
    }


# --------------------------------------------------------------------------- writing


def _attr_value(value: Any) -> Any:
    if isinstance(value, list):
        if value and all(isinstance(v, str) for v in value):
            return np.array(value, dtype=_STR)
        if not value:
            return np.zeros(0, dtype=np.float64)
        return np.array(value)
    return value


def _write_attrs(obj: h5py.HLObject, values: Mapping[str, Any], units: Mapping[str, str]) -> None:
    for name, value in values.items():
        obj.attrs[name] = _attr_value(value)
        obj.attrs[name + UNIT_SUFFIX] = units[name]


def _write_array(group: h5py.Group, name: str, arr: np.ndarray, unit: str) -> None:
    if arr.dtype.kind == "U":
        ds = group.create_dataset(name, data=arr.astype(object), dtype=_STR)
    elif arr.ndim >= 1 and arr.size > 4096:
        ds = group.create_dataset(name, data=arr, compression="gzip", compression_opts=4,
                                  shuffle=True)
    else:
        ds = group.create_dataset(name, data=arr)
    ds.attrs["unit"] = unit


def _write_table(parent: h5py.Group, name: str, table: Table) -> None:
    g = parent.create_group(name, track_order=True)
    g.attrs["columns"] = np.array(list(table.columns), dtype=_STR)
    g.attrs["n_rows"] = np.int64(len(table))
    for col in table.columns:
        _write_array(g, col, table.data[col], table.units[col])


def _write_case(cases: h5py.Group, case: StoredCase) -> None:
    g = cases.create_group(case.case_id, track_order=True)
    _write_attrs(g, case.inputs, case.input_units)
    g.attrs["_kind"] = case.kind
    g.attrs["_input_hash"] = case.input_hash
    g.attrs["_code_version"] = case.code_version
    g.attrs["_elapsed_s"] = float(case.elapsed_s)
    out = g.create_group("outputs", track_order=True)
    _write_attrs(out, {k: q.value for k, q in case.result.attrs.items()},
                 {k: q.unit for k, q in case.result.attrs.items()})
    arrays = g.create_group("arrays", track_order=True)
    for name, q in case.result.arrays.items():
        _write_array(arrays, name, q.value, q.unit)
    tables = g.create_group("tables", track_order=True)
    for name, t in case.result.tables.items():
        _write_table(tables, name, t)
    g.attrs["_complete"] = True


def _fsync(path: Path, directory: bool = False) -> None:
    flags = os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if directory else 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _file_mode(path: Path) -> int:
    """Mode of the existing ``path``, else 0666 minus the process umask."""
    try:
        return path.stat().st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def write_store(path: str | Path, header: StudyHeader, cases: Iterable[StoredCase], *,
                tables: Mapping[str, Table] | None = None,
                provenance_record: Mapping[str, str] | None = None) -> Path:
    """Write a complete study store to ``path`` atomically and return the path.

    Parameters
    ----------
    path : str or Path
        Target file (parent directories are created).
    header : StudyHeader
        Study metadata.
    cases : iterable of StoredCase
        The cases, in study order (ids unique).
    tables : Mapping[str, Table], optional
        Study-level tables.
    provenance_record : Mapping[str, str], optional
        Defaults to :func:`provenance`.

    Notes
    -----
    The previous file at ``path``, if any, stays intact until the new one is
    complete and synced; an exception leaves it intact and no temporary file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    cases = list(cases)
    ids = [c.case_id for c in cases]
    if len(set(ids)) != len(ids):
        raise RingsuiteError(f"duplicate case ids in store: {ids}")
    prov = dict(provenance() if provenance_record is None else provenance_record)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        os.chmod(tmp, _file_mode(path))  # mkstemp makes 0600; a store is an ordinary file
        with h5py.File(tmp, "w", track_order=True) as f:
            f.attrs["schema_version"] = SCHEMA_VERSION
            f.attrs["study_name"] = header.name
            f.attrs["study_kinds"] = np.array(list(header.kinds), dtype=_STR)
            f.attrs["study_description"] = header.description
            f.attrs["study_outputs"] = np.array(list(header.outputs), dtype=_STR)
            f.attrs["study_renderer"] = header.renderer
            f.attrs["study_order"] = np.int64(header.order)
            f.attrs["study_file"] = header.study_file
            f.attrs["study_text"] = header.study_text
            f.attrs["study_sha256"] = header.study_sha256
            for key, value in prov.items():
                f.attrs[f"provenance_{key}"] = str(value)
            grp = f.create_group("cases", track_order=True)
            grp.attrs["order"] = np.array(ids, dtype=_STR)
            for case in cases:
                _write_case(grp, case)
            if tables:
                tg = f.create_group("tables", track_order=True)
                for name, table in tables.items():
                    _write_table(tg, check_name(name, "table"), table)
            f.flush()
        _fsync(tmp)
        os.replace(tmp, path)
        _fsync(path.parent, directory=True)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise
    return path


def not_a_store(path: str | Path) -> str | None:
    """Why the existing file ``path`` is not a ringsuite store that a writer may replace
    (None when it is one, whatever its state): a measured record in HDF5, or any other
    file, must not be written over without a word (``sweep --out``, a study's store)."""
    try:
        with h5py.File(path, "r") as f:
            if "schema_version" in f.attrs and isinstance(f.get("cases"), h5py.Group):
                return None
    except OSError:
        return "not an HDF5 file"
    return "an HDF5 file that is not a ringsuite store (a measured record?)"


# --------------------------------------------------------------------------- reading


def _read_attr(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return [to_str(x) if isinstance(x, (bytes, str)) else x.item() for x in v.ravel()]
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, bytes):
        return v.decode("utf-8")
    return v


def _read_attrs(obj: h5py.HLObject) -> tuple[dict[str, Any], dict[str, str]]:
    values, units = {}, {}
    for n in obj.attrs:
        if n.endswith(UNIT_SUFFIX) or n.startswith("_"):
            continue
        values[n] = _read_attr(obj.attrs[n])
        units[n] = to_str(obj.attrs[n + UNIT_SUFFIX])
    return values, units


#: Peak bytes of reading one store array per value: its values and a copy.
READ_BYTES_PER_VALUE = 16.0
#: Arrays up to this many values are read unchecked (64 MB: no budget refuses them).
SMALL_ARRAY = 4_000_000


def _read_array(ds: h5py.Dataset) -> np.ndarray:
    """An array of a store, its size checked against the default memory budget first (a
    store whose array claimed 1e9 values, chunks never written, ended ``report`` in
    NumPy's 7.45 GiB allocation traceback)."""
    if ds.size > SMALL_ARRAY:
        from ringsuite.resources.memory import MemoryBudget, default_budget

        budget = MemoryBudget(default_budget().limit_bytes, "half the memory available now")
        budget.check(f"reading {Path(ds.file.filename).name}: its array {ds.name} of "
                     f"{ds.size:,} values", READ_BYTES_PER_VALUE * ds.size,
                     "the store is not one this machine can read (a damaged or foreign "
                     "store?)")
    if h5py.check_string_dtype(ds.dtype) is not None:
        return np.asarray(ds.asstr()[()], dtype=object).astype(str)
    return np.asarray(ds[()])


def _read_table(g: h5py.Group) -> Table:
    cols = [to_str(c) for c in np.asarray(g.attrs["columns"]).ravel()]
    return Table.from_columns([(c, _read_array(g[c]), to_str(g[c].attrs["unit"]))
                               for c in cols])


def _read_case(cid: str, g: h5py.Group) -> StoredCase:
    inputs, input_units = _read_attrs(g)
    out_values, out_units = _read_attrs(g["outputs"])
    result = CaseResult(
        attrs={k: (out_values[k], out_units[k]) for k in out_values},
        arrays={k: (_read_array(ds), to_str(ds.attrs["unit"])) for k, ds in g["arrays"].items()},
        tables={k: _read_table(t) for k, t in g["tables"].items()},
    )
    return StoredCase(cid, to_str(g.attrs["_kind"]), to_str(g.attrs["_input_hash"]),
                      to_str(g.attrs["_code_version"]), inputs, input_units, result,
                      float(g.attrs["_elapsed_s"]))


@dataclass(frozen=True, eq=False)
class StudyStore:
    """A study store read into memory (read-only).

    Attributes
    ----------
    path : Path
        The file it was read from.
    header : StudyHeader
        Study metadata.
    provenance : Mapping[str, str]
        Provenance record (see the module docstring).
    cases : Mapping[str, StoredCase]
        Cases by id, in study order.
    tables : Mapping[str, Table]
        Study-level tables (often empty; see :meth:`table`).
    """

    path: Path
    header: StudyHeader
    provenance: Mapping[str, str]
    cases: Mapping[str, StoredCase]
    tables: Mapping[str, Table] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """The study name."""
        return self.header.name

    def case(self, case_id: str) -> StoredCase:
        """Return case ``case_id`` (error lists the known ids)."""
        try:
            return self.cases[case_id]
        except KeyError:
            raise RingsuiteError(f"study {self.name!r} has no case {case_id!r}; cases: "
                                 f"{', '.join(self.cases)}") from None

    def cases_of_kind(self, kind: str) -> list[StoredCase]:
        """The cases of one kind, in study order."""
        return [c for c in self.cases.values() if c.kind == kind]

    def array(self, case: str, name: str) -> np.ndarray:
        """Array output ``name`` of case ``case`` (read-only)."""
        return self._array(case, name).value

    def unit(self, case: str, name: str) -> str:
        """Unit of the array, scalar output or input ``name`` of case ``case``."""
        c = self.case(case)
        if name in c.result.arrays:
            return c.result.arrays[name].unit
        if name in c.result.attrs:
            return c.result.attrs[name].unit
        if name in c.input_units:
            return c.input_units[name]
        raise RingsuiteError(f"case {case!r} has no quantity {name!r}")

    def _array(self, case: str, name: str) -> Quantity:
        c = self.case(case)
        try:
            return c.result.arrays[name]
        except KeyError:
            raise RingsuiteError(f"case {case!r} has no array {name!r}; arrays: "
                                 f"{', '.join(c.result.arrays) or 'none'}") from None

    def table(self, name: str) -> Table:
        """Return a table of the study.

        Lookup order: a study-level table ``name``; ``"cases"`` (one row per
        case: id, kind, scalar inputs and scalar outputs common to all cases);
        otherwise the case tables called ``name`` stacked in study order with
        a leading ``case`` column (columns and units must agree).
        """
        if name in self.tables:
            return self.tables[name]
        if name == "cases":
            return self.summary()
        parts = [(cid, c.result.tables[name]) for cid, c in self.cases.items()
                 if name in c.result.tables]
        if not parts:
            known = sorted({t for c in self.cases.values() for t in c.result.tables}
                           | set(self.tables) | {"cases"})
            raise RingsuiteError(f"study {self.name!r} has no table {name!r}; tables: "
                                 f"{', '.join(known)}")
        first = parts[0][1]
        for cid, t in parts[1:]:
            if t.columns != first.columns or dict(t.units) != dict(first.units):
                raise RingsuiteError(f"table {name!r} of case {cid!r} has other columns or "
                                     "units than the first case's; read it per case")
        cols = [("case", np.concatenate([np.full(len(t), cid) for cid, t in parts]), "")]
        cols += [(c, np.concatenate([t.data[c] for _, t in parts]), first.units[c])
                 for c in first.columns]
        return Table.from_columns(cols)

    def summary(self, kind: str | None = None) -> Table:
        """One row per case (of ``kind``, if given): scalar inputs and outputs."""
        cases = [c for c in self.cases.values() if kind is None or c.kind == kind]
        cols: list[tuple[str, Any, str]] = [("case", [c.case_id for c in cases], ""),
                                            ("kind", [c.kind for c in cases], "")]
        for source in ("inputs", "outputs"):
            names: list[str] = []
            for c in cases:
                vals = c.inputs if source == "inputs" else {k: q.value for k, q in
                                                            c.result.attrs.items()}
                names += [n for n in vals if n not in names]
            for n in names:
                vals, units = [], set()
                for c in cases:
                    if source == "inputs":
                        v, u = c.inputs.get(n), c.input_units.get(n)
                    else:
                        q = c.result.attrs.get(n)
                        v, u = (q.value, q.unit) if q else (None, None)
                    vals.append(v)
                    units.add(u)
                kinds = {type(v) for v in vals}
                if len(units) == 1 and len(kinds) == 1 and kinds <= {bool, int, float, str} \
                        and not any(n == c[0] for c in cols):
                    cols.append((n, vals, units.pop()))
        return Table.from_columns(cols)


@checked_call
def open_study(path: str | Path) -> StudyStore:
    """Read and validate the store at ``path``.

    Raises
    ------
    RingsuiteError
        If the file is missing pieces of the schema (lists them).
    FileNotFoundError
        If there is no file.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(2, "no such store", str(path))
    problems = validate_store(path)
    if problems:
        raise RingsuiteError(f"{path} is not a valid ringsuite store: " + "; ".join(problems))
    with h5py.File(path, "r") as f:
        header = _read_header(f)
        prov = {k[len("provenance_"):]: to_str(v) for k, v in f.attrs.items()
                if k.startswith("provenance_")}
        order = [to_str(c) for c in np.asarray(f["cases"].attrs["order"]).ravel()]
        cases = {cid: _read_case(cid, f["cases"][cid]) for cid in order}
        tables = {k: _read_table(t) for k, t in f["tables"].items()} if "tables" in f else {}
    return StudyStore(path, header, MappingProxyType(prov), MappingProxyType(cases),
                      MappingProxyType(tables))


def _read_header(f: h5py.File) -> StudyHeader:
    a = f.attrs
    return StudyHeader(
        name=to_str(a["study_name"]), kinds=tuple(_read_attr(a["study_kinds"])),
        description=to_str(a["study_description"]),
        outputs=tuple(_read_attr(a["study_outputs"])),
        renderer=to_str(a["study_renderer"]), order=int(a["study_order"]),
        study_file=to_str(a["study_file"]), study_text=to_str(a["study_text"]),
        study_sha256=to_str(a["study_sha256"]),
    )


@dataclass(frozen=True)
class StoreIndex:
    """A store's header and case list, read without touching any dataset.

    Attributes
    ----------
    path : Path
    header : StudyHeader
    cases : tuple of (case_id, input_hash)
        In study order; only complete cases.
    """

    path: Path
    header: StudyHeader
    cases: tuple[tuple[str, str], ...]


def read_index(path: str | Path) -> StoreIndex:
    """Read the header and ``(case_id, input_hash)`` list of a valid store (cheap).

    Raises
    ------
    RingsuiteError
        If the store is not valid (see :func:`validate_store`).
    """
    path = Path(path)
    problems = validate_store(path)
    if problems:
        raise RingsuiteError(f"{path} is not a valid ringsuite store: " + "; ".join(problems))
    with h5py.File(path, "r") as f:
        order = [to_str(c) for c in np.asarray(f["cases"].attrs["order"]).ravel()]
        cases = tuple((cid, to_str(f["cases"][cid].attrs["_input_hash"])) for cid in order
                      if bool(f["cases"][cid].attrs["_complete"]))
        return StoreIndex(path, _read_header(f), cases)


def read_cases(path: str | Path, case_ids: Iterable[str]) -> dict[str, StoredCase]:
    """Read only the listed cases of a (validated) store, by id."""
    with h5py.File(path, "r") as f:
        return {cid: _read_case(cid, f["cases"][cid]) for cid in case_ids}
