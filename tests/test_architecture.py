"""The rooms import one way (docs/architecture.md): a room may import only rooms of a
lower rank. A new import against the flow fails here, naming the file."""

import ast

from tests.paths import REPO

#: Rank of each room; the top-level vocabulary is rank 0 (errors, which all raise, below it).
RANK = {"errors": -1, "units": 0, "materials": 0, "paper": 0,
        "section": 1, "free_shape": 1.5,  # the free shape: read by ring, reads section
        "ring": 2, "modal": 3, "beam": 4, "solid": 4,
        "bore": 4.5,  # the ring in its bore: builds the beam's K, before dynamics
        "dynamics": 5,
        "analysis": 6, "study": 7, "report": 8, "cli": 9}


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
