"""An installed wheel carries its data, and nothing outside the repository is needed.

The wheel is built from a copy of the source (no network: the test extra installs
setuptools) and imported from the zip itself, from a folder that holds a checkout
named ``ringsuite``: the shipped sections (the top-level ``sections/`` folder, installed
as ``ringsuite.section.drawings``) and the RKN12 tableau must come from the wheel, not
from the working tree.
"""

import shutil
import subprocess
import sys
import zipfile
from importlib import resources
from pathlib import Path

import pytest

from ringsuite.section.library import DRAWINGS, library_names, library_section
from tests.paths import LIBRARY, REPO

#: The drawings' file types (the readers' extensions).
DRAWING_TYPES = (".json", ".csv", ".dxf", ".svg")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    src = tmp_path_factory.mktemp("src")
    for folder in ("ringsuite", "sections"):
        shutil.copytree(REPO / folder, src / folder, ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, src / name)
    out = tmp_path_factory.mktemp("wheel")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps",
                           "--no-build-isolation", "--no-index", "-w", str(out), str(src)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    (whl,) = out.glob("ringsuite-*.whl")
    return whl


def test_wheel_holds_every_shipped_data_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {f"ringsuite/section/drawings/{p.name}" for p in LIBRARY.iterdir()
               if p.suffix in DRAWING_TYPES}
    assert len(shipped) >= 9 and shipped <= names
    assert "ringsuite/section/drawings/README.md" in names
    assert "ringsuite/dynamics/rkn12_tableau.json" in names
    assert "ringsuite/materials.json" in names
    py = {p.relative_to(REPO).as_posix() for p in (REPO / "ringsuite").rglob("*.py")}
    assert py <= names


def test_wheel_finds_its_data_beside_a_checkout_named_ringsuite(wheel, tmp_path):
    (tmp_path / "ringsuite" / "ringsuite").mkdir(parents=True)  # a clone, as a user has it
    code = ("import ringsuite, ringsuite.section as s, ringsuite.dynamics.rkn12_tableau as t\n"
            f"assert ringsuite.__file__.startswith({str(wheel)!r}), ringsuite.__file__\n"
            "from importlib import resources\n"
            f"assert str(resources.files({DRAWINGS!r})).startswith({str(wheel)!r})\n"
            f"assert s.library_names() == {library_names()!r}\n"
            "for n in s.library_names():\n"
            "    assert s.library_section(n).name == n, n\n"
            "assert t.rkn12_tableau().c.size == 17\n"
            "from ringsuite.materials import material_from\n"
            "assert material_from('grey_cast_iron').E > 0\n")
    env = {"PYTHONPATH": str(wheel), "PATH": "/usr/bin:/bin"}
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_the_drawings_are_the_checkouts_sections_folder():
    """In the editable install the tests run on, the drawings' package is ``sections/``
    itself, so a drawing a user drops there is a library section by name."""
    assert Path(str(resources.files(DRAWINGS))).resolve() == LIBRARY
    assert not list((REPO / "ringsuite").rglob("*.dxf")), "a second copy inside the package"
    dropped = LIBRARY / "zz_dropped_by_test_packaging.csv"
    dropped.write_text("# units: mm\ny,z\n0,0\n2,0\n2,1\n0,1\n", encoding="utf-8")
    try:
        assert "zz_dropped_by_test_packaging" in library_names()
        # the rectangle written in mm, read in metres
        corners = {(round(y * 1e3, 9), round(z * 1e3, 9))
                   for y, z in library_section("zz_dropped_by_test_packaging").outer}
        assert corners == {(0, 0), (2, 0), (2, 1), (0, 1)}
    finally:
        dropped.unlink()
    assert "zz_dropped_by_test_packaging" not in library_names()


def test_nothing_refers_outside_the_repository():
    # spelled in pieces so that this file does not name them itself
    bad = ("../" + "shared", "DESIGN" + ".md", "/work/" + "venv")
    hits = []
    for p in REPO.rglob("*"):
        if (p.suffix in (".py", ".md", ".toml", ".txt", ".cfg") and p.is_file()
                and not {".venv", ".git", "results"} & set(p.relative_to(REPO).parts)):
            text = p.read_text(encoding="utf-8", errors="replace")
            hits += [f"{p.relative_to(REPO)}: {b}" for b in bad if b in text]
    assert not hits, hits
