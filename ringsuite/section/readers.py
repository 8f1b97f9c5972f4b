"""Read sections from files: JSON, CSV, DXF, SVG.

Formats
-------
Every file must say its length units — the ``units`` argument (``--units``) or a
declaration in the file — or reading it is an error: a drawing in mm read as metres
would be a 3 m section with plausible-looking, wrong frequencies.

* **JSON** — ``{"units": "mm", "outer": [[y, z], ...], "holes": [[[y, z], ...]],
  "name": ..., "description": ...}``; ``points`` is accepted for ``outer``.
* **CSV** — one ``y,z`` pair per line; an optional non-numeric header line;
  ``#`` comments (``# units: mm`` declares the units); a blank line starts a
  new loop (the first loop is the outer boundary, later loops are holes).
  Units from the ``units`` argument, else the declared units.
* **DXF / SVG** — read with trimesh's path loaders. Lines are taken as they
  are; arcs are discretised so that no chord deviates from the arc by more
  than ``chord_tol`` (sagitta R(1 − cos(Δθ/2)) ≤ tol), splines and Bézier
  curves are sampled with doubling until the midpoints of successive samples
  lie within ``chord_tol`` of the chords. The closed loop of largest area is
  the outer boundary, loops inside it are holes. Entities that do not close
  a loop are an error ("open outline"). SVG's y axis points down the page;
  it is flipped so that drawing up is +z. Units: the ``units`` argument (the
  length of one drawing unit), else the file's declaration: DXF ``$INSUNITS``; SVG
  the root's physical ``width`` (e.g. ``width="3.444mm"``) over its ``viewBox`` width.

The default chord tolerance is 1 µm (converted into drawing units).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path

import numpy as np
from shapely.geometry import Polygon

from ringsuite.errors import RingsuiteError, checked_call, read_text, refuse_directory
from ringsuite.resources.memory import MemoryBudget, budget_or_default
from ringsuite.section.shape import Section, signed_area
from ringsuite.units import length_scale

__all__ = [
    "DEFAULT_CHORD_TOL",
    "load_section",
    "read_csv",
    "read_drawing",
    "read_json",
]

#: default chord tolerance for curved drawing entities [m]
DEFAULT_CHORD_TOL = 1e-6

_TRIMESH_UNITS = {
    "meters": "m", "m": "m", "millimeters": "mm", "mm": "mm", "centimeters": "cm",
    "cm": "cm", "inches": "in", "in": "in", "microns": "um", "micrometers": "um",
}


#: Peak bytes of reading a drawing per byte of its file: the text, its rows as Python
#: strings, the points (measured 13: a 72 MB CSV of 3e6 points peaked at 940 MB resident,
#: ``/usr/bin/time -f %M ringsuite section poly3m.csv``).
READ_BYTES_PER_BYTE = 16.0


@checked_call
def load_section(
    path: str | Path, units: str | None = None, chord_tol: float = DEFAULT_CHORD_TOL,
    memory: MemoryBudget | None = None,
) -> Section:
    """Read a section file, dispatching on its extension.

    Parameters
    ----------
    path : str or Path
        ``.json``, ``.csv``, ``.dxf`` or ``.svg``; or the name of a shipped
        section (see :func:`library_names`) when no such file exists.
    units : str, optional
        Length units of the file's coordinates; overrides units the file
        declares (JSON ``units``, CSV ``# units:``, DXF ``$INSUNITS``, SVG
        ``width`` / ``viewBox``). A file that declares none needs it.
    chord_tol : float
        Chord tolerance for arcs and splines in drawings [m].
    memory : MemoryBudget, optional
        The budget a file is checked against by its size before it is read
        (:data:`READ_BYTES_PER_BYTE`; default: a share of the available memory).

    Raises
    ------
    RingsuiteError
        Unknown extension, unreadable content, invalid polygon, unknown units.
    FileNotFoundError
        If the file does not exist.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise RingsuiteError(f"a section is a drawing file or a shipped name (str or Path), "
                             f"got {type(path).__name__}")
    path = Path(path)
    if not path.exists():
        from ringsuite.section.library import library_names, library_section

        if not path.suffix and str(path) in library_names():
            if units is not None:
                raise RingsuiteError(f"{path} is a shipped section, which declares its units: "
                                     f"units ({units!r}, --units) apply to a section file "
                                     "only")
            return library_section(str(path), chord_tol=chord_tol)
        if path.suffix:
            raise FileNotFoundError(2, "file not found", str(path))
        raise FileNotFoundError(
            2, f"no such file and not a shipped section (shipped: {', '.join(library_names())})",
            str(path))
    refuse_directory(path, "section file (.json, .csv, .dxf or .svg)")
    size = path.stat().st_size
    budget_or_default(memory).check(f"reading {path} ({size:,} bytes)",
                                    READ_BYTES_PER_BYTE * size, "a drawing of fewer points")
    ext = path.suffix.lower()
    if ext == ".json":
        return read_json(path, units)
    if ext == ".csv":
        return read_csv(path, units)
    if ext in (".dxf", ".svg"):
        return read_drawing(path, units, chord_tol)
    raise RingsuiteError(
        f"{path.name}: unknown section file type {ext!r} (expected .json, .csv, .dxf or .svg)"
    )


