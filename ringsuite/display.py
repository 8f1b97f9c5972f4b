"""How results are shown to people: the one units and style helper of every figure and
report table.

SI inside, these units outside (lengths in mm, section properties in mm², mm⁴, mm⁶,
frequencies in Hz, moduli in GPa, line loads in N/mm, a stiffness per length in N/m²):
:func:`display_unit` and :func:`to_display` convert a value in an SI unit (as the stores
spell it, ``"m^4"``) to the unit a figure or table shows, :func:`quantity_label` writes
``"R (mm)"``. Figures share :data:`MODE_STYLE` and :data:`ARTEFACT_STYLE` (a response that is not
a mode is drawn grey dashed, never like a mode), :func:`artefact_label`,
:func:`legend_if_several` (a legend on every panel with more than one labelled line),
:func:`deformation_note` (the stated scale of every mode shape) and :func:`plain_log_ticks`
(1-2-5 ticks written as plain numbers, never ``6×10¹``).
"""

from __future__ import annotations

import math
from typing import Any

#: SI unit (as stores and docstrings spell it) -> (display unit, factor SI -> display).
DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    "m": ("mm", 1e3),
    "m^2": ("mm²", 1e6),
    "m^3": ("mm³", 1e9),
    "m^4": ("mm⁴", 1e12),
    "m^5": ("mm⁵", 1e15),
    "m^6": ("mm⁶", 1e18),
    "Pa": ("GPa", 1e-9),
    "m/s": ("mm/s", 1e3),
    "m/s^2": ("mm/s²", 1e3),
    "N/m": ("N/mm", 1e-3),
    "N/m^2": ("N/m²", 1.0),
    "1/m": ("1/mm", 1e-3),
    "kg/m^3": ("kg/m³", 1.0),
    "Hz": ("Hz", 1.0),
}

#: How a mode (a natural frequency, a response identified as one) is drawn.
MODE_STYLE: dict[str, Any] = {"color": "tab:red", "ls": ":", "lw": 0.8}
#: How a response that is not a mode (the end of the sweep, the record's edges) is drawn.
ARTEFACT_STYLE: dict[str, Any] = {"color": "0.6", "ls": "--", "lw": 1.3}

#: The response-frequency kinds (``analysis.response_frequencies.RESPONSE_KINDS``) that are
#: not modes, and what a legend calls them.
ARTEFACT_NAMES = {"end_of_sweep": "end-of-sweep response", "edge": "record-edge response",
                  "other": "unclassified response"}


def display_unit(si_unit: str | None) -> tuple[str, float]:
    """The unit a figure or table shows for ``si_unit`` and the factor to it.

    Parameters
    ----------
    si_unit : str or None
        An SI unit as stores spell it (``"m"``, ``"m^4"``, ``"Pa"``, ``"Hz"``, ...).

    Returns
    -------
    (str, float)
        The display unit and the factor (display value = factor · SI value); units not
        in :data:`DISPLAY_UNITS` are shown as they are (factor 1).
    """
    key = (si_unit or "").strip()
    return DISPLAY_UNITS.get(key, (key, 1.0))


def to_display(value: Any, si_unit: str | None) -> tuple[Any, str]:
    """``(value in the display unit, display unit)``; non-numbers are returned unchanged."""
    unit, factor = display_unit(si_unit)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value, unit
    return (value * factor if factor != 1.0 else value), unit


def quantity_label(name: str, si_unit: str | None) -> str:
    """``"name (display unit)"``, or ``name`` for a dimensionless quantity."""
    unit, _ = display_unit(si_unit)
    return f"{name} ({unit})" if unit not in ("", "1") else name


def artefact_label(kind: str) -> str:
    """The legend entry of a response of ``kind`` that is not a mode."""
    return f"{ARTEFACT_NAMES.get(kind, kind.replace('_', ' ') + ' response')} (not a mode)"


def is_mode(kind: str | None) -> bool:
    """Whether a response frequency of ``kind`` is drawn as a mode (no kind: a mode)."""
    return kind in (None, "", "mode")


def nice_scale(raw: float) -> float:
    """The largest 1-2-5 number not above ``raw`` (``raw`` > 0), e.g. 6.7 -> 5."""
    if not raw > 0 or not math.isfinite(raw):
        return 1.0
    e = 10.0 ** math.floor(math.log10(raw))
    return max(m * e for m in (1, 2, 5) if m * e <= raw * (1 + 1e-12))


def deformation_note(drawn_mm: float) -> str:
    """The stated scale of a mode shape drawn with its largest displacement ``drawn_mm``."""
    return f"normalised, max = {drawn_mm:g} mm"


def legend_if_several(ax: Any, **kwargs: Any) -> None:
    """A legend on ``ax`` (``kwargs`` to :meth:`~matplotlib.axes.Axes.legend`) when it has
    more than one labelled artist."""
    handles, labels = ax.get_legend_handles_labels()
    if len(handles) > 1:
        ax.legend(handles, labels, **kwargs)


def plain_log_ticks(axis: Any) -> None:
    """Log-axis ticks at 1, 2, 5 × 10ⁿ written as plain numbers (``60``, not ``6×10¹``)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


__all__ = ["ARTEFACT_STYLE", "DISPLAY_UNITS", "MODE_STYLE", "artefact_label",
           "deformation_note", "display_unit", "is_mode", "legend_if_several", "nice_scale",
           "plain_log_ticks", "quantity_label", "to_display"]
