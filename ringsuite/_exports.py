"""Flat re-exports of a room's public names, loaded on first use.

A room's ``__init__`` lists ``{name: module}``; :func:`lazy_exports` gives it the module
``__getattr__`` and ``__dir__`` (PEP 562) that import the owning module when a name is
first asked for, so ``from ringsuite.beam import build_model`` works while
``import ringsuite.beam.euler`` still loads the Euler module alone (and the study cache
keys, which follow static imports, do not grow).

A name that is also its module's name (``ringsuite.modal.mac``, the function of
``modal/mac.py``) would lose to the submodule: importing a submodule sets the package's
attribute of that name to the module, after which ``__getattr__`` is no longer asked. For
such names the package's module type keeps the exported object in that attribute when
the import system sets it, so ``from ringsuite.modal import mac`` is the function however
the submodule was first imported (``from ringsuite.modal.mac import ...`` still reads
the module; ``import ringsuite.modal.mac as m`` binds the function).
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Mapping


def lazy_exports(package: str, names: Mapping[str, str]
                 ) -> tuple[Callable[[str], object], Callable[[], list[str]], list[str]]:
    """``(__getattr__, __dir__, __all__)`` of ``package`` re-exporting ``names``.

    Parameters
    ----------
    package : str
        The package (its ``__name__``).
    names : dict[str, str]
        Public name -> submodule of ``package`` that defines it (``"model"``).
    """
    table = dict(names)
    _keep_exports_over_submodules(package, {n for n, sub in table.items() if n == sub})

    def __getattr__(name: str) -> object:
        if name in table:
            return getattr(importlib.import_module(f"{package}.{table[name]}"), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(set(table) | set(importlib.import_module(package).__dict__))

    return __getattr__, __dir__, sorted(table)


def _keep_exports_over_submodules(package: str, clashes: set[str]) -> None:
    """Make ``package``'s attributes in ``clashes`` hold the exported object, not the
    same-named submodule the import system assigns once that submodule has run."""
    if not clashes:
        return

    def __setattr__(self: types.ModuleType, attr: str, value: object) -> None:
        if (attr in clashes and isinstance(value, types.ModuleType)
                and value.__name__ == f"{package}.{attr}"):
            value = getattr(value, attr)
        types.ModuleType.__setattr__(self, attr, value)

    module = sys.modules[package]
    module.__class__ = type("RoomModule", (types.ModuleType,), {"__setattr__": __setattr__})
    for attr in clashes & set(vars(module)):  # a submodule imported before this call
        setattr(module, attr, vars(module)[attr])
