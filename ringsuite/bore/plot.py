"""Figures of an installed ring: polar plots of the line load (N/mm) and of the light gap
(µm, the unit a light gap is measured in). They return matplotlib Figures; the CLI saves
them (``cli/plots.py``)."""

from __future__ import annotations

import math

import numpy as np

from ringsuite.display import display_unit


def _polar(theta: np.ndarray, values: np.ndarray, label: str, title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="polar")
    ax.plot(theta, values, lw=1.5)
    ax.fill_between(theta, 0.0, values, alpha=0.2)
    ax.set_theta_zero_location("E")
    ax.set_title(f"{title}\n{label} (angle from the gap's centre)", fontsize=10)
    return fig


def line_load_figure(result, title: str = ""):
    """q(θ) around the ring (N/mm), the tip forces in the title."""
    f = result.tip_forces
    unit, factor = display_unit("N/m")
    return _polar(result.angle, factor * np.asarray(result.line_load), f"line load q [{unit}]",
                  f"{title} tip forces {f[0]:.3g}, {f[1]:.3g} N".strip())


def gap_figure(result, title: str = ""):
    """The light gap [µm] (clearance where positive) around the ring."""
    g = np.maximum(result.gap, 0.0) * 1e6
    lit = ", ".join(f"{math.degrees(a):.1f}..{math.degrees(b):.1f}°"
                    for a, b, _ in result.light_gaps) or "none"
    return _polar(result.angle, g, "light gap [µm]",
                  f"{title} light: {lit}, largest {result.largest_gap * 1e6:.3g} µm".strip())
