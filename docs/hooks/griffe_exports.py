"""Griffe extension: the rooms' lazy re-exports, seen by the static API reference.

A room's ``__init__`` re-exports its public names through
:func:`ringsuite._exports.lazy_exports` (``EXPORTS = {name: submodule}``), and
``ringsuite/__init__.py`` forwards ``API_NAMES`` to :mod:`ringsuite.api` on first use.
Griffe reads the source without importing it, so it sees neither: this extension reads
those literals and adds each name as an alias of the object that defines it, and sets
the module's ``__all__``, so that ``::: ringsuite.beam`` renders
``ringsuite.beam.build_model`` (the name a user types) with the docs of
``ringsuite.beam.model.build_model``. Only literals are read; nothing is imported.
A name that is also its module's (``ringsuite.modal.mac``, the function of ``mac.py``)
is what ``lazy_exports`` makes it at run time, the function: its alias is made once the
package is loaded, pointing at the object itself (a path would lead back to the alias).
"""

from __future__ import annotations

import ast
from typing import Any

import griffe


def _assigned(node: ast.Module, name: str) -> ast.expr | None:
    """The expression assigned (plainly or annotated) to ``name`` at module level."""
    for stmt in node.body:
        targets = (stmt.targets if isinstance(stmt, ast.Assign)
                   else [stmt.target] if isinstance(stmt, ast.AnnAssign) else [])
        if any(isinstance(t, ast.Name) and t.id == name for t in targets):
            return stmt.value
    return None


def _names(node: ast.Module, expr: ast.expr | None) -> list[str]:
    """The strings of a list or tuple literal, ``*OTHER`` expanded from another literal."""
    out: list[str] = []
    for elt in getattr(expr, "elts", []):
        if isinstance(elt, ast.Starred) and isinstance(elt.value, ast.Name):
            out += _names(node, _assigned(node, elt.value.id))
        elif isinstance(elt, ast.Constant) and isinstance(elt.value, str):
            out.append(elt.value)
    return out


class LazyExports(griffe.Extension):
    """Aliases and ``__all__`` for the names in ``EXPORTS`` (a room) or ``API_NAMES``."""

    def __init__(self) -> None:
        super().__init__()
        self._same_named: list[tuple[griffe.Module, str]] = []

    def on_module_members(self, *, node: ast.AST | griffe.ObjectNode, mod: griffe.Module,
                          agent: griffe.Visitor | griffe.Inspector, **kwargs: Any) -> None:
        """Add the aliases once the module's own members are known."""
        if not isinstance(node, ast.Module) or not mod.path.startswith("ringsuite"):
            return
        exports = _assigned(node, "EXPORTS")
        if isinstance(exports, ast.Dict):
            table = ast.literal_eval(exports)
            targets = {n: f"{mod.path}.{sub}.{n}" for n, sub in table.items()}
            public = sorted(targets)
        elif mod.path == "ringsuite":
            targets = {n: f"ringsuite.api.{n}" for n in _names(node, _assigned(node, "API_NAMES"))}
            public = _names(node, _assigned(node, "__all__"))
        else:
            return
        for name, target in targets.items():
            if target.endswith(f".{name}.{name}"):
                self._same_named.append((mod, name))
            else:
                mod.set_member(name, griffe.Alias(name, target, parent=mod))
        mod.exports = public

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader,
                   **kwargs: Any) -> None:
        """Point the same-named exports at the objects, now that the submodules exist."""
        for mod, name in self._same_named:
            obj = mod.members[name].members[name]
            mod.set_member(name, griffe.Alias(name, obj, parent=mod))
