"""Renderer of the ``euler_beam`` kind: Table 4 beside the paper, the fitted length, f(L)."""

from __future__ import annotations

import math

import numpy as np

from ringsuite import paper
from ringsuite.display import plain_log_ticks
from ringsuite.report.writer import Rendered, comparison_table, markdown_table, register_renderer

#: The paper's Table 4: mode -> (Euler ring model, FEA) [Hz].
PAPER_TABLE4 = {m: (e, f) for m, (e, f) in
                enumerate(zip(paper.TABLE4_EULER_HZ, paper.TABLE4_FEA_HZ, strict=True), 1)}


def render_euler(store) -> Rendered:
    """Table 4 beside the paper, the fitted length, the other cases and f(L)."""
    cases = store.cases_of_kind("euler_beam")
    parts: list[str] = []
    for c in cases:
        if not (c.result.attrs["fitted"].value and c.inputs["bc"] == "free-free"):
            continue
        f = c.result.arrays["frequencies"].value
        L = c.result.attrs["L"].value
        ratio = f[1] / f[0] if len(f) > 1 else math.nan
        rows = [("1 (fitted)", f[0], PAPER_TABLE4[1][0]),
                ("2 (predicted)", f[1] if len(f) > 1 else None, PAPER_TABLE4[2][0])]
        (e1, fea1), (e2, fea2) = PAPER_TABLE4[1], PAPER_TABLE4[2]
        parts += [
            f"**Case `{c.case_id}`** — free-free straight Euler–Bernoulli beam, E·Jyy, "
            f"L fitted so that mode 1 = {c.inputs['f1_target']:g} Hz: "
            f"**L = {L:.5f} m** (L/2π = {1e3 * L / (2 * math.pi):.2f} mm). "
            f"Mode 2 is then a prediction: f₂/f₁ = (β₂L/β₁L)² = {ratio:.5f}, independent of L.",
            "",
            comparison_table(rows, "ours (L fitted to mode 1)",
                             "paper Euler ring model").to_markdown(digits=2, diff_digits=3),
            "",
            "The same frequencies beside the paper's FEA. The paper quotes 11 % under and "
            f"9 % over: 100·({fea1} − {e1})/{fea1} = {100 * (fea1 - e1) / fea1:.1f} % is "
            f"relative to the FEA, but 100·({e2} − {fea2})/{e2} = {100 * (e2 - fea2) / e2:.1f} % "
            "is relative to the Euler value (relative to the FEA it is "
            f"{100 * (e2 - fea2) / fea2:.1f} %). The straight beam has no curvature:",
            "",
            comparison_table([(m, f[m - 1] if m <= len(f) else None, PAPER_TABLE4[m][1])
                              for m in (1, 2)], "ours (Euler beam)", "paper FEA").to_markdown(),
            "",
        ]
    n_show = max((len(c.result.arrays["frequencies"].value) for c in cases), default=0)
    rows = []
    for c in cases:
        f = c.result.arrays["frequencies"].value
        rows.append([c.case_id, c.inputs["bc"], f"{c.result.attrs['L'].value * 1e3:.1f}"]
                    + [f"{f[i]:.2f}" if i < len(f) else "—" for i in range(n_show)])
    parts += ["All cases:", "",
              markdown_table(["Case", "Ends", "L (mm)"] + [f"f{i + 1} (Hz)"
                                                          for i in range(n_show)], rows)]
    return Rendered("\n".join(parts), _length_figure(cases))


def _length_figure(cases) -> dict:
    by_bc: dict[str, list] = {}
    for c in cases:
        if not c.result.attrs["fitted"].value:
            by_bc.setdefault(c.inputs["bc"], []).append(c)
    if not any(len({c.inputs["L"] for c in v}) > 1 for v in by_bc.values()):
        return {}
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 4.0), layout="constrained")
    fig.set_label("Euler beam bending frequencies versus length (log-log, slope −2)")
    ax = fig.add_subplot()
    for bc, cs in sorted(by_bc.items()):
        cs = sorted(cs, key=lambda c: c.inputs["L"])
        L = 1e3 * np.array([c.inputs["L"] for c in cs])    # mm
        F = np.array([c.result.arrays["frequencies"].value[:2] for c in cs])
        style = "-" if bc == "free-free" else "--"
        for m in range(F.shape[1]):
            ax.loglog(L, F[:, m], style, marker="o", ms=3, label=f"{bc}, mode {m + 1}")
    for c in cases:
        if c.result.attrs["fitted"].value and c.inputs["bc"] == "free-free":
            Lf = 1e3 * c.result.attrs["L"].value
            ax.plot([Lf, Lf], [PAPER_TABLE4[1][0], PAPER_TABLE4[2][0]], "k*", ms=9,
                    label="paper Table 4 Euler model at fitted L")
    ticks = [200, 250, 300]
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.set_xticks([], minor=True)
    ax.set_xlabel("beam length L (mm)")
    ax.set_ylabel("frequency (Hz)")
    plain_log_ticks(ax.yaxis)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="center left")    # between the modes' lines, not 'best'
    ax.set_title("Euler–Bernoulli beam: bending frequencies against length", fontsize=10)
    return {"frequency_vs_length": fig}


register_renderer("euler_beam", render_euler)
