"""The readable layout of a store of any kind: what :func:`~ringsuite.report.writer.
generic_renderer` shows for a kind without a renderer of its own (a ``ringsuite sweep
--out`` store, a study of ``beam_modes`` cases, ...).

Never one wide dump: the scalars a reader looks for first, in a few narrow tables by
theme (:data:`GROUPS`: the ring, its section, the run, the results), each at most
:data:`MAX_COLUMNS` wide (split when wider), units in the headers in the display units of
:mod:`ringsuite.display` (mm, mm², mm⁴, mm⁶, Hz, GPa). A quantity that is the same in
every case of a multi-case store is stated once above the tables; the frequencies of an
array are summarised in one cell; the other stored scalars are one more narrow table when
they are few (a kind the groups do not know), else named below the tables
(``open_study(path).summary()`` holds them all). Case tables (e.g. the response
frequencies) are shown with display units and split the same way.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ringsuite.display import ARTEFACT_NAMES, artefact_label, display_unit
from ringsuite.report.writer import cell_text, markdown_table
from ringsuite.study.case_result import Table
from ringsuite.study.store import StoredCase, StudyStore

#: Widest table the layout writes (columns, the case column included).
MAX_COLUMNS = 12

#: The scalars shown, by theme: (table title, summary column names in order).
GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Ring", ("section", "rect_width", "rect_height", "R", "radius_is", "R_centroid",
              "gap", "gap_used", "closed_gap", "wall_ratio", "free_shape", "material", "bc")),
    ("Section", ("area", "Iyy", "Izz", "Iyz", "J", "Gamma", "shear_area_y", "shear_area_z")),
    ("In the bore", ("bore", "bore_diameter", "distortion", "gas_pressure", "liner_stiffness",
                     "groove_stiffness", "prestress", "tangential_force", "p0", "largest_gap",
                     "contact_fraction")),
    ("Run", ("excite", "damping", "duration", "rate", "cutoff_hz", "band_lo", "band_hi",
             "n_modes", "mesh", "discretisation", "formulation", "L")),
    ("Results", ("modes_kept", "rigid_body_modes", "n_dof", "f1_target")),
)

#: Quantities shown in another unit than their SI unit's display unit, by name: a gas
#: pressure in bar, a contact pressure in MPa (GPa is the moduli's unit), a light gap in µm.
NAMED_UNITS: dict[str, tuple[str, float]] = {"gas_pressure": ("bar", 1e-5),
                                            "p0": ("MPa", 1e-6), "largest_gap": ("µm", 1e6)}

#: A number below this fraction of the largest of its kind (a row's values of one unit, a
#: column of a case table) is round-off of it, shown as 0 (an Iyz of -8e-18 mm⁴ beside an
#: Izz of 3 mm⁴, an out-of-plane mode's in-plane share of 3e-17).
ROUND_OFF = 1e-9

#: Arrays summarised in the results table, in Hz (the first of them that a case has).
FREQUENCY_ARRAYS = ("natural_frequencies", "frequencies")
#: How many of an array's frequencies one cell shows.
FREQUENCIES_SHOWN = 6


def _unit(name: str, si_unit: str) -> tuple[str, float]:
    """The unit ``name`` is shown in and the factor to it from ``si_unit``."""
    return NAMED_UNITS.get(name) or display_unit(si_unit)


def _label(name: str, si_unit: str) -> str:
    """``"name (unit)"`` in the shown unit, ``name`` for a dimensionless quantity."""
    unit = _unit(name, si_unit)[0]
    return f"{name} ({unit})" if unit not in ("", "1") else name


def _cell(value: Any, name: str, unit: str) -> Any:
    """One table cell in the shown unit (no unit text: the header carries it; numbers are
    formatted by :func:`~ringsuite.report.writer.markdown_table`)."""
    if value is None or (isinstance(value, str) and not value):
        return "—"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    factor = _unit(name, unit)[1]
    return value * factor if factor != 1.0 else value


def _round_off_zero(cells: list, groups: Sequence[Any]) -> list:
    """``cells`` with each number below :data:`ROUND_OFF` of the largest number of its
    group (``groups``: a key per cell, e.g. its unit) as 0.0."""
    nums = [isinstance(c, float) and np.isfinite(c) for c in cells]
    top: dict[Any, float] = {}
    for c, g, ok in zip(cells, groups, nums, strict=True):
        if ok:
            top[g] = max(top.get(g, 0.0), abs(c))
    return [0.0 if ok and abs(c) < ROUND_OFF * top[g] else c
            for c, g, ok in zip(cells, groups, nums, strict=True)]


def _frequencies(case: StoredCase) -> str:
    """The case's first frequencies [Hz], e.g. ``24.5, 42.1, 76.2 (3)``; — without any."""
    for name in FREQUENCY_ARRAYS:
        if name in case.result.arrays:
            f = np.asarray(case.result.arrays[name].value, dtype=float).ravel()
            more = " …" if f.size > FREQUENCIES_SHOWN else ""
            return (", ".join(f"{x:.4g}" for x in f[:FREQUENCIES_SHOWN]) + more
                    + f" ({f.size})")
    return "—"


def narrow_tables(header: Sequence[str], rows: Sequence[Sequence[Any]], keep: int = 1,
                  max_columns: int = MAX_COLUMNS) -> list[str]:
    """Markdown tables of at most ``max_columns`` columns: the first ``keep`` columns (the
    row labels) repeated in each, the others split in order."""
    width = max(1, max_columns - keep)
    rest = range(keep, len(header))
    chunks = [list(rest[i:i + width]) for i in range(0, len(rest), width)] or [[]]
    out = []
    for chunk in chunks:
        cols = list(range(keep)) + chunk
        out.append(markdown_table([header[i] for i in cols],
                                  [[r[i] for i in cols] for r in rows]))
    return out