def read_json(path: str | Path, units: str | None = None) -> Section:
    """Read a JSON section file (see module docstring)."""
    path = Path(path)
    try:
        data = json.loads(read_text(path, "section file"))
    except json.JSONDecodeError as exc:
        raise RingsuiteError(f"{path.name}: not valid JSON ({exc})") from exc
    if not isinstance(data, dict):
        raise RingsuiteError(f"{path.name}: expected a JSON object with 'outer' and 'units'")
    if {"area", "J", "Iyy"} <= set(data) and "outer" not in data:
        raise RingsuiteError(f"{path.name} is a section properties file (the output of "
                             "'ringsuite section --json'), not a drawing: give it as --props "
                             "to the commands that take one")
    unknown = sorted(set(data) - JSON_KEYS)
    if unknown:
        raise RingsuiteError(f"{path.name}: unknown key(s) {', '.join(map(repr, unknown))}; a "
                             f"drawing has {', '.join(sorted(JSON_KEYS))}")
    outer = data.get("outer", data.get("points"))
    if outer is None:
        raise RingsuiteError(f"{path.name}: no 'outer' (or 'points') list of (y, z) pairs")
    _check_numbers(path, outer, "outer")
    holes = data.get("holes", []) or []
    if not isinstance(holes, list):
        raise RingsuiteError(f"{path.name}: 'holes' must be a list of loops of (y, z) pairs, "
                             f"got {holes!r}")
    for i, hole in enumerate(holes):
        _check_numbers(path, hole, f"hole {i}")
    u = units if units is not None else data.get("units")
    if u is None:
        raise _no_units(path, "a \"units\" key")
    try:
        return Section.from_points(
            outer, holes, units=u,
            name=str(data.get("name", path.stem)),
            description=str(data.get("description", "")),
        )
    except RingsuiteError as exc:
        raise RingsuiteError(f"{path.name}: {exc}") from exc


#: The keys of a JSON drawing (``points`` is ``outer``'s other name).
JSON_KEYS = frozenset({"units", "outer", "points", "holes", "name", "description"})


def _check_numbers(path: Path, points, what: str) -> None:
    """Refuse a JSON boolean where a coordinate belongs (Python reads true as 1)."""
    if isinstance(points, list):
        for i, p in enumerate(points):
            if isinstance(p, list) and any(isinstance(v, bool) for v in p):
                raise RingsuiteError(f"{path.name}: {what} point {i} is {p!r}: coordinates "
                                     "are numbers, not true/false")


def read_csv(path: str | Path, units: str | None = None) -> Section:
    """Read a CSV point list (see module docstring)."""
    path = Path(path)
    loops: list[list[list[float]]] = [[]]
    text = read_text(path, "section file")
    declared, header = None, None
    for lineno, row in enumerate(csv.reader(io.StringIO(text)), start=1):
        cells = [c.strip() for c in row]
        if not cells or all(c == "" for c in cells):
            if loops[-1]:
                loops.append([])
            continue
        if cells[0].startswith("#"):
            comment = ",".join(cells).lstrip("#").strip()
            if comment.lower().startswith("units:"):
                declared = comment.split(":", 1)[1].split()[0]
            continue
        cells = [c for c in cells if c != ""]
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            if header is None and len(loops) == 1 and not loops[0]:
                header = lineno
                continue  # one header line
            raise RingsuiteError(
                f"{path.name}, line {lineno}: expected two numbers 'y,z', got {row!r}"
            ) from None
        if len(vals) != 2:
            raise RingsuiteError(
                f"{path.name}, line {lineno}: expected two numbers 'y,z', got {len(vals)} values"
            )
        loops[-1].append(vals)
    loops = [r for r in loops if r]
    if not loops:
        raise RingsuiteError(f"{path.name}: no points found")
    try:
        if not (units or declared):
            raise _no_units(path, "a '# units: mm' comment line")
        return Section.from_points(loops[0], loops[1:], units=units or declared, name=path.stem)
    except RingsuiteError as exc:
        raise RingsuiteError(f"{path.name}: {exc}") from exc


