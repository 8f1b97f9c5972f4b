"""Mode-shape figures like the paper's Figure 3, and one GIF per mode.

In-plane modes are drawn in plan view (the ring's centre line displaced
radially and tangentially, normalised so that the largest displacement is drawn as a
stated length in mm); out-of-plane modes in developed view (axial displacement w and the
twist as R·φ along the arc, normalised to a largest value of 1 in the figure, to a stated
length in mm in the animation). Every panel has a legend and states its scale
(:func:`ringsuite.display.deformation_note`). One drawing (:func:`draw_mode`) serves the
figure of several modes (:func:`mode_shape_figure`) and the animation of one through a
cycle (:func:`animate_mode`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ringsuite.display import deformation_note, nice_scale
from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult
from ringsuite.modal.signs import canonical_modes, mode_sets
from ringsuite.report.figures import save_figure
from ringsuite.resources.files import written_whole

#: The animation's reference amplitude, as a fraction of the radius R: each shape is
#: normalised to a largest displacement of PEAK_FRACTION · R (the 1 % of R ``--vtu``
#: uses) and drawn DEFORMATION times enlarged ("deformation ×10"): the 1-2-5 factor
#: that keeps the drawn displacement within 15 % of R, as the figures' default.
PEAK_FRACTION = 0.01
DEFORMATION = 10


def plot_mode_shapes(result: ModalResult, path: str | Path, radius: float, gap: float,
                     count: int = 6, title: str | None = None, *,
                     max_drawn_mm: float | None = None) -> Path:
    """Write a PNG with the first ``count`` elastic modes of ``result``, beam or solid alike.

    The shapes are the result's centroid line (:attr:`ModalResult.centroid_line`: u, v, w,
    φ at its stations); ``radius`` [m] and ``gap`` [m] place them on the ring;
    ``max_drawn_mm`` as :func:`mode_shape_figure`.
    """
    s, shapes = centroid_shapes(result)
    fig = mode_shape_figure(s, shapes, result.frequencies_hz, result.kinds, radius, gap,
                            count=count, max_drawn_mm=max_drawn_mm,
                            title=title or f"{result.model}, {result.bc}, "
                            f"R = {radius * 1e3:.2f} mm, gap = {gap * 1e3:.2f} mm")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, out, dpi=110)


def centroid_shapes(result: ModalResult) -> tuple[np.ndarray, np.ndarray]:
    """``(s [m], shapes (k, 4, len(s)))``: u, v, w, φ of ``result``'s centroid line (the
    data every mode-shape figure and animation draws, beam or solid alike)."""
    line = result.centroid_line
    return line.s, np.stack([line.u, line.v, line.w, line.phi], axis=1)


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

    count = min(count, shapes.shape[0])
    shapes = oriented(shapes, frequencies_hz)
    ncol = min(3, count)
    nrow = int(np.ceil(count / ncol))
    fig = Figure(figsize=(4.2 * ncol, 3.8 * nrow), layout="constrained")
    axes = np.atleast_2d(fig.subplots(nrow, ncol, squeeze=False))
    if max_drawn_mm is not None and not (0 < max_drawn_mm < float("inf")):
        raise RingsuiteError(f"max_drawn_mm must be a positive length in mm, got {max_drawn_mm!r}")
    drawn = max_drawn_mm if max_drawn_mm is not None else nice_scale(0.15 * radius * 1e3)
    for i, ax in enumerate(axes.ravel()):
        if i >= count:
            ax.axis("off")
            continue
        draw_mode(ax, s, shapes[i], kinds[i], radius, gap, drawn)
        ax.set_title(f"mode {i + 1}: {frequencies_hz[i]:.1f} Hz ({kinds[i]})", fontsize=10)
    fig.suptitle((f"{title}\n" if title else "") + f"deformation: in-plane "
                 f"{deformation_note(drawn)} (largest displacement drawn), out-of-plane "
                 "normalised, max = 1", fontsize=10)
    return fig


def oriented(shapes: np.ndarray, frequencies_hz) -> np.ndarray:
    """Sampled shapes (k, ...) with each mode's sign, and each degenerate set's basis, fixed
    by the modes' own convention (:mod:`ringsuite.modal.signs`) on the samples drawn: a
    store whose shapes carry another sign (another solver path, an older store) draws the
    same figure."""
    k = shapes.shape[0]
    X = np.array(shapes, dtype=float).reshape(k, -1).T
    X = canonical_modes(X, mode_sets(np.asarray(frequencies_hz, dtype=float)[:k], 0))
    return X.T.reshape(shapes.shape)


def draw_mode(ax, s: np.ndarray, shape: np.ndarray, kind: str, radius: float, gap: float,
              drawn_mm: float, phase: float | None = None, gain: float = 1.0) -> None:
    """Draw one mode shape (4, len(s)) on ``ax``, its largest displacement as ``drawn_mm``.

    In-plane: plan view in mm (the centroid line displaced radially by u and tangentially
    by v, the gap centred at the bottom, the end s = 0 marked). Out-of-plane: w and R·φ
    along the arc, normalised to 1 (a figure, ``phase`` None) or drawn in mm
    (an animation frame). ``phase`` (in [−1, 1]) scales the shape for a frame and fixes the
    axes limits, so that the frames of one animation share them; ``gain`` is the frame's
    enlargement, said on its axis (an axis in mm of w and R·φ drawn ×10 read as ten times
    the displacement).
    """
    R = radius
    u, v, w, phi = shape
    theta = s / R + gap / (2 * R) - np.pi / 2  # gap centred at the bottom
    note = deformation_note(drawn_mm)
    c = 1.0 if phase is None else phase
    if kind == "in-plane":
        amp = c * 1e-3 * drawn_mm / max(np.hypot(u, v).max(), 1e-30)
        er = np.stack([np.cos(theta), np.sin(theta)])
        et = np.stack([-np.sin(theta), np.cos(theta)])
        base = R * er
        moved = base + amp * (u * er + v * et)
        ax.plot(*base * 1e3, color="0.7", lw=1.0, label="undeformed centre line")
        ax.plot(*moved * 1e3, color="C0", lw=1.8, label=f"mode shape ({note})")
        ax.plot(*base[:, [0]] * 1e3, "ks", ms=5, label="end s = 0")
        if phase is not None:
            lim = 1e3 * R + 1.2 * drawn_mm
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.legend(fontsize=7, loc="center")
        return
    scale = max(np.abs(w).max(), np.abs(R * phi).max(), 1e-30)
    to = c / scale if phase is None else c * drawn_mm / scale
    ax.axhline(0.0, color="0.7", lw=1.0)
    ax.plot(s * 1e3, w * to, color="C1", lw=1.8, label="w (axial)")
    ax.plot(s * 1e3, R * phi * to, color="C2", lw=1.2, ls="--", label="R·φ (twist)")
    ax.set_xlabel("arc length s [mm]")
    if phase is None:
        ax.set_ylabel("normalised, max = 1")
    else:
        ax.set_ylim(-1.2 * drawn_mm, 1.2 * drawn_mm)
        ax.set_ylabel("w, R·φ [mm]" if gain == 1.0 else f"w, R·φ × {gain:g} [mm]")
    ax.legend(fontsize=8, loc="upper right" if phase is not None else "best")


def animate_mode(s: np.ndarray, shape: np.ndarray, frequency_hz: float, kind: str,
                 radius: float, gap: float, path: str | Path, *, index: int = 1,
                 frames: int = 20, fps: int = 10) -> Path:
    """Write one mode (4, len(s)) as a GIF of ``frames`` frames through one cycle.

    The shape is normalised to a largest displacement of :data:`PEAK_FRACTION` · R and
    drawn :data:`DEFORMATION` times enlarged, both in the title; frame k draws
    :func:`draw_mode` at phase cos(2πk / frames). matplotlib.animation's PillowWriter
    (Pillow is a matplotlib dependency) grabs each frame once; the layout is fixed (no
    constrained layout per frame: half the drawing time).
    """
    from matplotlib.animation import PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    plan = kind == "in-plane"
    gain = DEFORMATION
    peak_mm = PEAK_FRACTION * radius * 1e3
    fig = Figure(figsize=(4.8, 4.8) if plan else (6.4, 3.4), dpi=90)
    FigureCanvasAgg(fig)
    fig.subplots_adjust(left=0.17 if plan else 0.12, right=0.96,
                        bottom=0.12 if plan else 0.16, top=0.88)
    ax = fig.subplots()
    out = Path(path)
    writer = PillowWriter(fps=fps)
    with written_whole(out) as tmp, writer.saving(fig, tmp, dpi=fig.dpi):
        for k in range(frames):
            ax.clear()
            draw_mode(ax, s, shape, kind, radius, gap, gain * peak_mm,
                      phase=float(np.cos(2 * np.pi * k / frames)), gain=gain)
            ax.set_title(f"mode {index}: {frequency_hz:.1f} Hz ({kind})\n"
                         f"deformation ×{gain:g} (largest displacement {peak_mm:.3g} mm)",
                         fontsize=9)
            writer.grab_frame()
    return out
