"""Renderers of the discretisation-convergence studies (beam, 3D solid, section J).

Registered for the kinds ``beam_convergence``, ``solid_convergence`` and
``section_convergence``, and as the named study renderer ``convergence``
(all three in one section of the report: a summary across models, the
per-model tables and log-log figures of error versus DOF). Reads the store only.
Wall times (the stores' ``seconds`` per size) are not rendered: the report is
the same bytes on every run of the same code (``docs/reproducibility.md``).
"""

from __future__ import annotations

import math

import numpy as np

from ringsuite.display import legend_if_several, plain_log_ticks
from ringsuite.report.figures import floor_line, on_log_grid, plot_floored
from ringsuite.report.writer import Rendered, markdown_table, register_renderer


def _a(case, name):
    return np.asarray(case.result.arrays[name].value)


def _s(case, name):
    return case.result.attrs[name].value


def _dense_note(case) -> str:
    """The eigensolver's switch as the store records it ("" in stores from before)."""
    if "dense_limit" not in case.result.attrs:
        return ""
    return (f" Above `ringsuite.modal.solve.DENSE_LIMIT` = {int(_s(case, 'dense_limit'))} DOF "
            "the sparse shift-invert Lanczos solver replaces dense LAPACK.")


def _fmt_err(e: float) -> str:
    return f"{e:.1e}" if math.isfinite(e) else "—"


#: The beam reference's own error (quintic Hermite, 20 elements: the eigensolver's ~1e-7
#: floor): a smaller difference from it is round-off, not a determined error.
BEAM_ERROR_FLOOR = 1e-6


#: The 3D solid's frequencies were reproducible to ~3e-7 relative with the BLAS assembly
#: (18 k DOF, measured between two BLAS/SIMD paths: docs/reproducibility.md, "Figures
#: across machines"; 1e-13 with the CPU-independent one), so an error of one frequency
#: against another (or a Richardson limit of them) to ~6e-7: above this floor it is
#: determined to better than 6 % on any assembly; at 1.2e-6 (the section series' modes
#: 2, 4, 7 at t = 1) it was not.
SOLID_ERROR_FLOOR = 1e-5


def _fmt_beam_err(e: float) -> str:
    """A beam error against the reference; below :data:`BEAM_ERROR_FLOOR` "< 1e-6" (two
    runs differing in the last bits print 3.3e-07 and 1.7e-07 there)."""
    return "< 1e-6" if math.isfinite(e) and e < BEAM_ERROR_FLOOR else _fmt_err(e)


def _fmt_int(n) -> str:
    return "not reached" if n is None or n < 0 else str(int(n))


def _at(values: np.ndarray, sizes: np.ndarray, size) -> float:
    if size is None or size < 0:
        return math.nan
    hit = np.flatnonzero(sizes == size)
    return float(values[hit[0]]) if hit.size else math.nan


# --------------------------------------------------------------------------- beam


def _beam_label(c) -> str:
    return f"{c.inputs['discretisation']}, {c.inputs['formulation']}, {c.inputs['bc']}"


def beam_summary_rows(store) -> list[list[str]]:
    """Rows: model, variant, order, size for 0.1 %, DOF there."""
    rows = []
    for c in store.cases_of_kind("beam_convergence"):
        sizes, ndof = _a(c, "sizes"), _a(c, "ndof")
        n01 = _s(c, "size_for_0.1pct")
        order = _s(c, "order")
        rows.append(["beam", _beam_label(c), f"{order:.1f} (h)" if math.isfinite(order) else "—",
                     f"n = {_fmt_int(n01)}", _fmt_int(_at(ndof, sizes, n01)
                                                   if n01 >= 0 else -1)])
    return rows


