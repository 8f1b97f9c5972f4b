"""Figures of a free shape: beside the closed circle (radial difference exaggerated, the
scale in the title) and the installed pattern (polar). They return matplotlib Figures;
the CLI saves them (``cli/plots.py``)."""

from __future__ import annotations

import math

import numpy as np

from ringsuite.free_shape.shape import FreeShape


def _scale(diff: float, radius: float) -> float:
    """A 1-2-5 magnification that shows the largest radial difference as ~15 % of R."""
    if diff <= 0:
        return 1.0
    raw = 0.15 * radius / diff
    e = 10.0 ** math.floor(math.log10(raw))
    return max(1.0, max(m * e for m in (1, 2, 5) if m * e <= raw))


def free_shape_figure(shape: FreeShape, bore: float, outer: float, title: str = ""):
    """The running face of the free ring beside the bore circle (radius D/2), the radial
    difference about the origin (the shape's frame) magnified by a stated factor."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = np.linspace(0.0, shape.length, 1441)
    face = shape.offset_points(s, outer)
    r, psi = np.hypot(face[:, 0], face[:, 1]), np.arctan2(face[:, 1], face[:, 0])
    Rb = 0.5 * bore
    k = _scale(float(np.abs(r - Rb).max()), Rb)
    shown = Rb + k * (r - Rb)
    t = np.linspace(0, 2 * math.pi, 721)
    mm = 1e3
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(Rb * np.cos(t) * mm, Rb * np.sin(t) * mm, "--", color="0.5",
            label=f"bore, D = {bore * mm:.4g} mm")
    ax.plot(shown * np.cos(psi) * mm, shown * np.sin(psi) * mm, "-", color="tab:blue",
            lw=1.5, label="free running face")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (gap on +x)")
    ax.set_ylabel("y [mm]")
    ax.set_title((title + "\n" if title else "")
                 + f"radial difference from the bore magnified {k:g}x")
    ax.legend(loc="center", fontsize=8)
    fig.tight_layout()
    return fig


def pattern_figure(theta: np.ndarray, line_load: np.ndarray, title: str = ""):
    """The installed line load q(θ) [N/m] in polar form, θ from the gap (on +x)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="polar")
    ax.plot(theta, line_load, "-", color="tab:red", lw=1.5)
    ax.fill_between(theta, 0, line_load, color="tab:red", alpha=0.15)
    ax.set_rlim(0, 1.1 * float(np.max(line_load)))
    ax.set_title((title + "\n" if title else "") + "installed line load q(θ) [N/m], "
                 "θ from the gap")
    fig.tight_layout()
    return fig
