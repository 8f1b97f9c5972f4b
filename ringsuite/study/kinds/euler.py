"""Case kind ``euler_beam``: the paper's "Euler ring model" (Table 4), and its renderer.

The paper's Table 4 "Euler ring model" frequencies (77.2 and 212.8 Hz) are the
first two free-free Euler–Bernoulli bending frequencies (E·Jyy) of a straight
beam: the developed ring without curvature. A case either takes the length
``L`` or fits it to a target first frequency ``f1_target``; with the fit, the
second mode is a genuine prediction because f₂/f₁ = (β₂L/β₁L)² does not
depend on L (nor on E, I, ρ, A).
"""

from __future__ import annotations

import math

import numpy as np

from ringsuite.beam.euler import (
    BOUNDARY_CONDITIONS,
    bending_frequencies,
    beta_l_roots,
    length_for_frequency,
)
from ringsuite.materials import PAPER_MATERIAL
from ringsuite.report.writer import Rendered, comparison_table, markdown_table, register_renderer
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.registry import Param, ParamError, register_case_kind

#: The paper's Table 4: mode -> (Euler ring model, FEA) [Hz].
PAPER_TABLE4 = {1: (77.2, 86.9), 2: (212.8, 193.0)}
#: The paper's Table 3 section: area [m²] and Jyy [m⁴].
PAPER_A = 3.461e-6
PAPER_JYY = 3.356e-13

PARAMS = {
    "E": Param("float", "Pa", PAPER_MATERIAL.E, "Young's modulus", positive=True),
    "I": Param("float", "m^4", PAPER_JYY, "second moment about the bending axis (Jyy)",
               positive=True),
    "rho": Param("float", "kg/m^3", PAPER_MATERIAL.rho, "density", positive=True),
    "A": Param("float", "m^2", PAPER_A, "cross-section area", positive=True),
    "L": Param("float", "m", None, "beam length (give L or f1_target)", positive=True),
    "f1_target": Param("float", "Hz", None, "fit L so that mode 1 has this frequency",
                       positive=True),
    "bc": Param("str", "", "free-free", "end conditions", choices=BOUNDARY_CONDITIONS),
    "n_modes": Param("int", "1", 4, "number of elastic modes", min=1, max=50),
}


def _check(params: dict) -> None:
    if ("L" in params) == ("f1_target" in params):
        raise ParamError("case kind 'euler_beam' needs exactly one of 'L' or 'f1_target'")


def run_euler_case(params: dict) -> CaseResult:
    """Run one ``euler_beam`` case (see :data:`PARAMS` for the inputs, SI)."""
    E, I, rho, A, bc, n = (params[k] for k in ("E", "I", "rho", "A", "bc", "n_modes"))
    fitted = "f1_target" in params
    L = length_for_frequency(params["f1_target"], 1, E, I, rho, A, bc) if fitted else params["L"]
    freqs = bending_frequencies(E, I, rho, A, L, bc, n)
    beta = beta_l_roots(bc, n)
    modes = Table.from_columns([("mode", np.arange(1, n + 1), "1"), ("beta_L", beta, "1"),
                                ("frequency", freqs, "Hz")])
    return CaseResult(
        attrs={"L": (float(L), "m"), "fitted": (fitted, ""),
               "bending_speed": (math.sqrt(E * I / (rho * A)), "m^2/s")},
        arrays={"frequencies": (freqs, "Hz"), "beta_L": (beta, "1")},
        tables={"modes": modes},
    )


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
        rows.append([c.case_id, c.inputs["bc"], f"{c.result.attrs['L'].value:.4f}"]
                    + [f"{f[i]:.2f}" if i < len(f) else "—" for i in range(n_show)])
    parts += ["All cases:", "",
              markdown_table(["Case", "Ends", "L (m)"] + [f"f{i + 1} (Hz)"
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
        L = np.array([c.inputs["L"] for c in cs])
        F = np.array([c.result.arrays["frequencies"].value[:2] for c in cs])
        style = "-" if bc == "free-free" else "--"
        for m in range(F.shape[1]):
            ax.loglog(L, F[:, m], style, marker="o", ms=3, label=f"{bc}, mode {m + 1}")
    for c in cases:
        if c.result.attrs["fitted"].value and c.inputs["bc"] == "free-free":
            Lf = c.result.attrs["L"].value
            ax.plot([Lf, Lf], [PAPER_TABLE4[1][0], PAPER_TABLE4[2][0]], "k*", ms=9,
                    label="paper Table 4 Euler model at fitted L")
    ticks = [0.2, 0.25, 0.3]
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.set_xticks([], minor=True)
    ax.set_xlabel("beam length L (m)")
    ax.set_ylabel("frequency (Hz)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return {"frequency_vs_length": fig}


register_case_kind("euler_beam", run_euler_case, PARAMS, validate=_check,
                   outputs=("modes", "frequencies", "beta_L", "L", "fitted", "bending_speed"),
                   doc="closed-form Euler–Bernoulli bending frequencies of a straight beam")
register_renderer("euler_beam", render_euler)
