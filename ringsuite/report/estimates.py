"""The error estimates a store holds beside its values, read for the renderers.

A case kind stores the bound on a value's discretisation error next to it (``frequencies``
and ``frequency_error`` [Hz], the same length); a renderer prints the value to the digits
that bound determines (:mod:`ringsuite.report.numbers`). A store written before a kind kept
its bound has none: :func:`stored_error` then gives NaN, which prints the table's own
digits (docs/reproducibility.md, "What the report's digits mean").
"""

from __future__ import annotations

import numpy as np

__all__ = ["stored_error"]


def stored_error(case, name: str = "frequency_error", size: int | None = None) -> np.ndarray:
    """The case's stored error bound ``name`` (an array; NaN where it has none).

    Parameters
    ----------
    case : StoredCase
        A case of a store.
    name : str
        The array of the bound.
    size : int, optional
        The length wanted (default the ``frequencies`` array's): padded with NaN.
    """
    arrays = case.result.arrays
    if size is None:
        size = len(arrays["frequencies"].value) if "frequencies" in arrays else 0
    out = np.full(size, np.nan)
    if name in arrays:
        e = np.asarray(arrays[name].value, float).ravel()[:size]
        out[:e.size] = e
    return out
