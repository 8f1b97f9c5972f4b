"""The cells of the tables against the paper (:mod:`ringsuite.report.paper`,
:mod:`ringsuite.report.table5`) and what they read of a case.

A value to the digits its error bound determines (``—`` when missing), a percentage
difference 100·(ours − paper)/paper to the digits the bound of ours determines, the bound
of such a difference when both sides carry one, and a case's stored frequencies and mode
kinds.
"""

from __future__ import annotations

import math

import numpy as np

from ringsuite.report.numbers import to_error
from ringsuite.report.writer import percent_difference


def num(x: float | None, digits: int = 1, error: float = math.nan) -> str:
    """``x`` to ``digits`` decimals, fewer where its error bound asks (:func:`to_error`)."""
    return "—" if x is None or not math.isfinite(x) else to_error(x, error, digits)


def pct_cell(ours: float | None, paper: float | None, error: float) -> str:
    """100·(ours − paper)/paper to 0.1, fewer where the error bound of ``ours`` asks."""
    d = percent_difference(ours, paper) if ours is not None and paper is not None else math.nan
    return "—" if not math.isfinite(d) else to_error(d, 100 * error / abs(paper), 1, sign=True)


def bound(ours: float | None, e_ours: float, ref: float | None, e_ref: float) -> float:
    """The error bound of ``ours`` that, divided by ``ref``, bounds 100·(ours/ref − 1) [%]
    when both carry one: e_ours + |ours|·e_ref/|ref|."""
    if ours is None or ref is None:
        return math.nan
    return e_ours + abs(ours) * e_ref / abs(ref)


def freqs(case) -> np.ndarray:
    """The stored natural frequencies of ``case`` [Hz]."""
    return np.asarray(case.result.arrays["frequencies"].value)


def mode_kinds(case) -> list[str]:
    """The kind of each stored mode of ``case`` (its ``modes`` table; empty without one)."""
    t = case.result.tables.get("modes")
    if t is None:
        return []
    return [r["kind"] for r in t.rows()]