# ---------------------------------------------------------------- drawings
def _arc_points(p: np.ndarray, closed: bool, tol: float) -> np.ndarray:
    """Discretise a three-point arc (start, mid, end) to chord tolerance ``tol``."""
    p0, p1, p2 = p
    # circle through three points
    a = np.array([[2 * (p1 - p0)[0], 2 * (p1 - p0)[1]], [2 * (p2 - p0)[0], 2 * (p2 - p0)[1]]])
    b = np.array([p1 @ p1 - p0 @ p0, p2 @ p2 - p0 @ p0])
    if abs(np.linalg.det(a)) < 1e-300:
        return np.array([p0, p2])
    c = np.linalg.solve(a, b)
    radius = float(np.linalg.norm(p0 - c))
    t0 = math.atan2(*(p0 - c)[::-1])
    if closed:
        sweep = 2 * math.pi
    else:
        t1 = math.atan2(*(p1 - c)[::-1])
        t2 = math.atan2(*(p2 - c)[::-1])
        ccw = (t2 - t0) % (2 * math.pi)
        mid = (t1 - t0) % (2 * math.pi)
        sweep = ccw if mid <= ccw else ccw - 2 * math.pi
    dtheta = 2 * math.acos(max(1 - tol / radius, -1.0)) if tol < radius else math.pi / 2
    n = max(2, math.ceil(abs(sweep) / dtheta))
    ang = t0 + sweep * np.linspace(0.0, 1.0, n + 1)
    pts = c + radius * np.column_stack([np.cos(ang), np.sin(ang)])
    if not closed:
        pts[0], pts[-1] = p0, p2
    return pts


def _curve_points(entity, vertices: np.ndarray, tol: float) -> np.ndarray:
    count = 9
    prev = np.asarray(entity.discrete(vertices, count=count))
    for _ in range(16):
        finer = np.asarray(entity.discrete(vertices, count=2 * count - 1))
        a, b, m = finer[:-1:2], finer[2::2], finer[1::2]
        ab = b - a
        length = np.maximum(np.linalg.norm(ab, axis=1), 1e-300)
        dev = np.abs(ab[:, 0] * (m - a)[:, 1] - ab[:, 1] * (m - a)[:, 0]) / length
        if dev.max() <= tol:
            return finer
        prev, count = finer, 2 * count - 1
    return prev


def _entity_points(entity, vertices: np.ndarray, tol: float) -> np.ndarray:
    kind = type(entity).__name__
    if kind == "Line":
        return vertices[entity.points]
    if kind == "Arc":
        return _arc_points(vertices[entity.points], bool(entity.closed), tol)
    if kind in ("BSpline", "Bezier"):
        return _curve_points(entity, vertices, tol)
    raise RingsuiteError(f"unsupported drawing entity {kind}")


def _chain(pieces: list[np.ndarray]) -> np.ndarray:
    """Join entity point lists end to end, reversing pieces where needed."""
    out = [pieces[0]]
    if len(pieces) > 1:
        first, second = pieces[0], pieces[1]
        ends = [np.linalg.norm(first[-1] - second[0]), np.linalg.norm(first[-1] - second[-1]),
                np.linalg.norm(first[0] - second[0]), np.linalg.norm(first[0] - second[-1])]
        if int(np.argmin(ends)) >= 2:
            out = [first[::-1]]
    for piece in pieces[1:]:
        tail = out[-1][-1]
        if np.linalg.norm(piece[-1] - tail) < np.linalg.norm(piece[0] - tail):
            piece = piece[::-1]
        out.append(piece[1:])
    loop = np.vstack(out)
    return loop


