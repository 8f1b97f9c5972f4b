"""Paths of the repository the tests run from (studies, shipped sections)."""

from pathlib import Path

#: The repository root (the folder holding ``pyproject.toml``).
REPO = Path(__file__).resolve().parent.parent
#: Declarative study files.
STUDIES = REPO / "studies"
#: The shipped section drawings: the one copy, installed as ``ringsuite.section.drawings``.
LIBRARY = REPO / "sections"
