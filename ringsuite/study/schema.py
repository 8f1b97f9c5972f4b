"""The HDF5 schema of a study store, and the validator that checks a file against it.

Schema ``ringsuite-study-store/1`` (also in ``docs/hdf5_schema.md``)::

    /                                  root attributes (all strings unless noted)
        schema_version                 "ringsuite-study-store/1"
        study_name, study_description, study_renderer, study_file
        study_kinds, study_outputs     1-D string arrays
        study_order                    int64, position in the report
        study_text                     the study file's full TOML text
        study_sha256                   SHA-256 (hex) of study_text
        provenance_<key>               ringsuite_version, code_version (hash of the
                                       package sources), git_commit, git_dirty,
                                       python_version, numpy_version, scipy_version,
                                       h5py_version, hdf5_version, date_utc
                                       (ISO 8601), host, platform
    /cases                             group; attribute ``order`` = case ids in study order
    /cases/<case_id>                   one group per case
        attributes                     the case's INPUTS: <name> = value (bool, int64,
                                       float64, string, or 1-D array of one of them)
                                       and <name>__unit = unit string, for every input;
                                       bookkeeping (leading underscore, never an input):
                                       _kind, _input_hash (SHA-256 hex of kind + inputs +
                                       code version), _code_version, _elapsed_s (float, s),
                                       _complete (bool, written last)
        outputs/                       group; attributes = scalar outputs, same
                                       <name> / <name>__unit convention as the inputs
        arrays/<name>                  dataset (any shape; bool, int, uint, float,
                                       complex, or UTF-8 variable-length string);
                                       attribute ``unit``
        tables/<name>/                 a table = group of equal-length 1-D column
                                       datasets; group attributes ``columns`` (string
                                       array, column order) and ``n_rows`` (int64);
                                       each column dataset has attribute ``unit``
    /tables/<name>/                    optional study-level tables (same layout)

Units are strings (``"Hz"``, ``"m"``, ``"Pa"``, ``"m^4"``; ``"1"`` dimensionless,
``""`` labels). Tables are groups of column datasets rather than one compound
dataset: strings, units per column and column order all round-trip exactly, and
HDFView/h5dump show each column as an ordinary dataset.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import h5py
import numpy as np

#: Version string in every store's root attribute ``schema_version``.
SCHEMA_VERSION = "ringsuite-study-store/1"
#: Suffix of the attribute that holds the unit of attribute ``<name>``.
UNIT_SUFFIX = "__unit"
#: Root attributes every store carries.
ROOT_ATTRS = ("schema_version", "study_name", "study_kinds", "study_description",
              "study_outputs", "study_renderer", "study_order", "study_file",
              "study_text", "study_sha256")
#: Bookkeeping attributes of every case group.
CASE_ATTRS = ("_kind", "_input_hash", "_code_version", "_elapsed_s", "_complete")


def to_str(v: Any) -> str:
    """An HDF5 string attribute (bytes or str) as str."""
    return v.decode("utf-8") if isinstance(v, bytes) else str(v)



def _check_units(obj: h5py.HLObject, where: str, problems: list[str],
                 skip_private: bool = False) -> None:
    names = [n for n in obj.attrs if not n.endswith(UNIT_SUFFIX)]
    for n in names:
        if skip_private and n.startswith("_"):
            continue
        if n + UNIT_SUFFIX not in obj.attrs:
            problems.append(f"{where}: attribute {n!r} has no {n + UNIT_SUFFIX!r}")
    for n in obj.attrs:
        if n.endswith(UNIT_SUFFIX) and n[: -len(UNIT_SUFFIX)] not in obj.attrs:
            problems.append(f"{where}: unit attribute {n!r} has no value attribute")


def _check_table(g: Any, where: str, problems: list[str]) -> None:
    if not isinstance(g, h5py.Group):
        problems.append(f"{where}: a table must be a group of column datasets")
        return
    if "columns" not in g.attrs:
        problems.append(f"{where}: missing attribute 'columns'")
        return
    cols = [to_str(c) for c in np.asarray(g.attrs["columns"]).ravel()]
    lengths = set()
    for c in cols:
        if c not in g or not isinstance(g[c], h5py.Dataset):
            problems.append(f"{where}: missing column dataset {c!r}")
            continue
        if g[c].ndim != 1:
            problems.append(f"{where}/{c}: a column must be 1-D")
        if "unit" not in g[c].attrs:
            problems.append(f"{where}/{c}: missing attribute 'unit'")
        lengths.add(g[c].shape[0] if g[c].ndim else -1)
    if len(lengths) > 1:
        problems.append(f"{where}: columns have different lengths {sorted(lengths)}")
    if "n_rows" in g.attrs and lengths and int(g.attrs["n_rows"]) not in lengths:
        problems.append(f"{where}: n_rows does not match the column length")
    extra = set(g) - set(cols)
    if extra:
        problems.append(f"{where}: datasets not listed in 'columns': {sorted(extra)}")


def validate_store(path: str | Path) -> list[str]:
    """Check a store against the schema; return the problems found (empty: valid).

    Each problem names the missing or malformed piece, e.g.
    ``"/cases/a: missing attribute '_input_hash'"``.
    """
    problems: list[str] = []
    try:
        f = h5py.File(path, "r")
    except (OSError, ValueError) as exc:
        return [f"cannot open {path} as HDF5: {exc}"]
    with f:
        for a in ROOT_ATTRS:
            if a not in f.attrs:
                problems.append(f"/: missing attribute {a!r}")
        if "schema_version" in f.attrs and to_str(f.attrs["schema_version"]) != SCHEMA_VERSION:
            problems.append(f"/: schema_version {to_str(f.attrs['schema_version'])!r} is "
                            f"not {SCHEMA_VERSION!r}")
        for key in ("ringsuite_version", "code_version", "git_commit", "date_utc", "host",
                    "numpy_version", "scipy_version", "h5py_version"):
            if f"provenance_{key}" not in f.attrs:
                problems.append(f"/: missing attribute 'provenance_{key}'")
        if "cases" not in f or not isinstance(f["cases"], h5py.Group):
            problems.append("/: missing group 'cases'")
            return problems
        cases = f["cases"]
        if "order" not in cases.attrs:
            problems.append("/cases: missing attribute 'order'")
            order = list(cases)
        else:
            order = [to_str(c) for c in np.asarray(cases.attrs["order"]).ravel()]
            if sorted(order) != sorted(cases):
                problems.append(f"/cases: 'order' {order} does not list the case groups "
                                f"{sorted(cases)}")
        for cid in cases:
            where = f"/cases/{cid}"
            g = cases[cid]
            if not isinstance(g, h5py.Group):
                problems.append(f"{where}: a case must be a group")
                continue
            for a in CASE_ATTRS:
                if a not in g.attrs:
                    problems.append(f"{where}: missing attribute {a!r}")
            if "_complete" in g.attrs and not bool(g.attrs["_complete"]):
                problems.append(f"{where}: case is not complete")
            _check_units(g, where, problems, skip_private=True)
            for sub in ("outputs", "arrays", "tables"):
                if sub not in g or not isinstance(g[sub], h5py.Group):
                    problems.append(f"{where}: missing group {sub!r}")
            if "outputs" in g:
                _check_units(g["outputs"], f"{where}/outputs", problems)
            if "arrays" in g:
                for name, ds in g["arrays"].items():
                    if not isinstance(ds, h5py.Dataset):
                        problems.append(f"{where}/arrays/{name}: must be a dataset")
                    elif "unit" not in ds.attrs:
                        problems.append(f"{where}/arrays/{name}: missing attribute 'unit'")
            if "tables" in g:
                for name, t in g["tables"].items():
                    _check_table(t, f"{where}/tables/{name}", problems)
        if "tables" in f:
            for name, t in f["tables"].items():
                _check_table(t, f"/tables/{name}", problems)
    return problems
