"""The shipped section library: the drawings of the top-level ``sections/`` folder, by name.

``sections/`` is the one copy of every shipped section (``tools/make_sections.py``
writes the generated ones; ``sections/README.md`` describes the formats).
``pyproject.toml`` installs that folder as the package ``ringsuite.section.drawings``,
and the files are located through :func:`importlib.resources.files` of it, so an
installed wheel and an editable install both find the copy that ships with the code
that runs. In an editable install the package *is* the checkout's ``sections/``
folder: a drawing a user drops there is listed by :func:`library_names` and loaded
by name like the shipped ones.
"""

from __future__ import annotations

import dataclasses
import hashlib
from importlib import resources
from pathlib import Path

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.section.readers import load_section
from ringsuite.section.shape import Section

__all__ = ["library_names", "library_section", "library_version"]

#: The package that holds the drawings (the ``sections/`` folder, see ``pyproject.toml``).
DRAWINGS = "ringsuite.section.drawings"


def _library_dir():
    return resources.files(DRAWINGS)


def library_names() -> list[str]:
    """Names of the shipped sections (the drawings in ``sections/``), sorted."""
    return sorted(
        Path(str(p.name)).stem for p in _library_dir().iterdir()
        if Path(str(p.name)).suffix.lower() in (".json", ".csv", ".dxf", ".svg")
    )


def library_suffix(name: str) -> str | None:
    """The file type (``".json"``, ``".dxf"``, ...) of the shipped section ``name``, None when
    no shipped section has that name."""
    for p in _library_dir().iterdir():
        if Path(str(p.name)).stem == name:
            return Path(str(p.name)).suffix.lower()
    return None


@checked_call
def library_section(name: str, chord_tol: float | None = None) -> Section:
    """Load a shipped section by name (file stem), e.g. ``"paper_rectangle"``; ``chord_tol``
    [m] is that of the DXF and SVG drawings' arcs (default: the readers').

    Raises
    ------
    RingsuiteError
        If no shipped section has that name.
    """
    for p in _library_dir().iterdir():
        if Path(str(p.name)).stem == name:
            with resources.as_file(p) as real:  # a temporary copy when zipped: keep the name
                kw = {} if chord_tol is None else {"chord_tol": chord_tol}
                return dataclasses.replace(load_section(real, **kw), name=name)
    raise RingsuiteError(
        f"no shipped section named {name!r}; available: {', '.join(library_names())}"
    )


def library_version() -> str:
    """SHA-256 (first 16 hex digits) of the shipped section files, names and bytes."""
    h = hashlib.sha256()
    folder = _library_dir()
    for p in sorted(folder.iterdir(), key=lambda p: p.name):
        if p.is_file():
            h.update(p.name.encode())
            h.update(p.read_bytes())
    return "sections-" + h.hexdigest()[:16]