def beam_detail(store) -> str:
    """Per-case tables of max error versus size."""
    cases = store.cases_of_kind("beam_convergence")
    if not cases:
        return ""
    c0 = cases[0]
    n_modes = _a(c0, "errors").shape[1]
    parts = [f"**Beam models** — worst relative error over the first {n_modes} elastic modes "
             "against quintic Hermite elements with 20 elements (converged to the eigen "
             "solver's ~1e-7 floor); observed order = log-log slope of that error versus "
             "the element length h over the errors in [1e-6, 1e-2] (orders to 0.1: a slope "
             "over three meshes determines no more; errors below 1e-6 are round-off against "
             "the reference, shown '< 1e-6'); n is grid points (fd) or "
             "elements (hermite)." + _dense_note(c0), ""]
    by_disc: dict[str, list] = {}
    for c in cases:
        by_disc.setdefault(c.inputs["discretisation"], []).append(c)
    for disc, cs in by_disc.items():
        sizes = _a(cs[0], "sizes")
        header = ["variant", "order"] + [f"n={n}" for n in sizes]
        rows = []
        for c in cs:
            if not np.array_equal(_a(c, "sizes"), sizes):
                continue
            err = _a(c, "errors")
            worst = np.where(np.all(np.isfinite(err), axis=1), err.max(axis=1), np.nan)
            rows.append([f"{c.inputs['formulation']}, {c.inputs['bc']}",
                         f"{_s(c, 'order'):.1f}"] + [_fmt_beam_err(e) for e in worst])
        ndof = _a(cs[0], "ndof")
        parts += [f"`{disc}` (DOF: {', '.join(str(int(d)) for d in ndof)}):", "",
                  markdown_table(header, rows), ""]
    return "\n".join(parts)


def beam_figure(store):
    """Error vs DOF per boundary condition."""
    cases = store.cases_of_kind("beam_convergence")
    if not cases:
        return None
    from matplotlib.figure import Figure

    bcs = sorted({c.inputs["bc"] for c in cases})
    fig = Figure(figsize=(4.6 * len(bcs), 4.8), layout="constrained")
    fig.set_label("Beam models: worst-mode frequency error versus DOF per boundary "
                  "condition")
    fig.suptitle("Beam models: worst-mode frequency error against DOF "
                 "(solid curved beam, dashed the paper's)", fontsize=10)
    axes = fig.subplots(1, len(bcs), squeeze=False)[0]
    colours = {"fd": "C0", "hermite3": "C1", "hermite5": "C2"}
    styles = {"curved": "-", "paper": "--"}
    for c in cases:
        disc, form, bc = (c.inputs[k] for k in ("discretisation", "formulation", "bc"))
        err = _a(c, "errors")
        worst = np.where(np.all(np.isfinite(err), axis=1), err.max(axis=1), np.nan)
        kw = {"color": colours.get(disc, "k"), "ls": styles.get(form, ":"), "ms": 3}
        ax = axes[bcs.index(bc)]
        ax.set_xscale("log")
        ax.set_yscale("log")
        plot_floored(ax, _a(c, "ndof"), worst, BEAM_ERROR_FLOOR, marker="o",
                     label=f"{disc}, {form}", **kw)
    for ax, bc in zip(axes, bcs, strict=True):
        floor_line(ax, BEAM_ERROR_FLOOR, "round-off")
        ax.set_title(bc, fontsize=9)
        ax.set_xlabel("DOF")
        plain_log_ticks(ax.xaxis)
        ax.set_ylabel("max |f/f_ref − 1|")
        ax.axhline(1e-3, color="0.5", lw=0.8, ls=":")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    return fig


# --------------------------------------------------------------------------- solid


def solid_summary_rows(store) -> list[list[str]]:
    rows = []
    for c in store.cases_of_kind("solid_convergence"):
        series, n_arc, ndof = (_a(c, k) for k in ("series", "n_arc", "n_dof"))
        n01 = _s(c, "n_arc_for_0.1pct")
        arc = np.flatnonzero((series == "arc") & (n_arc == n01))
        rows.append(["3D solid (hex27)",
                     f"{c.inputs['section']}, {c.inputs['bc']}, arc series at t = "
                     f"{c.inputs['base_thick']}",
                     f"{_s(c, 'arc_order_min'):.1f}–{_s(c, 'arc_order_max'):.1f} (arc h)",
                     f"n_arc = {_fmt_int(n01)}",
                     str(int(ndof[arc[0]])) if arc.size else "—"])
    return rows


