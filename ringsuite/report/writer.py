"""The reproduced report: Markdown tables and PNG figures rendered from the stores alone.

Each case kind contributes a *renderer*, registered alongside it::

    register_renderer("euler_beam", render_euler)      # func(store) -> Rendered

A renderer receives a :class:`ringsuite.study.store.StudyStore` and returns a
:class:`Rendered` (or a ``(markdown, figures)`` tuple): Markdown text and a
mapping ``{stem: matplotlib.figure.Figure}``. Build figures with
``matplotlib.figure.Figure`` (not ``pyplot``): they render with the Agg canvas,
need no GUI and keep no global state. :func:`write_report` saves each figure
as ``<results>/<study>-<stem>.png`` and links it below the renderer's text.

A study uses the renderer named by ``[study] renderer`` if given, else the
renderer of each of its kinds, else :func:`generic_renderer` (the case summary
and every case table). Nothing is recomputed: ``ringsuite report results/``
reads the ``*.h5`` stores only.

Paper comparisons go through :func:`comparison_table`, which computes the
percentage differences 100·(ours − paper)/paper.
"""

from __future__ import annotations

import importlib
import math
import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.report.figures import save_figure
from ringsuite.report.numbers import fixed
from ringsuite.study.store import StudyStore, open_study

REPORT_NAME = "REPORT.md"


@dataclass(frozen=True)
class Rendered:
    """A study's part of the report.

    Attributes
    ----------
    markdown : str
        Markdown body (no top-level heading; the report adds ``## <study>``).
    figures : Mapping[str, Any]
        ``{stem: matplotlib Figure}``; saved as ``<study>-<stem>.png``.
        A figure's caption is its ``get_label()`` if set, else the stem.
    title : str
        The section's heading instead of the study's name (a study name cannot hold
        spaces); "" keeps the name.
    parent : str
        The heading of the section this study continues as a subsection (its markdown
        opens with its own ``###`` heading): written right after that section when the
        report has it (study ``order``), under a ``## parent`` heading of its own when not;
        "" for a section of its own.
    """

    markdown: str
    figures: Mapping[str, Any] = field(default_factory=dict)
    title: str = ""
    parent: str = ""


Renderer = Callable[[StudyStore], "Rendered | tuple[str, Mapping[str, Any]]"]
_RENDERERS: dict[str, Renderer] = {}


def register_renderer(kind: str, func: Renderer, *, replace: bool = False) -> None:
    """Register the report renderer of a case kind (or a named study renderer).

    Raises
    ------
    RingsuiteError
        If ``kind`` already has a different renderer and ``replace`` is False.
    """
    old = _RENDERERS.get(kind)
    if old is not None and old is not func and not replace:
        raise RingsuiteError(f"renderer {kind!r} is already registered")
    _RENDERERS[kind] = func


def renderers() -> Mapping[str, Renderer]:
    """All registered renderers (the built-in ones loaded), read-only."""
    from ringsuite.report import RENDERER_MODULES

    for mod in RENDERER_MODULES:
        importlib.import_module(mod)
    return MappingProxyType(_RENDERERS)


# --------------------------------------------------------------------------- tables


def percent_difference(ours: float, paper: float) -> float:
    """100·(ours − paper)/paper [%]; NaN when either is missing or paper is 0."""
    if ours is None or paper is None or paper == 0:
        return math.nan
    if not (math.isfinite(ours) and math.isfinite(paper)):
        return math.nan
    return 100.0 * (ours - paper) / paper


@dataclass(frozen=True)
class ComparisonRow:
    """One row of a paper comparison: label, our value, the paper's, difference [%]."""

    label: str
    ours: float | None
    paper: float | None
    diff_percent: float


@dataclass(frozen=True)
class ComparisonTable:
    """Our values beside the paper's with percentage differences.

    Attributes
    ----------
    rows : tuple of ComparisonRow
    ours_label, paper_label, label_header, unit : str
        Column headings and the unit of the values.
    absolute : bool
        Differences shown as |%| (the paper's Table 5 convention).
    """

    rows: tuple[ComparisonRow, ...]
    ours_label: str
    paper_label: str
    label_header: str = "Mode"
    unit: str = "Hz"
    absolute: bool = False

    @property
    def max_abs_diff_percent(self) -> float:
        """Largest |difference| [%] over the rows with both values (NaN if none)."""
        d = [abs(r.diff_percent) for r in self.rows if math.isfinite(r.diff_percent)]
        return max(d) if d else math.nan

    def to_markdown(self, digits: int = 1, diff_digits: int = 1) -> str:
        """Render as a Markdown table."""
        u = f" ({self.unit})" if self.unit else ""
        diff_head = "|Δ| (%)" if self.absolute else "Δ (%)"
        header = [self.label_header, f"{self.ours_label}{u}", f"{self.paper_label}{u}", diff_head]
        body = []
        for r in self.rows:
            d = abs(r.diff_percent) if self.absolute else r.diff_percent
            if not math.isfinite(d):
                cell = "—"
            elif self.absolute:
                cell = f"{d:.{diff_digits}f}"
            else:
                cell = fixed(d, diff_digits, sign=True)   # no "-0.000" for a fitted value
            body.append([r.label, cell_text(r.ours, digits), cell_text(r.paper, digits), cell])
        return markdown_table(header, body)