def _columns(summary: Table) -> dict[str, tuple[list, str]]:
    """``{name: (values, SI unit)}`` of the store's summary, empty columns left out."""
    out = {}
    for name in summary.columns:
        values = summary.data[name].tolist()
        if any(v not in (None, "") for v in values):
            out[name] = (values, summary.units[name])
    return out


def _round_off_rows(cols: dict[str, tuple[list, str]]) -> dict[str, tuple[list, str]]:
    """``cols`` with each case's numbers below :data:`ROUND_OFF` of its largest number of
    the same unit (all its stored scalars: an Iyz beside the Izz said once) as 0.0."""
    names = list(cols)
    units = [cols[nm][1] for nm in names]
    rows = zip(*(cols[nm][0] for nm in names), strict=True)
    zeroed = list(zip(*(_round_off_zero(list(r), units) for r in rows), strict=True))
    return {nm: (list(zeroed[j]) if zeroed else cols[nm][0], cols[nm][1])
            for j, nm in enumerate(names)}


def store_layout(store: StudyStore) -> str:
    """The Markdown of ``store`` in the readable layout (see the module docstring); a
    store of several kinds is laid out kind by kind (each kind has its own quantities)."""
    kinds = list(dict.fromkeys(c.kind for c in store.cases.values()))
    if len(kinds) <= 1:
        return _kind_layout(store, kinds[0] if kinds else None)
    return "\n\n".join(f"**{kind}**\n\n{_kind_layout(store, kind)}" for kind in kinds)


def _kind_layout(store: StudyStore, kind: str | None) -> str:
    """The layout of the cases of ``kind`` (all cases when None)."""
    cols = _round_off_rows(_columns(store.summary(kind)))
    cases = [c for c in store.cases.values() if kind is None or c.kind == kind]
    n = len(cases)
    ids = [str(v) for v in cols.pop("case", ([c.case_id for c in cases], ""))[0]]
    cols.pop("kind", None)                  # said in the first line
    common = _pop_common(cols) if n > 1 else []
    shown: set[str] = {"case", *(name for name, _ in common)}
    said = ", ".join(text for _, text in common)
    parts = [f"{n} {'case' if n == 1 else 'cases'} ({kind or 'none'})"
             + (f"; the same in all: {said}." if said else "."), ""]

    def rows_of(names):
        return [[ids[i]] + [_cell(cols[nm][0][i], nm, cols[nm][1]) for nm in names]
                for i in range(n)]

    for title, names in GROUPS:
        present = [nm for nm in names if nm in cols]
        header = ["case"] + [_label(nm, cols[nm][1]) for nm in present]
        rows = rows_of(present)
        if title == "Results" and any(nm in c.result.arrays for c in cases
                                      for nm in FREQUENCY_ARRAYS):
            header.append("first frequencies (Hz)")
            for row, c in zip(rows, cases, strict=True):
                row.append(_frequencies(c))
        shown.update(present)
        if len(header) > 1:
            parts += [f"{title}:", ""]
            for table in narrow_tables(header, rows):
                parts += [table, ""]
    rest = [nm for nm in cols if nm not in shown]
    if 0 < len(rest) < MAX_COLUMNS:       # a kind the groups do not know: its scalars
        header = ["case"] + [_label(nm, cols[nm][1]) for nm in rest]
        parts += ["Other scalars:", "", markdown_table(header, rows_of(rest)), ""]
    elif rest:                              # many more: named, not dumped
        parts += ["Also in the store (`open_study(path).summary()`): "
                  + ", ".join(_label(nm, cols[nm][1]) for nm in rest) + ".", ""]
    return "\n".join(parts).rstrip()


def _pop_common(cols: dict) -> list[tuple[str, str]]:
    """Remove the grouped quantities that are the same in every case from ``cols``;
    return ``(name, "label value")`` of each, to be said once (numbers as the tables
    write them)."""
    out = []
    for name in [nm for _, group in GROUPS for nm in group]:
        if name in cols and len({repr(v) for v in cols[name][0]}) == 1:
            value, unit = cols.pop(name)
            cell = _cell(value[0], name, unit)
            out.append((name, f"{_label(name, unit)} "
                              f"{cell if isinstance(cell, str) else cell_text(cell)}"))
    return out


def table_layout(table: Table) -> list[str]:
    """A stored :class:`~ringsuite.study.case_result.Table` in display units (a header's
    unit in parentheses), a column's round-off of its largest value as 0, split into
    tables of at most :data:`MAX_COLUMNS` columns."""
    header = [_label(c, table.units[c]) for c in table.columns]
    columns = [_round_off_zero([_cell(v, c, table.units[c]) for v in table.data[c].tolist()],
                               [c] * len(table.data[c])) for c in table.columns]
    if "kind" in table.columns:      # a response frequency's kind: what is not a mode says so
        k = table.columns.index("kind")
        columns[k] = [artefact_label(v) if v in ARTEFACT_NAMES else v for v in columns[k]]
    return narrow_tables(header, [list(r) for r in zip(*columns, strict=True)])


__all__ = ["GROUPS", "MAX_COLUMNS", "NAMED_UNITS", "ROUND_OFF", "narrow_tables", "store_layout",
           "table_layout"]