def solid_detail(store) -> str:
    parts = []
    for c in store.cases_of_kind("solid_convergence"):
        ref = _a(c, "reference")
        err = _a(c, "errors")
        F = _a(c, "frequencies")
        order = _a(c, "arc_order")
        m = len(ref)
        parts += [
            f"**3D solid** (`{c.inputs['section']}`, R = {1e3 * c.inputs['R']:.1f} mm centroid, "
            f"gap {1e3 * c.inputs['gap']:.1f} mm, {c.inputs['bc']}; quadratic hex27 swept "
            "mesh): t = elements across the thinnest extent, n_arc = elements along the arc. "
            "Reference f* = Richardson limit of the arc series (order from its three finest "
            "meshes, bounded to [2, 4]) + the section correction S(t_max) − S(t_base).", "",
            markdown_table(["series", "t", "n_arc", "DOF", "max error"]
                           + [f"f{i + 1} (Hz)" for i in range(m)],
                           [[s, str(int(t)), str(int(n)), str(int(d)),
                             _fmt_err(float(e.max()))] + [f"{f:.3f}" for f in fr]
                            for s, t, n, d, e, fr in zip(
                                _a(c, "series"), _a(c, "n_thick"), _a(c, "n_arc"),
                                _a(c, "n_dof"), err, F, strict=True)]
                           + [["reference f*", "", "∞", "", ""] + [f"{f:.3f}" for f in ref],
                              ["arc order p", "", "", "", ""] + [f"{p:.1f}" for p in order]]),
            ""]
    return "\n".join(parts)


def solid_figure(store):
    cases = store.cases_of_kind("solid_convergence")
    if not cases:
        return None
    from matplotlib.figure import Figure

    c = cases[0]
    series, n_arc, n_thick, err = (_a(c, k) for k in ("series", "n_arc", "n_thick", "errors"))
    fig = Figure(figsize=(8.0, 3.8), layout="constrained")
    fig.set_label("3D solid: arc discretisation error per mode versus arc elements (against "
                  "the arc series' Richardson limit), section discretisation error versus "
                  "section divisions (against the finest section mesh)")
    fig.suptitle(f"3D solid ({c.inputs['section']}): frequency error per mode against arc "
                 "elements and section divisions", fontsize=10)
    ax1, ax2 = fig.subplots(1, 2)
    arc, sec = series == "arc", series == "section"
    ref = _a(c, "reference")
    s_of = {int(t): f for t, f in zip(n_thick[sec], _a(c, "frequencies")[sec], strict=True)}
    t_max, t_base = max(s_of), int(c.inputs["base_thick"])
    a_inf = ref - (s_of[t_max] - s_of[t_base])          # Richardson limit of the arc series
    e_arc = np.abs(_a(c, "frequencies")[arc] / a_inf - 1.0)
    ts = sorted(t for t in s_of if t != t_max)
    e_sec = np.array([np.abs(s_of[t] / s_of[t_max] - 1.0) for t in ts])
    ax1.set_xscale("log")
    for ax in (ax1, ax2):
        ax.set_yscale("log")
    for m in range(err.shape[1]):
        plot_floored(ax1, n_arc[arc], e_arc[:, m], SOLID_ERROR_FLOOR, marker="o", ms=3,
                     label=f"mode {m + 1}")
        if ts:
            plot_floored(ax2, ts, e_sec[:, m], SOLID_ERROR_FLOOR, marker="o", ms=3,
                         label=f"mode {m + 1}")
    n = np.array([n_arc[arc].min(), n_arc[arc].max()], float)
    start = on_log_grid(0.5 * e_arc[0].min())    # not on the data's last bits
    for p in (3.0, 4.0):
        ax1.loglog(n, start * (n / n[0]) ** -p, color="0.5", lw=0.8, ls=":")
        ax1.text(n[1], start * (n[1] / n[0]) ** -p, f"p={p:g}", fontsize=7)
    plain_log_ticks(ax1.xaxis)              # plain numbers, not 4×10¹ ...
    ax1.set_xticks(np.unique(n_arc[arc]))   # ... at the meshes drawn (40, 60, 80, 100)
    ax1.set_xlabel("arc elements n_arc")
    ax1.set_ylabel("|f/A∞ − 1|")
    ax1.set_title(f"arc series at t = {t_base}", fontsize=9)
    ax2.set_xlabel("section divisions t")
    ax2.set_ylabel(f"|S(t)/S({t_max}) − 1|")
    ax2.set_title(f"section series at n_arc = {int(n_arc[sec][0])}", fontsize=9)
    ax2.set_xticks(ts)
    for ax in (ax1, ax2):
        if np.nanmin(e_arc if ax is ax1 else e_sec, initial=np.inf) < SOLID_ERROR_FLOOR:
            floor_line(ax, SOLID_ERROR_FLOOR, "round-off")
        ax.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=6, ncols=2)
    # the section series falls from the top left to the right, above the floor: the
    # legend in the empty lower left, clear of the floor's markers
    legend_if_several(ax2, fontsize=6, ncols=2, loc="lower left", bbox_to_anchor=(0.0, 0.07))
    return fig


