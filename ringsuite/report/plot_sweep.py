"""Figures of a stored ``ring_sweep`` case: scalograms (Figures 9/10), excitation
(Figure 8), H1 — drawn from the stored arrays alone. Displacements in mm, frequencies in
Hz; a response frequency that is not a mode (the end of the sweep) is drawn as such
(:mod:`ringsuite.display`)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ringsuite.display import MODE_STYLE, display_unit
from ringsuite.report.figures import plot_envelope
from ringsuite.report.numbers import snapped
from ringsuite.report.plot_time import plot_scalogram, plot_time_history


def sweep_figures(result) -> dict:
    """``{stem: Figure}`` for a ``ring_sweep`` :class:`~ringsuite.study.case_result.CaseResult`."""
    a = {k: v.value for k, v in result.arrays.items()}
    table = result.tables["response_frequencies"]
    peaks = [SimpleNamespace(frequency_hz=r["frequency"], direction=r["direction"],
                             kind=r.get("kind")) for r in table.rows()]
    f_inst = stored_excitation_frequency(result)
    figs = {}
    quiet = round_off_directions(a)
    for name, label in (("axial", "out-of-plane (axial)"), ("radial", "in-plane (radial)")):
        key = f"scalogram_{name}"
        if key not in a:
            continue
        if name in quiet:       # a colour scale stretched over round-off looks like content
            figs[f"scalogram-{name}"] = _round_off_figure(a, name, label)
            continue
        mine = [p for p in peaks if p.direction == name]
        figs[f"scalogram-{name}"] = plot_scalogram(
            stored_scalogram(result, name),
            title=f"free-end {label} response, relative to the clamp",
            excitation_frequency=f_inst, peaks=mine)
    if "h1_f" in a:
        figs["h1"] = _h1_figure(a, quiet)
    figs["excitation"] = plot_time_history(
        a["t"], {"clamp z_f": a["excitation"], "free end w": a["axial"],
                 "free end u": a["radial"]}, unit="m",
        title="clamp motion and free-end response relative to the clamp", secondary=f_inst)
    return figs


def stored_excitation_frequency(result):
    """The instantaneous excitation frequency f(t) [Hz] of a stored ``ring_sweep`` case:
    the linear sweep through its stored swept band (``swept_band``, ``sweep_rate``)."""
    f0 = float(result.arrays["swept_band"].value[0])
    rate = float(result.attrs["sweep_rate"].value)
    two_pi = 2 * np.pi

    def f_inst(t):  # the arithmetic of LinearSweep.instantaneous_frequency, bit for bit
        return two_pi * (f0 + rate * np.asarray(t, dtype=float)) / two_pi

    return f_inst


def stored_scalogram(result, name: str) -> SimpleNamespace:
    """The stored scalogram of output ``name`` of a ``ring_sweep`` case: ``t``,
    ``frequencies_hz``, ``magnitude`` and, when the store has them, ``n_cycles``,
    ``duration`` and ``cone`` (the cone of influence's edges at 3 σ_t, stored by the kind)."""
    a = result.arrays
    at = result.attrs
    return SimpleNamespace(
        t=a["scalogram_t"].value, frequencies_hz=a["scalogram_f"].value,
        magnitude=a[f"scalogram_{name}"].value,
        n_cycles=at["scalogram_n_cycles"].value if "scalogram_n_cycles" in at else None,
        duration=at["scalogram_duration"].value if "scalogram_duration" in at else None,
        cone=((a["scalogram_cone_start"].value, a["scalogram_cone_end"].value)
              if "scalogram_cone_start" in a else None))


#: A free-end direction whose largest response is at most this share of the other's is
#: round-off: the direction the sweep did not drive (``--excite axial``: a flat ring's
#: in-plane and out-of-plane motions do not couple; measured 2.7e-18 m against 5.7e-5 m).
ROUND_OFF_SHARE = 1e-9


def round_off_directions(a: dict) -> set[str]:
    """The free-end directions (``axial``, ``radial``) of stored arrays ``a`` whose
    response is round-off beside the other's (:data:`ROUND_OFF_SHARE`)."""
    peak = {n: float(np.max(np.abs(a[n]))) for n in ("axial", "radial") if n in a}
    top = max(peak.values(), default=0.0)
    return {n for n, v in peak.items() if top > 0 and v <= ROUND_OFF_SHARE * top}


def _round_off_figure(a: dict, name: str, label: str):
    """The figure in place of a round-off direction's scalogram: what it is, in words."""
    from matplotlib.figure import Figure

    shown, factor = display_unit("m")
    other = "radial" if name == "axial" else "axial"
    peak, top = (float(np.max(np.abs(a[n]))) for n in (name, other))
    fig = Figure(figsize=(8.0, 2.4), layout="constrained")
    ax = fig.add_subplot()
    ax.set_axis_off()
    ax.set_title(f"free-end {label} response, relative to the clamp")
    ax.text(0.5, 0.5, f"round-off only: largest |{name}| {factor * peak:.2g} {shown}, "
                      f"{peak / top:.1e} of the {other} response\n(this sweep does not drive "
                      "it; no scalogram drawn)", ha="center", va="center",
            transform=ax.transAxes)
    return fig


def _h1_figure(a: dict, quiet: set[str] = frozenset()):
    """|H1| of the free-end responses against the clamp motion, natural frequencies marked:
    a finite chirp's own spectral ripple shows in a plain response spectrum, not in H1.
    The ``quiet`` directions (round-off) are left out, and the title says so."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 4.0), layout="constrained")
    ax = fig.add_subplot()
    f = a["h1_f"]
    band = (snapped(f) >= 1.0) & (snapped(f) <= 100.0)   # 100 Hz on the grid is in it
    for name in ("axial", "radial"):
        if f"h1_{name}" in a and name not in quiet:
            ax.semilogy(f[band], a[f"h1_{name}"][band], lw=0.9, label=f"|H1| {name}")
    label = "clamped-free natural frequency"
    for fn in a.get("natural_frequencies", []):
        if fn <= 100.0:
            ax.axvline(fn, label=label, **MODE_STYLE)
            label = None
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|H1| (free end / clamp)")
    ax.set_title("H1 = S_xy / S_xx (Welch)" + "".join(
        f"; {n}: round-off, not drawn" for n in sorted(quiet)))
    ax.legend()
    return fig


def damped_comparison_figures(undamped, damped) -> dict:
    """``{stem: Figure}`` comparing two ``ring_sweep`` cases, undamped and damped:
    ``scalogram-damped-vs-undamped`` (rows axial, radial; columns undamped, damped; one
    colour scale per row, the cone of influence hatched, drawn by
    :func:`~ringsuite.report.plot_time.draw_scalogram`) and ``response-damped-vs-undamped``
    (the free-end displacements against time, both cases overlaid)."""
    from matplotlib.figure import Figure

    from ringsuite.report.plot_time import draw_scalogram

    f_inst = stored_excitation_frequency(undamped)
    names = [n for n in ("axial", "radial") if f"scalogram_{n}" in undamped.arrays
             and f"scalogram_{n}" in damped.arrays]
    labels = {"axial": "out-of-plane (axial)", "radial": "in-plane (radial)"}
    zeta = damped.attrs["damping"].value if "damping" in damped.attrs else "damped"
    shown, factor = display_unit("m")
    fig = Figure(figsize=(13.0, 4.2 * len(names)), layout="constrained")
    axes = fig.subplots(len(names), 2, squeeze=False, sharex=True, sharey=True)
    for r, name in enumerate(names):
        scs = [stored_scalogram(res, name) for res in (undamped, damped)]
        top = max(float(sc.magnitude.max()) for sc in scs)
        for col, (sc, what) in enumerate(zip(scs, ("undamped", f"damped, {zeta}"),
                                             strict=True)):
            mesh = draw_scalogram(axes[r, col], sc, title=f"{labels[name]}: {what}",
                                  excitation_frequency=f_inst, vmax=top,
                                  secondary_axis=False, scale=factor)
        fig.colorbar(mesh, ax=axes[r, :].tolist(), label=f"|W| [{shown}]")
    out = {"scalogram-damped-vs-undamped": fig}
    fig2 = Figure(figsize=(10.0, 2.0 + 2.0 * len(names)), layout="constrained")
    axes2 = fig2.subplots(len(names), 1, squeeze=False, sharex=True)[:, 0]
    for ax, name in zip(axes2, names, strict=True):
        for res, what in ((undamped, "undamped"), (damped, f"damped, {zeta}")):
            plot_envelope(ax, res.arrays["t"].value, factor * res.arrays[name].value, lw=0.5,
                          label=what)   # its extremes per 1/1000 of the record
        ax.set_ylabel(f"free end, {name} [{shown}]")
        ax.legend(loc="upper left", fontsize=8)
    axes2[-1].set_xlabel("time [s]")
    out["response-damped-vs-undamped"] = fig2
    return out


__all__ = ["damped_comparison_figures", "round_off_directions", "stored_excitation_frequency",
           "stored_scalogram", "sweep_figures"]
