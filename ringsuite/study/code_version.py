"""Content hashes of the ringsuite sources, part of every case's cache key.

Two granularities:

* :func:`code_version` with no argument hashes every ``.py`` file of the
  package (recorded as provenance in each store);
* ``code_version("ringsuite.study.kinds.euler")`` hashes only that module and the
  ringsuite modules it imports, transitively (found statically with
  :mod:`ast`: ``import ringsuite.x``, ``from ringsuite.x import y``,
  ``from ringsuite import x``, ``from . import x`` — at any depth, including
  imports inside functions), plus ``ringsuite/__init__.py``. The runner keys a
  case on the version of its kind's module, so editing the 3D solid model does
  not invalidate the Euler beam's stored cases, while editing anything the
  Euler kind imports does. Imports spelled with :func:`importlib.import_module`
  are invisible to the scan: a kind that loads code that way must say so with
  its ``version`` string (see :func:`ringsuite.study.registry.register_case_kind`).

Modules that only present results (the CLI, progress output, the report) are
left out of both hashes (:data:`EXCLUDED`): editing them cannot change a
computed number, and must not force a recomputation.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import sys
from pathlib import Path

#: Paths (relative to the package directory, POSIX style) left out of the hashes:
#: presentation, and the list of kind modules (naming a module computes nothing).
EXCLUDED = ("report/", "cli/", "__main__.py", "study/progress.py", "study/kinds/__init__.py")

_ROOT = Path(__file__).resolve().parents[1]  # the ringsuite package directory
_PACKAGE = _ROOT.name


def _excluded(rel: str) -> bool:
    return any(rel == e or (e.endswith("/") and rel.startswith(e)) for e in EXCLUDED)


def _module_file(name: str, root: Path, package: str) -> Path | None:
    """File of dotted module ``name`` inside ``package`` at ``root``, if it exists."""
    if name != package and not name.startswith(package + "."):
        return None
    parts = name.split(".")[1:]
    base = root.joinpath(*parts) if parts else root
    for cand in (base.with_suffix(".py") if parts else None, base / "__init__.py"):
        if cand is not None and cand.is_file():
            return cand
    return None


def _module_name(path: Path, root: Path, package: str) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = [package, *rel.parts]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path, root: Path, package: str) -> set[Path]:
    """Package files imported anywhere in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    here = _module_name(path, root, package)
    is_pkg = path.name == "__init__.py"
    found: set[Path] = set()
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here.split(".")
                base = base if is_pkg else base[:-1]
                base = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            names = [mod] + [f"{mod}.{a.name}" for a in node.names]
        for n in names:
            parts = n.split(".")
            for i in range(1, len(parts) + 1):  # a.b.c imports a, a.b and a.b.c
                f = _module_file(".".join(parts[:i]), root, package)
                if f is not None:
                    found.add(f)
    return found


def module_closure(module: str, root: Path | None = None, package: str | None = None
                   ) -> list[Path]:
    """The package files ``module`` depends on (itself included, always), sorted.

    Parameters
    ----------
    module : str
        Dotted module name inside the package, e.g. ``"ringsuite.study.kinds.euler"``.
    root, package : optional
        Package directory and name (default: ringsuite itself; for tests).

    Raises
    ------
    ValueError
        If ``module`` is not a module of the package.
    """
    root = _ROOT if root is None else Path(root)
    package = root.name if package is None else package
    start = _module_file(module, root, package)
    if start is None:
        raise ValueError(f"{module!r} is not a module of package {package!r} at {root}")
    seen: set[Path] = set()
    stack = [start, root / "__init__.py"]
    while stack:
        f = stack.pop()
        if f in seen or not f.is_file():
            continue
        if f != start and _excluded(f.relative_to(root).as_posix()):
            continue  # presentation modules and what only they import do not count
        seen.add(f)
        stack.extend(_imports(f, root, package) - seen)
    return sorted(seen)


def _hash_files(files: list[Path], root: Path) -> str:
    h = hashlib.sha256()
    for path in sorted(files):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


@functools.cache
def code_version(module: str | None = None) -> str:
    """SHA-256 (hex, first 16 digits) of the package sources, cached per process.

    Parameters
    ----------
    module : str, optional
        Restrict the hash to this module's import closure (see the module
        docstring). A module outside the package (a kind registered by a test
        or a plugin) gets the whole-package hash combined with its own source.
    """
    if module is not None and _module_file(module, _ROOT, _PACKAGE) is not None:
        return _hash_files(module_closure(module), _ROOT)
    files = [p for p in _ROOT.rglob("*.py") if not _excluded(p.relative_to(_ROOT).as_posix())]
    digest = _hash_files(files, _ROOT)
    if module is None:
        return digest
    mod = sys.modules.get(module)
    source = getattr(mod, "__file__", None)
    extra = Path(source).read_bytes() if source and Path(source).is_file() else module.encode()
    return hashlib.sha256(digest.encode() + b"\0" + extra).hexdigest()[:16]
