"""Read measured time records (CSV or HDF5 columns) and convert their units to SI.

CSV: a header row with column names (or none: then columns are addressed by 0-based
index), comma, semicolon, tab or whitespace separated. HDF5: each column is a 1-D dataset
addressed by its path (e.g. ``/time``, ``ldv2/velocity``).

Units (``signal_scale``): a length unit of :data:`ringsuite.units.LENGTH_UNITS`, optionally
followed by ``/s`` (velocity) or ``/s^2`` (acceleration), e.g. ``mm``, ``m/s``, ``mm/s^2``;
also ``g`` (9.80665 m/s²) and ``V`` with an explicit ``--scale``-style factor left to the
caller. Time units: ``s`` or ``ms``.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ringsuite.errors import RingsuiteError, checked_call, read_text, refuse_directory
from ringsuite.resources.memory import MemoryBudget, budget_or_default
from ringsuite.units import length_scale

G0 = 9.80665

#: Peak bytes of reading a CSV record per byte of the file: its text, its lines and the
#: rows of cells as Python strings before they are numbers (measured 9.96 for a 38 MB
#: record of three columns, tracemalloc's peak; docs/resources.md, "The fifth batch").
CSV_BYTES_PER_BYTE = 12.0
#: Peak bytes of an HDF5 record per value read: the dataset's values and their float copy.
HDF5_BYTES_PER_VALUE = 16.0
#: What a refused record can change.
RECORD_ADVICE = "a shorter record (or a part of it)"


@dataclass(frozen=True)
class Record:
    """Columns of a record in SI units.

    Attributes
    ----------
    t : ndarray
        Time (s).
    columns : dict[str, ndarray]
        The requested columns, converted to SI.
    kinds : dict[str, str]
        ``"displacement"``, ``"velocity"`` or ``"acceleration"`` per column.
    sample_rate : float
        1 / median time step (Hz).
    """

    t: np.ndarray
    columns: dict
    kinds: dict
    sample_rate: float


def signal_scale(units: str) -> tuple[float, str]:
    """Factor to SI and kind of a signal unit string (``mm``, ``m/s``, ``mm/s^2``, ``g``)."""
    u = str(units).strip().replace("²", "^2").replace(" ", "")
    if u.lower() == "g":
        return G0, "acceleration"
    try:
        for suffix, kind in (("/s^2", "acceleration"), ("/s2", "acceleration"),
                             ("/s", "velocity")):
            if u.lower().endswith(suffix):
                return length_scale(u[: -len(suffix)]), kind
        return length_scale(u), "displacement"
    except RingsuiteError:      # the forms a signal takes, not the length units alone
        raise RingsuiteError(
            f"unknown signal units {units!r}: a displacement LENGTH, a velocity LENGTH/s, an "
            "acceleration LENGTH/s^2 (LENGTH one of m, cm, mm, um, in) or g (a voltage is "
            "not read: scale the record to one of these first)") from None


def time_scale(units: str) -> float:
    """The factor from ``units`` (s, ms, us) to seconds."""
    table = {"s": 1.0, "ms": 1e-3, "us": 1e-6}
    key = str(units).strip().lower()
    if key not in table:
        raise RingsuiteError(f"unknown time units {units!r}; known: s, ms, us")
    return table[key]


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    text = read_text(path, "record")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise RingsuiteError(f"{path}: no data")
    try:
        dialect = csv.Sniffer().sniff(lines[0], delimiters=",;\t ")
        delim = dialect.delimiter
    except csv.Error:
        delim = ","
    rows = list(csv.reader(lines, delimiter=delim, skipinitialspace=True))
    rows = [[c for c in r if c != ""] if delim == " " else r for r in rows]
    first = rows[0]
    try:
        [float(c) for c in first]
        header = [str(i) for i in range(len(first))]
        body = rows
    except ValueError:
        header = [c.strip() for c in first]
        body = rows[1:]
    if not body:
        raise RingsuiteError(f"{path}: a header row ({', '.join(header)}) and no data rows")
    odd = next((i for i, r in enumerate(body) if len(r) != len(header)), None)
    if odd is not None:
        n = len(body[odd])
        raise RingsuiteError(f"{path}: data row {odd + 1} has {n} value{'s' * (n != 1)}, "
                             f"the {'header' if body is not rows else 'first row'} has "
                             f"{len(header)}")
    try:
        data = np.array([[float(c) for c in r] for r in body], dtype=float)
    except ValueError:
        raise _not_a_number(path, header, body) from None
    twice = sorted({h for h in header if h and header.count(h) > 1})
    if twice:
        raise RingsuiteError(f"{path}: the header names column(s) {', '.join(twice)} more than "
                             "once: which one is meant? rename one")
    cols = {name: data[:, i] for i, name in enumerate(header)}
    for i in range(len(header)):
        cols.setdefault(str(i), data[:, i])
    return cols


def _read_hdf5(path: Path, names, memory: MemoryBudget) -> dict[str, np.ndarray]:
    import h5py

    out = {}
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise RingsuiteError(f"{path}: not a readable HDF5 file ({exc})") from None
    with f:
        # a ringsuite store (``ringsuite sweep --out``): one case's arrays by their names
        cases = list(f["cases"]) if isinstance(f.get("cases"), h5py.Group) else []
        prefix = f"cases/{cases[0]}/arrays/" if len(cases) == 1 else ""
        found = {}
        for name in names:
            where = name if name in f else prefix + name
            if where not in f or not isinstance(f[where], h5py.Dataset):
                raise RingsuiteError(f"{path}: no dataset {name!r}"
                                     + _store_hint(f, cases, name))
            found[name] = where
        # the sizes a file claims are checked before its values are read (a few-kB file
        # whose datasets claim 1e9 samples each asked NumPy for 7.45 GiB, a traceback)
        sizes = {name: int(f[where].size) for name, where in found.items()}
        memory.check(f"reading {path} ({len(sizes)} dataset(s) of up to "
                     f"{max(sizes.values()):,} values)",
                     HDF5_BYTES_PER_VALUE * sum(sizes.values()), RECORD_ADVICE)
        for name, where in found.items():
            out[name] = _column(path, where, f[where])
    return out


def _not_a_number(path: Path, header: list[str], body: list[list[str]]) -> RingsuiteError:
    """The first cell of ``body`` that is not a number, named by its data row and column
    (before: "non-numeric data (could not convert string to float: ...)", no row)."""
    for i, row in enumerate(body):
        for j, cell in enumerate(row):
            try:
                float(cell)
            except ValueError:
                return RingsuiteError(f"{path}: data row {i + 1}, column {header[j]!r}: "
                                      f"{cell!r} is not a number")
    return RingsuiteError(f"{path}: non-numeric data")


def _store_hint(f, cases: list[str], name: str) -> str:
    """What a ringsuite study store holds instead of the dataset ``name``: the cases to
    name it under when some hold it, else its kind and arrays (an euler_beam store was
    told to name 'cases/<case>/arrays/t', which none of its cases has)."""
    if not cases:
        return ""
    kinds = ", ".join(str(k) for k in np.atleast_1d(f.attrs.get("study_kinds", [])))
    study = f"a ringsuite store of study {f.attrs.get('study_name', '?')!s} ({kinds})"
    holding = [c for c in cases if f"cases/{c}/arrays/{name}" in f]
    if holding:
        return (f"; {study} of {len(cases)} cases: name the dataset as "
                f"cases/<case>/arrays/{name} (cases holding it: {', '.join(holding[:5])})")
    arrays = sorted({a for c in cases[:20] for a in f.get(f"cases/{c}/arrays", {})})
    records = "t" in arrays       # a sweep's store: another of its arrays was meant
    return (f"; {study}: none of its {len(cases)} case(s) holds an array {name!r}"
            + (f" (its arrays: {', '.join(arrays[:12])})" if arrays else " (it has no arrays)")
            + ("" if records else "; it holds no time record: analyse reads one, e.g. a "
               "`ringsuite sweep --out` store"))


def _column(path: Path, where: str, dataset) -> np.ndarray:
    """The values of one HDF5 dataset as a record column: numbers along one axis (a
    shape such as (n, 1) is that axis); anything else is refused naming the dataset."""
    if dataset.dtype.kind not in "biuf":
        raise RingsuiteError(f"{path}: dataset {where!r} holds {dataset.dtype} values, not "
                             "numbers: a record column is a numeric dataset")
    long_axes = [n for n in dataset.shape if n != 1]
    if len(long_axes) > 1:
        raise RingsuiteError(f"{path}: dataset {where!r} has shape {dataset.shape}: a record "
                             "column is one 1-D dataset (store each column as its own)")
    return np.asarray(dataset[...], dtype=float).ravel()


@checked_call
def read_record(path, time: str, columns: dict[str, tuple[str, str]],
                time_units: str = "s", memory: MemoryBudget | None = None) -> Record:
    """Read a record.

    Parameters
    ----------
    path : str or Path
        ``.csv``/``.txt`` or ``.h5``/``.hdf5``.
    time : str
        Name (or CSV index) of the time column.
    columns : dict[str, (str, str)]
        Output name → (column name, unit string), e.g. ``{"axial": ("v2", "mm/s")}``.
    time_units : str
        ``s`` or ``ms``.
    memory : MemoryBudget, optional
        The budget the reading is checked against before it starts (default: a share
        of the available memory): a CSV by its file size (:data:`CSV_BYTES_PER_BYTE`), an
        HDF5 file by the sizes its datasets claim (:data:`HDF5_BYTES_PER_VALUE`).

    Raises
    ------
    RingsuiteError
        Unknown format or column, bad units, non-uniform or non-increasing time; a
        :class:`~ringsuite.resources.memory.MemoryBudgetError` for a record above the
        budget.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(2, "file not found", str(path))
    refuse_directory(path, "record (.csv or .h5)")
    ext = path.suffix.lower()
    wanted = [time] + [c for c, _ in columns.values()]
    memory = budget_or_default(memory)
    if ext in (".csv", ".tsv", ".txt", ".dat"):
        memory.check(f"reading {path} ({path.stat().st_size:,} bytes of text)",
                     CSV_BYTES_PER_BYTE * path.stat().st_size, RECORD_ADVICE)
        raw = _read_csv(path)
        missing = [w for w in wanted if w not in raw]
        if missing:
            known = ", ".join(k for k in raw if not k.isdigit()) or "(no header)"
            raise RingsuiteError(f"{path}: no column(s) {missing}; columns: {known}")
    elif ext in (".h5", ".hdf5", ".hdf"):
        raw = _read_hdf5(path, wanted, memory)
    else:
        raise RingsuiteError(f"{path}: unknown record format {ext!r} (use .csv or .h5)")
    for name in wanted:
        bad = np.flatnonzero(~np.isfinite(raw[name]))
        if bad.size:
            raise RingsuiteError(f"{path}: column {name!r} has a non-finite value "
                                 f"({raw[name][bad[0]]}) at data row {bad[0] + 1} "
                                 f"({bad.size} in all)")
    t = raw[time] * time_scale(time_units)
    if t.size < 16:
        raise RingsuiteError(f"{path}: need at least 16 samples, got {t.size}")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0])
        raise RingsuiteError(f"{path}: time column {time!r} must increase strictly: data row "
                             f"{i + 2} has {raw[time][i + 1]:.9g} after {raw[time][i]:.9g}")
    step = float(np.median(dt))
    uneven = np.flatnonzero(np.abs(dt - step) > 1e-3 * step)
    if uneven.size:
        i = int(uneven[0])
        raise RingsuiteError(f"{path}: time column {time!r} is not uniformly sampled: the step "
                             f"to data row {i + 2} is {dt[i]:.6g} s, the median step "
                             f"{step:.6g} s ({uneven.size} uneven step(s); resample the record)")
    cols, kinds = {}, {}
    for name, (col, unit) in columns.items():
        scale, kind = signal_scale(unit)
        x = raw[col]
        if x.shape != t.shape:
            raise RingsuiteError(f"{path}: column {col!r} has {x.size} samples, the time "
                                 f"column {time!r} {t.size}")
        cols[name] = x * scale
        kinds[name] = kind
    return Record(t=t - t[0], columns=cols, kinds=kinds, sample_rate=1.0 / step)