# --------------------------------------------------------------------------- section J


def _grading(c) -> str:
    return "graded" if c.inputs["grade"] else "uniform"


def section_summary_rows(store) -> list[list[str]]:
    rows = []
    for c in store.cases_of_kind("section_convergence"):
        n01 = _s(c, "nodes_for_0.1pct")
        order = _s(c, "order_in_h")
        rows.append(["section J (P2)", f"{c.inputs['section']}, {_grading(c)}, vs "
                     f"{c.inputs['reference']}",
                     f"{order:.1f} (h0)" if math.isfinite(order) else "—",
                     f"{_fmt_int(n01)} nodes", _fmt_int(n01)])
    return rows


def section_detail(store) -> str:
    cases = store.cases_of_kind("section_convergence")
    if not cases:
        return ""
    rows = []
    for c in cases:
        nodes, err = _a(c, "nodes"), _a(c, "errors")
        n6 = _s(c, "nodes_for_1e-6")
        q = _s(c, "rate_in_nodes")
        ref = c.inputs["reference"]
        if ref == "fine":
            ref = f"fine (rtol {c.inputs['reference_rtol']:.0e})"
        rows.append([f"`{c.inputs['section']}`", _grading(c), ref,
                     f"{1e12 * _s(c, 'J_reference'):.8f}",
                     f"{q:.1f}" if math.isfinite(q) else "—",
                     f"{2 * q:.1f}" if math.isfinite(q) else "—",
                     _fmt_int(_s(c, "nodes_for_0.1pct")), _fmt_int(n6),
                     " / ".join(f"{int(n)}: {e:.1e}" for n, e in zip(nodes, err, strict=True))])
    return "\n".join([
        "**Section torsion constant J** (P2 warping functions): relative error against the "
        "Saint-Venant series (rectangle) or against `section_properties` at the stated "
        "rtol (`fine`, corner-graded and Richardson-controlled); h0 = mesh size away from "
        "corners as a fraction of t = 2A/P; N = P2 nodes; rate q from error ∝ N^−q over "
        "the three finest meshes with errors in [1e-9, 1e-1] (floor 3 × rtol for `fine`), "
        "and the order in h0 is 2q. "
        "Re-entrant corners limit uniform meshes to h^{2λ} (λ = π/α: q = 2/3 at 270°); "
        "grading toward the corners restores q ≈ 2.", "",
        markdown_table(["section", "mesh", "reference", "J_ref (mm⁴)", "rate q (N)",
                        "order (h0)", "nodes for 0.1 %", "nodes for 1e-6",
                        "nodes: error"], rows), ""])


