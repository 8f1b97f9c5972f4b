"""Renderer of the ``in_bore`` study: the paper's ring in its bore, "## The ring in the bore".

Reads the ``in_bore_modes`` cases of the store: a table of the free-free and the in-bore
frequencies side by side for each case (the installed state's Ft, p0, gas, groove and
liner beside them), and a Campbell diagram of the first case: its in-bore frequencies as
horizontal lines against engine speed, the engine orders k·rpm/60 (k = 0.5, 1, …, 12, the
half orders of a four-stroke engine) as rays, every crossing marked and listed.
"""

from __future__ import annotations

import numpy as np

from ringsuite.report.estimates import stored_error
from ringsuite.report.numbers import to_error
from ringsuite.report.writer import Rendered, markdown_table, register_renderer

TITLE = "The ring in the bore"
#: Engine speed range [rpm] and the engine orders of the Campbell diagram.
RPM_MAX = 8000.0
ORDERS = np.arange(1, 25) * 0.5


def crossings(frequencies_hz, orders=ORDERS, rpm_max: float = RPM_MAX) -> list[tuple]:
    """(mode, f [Hz], order k, speed [rpm]) where the order k·rpm/60 meets a frequency
    within 0 < rpm ≤ ``rpm_max``, by speed."""
    out = [(i + 1, float(f), float(k), 60.0 * float(f) / float(k))
           for i, f in enumerate(frequencies_hz) for k in orders
           if 0.0 < 60.0 * f / k <= rpm_max]
    return sorted(out, key=lambda c: (c[3], c[0]))


def _attr(case, name):
    return case.result.attrs[name].value


def _table(cases) -> str:
    rows = []
    for c in cases:
        t = c.result.tables["modes"]
        f, ff = np.asarray(t["frequency"], float), np.asarray(t["free_frequency"], float)
        e, fe = stored_error(c, size=f.size), stored_error(c, "free_frequency_error", f.size)
        for i in range(f.size):
            rows.append([c.case_id if i == 0 else "", str(i + 1), to_error(ff[i], fe[i], 1),
                         t["free_kind"][i], to_error(f[i], e[i], 1), t["kind"][i]])
    return markdown_table(["case", "mode", "free-free [Hz]", "kind", "in the bore [Hz]",
                           "kind"], rows)


def _states(cases) -> str:
    rows = [[c.case_id, f"{_attr(c, 'tangential_force'):.2f}", f"{_attr(c, 'p0') / 1e6:.3f}",
             f"{_attr(c, 'gas_pressure') / 1e5:g}", f"{_attr(c, 'liner_stiffness'):.3g}",
             f"{_attr(c, 'groove_stiffness'):.3g}" if _attr(c, 'groove_stiffness') else
             "mean plane held", f"{100 * _attr(c, 'contact_fraction'):.1f}",
             "on" if _attr(c, "prestress") else "off"] for c in cases]
    return markdown_table(["case", "Ft [N]", "p0 [MPa]", "gas [bar]", "liner [N/m²]",
                           "groove [N/m²]", "in contact [%]", "pre-stress"], rows)


def _campbell(case, cross: list[tuple]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f = np.asarray(case.result.arrays["frequencies"].value, float)
    kinds = list(case.result.tables["modes"]["kind"])
    top = 1.15 * ORDERS[-1] * RPM_MAX / 60.0
    fig, ax = plt.subplots(figsize=(8.0, 5.2), constrained_layout=True)
    rpm = np.array([0.0, RPM_MAX])
    ax.plot([], [], color="0.35", lw=0.9, label="engine orders k·rpm/60, k whole")
    ax.plot([], [], color="0.7", lw=0.6, ls="--", label="half orders")
    for k in ORDERS:
        whole = float(k).is_integer()
        ax.plot(rpm, k * rpm / 60.0, color="0.35" if whole else "0.7",
                lw=0.9 if whole else 0.6, ls="-" if whole else "--")
        if k * RPM_MAX / 60.0 <= top and ((whole and k % 2 == 0) or k == 1):
            ax.annotate(f"{k:g}", (RPM_MAX, k * RPM_MAX / 60.0), fontsize=7,
                        xytext=(2, 0), textcoords="offset points", va="center")
    shown = False
    for i, fi in enumerate(f):
        if fi <= top:
            ax.axhline(fi, color=f"C{i % 10}", lw=1.6,
                       ls="-." if kinds[i] == "in-plane" else "-",
                       label=f"mode {i + 1}: {fi:.0f} Hz ({kinds[i]})")
            shown = True
    if cross:
        ax.plot([c[3] for c in cross], [c[1] for c in cross], "ko", ms=4,
                label=f"crossings ({len(cross)})")
    ax.set_xlim(0.0, RPM_MAX)
    ax.set_ylim(0.0, top)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(f"Campbell diagram: in-bore frequencies (case {case.case_id}) against engine "
                 "speed", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", title="in the bore" if shown else
              "no in-bore mode below the orders' range", title_fontsize=7)
    fig.set_label(f"Campbell diagram of the paper's ring in its "
                  f"{_attr(case, 'bore_diameter') * 1e3:.0f} mm bore (case {case.case_id}): "
                  "in-bore frequencies (horizontal; solid out-of-plane, dash-dotted in-plane) "
                  "against engine speed; engine orders k = 0.5 … 12 as rays (whole orders "
                  "solid, half "
                  "orders dashed, even orders labelled), crossings marked")
    return fig


def render_in_bore(store) -> Rendered:
    """The section "The ring in the bore" (see the module docstring)."""
    cases = list(store.cases_of_kind("in_bore_modes"))
    if not cases:
        return Rendered("No in-bore case in this store.\n", title=TITLE)
    first = cases[0]
    f = np.asarray(first.result.arrays["frequencies"].value, float)
    err = stored_error(first, size=f.size)
    cross = crossings(f)
    by_mode: dict[int, list] = {}
    for m, fi, k, r in cross:   # the speed 60 f / k carries the error 60 e / k
        by_mode.setdefault(m, [to_error(fi, err[m - 1], 1)]).append(
            f"{k:g} ({to_error(r, 60 * err[m - 1] / k, 0)})")
    listed = (markdown_table(["mode", "f [Hz]", "engine orders crossing it (speed [rpm])"],
                             [[str(m), v[0], ", ".join(v[1:])]
                              for m, v in sorted(by_mode.items())])
              if cross else "No in-bore frequency meets an engine order below "
                            f"{RPM_MAX:.0f} rpm.")
    md = ("The paper's ring (section `paper_table3`, R and free gap identified from Table "
          "1, the free shape that presses on the bore uniformly, closed gap 0.3 mm) closed "
          f"into its {_attr(first, 'bore_diameter') * 1e3:.0f} mm bore and linearised about "
          "the installed state: the liner's radial stiffness over the contact arcs, the "
          "installed hoop force's and moments' geometric stiffness, the stiffness of the "
          "liner's load (directed at the bore's axis) and of the gas (a follower pressure), "
          "the groove's axial support where given (docs/bore.md, 'In-bore modes'). Curved "
          "beam; the free ring is the same ring free-free.\n\n"
          "**Installed states**\n\n" + _states(cases)
          + "\n\n**Free-free and in-bore frequencies**\n\n" + _table(cases)
          + f"\n\n**Crossings of the Campbell diagram** (case {first.case_id}, 0–"
            f"{RPM_MAX:.0f} rpm, orders 0.5–12):\n\n" + listed + "\n")
    return Rendered(md, {"campbell": _campbell(first, cross)}, title=TITLE)


register_renderer("in_bore", render_in_bore)
