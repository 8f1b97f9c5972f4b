"""Figures of a free shape: beside today's circle with a gap of the same length and
turning (radial difference exaggerated, the scale in the title) and the installed pattern
(polar). They return matplotlib Figures;
the CLI saves them (``cli/plots.py``)."""

from __future__ import annotations

import math

import numpy as np

from ringsuite.display import display_unit, nice_scale
from ringsuite.free_shape.shape import FreeShape


def _scale(diff: float, radius: float) -> float:
    """A 1-2-5 magnification (at least 1) that shows the largest radial difference as
    ~15 % of R."""
    return 1.0 if diff <= 0 else max(1.0, nice_scale(0.15 * radius / diff))


def free_shape_figure(shape: FreeShape, bore: float, outer: float, title: str = ""):
    """The free running face beside today's ring of the same length and turning (the
    circle with a gap of :attr:`FreeShape.equivalent_radius`), the radial difference
    about the origin (the shape's frame) magnified by a factor stated in the title."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = np.linspace(0.0, shape.length, 1441)
    face = shape.offset_points(s, outer)
    r, psi = np.hypot(face[:, 0], face[:, 1]), np.arctan2(face[:, 1], face[:, 0]) % (2 * math.pi)
    Rc = shape.equivalent_radius + outer
    k = _scale(float(np.abs(r - Rc).max()), Rc)
    half = shape.equivalent_gap / (2 * shape.equivalent_radius)
    t = np.linspace(half, 2 * math.pi - half, 721)
    mm = 1e3
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(Rc * np.cos(t) * mm, Rc * np.sin(t) * mm, "--", color="0.5",
            label=f"circle with a gap, R = {shape.equivalent_radius * mm:.4g} mm, "
                  f"gap {shape.equivalent_gap * mm:.3g} mm")
    shown = Rc + k * (r - Rc)
    ax.plot(shown * np.cos(psi) * mm, shown * np.sin(psi) * mm, "-", color="tab:blue", lw=1.5,
            label=f"free running face, free gap {shape.gap(outer) * mm:.4g} mm")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (gap on +x)")
    ax.set_ylabel("y [mm]")
    ax.set_title((title + ", " if title else "") + f"bore {bore * mm:.4g} mm\n"
                 f"running faces; radial difference from the circle magnified {k:g}x")
    ax.legend(loc="center", fontsize=7)
    fig.tight_layout()
    return fig


def pattern_figure(theta: np.ndarray, line_load: np.ndarray, title: str = ""):
    """The installed line load q(θ) (``line_load`` in N/m, drawn in N/mm) in polar form,
    θ from the gap (on +x)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    unit, factor = display_unit("N/m")
    q = factor * np.asarray(line_load)
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="polar")
    ax.plot(theta, q, "-", color="tab:red", lw=1.5)
    ax.fill_between(theta, 0, q, color="tab:red", alpha=0.15)
    ax.set_rlim(0, 1.1 * float(np.max(q)))
    ax.set_title((title + "\n" if title else "") + f"installed line load q(θ) [{unit}], "
                 "θ from the gap")
    fig.tight_layout()
    return fig
