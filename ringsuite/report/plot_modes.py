"""Mode-shape figures like the paper's Figure 3, and one GIF per mode.

In-plane modes are drawn in plan view (the ring's centre line displaced
radially and tangentially, exaggerated); out-of-plane modes in developed
view (axial displacement w and the twist as R·φ along the arc). One drawing
(:func:`draw_mode`) serves the figure of several modes (:func:`mode_shape_figure`)
and the animation of one through a cycle (:func:`animate_mode`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ringsuite.modal.result import ModalResult
from ringsuite.report.figures import save_figure


def plot_mode_shapes(result: ModalResult, path: str | Path, radius: float, gap: float,
                     count: int = 6, title: str | None = None) -> Path:
    """Write a PNG with the first ``count`` elastic modes of ``result``, beam or solid alike.

    The shapes are the result's centroid line (:attr:`ModalResult.centroid_line`: u, v, w,
    φ at its stations); ``radius`` [m] and ``gap`` [m] place them on the ring.
    """
    s, shapes = centroid_shapes(result)
    fig = mode_shape_figure(s, shapes, result.frequencies_hz, result.kinds, radius, gap,
                            count=count,
                            title=title or f"{result.model}, {result.bc}, "
                            f"R = {radius * 1e3:.2f} mm, gap = {gap * 1e3:.2f} mm")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, out, dpi=110)


#: The drawn peak displacement of a mode, as a fraction of the radius R: each shape is
#: normalised to a peak centroid-line displacement (|u|, |v|, |w| or |R·φ|) of
#: :data:`PEAK_FRACTION` R, as ``write_vtu`` normalises it, and drawn
#: :data:`DEFORMATION` times enlarged.
PEAK_FRACTION = 0.01
DEFORMATION = 15


def mode_shape_figure(s: np.ndarray, shapes: np.ndarray, frequencies_hz, kinds, radius: float,
                      gap: float, count: int = 6, title: str = ""):
    """Figure of sampled mode shapes (k, 4, len(s)): u, v, w [m], φ [rad] along s [m].

    Works from stored arrays alone, so reports can redraw it without the model.
    """
    from matplotlib.figure import Figure

    count = min(count, shapes.shape[0])
    ncol = min(3, count)
    nrow = int(np.ceil(count / ncol))
    fig = Figure(figsize=(4.2 * ncol, 3.8 * nrow), layout="constrained")
    axes = np.atleast_2d(fig.subplots(nrow, ncol, squeeze=False))
    for i, ax in enumerate(axes.ravel()):
        if i >= count:
            ax.axis("off")
            continue
        draw_mode(ax, s, shapes[i], kinds[i], radius, gap)
        ax.set_title(f"mode {i + 1}: {frequencies_hz[i]:.1f} Hz ({kinds[i]})", fontsize=10)
    fig.suptitle(f"{title}; deformation ×{DEFORMATION}" if title
                 else f"deformation ×{DEFORMATION}", fontsize=11)
    return fig


def draw_mode(ax, s: np.ndarray, shape: np.ndarray, kind: str, radius: float, gap: float,
              phase: float = 1.0) -> None:
    """Draw one mode shape (4, len(s)) on ``ax``, in mm, ``phase`` × its amplitude.

    In-plane modes in plan view (the centroid line displaced radially by u and
    tangentially by v, the gap centred at the bottom, the end s = 0 marked), out-of-plane
    modes in developed view (w and R·φ along the arc). The shape is normalised to a peak
    of :data:`PEAK_FRACTION` R and drawn ×:data:`DEFORMATION`; the axes limits do not
    depend on ``phase``, so the frames of an animation share them.
    """
    R = radius
    u, v, w, phi = shape
    peak = max(np.abs(u).max(), np.abs(v).max(), np.abs(w).max(), np.abs(R * phi).max(),
               1e-300)
    gain = phase * DEFORMATION * PEAK_FRACTION * R / peak
    if kind == "in-plane":
        theta = s / R + gap / (2 * R) - np.pi / 2  # gap centred at the bottom
        er = np.stack([np.cos(theta), np.sin(theta)])
        et = np.stack([-np.sin(theta), np.cos(theta)])
        base = R * er
        moved = base + gain * (u * er + v * et)
        ax.plot(*base * 1e3, color="0.7", lw=1.0)
        ax.plot(*moved * 1e3, color="C0", lw=1.8)
        ax.plot(*base[:, [0]] * 1e3, "ks", ms=5)  # the end s = 0
        lim = 1e3 * R * (1 + 1.2 * DEFORMATION * PEAK_FRACTION)
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
    else:
        ax.axhline(0.0, color="0.7", lw=1.0)
        ax.plot(s * 1e3, gain * w * 1e3, color="C1", lw=1.8, label="w (axial)")
        ax.plot(s * 1e3, gain * R * phi * 1e3, color="C2", lw=1.2, ls="--",
                label="R·φ (twist)")
        lim = 1e3 * R * 1.2 * DEFORMATION * PEAK_FRACTION
        ax.set_ylim(-lim, lim)
        ax.set_xlabel("arc length s [mm]")
        ax.set_ylabel(f"displacement ×{DEFORMATION} [mm]")
        ax.legend(fontsize=8, loc="upper right")


def animate_mode(s: np.ndarray, shape: np.ndarray, frequency_hz: float, kind: str,
                 radius: float, gap: float, path: str | Path, *, index: int = 1,
                 frames: int = 20, fps: int = 10, title: str = "") -> Path:
    """Write one mode (4, len(s)) as a GIF of ``frames`` frames through one cycle.

    Frame k draws :func:`draw_mode` at phase cos(2πk / frames); the title states the
    frequency and the deformation scale. matplotlib.animation's PillowWriter (Pillow is a
    matplotlib dependency) grabs each frame once; the layout is fixed (no constrained
    layout per frame, half the drawing time).
    """
    from matplotlib.animation import PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    plan = kind == "in-plane"
    fig = Figure(figsize=(4.8, 4.8) if plan else (6.4, 3.4), dpi=90)
    FigureCanvasAgg(fig)
    fig.subplots_adjust(left=0.17 if plan else 0.12, right=0.96, bottom=0.12 if plan else 0.16,
                        top=0.9)
    ax = fig.subplots()
    out = Path(path)
    writer = PillowWriter(fps=fps)
    with writer.saving(fig, out, dpi=fig.dpi):
        for k in range(frames):
            ax.clear()
            draw_mode(ax, s, shape, kind, radius, gap, phase=np.cos(2 * np.pi * k / frames))
            ax.set_title(f"{title}mode {index}: {frequency_hz:.1f} Hz ({kind}), "
                         f"deformation ×{DEFORMATION}", fontsize=9)
            writer.grab_frame()
    return out


def centroid_shapes(result: ModalResult) -> tuple[np.ndarray, np.ndarray]:
    """``(s [m], shapes (k, 4, len(s)))``: u, v, w, φ of ``result``'s centroid line (the
    data every mode-shape figure and animation draws, beam or solid alike)."""
    line = result.centroid_line
    return line.s, np.stack([line.u, line.v, line.w, line.phi], axis=1)
