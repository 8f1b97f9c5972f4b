"""Renderer of the ``conformability`` kind: the largest bore distortion per order, per design.

Reads the ``orders`` table of each case (Dunaevsky's A_n and, at the crest and trough
phases, the amplitude without light away from the tips and the tip light at it) and draws
A_n in µm against the order on a log scale, one line per design (the worse of the two
phases solid, Dunaevsky's closed ring dashed in the same colour), in panels of at most
:data:`PER_PANEL` designs, each with its legend; a table gives the ratios to Dunaevsky.
The markdown opens with ``### Conformability`` (a subsection of "The ring in the bore").
"""

from __future__ import annotations

import numpy as np

from ringsuite.report.in_bore import TITLE as PARENT
from ringsuite.report.numbers import plus_minus
from ringsuite.report.writer import Rendered, markdown_table, register_renderer

#: Designs per panel of the chart.
PER_PANEL = 3
HEADING = "### Conformability"
#: The search tolerance of a case that does not store one (the kind's default).
DEFAULT_RTOL = 1e-2


def _designs(store) -> list[tuple[str, dict, dict]]:
    """(label, attrs, orders table columns) per case, in the store's order; the attrs hold
    the case's search tolerance ``rtol`` too."""
    out = []
    for c in store.cases_of_kind("conformability"):
        a = {k: v.value for k, v in c.result.attrs.items()}
        a["rtol"] = float(c.inputs.get("rtol", DEFAULT_RTOL))
        t = c.result.tables["orders"]
        out.append((str(a["design"]), a, {k: np.asarray(t[k], float) for k in t.columns}))
    return out


def bracket_error(rtol: float) -> float:
    """The relative error bound of a limit found by a bracket [lo, hi] that stops when
    hi − lo ≤ rtol·hi and returns lo: a − lo ≤ rtol·hi ≤ rtol/(1 − rtol)·lo."""
    return rtol / (1.0 - rtol)


def _figure(designs):
    from matplotlib.figure import Figure

    panels = [designs[i:i + PER_PANEL] for i in range(0, len(designs), PER_PANEL)]
    fig = Figure(figsize=(6.2 * len(panels), 4.6), layout="constrained")
    axes = fig.subplots(1, len(panels), squeeze=False, sharey=True)[0]
    for ax, group in zip(axes, panels, strict=True):
        for k, (label, _, col) in enumerate(group):
            colour = f"C{k}"
            n = col["order"]
            ax.semilogy(n, 1e6 * col["worst"], "o-", color=colour, ms=4,
                        label=f"{label}: split ring, worse phase")
            ax.semilogy(n, 1e6 * col["dunaevsky"], "--", color=colour, lw=1,
                        label=f"{label}: Dunaevsky, closed ring")
        ax.set_xlabel("bore distortion order n")
        ax.set_xticks(range(2, 13))
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="upper right")
    axes[0].set_ylabel("largest amplitude followed, A_n [µm]")
    fig.suptitle("Conformability: the largest bore distortion each ring follows\n"
                 "per order n (dashed: Dunaevsky's closed ring)", fontsize=10)
    fig.set_label("Conformability: the largest bore distortion a cos n(θ − φ) each ring "
                  "follows without light away from its tips (the worse of a crest and a "
                  "trough at the gap), against Dunaevsky's closed ring with the same "
                  "pre-load (dashed)")
    return fig


def _table(designs) -> str:
    """One row per order: each design's A_n (the worse phase) and its ratio to Dunaevsky."""
    orders = sorted({int(n) for _, _, col in designs for n in col["order"]})
    rows = []
    for n in orders:
        cells = [str(n)]
        for _, a, col in designs:
            i = np.flatnonzero(col["order"] == n)
            if not i.size:
                cells.append("")
                continue
            e = bracket_error(a["rtol"])
            w, r = col["worst"][i[0]] * 1e6, col["worst_to_dunaevsky"][i[0]]
            cells.append(f"{plus_minus(w, e * w, 5)} ({plus_minus(r, e * r, 3)})")
        rows.append(cells)
    return markdown_table(["n", *(f"{label} [µm] (/ Dunaevsky)" for label, _, _ in designs)],
                          rows)


def _tips(designs) -> str:
    """The tip light at the limit, lowest and highest order, both phases."""
    parts = []
    for label, _, col in designs:
        cells = []
        for i in (0, col["order"].size - 1):
            cells.append(f"n = {int(col['order'][i])}: "
                         + ", ".join(f"{ph} {col[f'tip_arc_{ph}'][i]:.0f}° and "
                                     f"{col[f'tip_gap_{ph}'][i] * 1e6:.3g} µm"
                                     for ph in ("crest", "trough")))
        parts.append(f"{label}: " + "; ".join(cells))
    return "Light at the tips at the limit (arc, largest gap): " + ". ".join(parts) + "."


def render_conformability(store) -> Rendered:
    """The chart and the table (see the module docstring)."""
    designs = _designs(store)
    if not designs:
        return Rendered(f"{HEADING}\n\nNo conformability cases in this store.\n",
                        parent=PARENT)
    pre = "; ".join(f"{label}: q₀ {a['q0']:.4g} N/m, Ft {a['tangential_force']:.4g} N"
                    for label, a, _ in designs)
    intro = (f"{HEADING}\n\n"
             "The largest amplitude of a bore distortion a cos n(θ − φ) each ring follows "
             "without light away from its tips, on the unilateral contact problem (the "
             "classical curved beam on a rigid liner), at a crest (φ = 0) and a trough "
             "(φ = 180°/n) of the distortion at the gap, against Dunaevsky's closed ring "
             "A_n = q₀ R⁴ / (E I (n² − 1)²) with the ring's mean line load q₀ as the pre-load. "
             "A split ring's free tips carry no moment, so they lift at any amplitude (the "
             "light gap there grows like a²). "
             "Each limit is printed ± its search bracket (rtol/(1 − rtol) of it, the case's "
             "rtol). The 120 multiplier intervals resolve the limit to about 1 % up to "
             "n ≈ 9; above, it moves by a few % with the grid (docs/bore.md), which the ± "
             "does not hold. "
             f"Pre-loads: {pre}. Derivation and measurements: docs/bore.md.\n\n")
    return Rendered(intro + _table(designs) + "\n\n" + _tips(designs) + "\n",
                    {"chart": _figure(designs)}, parent=PARENT)


register_renderer("conformability", render_conformability)
