"""The rooms import one way (docs/architecture.md): a room may import only rooms of a
lower rank. A new import against the flow fails here, naming the file."""

import ast

from tests.paths import REPO

#: Rank of each room; the top-level vocabulary is rank 0 (errors, which all raise, below it;
#: the reproducibility hook, which the materials call, between them).
RANK = {"errors": -1, "reproducibility": -0.5, "units": 0, "display": 0, "materials": 0, "paper": 0,
        "resources": 0,
        "section": 1, "free_shape": 1.5,  # the free shape: read by ring, reads section
        "ring": 2, "modal": 3, "beam": 4, "solid": 4,
        "bore": 4.5,  # the ring in its bore: builds the beam's K, before dynamics
        "dynamics": 5,
        "analysis": 6, "study": 7, "report": 8, "api": 9, "cli": 10}


def _room(parts: tuple[str, ...]) -> str:
    return parts[0] if len(parts) > 1 else parts[0].removesuffix(".py")


def test_imports_flow_one_way():
    pkg = REPO / "ringsuite"
    bad = []
    for path in pkg.rglob("*.py"):
        rel = path.relative_to(pkg).parts
        room = _room(rel)
        if room not in RANK:  # __init__.py, __main__.py
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module:
                names = ([node.module] if node.module != "ringsuite"
                         else [f"ringsuite.{a.name}" for a in node.names])
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            for name in names:
                parts = name.split(".")
                if parts[0] != "ringsuite" or len(parts) < 2 or parts[1] not in RANK:
                    continue
                target = parts[1]
                if target != room and RANK[target] >= RANK[room]:
                    bad.append(f"{'/'.join(rel)} ({room}) imports {name} ({target})")
    assert not bad, "\n".join(bad)


def test_every_room_has_a_rank_and_a_docstring():
    pkg = REPO / "ringsuite"
    rooms = {p.name for p in pkg.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert rooms <= set(RANK), rooms - set(RANK)
    for r in rooms:
        assert ast.get_docstring(ast.parse((pkg / r / "__init__.py").read_text())), r


#: What ``report/`` may import: the stores, the result types, the modes' sign convention
#: (a mode figure orients stored shapes by it), the paper's numbers and the display units
#: and styles, and the writing of its files whole (it renders stores; it computes no model,
#: sweep or analysis).
REPORT_MAY_IMPORT = ("ringsuite.report", "ringsuite.study.store", "ringsuite.study.case_result",
                     "ringsuite.modal.result", "ringsuite.modal.fractions",
                     "ringsuite.modal.signs", "ringsuite.paper",
                     "ringsuite.errors", "ringsuite.units", "ringsuite.display",
                     "ringsuite.materials", "ringsuite.resources.files")

#: Imports of ``report/`` beyond those (file, module). A new one fails the test below; a
#: fixed one must be struck from this list.
REPORT_KNOWN_EXCEPTIONS: set[tuple[str, str]] = set()


def _imports_of(path):
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            yield from ([node.module] if node.module != "ringsuite"
                        else [f"ringsuite.{a.name}" for a in node.names])
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names)


def test_report_reads_stores_only():
    """report/ imports no beam, solid, dynamics or analysis, and of the rest only the
    stores, the result types and the paper's numbers (plus the listed known exception)."""
    found, seen = [], set()
    for path in sorted((REPO / "ringsuite" / "report").glob("*.py")):
        for name in _imports_of(path):
            if not name.startswith("ringsuite"):
                continue
            parts = name.split(".")
            assert parts[1:2] not in (["beam"], ["solid"], ["dynamics"], ["analysis"]), (
                f"{path.name}: {name}")
            if name == "ringsuite" or any(name == ok or name.startswith(ok + ".")
                                          for ok in REPORT_MAY_IMPORT):
                continue
            seen.add((path.name, name))
            if (path.name, name) not in REPORT_KNOWN_EXCEPTIONS:
                found.append(f"{path.name} imports {name}")
    assert not found, "\n".join(found)
    assert REPORT_KNOWN_EXCEPTIONS <= seen, REPORT_KNOWN_EXCEPTIONS - seen


def test_the_drawings_live_in_sections_only():
    """The shipped drawings have one copy, the top-level ``sections/`` folder (the design
    card's layout, beside ``ringsuite/``, ``studies/`` and ``results/``), which
    ``pyproject.toml`` installs as ``ringsuite.section.drawings``; no drawing sits inside
    the package folder, and ``sections/`` holds drawings, its README and its
    ``__init__.py`` only."""
    from ringsuite.study.file import tomllib  # tomli before Python 3.11

    kinds = {".json", ".csv", ".dxf", ".svg"}
    inside = [p for p in (REPO / "ringsuite").rglob("*") if p.suffix in {".csv", ".dxf", ".svg"}
              or p.parent.name == "library"]
    assert not inside, inside
    files = {p.name for p in (REPO / "sections").iterdir() if p.name != "__pycache__"}
    assert {"README.md", "__init__.py"} <= files
    assert all(n in {"README.md", "__init__.py"} or n[n.rfind("."):] in kinds for n in files)
    setup = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["tool"]
    assert setup["setuptools"]["package-dir"] == {"ringsuite.section.drawings": "sections"}


def test_the_map_names_every_module_once():
    """docs/architecture.md holds one row per room, naming every module of the room, and
    one row per top-level module: a module added without its line on the map, or a row
    left twice by a merge (the solid, modal and bore rows once were, each copy missing a
    module the other named), fails here."""
    import re

    doc = (REPO / "docs" / "architecture.md").read_text(encoding="utf-8")
    pkg = REPO / "ringsuite"
    rows = {}
    for line in doc.splitlines():
        m = re.match(r"^\| `([a-z_]+)(?:/|\.py)`", line)
        if m:
            assert m[1] not in rows, f"{m[1]}: two rows"
            rows[m[1]] = line
    rooms = {p.name for p in pkg.iterdir() if (p / "__init__.py").exists()}
    tops = {p.stem for p in pkg.glob("*.py")} - {"__init__", "__main__", "_exports", "api"}
    assert rooms | tops <= set(rows), (rooms | tops) - set(rows)
    missing = [f"{room}/{p.stem}" for room in rooms for p in (pkg / room).glob("*.py")
               if p.stem != "__init__" and f"`{p.stem}`" not in rows[room]]
    assert not missing, missing
