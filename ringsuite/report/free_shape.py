"""Renderer of the ``free_shape`` study: the paper's ring as a circle and with its free shape.

Reads the ``beam_modes`` cases of the store (their ``free_shape`` attribute says which
ring each is: ``circle``, or ``design <pattern>``): a table of the first modes against
the circle, Table 5's measured peaks beside the clamped-free natural frequencies of each
ring (matched by family, as the clamp identification matches them), and a figure of the
first clamped-free and free-free frequencies against the pressure pattern.
"""

from __future__ import annotations

import numpy as np

from ringsuite import paper as pv
from ringsuite.report.estimates import stored_error
from ringsuite.report.numbers import to_error
from ringsuite.report.writer import Rendered, markdown_table, register_renderer

#: The measured peaks' families (the clamp identification's: 94.8 Hz, which the paper
#: calls radial, is the model's third out-of-plane mode).
PEAK_FAMILIES = ("out-of-plane", "out-of-plane", "in-plane", "out-of-plane")
#: Pattern order of the figure and tables, and their labels.
PATTERNS = {"circle": "circle with a gap", "design fourier:c2=-0.336": "1 − 0.336 cos 2θ",
            "design uniform": "uniform", "design fourier:c2=0.336": "1 + 0.336 cos 2θ"}


def _rings(store) -> dict[tuple[str, str], object]:
    """``{(free_shape, bc): case}`` of the store's beam_modes cases."""
    return {(c.result.attrs["free_shape"].value, c.inputs["bc"]): c
            for c in store.cases_of_kind("beam_modes")}


def peak_frequencies(case) -> list[tuple[float, float]]:
    """The model frequency of each Table 5 peak, the k-th mode of the peak's family, with
    its error bound [Hz]."""
    t = case.result.tables["modes"]
    f, kinds = np.asarray(t["frequency"], float), list(t["kind"])
    err = stored_error(case)
    out, seen = [], {}
    for fam in PEAK_FAMILIES:
        idx = [j for j, k in enumerate(kinds) if k == fam]
        n = seen.get(fam, 0)
        out.append((float(f[idx[n]]), float(err[idx[n]])) if n < len(idx)
                   else (float("nan"), float("nan")))
        seen[fam] = n + 1
    return out


def _against(x: float, ex: float, y: float, ey: float) -> str:
    """``x`` and its change against ``y`` [%], each to the digits their errors determine."""
    pct, epct = 100 * (x / y - 1), 100 * (ex / y + abs(x) * ey / y ** 2)
    return f"{to_error(x, ex, 2)} ({to_error(pct, epct, 2, sign=True)} %)"


def _measured(f: float, err: float, fe: float) -> str:
    """A model frequency and its difference from the measured ``fe`` [%], to their digits."""
    return f"{to_error(f, err, 2)} ({to_error(100 * (f / fe - 1), 100 * err / fe, 1, sign=True)} %)"


def _mode_table(rings: dict, shapes: list[str]) -> str:
    rows = []
    for bc in ("free-free", "clamped-free"):
        ref = rings.get(("circle", bc))
        for fs in shapes:
            c = rings.get((fs, bc))
            if c is None:
                continue
            f = np.asarray(c.result.arrays["frequencies"].value, float)[:6]
            ef = stored_error(c)[:6]
            a = {k: v.value for k, v in c.result.attrs.items()}
            kappa = (f"{a['kappa_min']:.2f}–{a['kappa_max']:.2f}" if "kappa_min" in a
                     else f"{1 / a['R_centroid']:.2f}")
            cells = [to_error(x, e, 2) for x, e in zip(f, ef, strict=True)]
            if ref is not None and fs != "circle":
                r = np.asarray(ref.result.arrays["frequencies"].value, float)[:6]
                er = stored_error(ref)[:6]
                cells = [_against(*v) for v in zip(f, ef, r, er, strict=True)]
            rows.append([PATTERNS.get(fs, fs), bc, kappa, *cells])
    return markdown_table(["ring", "ends", "κ [1/m]", *(f"mode {i}" for i in range(1, 7))],
                          rows)


