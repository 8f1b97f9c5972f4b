"""Mode-shape figures like the paper's Figure 3.

In-plane modes are drawn in plan view (the ring's centre line displaced
radially and tangentially, normalised so that the largest displacement is drawn as a
stated length in mm); out-of-plane modes in developed view (axial displacement w and the
twist as R·φ along the arc, normalised to a largest value of 1). Every panel has a
legend and states its scale (:func:`ringsuite.display.deformation_note`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ringsuite.display import deformation_note, nice_scale
from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult
from ringsuite.report.figures import save_figure


def plot_mode_shapes(result: ModalResult, path: str | Path, radius: float, gap: float,
                     count: int = 6, title: str | None = None, *,
                     max_drawn_mm: float | None = None) -> Path:
    """Write a PNG with the first ``count`` elastic modes of ``result``, beam or solid alike.

    The shapes are the result's centroid line (:attr:`ModalResult.centroid_line`: u, v, w,
    φ at its stations); ``radius`` [m] and ``gap`` [m] place them on the ring;
    ``max_drawn_mm`` as :func:`mode_shape_figure`.
    """
    line = result.centroid_line
    shapes = np.stack([line.u, line.v, line.w, line.phi], axis=1)
    fig = mode_shape_figure(line.s, shapes, result.frequencies_hz, result.kinds, radius, gap,
                            count=count, max_drawn_mm=max_drawn_mm,
                            title=title or f"{result.model}, {result.bc}, "
                            f"R = {radius * 1e3:.2f} mm, gap = {gap * 1e3:.2f} mm")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, out, dpi=110)


def mode_shape_figure(s: np.ndarray, shapes: np.ndarray, frequencies_hz, kinds, radius: float,
                      gap: float, count: int = 6, title: str = "", *,
                      max_drawn_mm: float | None = None):
    """Figure of sampled mode shapes (k, 4, len(s)): u, v, w [m], φ [rad] along s [m].

    Works from stored arrays alone, so reports can redraw it without the model. An
    in-plane shape is normalised so that its largest displacement is drawn as
    ``max_drawn_mm`` [mm] (default: the 1-2-5 length nearest below 15 % of R), an
    out-of-plane one to a largest value of 1; each panel's legend and the title say so.
    """
    from matplotlib.figure import Figure

    R = radius
    count = min(count, shapes.shape[0])
    ncol = min(3, count)
    nrow = int(np.ceil(count / ncol))
    fig = Figure(figsize=(4.2 * ncol, 3.8 * nrow), layout="constrained")
    axes = np.atleast_2d(fig.subplots(nrow, ncol, squeeze=False))
    theta = s / R + gap / (2 * R) - np.pi / 2  # gap centred at the bottom
    if max_drawn_mm is not None and not (0 < max_drawn_mm < float("inf")):
        raise RingsuiteError(f"max_drawn_mm must be a positive length in mm, got {max_drawn_mm!r}")
    drawn = max_drawn_mm if max_drawn_mm is not None else nice_scale(0.15 * R * 1e3)
    note = deformation_note(drawn)
    for i, ax in enumerate(axes.ravel()):
        if i >= count:
            ax.axis("off")
            continue
        u, v, w, phi = shapes[i]
        f, kind = frequencies_hz[i], kinds[i]
        if kind == "in-plane":
            amp = 1e-3 * drawn / max(np.hypot(u, v).max(), 1e-30)
            er = np.stack([np.cos(theta), np.sin(theta)])
            et = np.stack([-np.sin(theta), np.cos(theta)])
            base = R * er
            moved = base + amp * (u * er + v * et)
            ax.plot(*base * 1e3, color="0.7", lw=1.0, label="undeformed centre line")
            ax.plot(*moved * 1e3, color="C0", lw=1.8, label=f"mode shape ({note})")
            ax.plot(*base[:, [0]] * 1e3, "ks", ms=5, label="end s = 0")
            ax.set_aspect("equal")
            ax.set_xlabel("x [mm]")
            ax.set_ylabel("y [mm]")
            ax.legend(fontsize=7, loc="center")
        else:
            scale = max(np.abs(w).max(), np.abs(R * phi).max(), 1e-30)
            ax.axhline(0.0, color="0.7", lw=1.0)
            ax.plot(s * 1e3, w / scale, color="C1", lw=1.8, label="w (axial)")
            ax.plot(s * 1e3, R * phi / scale, color="C2", lw=1.2, ls="--", label="R·φ (twist)")
            ax.set_xlabel("arc length s [mm]")
            ax.set_ylabel("normalised, max = 1")
            ax.legend(fontsize=8, loc="best")
        ax.set_title(f"mode {i + 1}: {f:.1f} Hz ({kind})", fontsize=10)
    fig.suptitle((f"{title}\n" if title else "") + f"deformation: in-plane {note} "
                 "(largest displacement drawn), out-of-plane normalised, max = 1", fontsize=10)
    return fig