def read_drawing(
    path: str | Path, units: str | None = None, chord_tol: float = DEFAULT_CHORD_TOL
) -> Section:
    """Read the closed outline(s) of a DXF or SVG drawing (see module docstring)."""
    import trimesh

    path = Path(path)
    if not (math.isfinite(chord_tol) and chord_tol > 0):
        raise RingsuiteError(f"chord tolerance must be a positive length, got {chord_tol!r}")
    text = read_text(path, "drawing")    # a binary file or a directory: a named error
    if path.suffix.lower() == ".dxf":
        _check_dxf(path, text)
    try:
        drawing = trimesh.load_path(str(path))
    except Exception as exc:  # trimesh raises many kinds on bad files
        raise RingsuiteError(f"{path.name}: cannot read drawing ({exc})") from exc
    if units is not None:
        scale = length_scale(units)
    elif path.suffix.lower() == ".svg":
        scale = _svg_unit_length(path)
        if scale is None:
            raise _no_units(path, 'a physical root width with its viewBox (width="3.4mm" '
                            'viewBox="0 0 3.4 1.2")')
    else:
        declared = getattr(drawing, "units", None)
        if not declared or str(declared).lower() not in _TRIMESH_UNITS:
            raise _no_units(path, "$INSUNITS in its header")
        scale = length_scale(_TRIMESH_UNITS[str(declared).lower()])
    tol = chord_tol / scale
    if not hasattr(drawing, "entities") or len(drawing.entities) == 0:
        raise RingsuiteError(f"{path.name}: the drawing contains no curves")
    vertices = np.asarray(drawing.vertices, dtype=float)[:, :2]
    dangling = list(getattr(drawing, "dangling", []))
    if dangling:
        raise RingsuiteError(
            f"{path.name}: open outline — {len(dangling)} drawing entities do not form a "
            f"closed loop (check for gaps between segment ends)"
        )
    loops = []
    for entity_ids in drawing.paths:
        pieces = [_entity_points(drawing.entities[i], vertices, tol) for i in entity_ids]
        loop = _chain(pieces)
        if np.linalg.norm(loop[0] - loop[-1]) <= 1e-9 * max(np.ptp(loop, axis=0).max(), 1e-300):
            loop = loop[:-1]
        loops.append(loop)
    if not loops:
        raise RingsuiteError(f"{path.name}: open outline — no closed loop in the drawing")
    if path.suffix.lower() == ".svg":
        loops = [np.column_stack([r[:, 0], -r[:, 1]]) for r in loops]
    areas = [abs(signed_area(r)) for r in loops]
    k = int(np.argmax(areas))
    outer = loops[k]
    holes = [r for i, r in enumerate(loops) if i != k]
    outer_poly = Polygon(outer)
    apart = sum(1 for h in holes if not outer_poly.intersects(Polygon(h)))
    if apart:
        raise RingsuiteError(
            f"{path.name}: the drawing holds {apart + 1} separate outlines; a section file "
            "must contain one outline (plus holes inside it)"
        )
    try:
        return Section.from_points(outer * scale, [h * scale for h in holes], units="m",
                                   name=path.stem)
    except RingsuiteError as exc:
        raise RingsuiteError(f"{path.name}: {exc}") from exc


def _check_dxf(path: Path, text: str) -> None:
    """Refuse a file that is not an ASCII DXF, or one cut short (no ``0 / EOF`` at its end).

    A DXF is pairs of lines, group code then value: it opens with ``0 / SECTION`` (after
    optional ``999`` comments) and closes with ``0 / EOF``.
    """
    lines = [ln.strip() for ln in text.splitlines()]
    i = 0
    while i + 1 < len(lines) and lines[i] == "999":
        i += 2
    if lines[i:i + 2] != ["0", "SECTION"]:
        raise RingsuiteError(f"{path.name}: not a DXF drawing (an ASCII DXF starts with the "
                             "group '0' / 'SECTION')")
    while lines and not lines[-1]:
        lines.pop()
    if lines[-2:] != ["0", "EOF"]:
        raise RingsuiteError(f"{path.name}: truncated DXF drawing (it does not end with the "
                             "group '0' / 'EOF')")


def _no_units(path: Path, declaration: str) -> RingsuiteError:
    return RingsuiteError(f"{path.name} declares no length units: give them (units='mm', "
                          f"--units mm) or add {declaration} to the file")


_SVG_LENGTH = {"mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254, "pt": 0.0254 / 72,
               "pc": 0.0254 / 6}


def _svg_unit_length(path: Path) -> float | None:
    """Metres per SVG user unit from the root's ``width`` and ``viewBox``, if declared."""
    import re
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise RingsuiteError(f"{path.name}: not valid SVG/XML ({exc})") from exc
    m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*(mm|cm|m|in|pt|pc)\s*", root.get("width", ""))
    box = root.get("viewBox", "").replace(",", " ").split()
    if not m or len(box) != 4:
        return None
    try:
        width, box_width = float(m.group(1)), float(box[2])
    except ValueError:
        return None
    if not (width > 0 and box_width > 0):
        return None
    return width * _SVG_LENGTH[m.group(2)] / box_width
