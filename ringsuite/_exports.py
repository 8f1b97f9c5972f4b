"""Flat re-exports of a room's public names, loaded on first use.

A room's ``__init__`` lists ``{name: module}``; :func:`lazy_exports` gives it the module
``__getattr__`` and ``__dir__`` (PEP 562) that import the owning module when a name is
first asked for, so ``from ringsuite.beam import build_model`` works while
``import ringsuite.beam.euler`` still loads the Euler module alone (and the study cache
keys, which follow static imports, do not grow).
"""

from __future__ import annotations

import importlib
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

    def __getattr__(name: str) -> object:
        if name in table:
            return getattr(importlib.import_module(f"{package}.{table[name]}"), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(set(table) | set(importlib.import_module(package).__dict__))

    return __getattr__, __dir__, sorted(table)
