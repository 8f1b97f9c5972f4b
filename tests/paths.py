"""Paths of the repository the tests run from (studies, shipped sections)."""

from importlib import resources
from pathlib import Path

#: The repository root (the folder holding ``pyproject.toml``).
REPO = Path(__file__).resolve().parent.parent
#: Declarative study files.
STUDIES = REPO / "studies"
#: The shipped section library: the one copy, inside the package.
LIBRARY = Path(str(resources.files("ringsuite.section.library")))
