"""Figures of `ringsuite analyse`'s modal identification (matplotlib, Agg; no pyplot state),
drawn from the live identification (the report draws stores only).

* :func:`plot_stability` — the stability diagram: poles of every model order against
  frequency, marked new / stable in frequency / stable, over |data|, selected modes marked.
* :func:`plot_fit` — |H1| (or the half-spectrum) of each response with the fitted modal
  model overlaid.
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ringsuite.analysis.modal_identification import (
    NEW,
    STABLE,
    STABLE_FREQUENCY,
    ModalIdentification,
)
from ringsuite.report.figures import save_figure


def _figure(size) -> Figure:
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def plot_stability(ident: ModalIdentification, path=None, *, title: str = "") -> Figure:
    """Stability diagram of ``ident`` (orders up, frequency across), |data| behind."""
    fig = _figure((8.0, 5.0))
    ax = fig.subplots()
    st = ident.stability
    styles = {NEW: ("o", "0.65", "new"), STABLE_FREQUENCY: ("+", "tab:blue", "stable f"),
              STABLE: ("x", "tab:red", "stable f, ζ")}
    for code, (marker, colour, label) in styles.items():
        fx = [f[s == code] for f, s in zip(st.frequencies_hz, st.status, strict=True)]
        oy = [np.full(f.size, o) for f, o in zip(fx, st.orders, strict=True)]
        if fx:
            kw = ({"facecolors": "none", "edgecolors": colour} if marker == "o"
                  else {"c": colour})
            ax.scatter(np.concatenate(fx), np.concatenate(oy), marker=marker, s=14,
                       label=label, linewidths=0.8, **kw)
    for m in ident.modes:
        ax.axvline(m.frequency_hz, color="k", lw=0.6, ls=":")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("model order")
    ax.set_xlim(ident.frequencies_hz[0], ident.frequencies_hz[-1])
    ax2 = ax.twinx()
    for name, d in ident.data.items():
        ax2.semilogy(ident.frequencies_hz, np.abs(d), lw=0.6, alpha=0.6, label=f"|{name}|")
    ax2.set_ylabel("|H1|" if ident.method == "lscf-h1" else "|half-spectrum|")
    ax.legend(loc="upper left", fontsize=8)
    ax2.legend(loc="upper right", fontsize=8)
    ax.set_title(title or f"stability diagram ({ident.method})")
    if path is not None:
        save_figure(fig, path, dpi=130)
    return fig


def plot_fit(ident: ModalIdentification, path=None, *, title: str = "") -> Figure:
    """|data| and |fitted model| of each response, modes marked; without an identified
    mode the measured spectra alone, the title saying so (the fit's lines are zero: they
    were legend entries for nothing drawn)."""
    names = list(ident.data)
    fig = _figure((8.0, 1.6 + 2.4 * len(names)))
    axes = np.atleast_1d(fig.subplots(len(names), 1, sharex=True))
    f = ident.frequencies_hz
    if not ident.modes and not title:
        title = "no mode identified: the measured spectra alone"
    for ax, name in zip(axes, names, strict=True):
        ax.semilogy(f, np.abs(ident.data[name]), lw=0.8, label="measured")
        if ident.modes:
            ax.semilogy(f, np.abs(ident.model[name]), lw=0.9, ls="--", label="fitted modes")
        if ident.modes and ident.method == "lscf-h1":
            ax.semilogy(f, np.abs(ident.fit[name]), lw=0.6, ls=":",
                        label="fitted modes + record transient / X")
        for m in ident.modes:
            ax.axvline(m.frequency_hz, color="k", lw=0.5, ls=":")
        ax.set_ylabel(f"|{'H1' if ident.method == 'lscf-h1' else 'S+'}| {name}")
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("frequency [Hz]")
    if title:
        axes[0].set_title(title)
    if path is not None:
        save_figure(fig, path, dpi=130)
    return fig