def comparison_table(rows: Iterable[Sequence[Any]], ours_label: str, paper_label: str, *,
                     label_header: str = "Mode", unit: str = "Hz",
                     absolute: bool = False) -> ComparisonTable:
    """Build a paper comparison from ``(label, ours, paper)`` rows.

    Parameters
    ----------
    rows : iterable of (label, ours, paper)
        ``ours``/``paper`` are numbers or None (shown as "—").
    ours_label, paper_label : str
        Column headings.
    label_header, unit : str
        First column heading and the values' unit.
    absolute : bool
        Show |difference|.

    Returns
    -------
    ComparisonTable
        With ``diff_percent`` = 100·(ours − paper)/paper on every row.
    """
    out = []
    for row in rows:
        if len(row) != 3:
            raise RingsuiteError(f"comparison rows are (label, ours, paper), got {row!r}")
        label, ours, paper = row
        ours = None if ours is None else float(ours)
        paper = None if paper is None else float(paper)
        out.append(ComparisonRow(str(label), ours, paper, percent_difference(ours, paper)))
    return ComparisonTable(tuple(out), ours_label, paper_label, label_header, unit, absolute)


def cell_text(v: Any, digits: int | None = None) -> str:
    """The text :func:`markdown_table` writes for the cell ``v``: floats to 5 significant
    digits (``digits`` decimals when given), booleans yes/no, None and non-finite —."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return "—"
        if digits is not None:
            return f"{v:.{digits}f}"
        return f"{v:.5g}"
    return str(v)


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """A Markdown pipe table; cells that are not strings are formatted (floats to 5 digits)."""
    rows = [[c if isinstance(c, str) else cell_text(c) for c in r] for r in rows]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(lines)


# --------------------------------------------------------------------------- report


def generic_renderer(store: StudyStore) -> Rendered:
    """Fallback: the cases in the readable layout of
    :func:`~ringsuite.report.store_table.store_layout` (a few narrow tables by theme, mm
    and Hz) and every case table (:func:`~ringsuite.report.store_table.table_layout`), no
    paper comparison."""
    from ringsuite.report.store_table import store_layout, table_layout

    parts = [store_layout(store)]
    names = []
    for c in store.cases.values():
        names += [t for t in c.result.tables if t not in names]
    for n in names:
        try:
            t = store.table(n)
        except RingsuiteError:
            continue
        parts += ["", f"Table `{n}`:", ""]
        for md in table_layout(t):
            parts += [md, ""]
    return Rendered("\n".join(parts).rstrip())


def render_study(store: StudyStore) -> list[Rendered]:
    """Run the renderer(s) that apply to ``store`` (see the module docstring)."""
    regs = renderers()
    if store.header.renderer:
        if store.header.renderer not in regs:
            raise RingsuiteError(f"study {store.name!r} names renderer "
                                 f"{store.header.renderer!r}, which is not registered")
        funcs = [regs[store.header.renderer]]
    else:
        funcs = [regs[k] for k in store.header.kinds if k in regs] or [generic_renderer]
    out = []
    for f in funcs:
        r = f(store)
        if isinstance(r, tuple):
            r = Rendered(*r)
        if not isinstance(r, Rendered):
            raise RingsuiteError(f"renderer {f!r} returned {type(r).__name__}, not Rendered")
        out.append(r)
    return out


def find_stores(results_dir: str | Path) -> list[Path]:
    """The study stores in ``results_dir`` (checkpoints and temporary files excluded)."""
    d = Path(results_dir)
    if d.exists() and not d.is_dir():
        raise RingsuiteError(f"{d}: is a file, expected the results folder of the stores")
    if not d.is_dir():
        raise RingsuiteError(f"results directory {d} does not exist")
    return sorted(p for p in d.glob("*.h5")
                  if not p.name.endswith(".partial.h5") and not p.name.startswith("."))


def provenance_lines(results_dir: str | Path) -> list[str]:
    """One line per store: when, with which ringsuite and from which commit it was
    computed (what the report leaves out to stay reproducible)."""
    lines = []
    for p in find_stores(results_dir):
        try:
            prov = open_study(p).provenance
        except RingsuiteError:
            continue
        dirty = " (dirty)" if prov.get("git_dirty") == "true" else ""
        lines.append(f"{p.name}: computed {prov.get('date_utc', '?')}, ringsuite "
                     f"{prov.get('ringsuite_version', '?')}, commit "
                     f"{prov.get('git_commit', '?')[:12]}{dirty}")
    return lines


def previous_sections(report: Path) -> list[str]:
    """The study sections (``## name``) of an existing report, in order; [] without one."""
    try:
        text = report.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return []
    names = [ln[3:].strip() for ln in text.splitlines() if ln.startswith("## ")]
    # a missing-stores note of the previous report names the sections it already lacked
    return list(dict.fromkeys(n for n in names + _noted(text) if n))


def _noted(text: str) -> list[str]:
    """The sections a report's missing-stores note names."""
    names = []
    for ln in text.splitlines():
        if ln.startswith("Not in this folder (") and "): " in ln:
            names += [n.strip() for n in ln.split("): ", 1)[1].rstrip(".").split(",")]
    return names


def previous_stores(report: Path) -> set[str]:
    """The store files (``x.h5``) an existing report's first table names; a set no
    folder holds without one (an old report without the table, or none)."""
    try:
        text = report.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return {"/"}
    cells = [ln.split("|") for ln in text.splitlines() if ln.startswith("| ")]
    names = {c[2].strip() for c in cells if len(c) > 3 and c[2].strip().endswith(".h5")}
    return names or {"/"}


@checked_call
def write_report(results_dir: str | Path, *, dpi: int = 110) -> Path:
    """Render every store in ``results_dir`` into ``results_dir/REPORT.md`` + PNGs.

    Returns the report's path. Stores are ordered by ``[study] order``, then
    name. Only the stores are read; nothing is recomputed. A section of the previous
    report whose store is missing now is named on stderr and in the report (a report is
    never shortened silently).
    """
    if not isinstance(results_dir, (str, os.PathLike)):
        raise RingsuiteError(f"write_report: results_dir must be a folder path, got "
                             f"{type(results_dir).__name__}")
    d = Path(results_dir)
    stores, skipped = [], []
    for p in find_stores(d):
        try:
            stores.append(open_study(p))
        except RingsuiteError as exc:
            print(f"warning: skipping {p}: {exc}", file=sys.stderr)
            skipped.append(p.name)
    if not stores:
        not_stores = f" ({', '.join(skipped)}: not study stores, see above)" if skipped else ""
        raise RingsuiteError(f"no valid study stores (*.h5) in {d}{not_stores}; run "
                             "`ringsuite study` first")
    stores.sort(key=lambda s: (s.header.order, s.name))
    prov = stores[0].provenance
    lines = [
        "# ringsuite: reproduction of the paper's tables",
        "",
        "Generated by `ringsuite report` from the HDF5 stores in this directory "
        "(nothing recomputed). Percentage differences are 100·(ours − paper)/paper.",
        "",
        markdown_table(["Study", "Store", "Cases", "ringsuite"],
                       [[s.name, s.path.name, str(len(s.cases)),
                         s.provenance.get("ringsuite_version", "?")] for s in stores]),
        "",
        "When and from which commit each store was computed, and the wall times, are in "
        "the stores (`provenance`, each case's `elapsed_s`) and on the console of "
        "`ringsuite report`/`reproduce`, not here: this file is the same on every run of "
        "the same code (docs/reproducibility.md).",
        "",
        f"numpy {prov.get('numpy_version', '?')}, scipy {prov.get('scipy_version', '?')}, "
        f"h5py {prov.get('h5py_version', '?')}, Python {prov.get('python_version', '?')}.",
    ]
    if skipped:
        lines += ["", f"Skipped (not valid ringsuite stores): {', '.join(skipped)}."]
    rendered = [(s, render_study(s)) for s in stores]
    heading = {s.name: next((r.title or r.parent for r in rs if r.title or r.parent), s.name)
               for s, rs in rendered}
    # a subsection's parent is not present through it: a missing parent is still reported
    present = set(heading) | {r.title or s.name for s, rs in rendered for r in rs
                              if not r.parent}
    previous = previous_sections(d / REPORT_NAME)
    if previous_stores(d / REPORT_NAME) <= {s.path.name for s in stores}:
        # every store of the previous report is here: only what it already lacked (a
        # subsection's store alone writes its parent's heading, not the parent's store)
        previous = _noted((d / REPORT_NAME).read_text(encoding="utf-8"))
    missing = [n for n in previous if n not in present]
    if missing:   # never drop a section silently: say which stores this folder lacks now
        print(f"warning: {d / REPORT_NAME} had section(s) {', '.join(missing)} whose stores "
              f"are not in {d}: the new report lacks them", file=sys.stderr)
        lines += ["", "Not in this folder (sections of the previous report whose stores are "
                  f"missing): {', '.join(missing)}."]
    last = None
    for s, rs in rendered:
        continues = any(r.parent for r in rs) and last == heading[s.name]
        if not continues:
            lines += ["", f"## {heading[s.name]}", ""]
        last = heading[s.name]
        if s.header.description and not continues:
            lines += [s.header.description.strip(), ""]
        for r in rs:
            lines += [r.markdown.rstrip(), ""]
            for stem, fig in r.figures.items():
                fname = f"{s.name}-{stem}.png"
                save_figure(fig, d / fname, dpi=dpi)
                caption = fig.get_label() or stem
                lines += [f"![{caption}]({fname})", ""]
    path = d / REPORT_NAME
    text = "\n".join(lines).rstrip() + "\n"
    tmp = path.with_name(f".{REPORT_NAME}.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path