def _table5(rings: dict, shapes: list[str]) -> tuple[str, str]:
    """Table 5's peaks beside each ring's clamped natural frequencies, and the verdict."""
    cols = {fs: peak_frequencies(rings[(fs, "clamped-free")]) for fs in shapes
            if (fs, "clamped-free") in rings}
    rows = []
    for i, fe in enumerate(pv.TABLE5_EXPERIMENT_HZ):
        rows.append([f"{fe:.1f}", PEAK_FAMILIES[i], *(_measured(*cols[fs][i], fe) for fs in cols)])
    table = markdown_table(["Experiment (Hz)", "model mode family",
                            *(PATTERNS.get(fs, fs) for fs in cols)], rows)
    verdict = ""
    if "circle" in cols and "design uniform" in cols:
        fe = pv.TABLE5_EXPERIMENT_HZ[1]
        (fc, ec), (fu, eu) = cols["circle"][1], cols["design uniform"][1]
        moved = fu - fc
        share = -moved / (fc - fe) if fc != fe else float("nan")
        verdict = (f"The 42.3 Hz peak: the circle predicts {to_error(fc, ec, 2)} Hz "
                   f"({to_error(fc - fe, ec, 2, sign=True)} Hz), "
                   f"the true free shape under a uniform pressure {to_error(fu, eu, 2)} Hz: "
                   f"the free shape moves it by {to_error(moved, ec + eu, 2, sign=True)} Hz, "
                   + (f"which explains {100 * share:.0f} % of the miss."
                      if share > 0 else
                      f"away from the measurement: it explains none of the miss and adds "
                      f"{100 * -share:.0f} % to it; the clamp remains the candidate (Table 5's "
                      "clamp identification)."))
    return table, verdict


def _figure(rings: dict, shapes: list[str]):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.0, 4.4), layout="constrained")
    axes = fig.subplots(1, 2, sharey=True)
    labels = [PATTERNS.get(fs, fs) for fs in shapes]
    for ax, bc in zip(axes, ("clamped-free", "free-free"), strict=True):
        ref = np.asarray(rings[("circle", bc)].result.arrays["frequencies"].value, float)
        for order, marker in zip(range(4), "osD^", strict=True):
            t = rings[("circle", bc)].result.tables["modes"]
            y = [100 * (float(np.asarray(rings[(fs, bc)].result.arrays["frequencies"].value)
                              [order]) / ref[order] - 1) for fs in shapes]
            ax.plot(range(len(shapes)), y, marker=marker,
                    label=f"mode {order + 1}: {ref[order]:.1f} Hz ({t['kind'][order]})")
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xticks(range(len(shapes)), labels, rotation=20, fontsize=8)
        ax.set_title(f"{bc}: change against the circle with a gap", fontsize=9)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.28), ncol=2)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("frequency change [%]")
    fig.set_label("The paper's ring: the first four clamped-free and free-free frequencies "
                  "against the free shape's pressure pattern, relative to the circle with a "
                  "gap (same length and free gap; curved beam)")
    return fig


def render_free_shape(store) -> Rendered:
    """Tables and the figure of the free-shape study (see the module docstring)."""
    rings = _rings(store)
    shapes = [fs for fs in PATTERNS if any(k[0] == fs for k in rings)]
    shapes += sorted({k[0] for k in rings} - set(shapes))
    ok = all((fs, bc) in rings for fs in shapes for bc in ("free-free", "clamped-free"))
    table5, verdict = _table5(rings, shapes)
    intro = ("The paper's ring (section `paper_table3`, R and free gap identified from Table 1) "
             "as today's circle with a gap and as a ring whose free shape presses on a round "
             "bore with a pattern: the same developed length and the same running-face free "
             "gap, the bore that length closes into with a 0.3 mm closed gap (the paper gives "
             "none). Curved beam (shear deformation on); percentages against the circle. "
             "κ: the free centroid line's curvature range (docs/free_shape.md).\n\n")
    md = (intro + _mode_table(rings, shapes)
          + "\n\n**Table 5 with the true free shape** (clamped-free natural frequencies of "
            "each ring, the peaks matched by mode family; nothing tuned):\n\n"
          + table5 + "\n\n" + verdict + "\n")
    return Rendered(md, {"frequencies": _figure(rings, shapes)} if ok else {})


register_renderer("free_shape", render_free_shape)