def section_figure(store):
    cases = store.cases_of_kind("section_convergence")
    if not cases:
        return None
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.6, 5.8), layout="constrained")
    fig.set_label("Section J: relative error versus P2 nodes (uniform vs graded)")
    ax1 = fig.subplots(1, 1)
    ax1.set_title("Section J: relative error against P2 nodes (solid graded, dashed uniform)",
                  fontsize=9)
    floors: dict[float, list[str]] = {}
    for i, c in enumerate(cases):
        nodes, err = _a(c, "nodes"), _a(c, "errors")
        ls = "-" if c.inputs["grade"] else "--"
        lab = f"{c.inputs['section']}, {_grading(c)}"
        fine = c.inputs["reference"] == "fine"
        floor = 3.0 * c.inputs.get("reference_rtol", 0.0) if fine else 0.0
        ax1.set_xscale("log")
        ax1.set_yscale("log")
        plot_floored(ax1, nodes, err, floor, ls=ls, marker="o", ms=3, color=f"C{i}",
                     label=lab)
        floors.setdefault(floor, []).append(lab)
    n = np.array([3e2, 3e4])
    for q, txt, y0 in ((2.0, r"$N^{-2}$", 3e-5), (2.0 / 3.0, r"$N^{-2/3}$", 1e-2)):
        ax1.loglog(n, y0 * (n / n[0]) ** -q, color="0.4", lw=1.0, ls=":")
        ax1.text(n[1] * 1.1, y0 * (n[1] / n[0]) ** -q, txt, fontsize=8, color="0.3")
    for floor in sorted(f for f in floors if f > 0):
        floor_line(ax1, floor, f"{'; '.join(floors[floor])}: fine reference's (3 × rtol)")
    ax1.set_xlabel("P2 nodes N")
    ax1.set_ylabel("|J/J_ref − 1|")
    ax1.axhline(1e-3, color="0.5", lw=0.8, ls=":")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=1)
    return fig


# --------------------------------------------------------------------------- combined


SUMMARY_HEADER = ["model", "variant", "observed order", "size for 0.1 %",
                  "DOF / nodes there"]


def _render(store, parts_of) -> Rendered:
    rows = [r for f, _, _ in parts_of for r in f(store)]
    md = []
    if rows:
        md += ["Summary — observed order of convergence (in the element length; the beam "
               "and solid in frequency, the section in J), the size needed for 0.1 % and its "
               "DOF (the wall time of each size is in the store, `seconds`; the costs are "
               "measured by the benchmarks, `pytest -m bench`):", "",
               markdown_table(SUMMARY_HEADER, rows), ""]
    figures = {}
    for _, detail, figure in parts_of:
        text = detail(store)
        if text:
            md += [text, ""]
        fig = figure(store)
        if fig is not None:
            figures[figure.__name__.removesuffix("_figure")] = fig
    return Rendered("\n".join(md), figures)


_BEAM = (beam_summary_rows, beam_detail, beam_figure)
_SOLID = (solid_summary_rows, solid_detail, solid_figure)
_SECTION = (section_summary_rows, section_detail, section_figure)


def render_convergence(store) -> Rendered:
    """All three models: summary table, per-model tables and figures."""
    return _render(store, (_BEAM, _SOLID, _SECTION))


def render_beam_convergence(store) -> Rendered:
    """Beam-model convergence only."""
    return _render(store, (_BEAM,))


def render_solid_convergence(store) -> Rendered:
    """3D-solid convergence only."""
    return _render(store, (_SOLID,))


def render_section_convergence(store) -> Rendered:
    """Section J convergence only."""
    return _render(store, (_SECTION,))


register_renderer("convergence", render_convergence)
register_renderer("beam_convergence", render_beam_convergence)
register_renderer("solid_convergence", render_solid_convergence)
register_renderer("section_convergence", render_section_convergence)
