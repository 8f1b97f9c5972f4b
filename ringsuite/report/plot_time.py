"""Figures of the time-domain analysis (matplotlib, Agg; no pyplot state).

* :func:`plot_scalogram` — a scalogram like the paper's Figures 7, 9 and 10: time on the
  bottom axis, the excitation's instantaneous frequency on a secondary top axis and as a
  labelled line, frequency (log) up, |W| colour-coded, the cone of influence hatched,
  extracted response frequencies marked (modes red dotted, a response that is not a mode,
  such as the end of the sweep, grey dashed and labelled so). :func:`draw_scalogram` draws
  one on a given axes (the report's side-by-side panels); every scalogram figure (report,
  ``analyse --plot``) goes through it.
* :func:`plot_frf` — |H1| and coherence of one or more responses.
* :func:`plot_time_history` — records against time.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from ringsuite.display import (
    ARTEFACT_STYLE,
    MODE_STYLE,
    artefact_label,
    display_unit,
    is_mode,
    legend_if_several,
    plain_log_ticks,
)
from ringsuite.errors import RingsuiteError
from ringsuite.report.figures import plot_envelope, save_figure
from ringsuite.report.numbers import snapped

#: Colour levels of a scalogram's |W| (viridis in this many steps over its range, 3 decades
#: by default: a level is 1/10.7 decade, 24 % in |W|). A cell's colour flips between machines
#: with a probability of its spread over a level's width: measured on the 10 s sweep, the
#: expected flips outside the cone of influence were 0.34 + 0.10 (axial, radial) at 256
#: levels, 0.04 + 0.01 at 32 (docs/reproducibility.md).
SCALOGRAM_LEVELS = 32


def _interp(x, xp, fp):
    """np.interp with linear extrapolation beyond both ends (for secondary axes)."""
    x = np.asarray(x, dtype=float)
    y = np.interp(x, xp, fp)
    lo, hi = x < xp[0], x > xp[-1]
    y[lo] = fp[0] + (x[lo] - xp[0]) * (fp[1] - fp[0]) / (xp[1] - xp[0])
    y[hi] = fp[-1] + (x[hi] - xp[-1]) * (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])
    return y


def _figure(size=(8.0, 4.5)) -> Figure:
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path) -> Figure:
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        save_figure(fig, path, dpi=120)
    return fig


def plot_scalogram(sc, path=None, *, title: str = "", excitation_frequency=None,
                   peaks=None, unit: str = "m", color_scale: str = "log",
                   dynamic_range: float = 1e3, cone=None,
                   duration: float | None = None) -> Figure:
    """Scalogram figure (one panel; :func:`draw_scalogram` on a new figure).

    Parameters
    ----------
    sc : Scalogram
        Or any object with ``t``, ``frequencies_hz``, ``magnitude`` (a stored scalogram);
        its ``cone_of_influence(n_sigma)`` (a live one) or ``cone`` and ``duration`` (a
        stored one) give the cone of influence when it has them.
    path : str or Path, optional
        Write a PNG here.
    title : str
    excitation_frequency : callable or (t, f) arrays, optional
        Instantaneous excitation frequency (Hz) against time (s), drawn as a labelled
        line and on a secondary top axis (must increase with time), e.g.
        ``sweep.instantaneous_frequency``.
    peaks : sequence, optional
        Objects with ``frequency_hz`` (and optionally ``direction`` and ``kind``, a
        response-frequency kind: those not ``mode`` are drawn as artefacts) to mark.
    unit : str
        SI unit of |W| (``m``: shown in mm, :func:`ringsuite.display.display_unit`).
    color_scale : {"log", "linear"}
        Colour scale of |W|; ``log`` spans ``dynamic_range`` below the maximum.
    cone : (ndarray, ndarray), optional
        The cone's edges (t_start, t_end) per row [s] (3 σ_t,
        :func:`ringsuite.analysis.wavelet.cone_of_influence`) when ``sc`` does not carry
        them; without a cone and ``duration`` [s] the cone is not drawn.
    """
    fig = _figure()
    ax = fig.add_subplot()
    shown, factor = display_unit(unit)
    mesh = draw_scalogram(ax, sc, title=title, excitation_frequency=excitation_frequency,
                          peaks=peaks, color_scale=color_scale, dynamic_range=dynamic_range,
                          cone=cone, duration=duration, scale=factor)
    fig.colorbar(mesh, ax=ax, label=f"|W| [{shown}]")
    return _save(fig, path)


def draw_scalogram(ax, sc, *, title: str = "", excitation_frequency=None, peaks=None,
                   color_scale: str = "log", dynamic_range: float = 1e3,
                   cone=None, duration: float | None = None,
                   vmax: float | None = None, secondary_axis: bool = True,
                   cone_sigmas: float = 3.0, scale: float = 1.0):
    """Draw a scalogram on ``ax``: |W| colour map (log frequency), the cone of influence
    hatched (within ``cone_sigmas`` σ_t of the record ends: ``sc.cone_of_influence`` of a
    live :class:`~ringsuite.analysis.wavelet.Scalogram`, or the ``cone`` a stored one
    carries, computed at 3 σ_t by the kind), the instantaneous excitation frequency as a
    labelled dashed line (and a top axis when ``secondary_axis``), peaks marked. Arguments
    as :func:`plot_scalogram`; ``vmax`` fixes the colour scale's top (to compare panels),
    in the unit of ``sc.magnitude``; ``scale`` multiplies |W| (and ``vmax``) for display
    (1e3: metres shown in mm). Returns the colour mesh.
    """
    if color_scale not in ("log", "linear"):
        raise RingsuiteError(f"color_scale must be 'log' or 'linear', got {color_scale!r}")
    duration = getattr(sc, "duration", None) if duration is None else duration
    if cone is None and callable(getattr(sc, "cone_of_influence", None)):
        cone = sc.cone_of_influence(cone_sigmas)
    elif cone is None:
        cone = getattr(sc, "cone", None)
    if duration is None:
        cone = None
    magnitude = scale * np.asarray(sc.magnitude, dtype=float)
    top = scale * float(vmax if vmax is not None else np.max(sc.magnitude)) or 1.0
    if cone is not None:    # not determined there (edge effects, a long run's last bits)
        magnitude = np.ma.masked_array(magnitude, _in_cone(sc.t, cone))
    norm = LogNorm(vmin=top / dynamic_range, vmax=top) if color_scale == "log" else None
    mesh = ax.pcolormesh(sc.t, sc.frequencies_hz, np.ma.maximum(magnitude, top / dynamic_range
                                                                if norm else 0.0),
                         shading="auto", cmap=colormaps["viridis"].resampled(SCALOGRAM_LEVELS),
                         rasterized=True, norm=norm,
                         vmax=None if norm else top)
    ax.set_yscale("log")
    plain_log_ticks(ax.yaxis)               # 1, 2, 5, 10, 20 Hz: not 10⁰, 10¹
    ax.set_xlabel("time [s]")
    ax.set_ylabel("frequency [Hz]")
    if title:
        ax.set_title(title)
    f = np.asarray(sc.frequencies_hz, dtype=float)
    ax.set_ylim(f[0], f[-1])
    if cone is not None:
        t_start, t_end = cone
        kw = dict(facecolor="0.85", edgecolor="0.55", hatch="//", lw=0.0)
        ax.fill_betweenx(f, 0.0, t_start, gid="cone-start",
                         label=f"cone of influence ({cone_sigmas:g} σ_t), not drawn", **kw)
        ax.fill_betweenx(f, t_end, duration, gid="cone-end", **kw)
        ax.set_xlim(0.0, duration)
    if excitation_frequency is not None:
        if callable(excitation_frequency):
            tt = np.linspace(sc.t[0], sc.t[-1], 512)
            ff = np.asarray(excitation_frequency(tt), dtype=float)
        else:
            tt, ff = (np.asarray(v, dtype=float) for v in excitation_frequency)
        ax.plot(tt, ff, color="w", lw=0.8, ls="--", alpha=0.8, gid="excitation",
                label="excitation frequency f(t)")
        if secondary_axis and np.all(np.diff(ff) > 0):
            sec = ax.secondary_xaxis(
                "top", functions=(lambda t: _interp(t, tt, ff), lambda f: _interp(f, ff, tt)))
            sec.set_xlabel("excitation frequency [Hz]")
        ax.set_ylim(f[0], f[-1])
    _mark_peaks(ax, sc, peaks or [])
    if ax.get_legend_handles_labels()[0]:
        leg = ax.legend(loc="upper left", fontsize=7, framealpha=0.3, labelcolor="w")
        leg.get_frame().set_facecolor("k")
    return mesh


def _in_cone(t, cone) -> np.ndarray:
    """(frequencies, times) boolean: the scalogram's cells within the cone of influence
    ``cone`` = (t_start, t_end) per frequency row [s] of times ``t`` [s], compared at 10
    significant digits (an edge on a cell's time goes one way everywhere)."""
    t = snapped(np.asarray(t, dtype=float))[None, :]
    t_start, t_end = (snapped(np.asarray(c, dtype=float))[:, None] for c in cone)
    return (t < t_start) | (t > t_end)


def _mark_peaks(ax, sc, peaks) -> None:
    """Mark response frequencies on a scalogram: modes red dotted, a response that is not
    a mode (its ``kind``: end of sweep, record edge, other) grey dashed, each legend
    entry once. A response without a kind (``analyse`` of a record: no model to classify
    it against) is drawn like a mode but called "not classified", not a mode."""
    seen: set[str] = set()
    for p in peaks:
        kind = getattr(p, "kind", None)
        mode = is_mode(kind)
        entry = ("response frequency (not classified)" if kind is None
                 else "response frequency (mode)" if mode else artefact_label(kind))
        ax.axhline(p.frequency_hz, gid="mode" if mode else "artefact",
                   label=None if entry in seen else entry,
                   **(MODE_STYLE if mode else ARTEFACT_STYLE))
        seen.add(entry)
        label = f"{p.frequency_hz:.1f} Hz"
        if getattr(p, "direction", None):
            label += f" ({p.direction})"
        if not mode:
            label += ", not a mode"
        # inside the axes (hanging below a line near the top), on a dark box over the lines
        below = _near_top(ax, p.frequency_hz)
        ax.annotate(label, (sc.t[-1], p.frequency_hz), xytext=(-4, -2 if below else 2),
                    textcoords="offset points", ha="right", va="top" if below else "baseline",
                    color="w" if mode else "0.8", fontsize=7,
                    bbox={"boxstyle": "square,pad=0.1", "fc": "k", "alpha": 0.45, "lw": 0})


def _near_top(ax, f: float, fraction: float = 0.94) -> bool:
    """Whether ``f`` lies in the top (1 − ``fraction``) of ``ax``'s log frequency axis."""
    lo, hi = ax.get_ylim()
    return math.log(f / lo) > fraction * math.log(hi / lo) if 0 < lo < hi and f > 0 else False


def plot_frf(frfs: Mapping, path=None, *, band=None, peaks: Mapping | None = None,
             title: str = "") -> Figure:
    """|H1| (log) and coherence of each response against the excitation, within ``band``
    (Hz) when given; its ``peaks`` (per response) in that range marked ▼ (one legend
    entry), a peak outside the drawn curve left out. The title says what H1 is unless
    ``title`` says otherwise."""
    if not frfs:
        raise RingsuiteError("no FRF to plot")
    fig = _figure((8.0, 5.0))
    ax, axc = fig.subplots(2, 1, sharex=True, height_ratios=[3, 1])
    marked = False
    for name, frf in frfs.items():
        sel = np.ones(frf.frequencies_hz.size, dtype=bool)
        if band is not None:
            sel = (frf.frequencies_hz >= band[0]) & (frf.frequencies_hz <= band[1])
        ax.semilogy(frf.frequencies_hz[sel], np.abs(frf.h1[sel]), label=f"|H1| {name}",
                    lw=0.9)
        axc.plot(frf.frequencies_hz[sel], frf.coherence[sel], lw=0.8, label=name)
        lo, hi = (frf.frequencies_hz[sel].min(), frf.frequencies_hz[sel].max()) if sel.any() \
            else (np.inf, -np.inf)
        for p in (peaks or {}).get(name, []):
            if lo <= p.frequency_hz <= hi:
                ax.plot(p.frequency_hz, p.magnitude, "kv", ms=4,
                        label=None if marked else "H1 peak")
                marked = True
    ax.set_ylabel("|H1| (response / excitation)")
    ax.legend(fontsize=8)
    axc.set_ylabel("γ²")
    axc.set_ylim(0, 1.05)
    legend_if_several(axc, fontsize=7)
    axc.set_xlabel("frequency [Hz]")
    ax.set_title(title or "H1 = S_xy / S_xx (Welch) of each response against the excitation",
                 fontsize=10)
    return _save(fig, path)


def plot_time_history(t, signals: Mapping[str, np.ndarray], path=None, *, unit: str = "m",
                      title: str = "",
                      secondary: Callable | None = None) -> Figure:
    """Records against time (one panel per signal), all in one unit: ``unit`` is their SI
    unit, shown in its display unit (metres in mm, :func:`ringsuite.display.display_unit`)."""
    if not signals:
        raise RingsuiteError("no signals to plot")
    shown, factor = display_unit(unit)
    fig = _figure((8.0, 1.8 + 1.4 * len(signals)))
    axes = np.atleast_1d(fig.subplots(len(signals), 1, sharex=True))
    for ax, (name, x) in zip(axes, signals.items(), strict=True):
        plot_envelope(ax, t, factor * np.asarray(x, dtype=float), lw=0.4)
        ax.set_ylabel(f"{name} [{shown}]")
    axes[-1].set_xlabel("time [s]")
    if secondary is not None:
        tt = np.linspace(t[0], t[-1], 512)
        ff = np.asarray(secondary(tt), dtype=float)
        if np.all(np.diff(ff) > 0):
            sec = axes[0].secondary_xaxis(
                "top", functions=(lambda s: _interp(s, tt, ff), lambda f: _interp(f, ff, tt)))
            sec.set_xlabel("excitation frequency [Hz]")
    if title:
        axes[0].set_title(title)
    return _save(fig, path)
