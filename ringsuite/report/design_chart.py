"""Renderer ``design_chart``: first in-plane / out-of-plane frequency against outer diameter.

Reads a store of ``beam_modes`` cases (a grid over section, outer radius ``R``
with ``radius_is = "outer"``, ``wall_ratio``, material and ``bc``) and, optionally,
``solid_modes`` cases at some of the same points. One figure per material, small
multiples: a row per section, columns the first in-plane and the first out-of-plane
frequency against D = 2R (linear, mm), in each panel one colour per end condition and
one line style per wall ratio, the solid checks as markers, a legend per panel. The
Markdown gives the grid's size, the chart's values at the middle wall ratio and the
beam-vs-solid error at every solid case (100·(beam − solid)/solid), matched on section,
R, wall ratio, E, ρ, gap and bc.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ringsuite.report.writer import Rendered, markdown_table, register_renderer
from ringsuite.study.case_result import stored_material

_MATCH = ("section", "R", "wall_ratio", "gap", "bc")


@dataclass(frozen=True)
class Point:
    """One case reduced to the chart's coordinates.

    Attributes
    ----------
    case_id : str
        The case.
    section, bc : str
        Section name and end condition.
    D : float
        Outer diameter 2R [m].
    wall_ratio : float
        D / radial wall [1].
    E, rho : float
        Young's modulus [Pa] and density [kg/m³].
    gap : float
        Free gap [m].
    f_ip, f_op : float
        First in-plane and first out-of-plane elastic frequency [Hz] (NaN if
        none among the computed modes).
    """

    case_id: str
    section: str
    bc: str
    D: float
    wall_ratio: float
    E: float
    rho: float
    gap: float
    f_ip: float
    f_op: float

    def key(self) -> tuple:
        """The inputs that pair a beam case with a solid case."""
        return (self.section, self.D, self.wall_ratio, self.E, self.rho, self.gap, self.bc)


def _first(freqs: np.ndarray, kinds: Iterable[str], which: str) -> float:
    hits = [float(f) for f, k in zip(freqs, kinds, strict=True) if k == which]
    return hits[0] if hits else float("nan")


def chart_points(store, kind: str) -> list[Point]:
    """The cases of ``kind`` (``beam_modes`` or ``solid_modes``) that the chart can place."""
    out = []
    for c in store.cases_of_kind(kind):
        inp = c.inputs
        if not all(k in inp for k in _MATCH) or inp.get("radius_is") != "outer":
            continue
        f = c.result.arrays["frequencies"].value
        kinds = (list(c.result.tables["modes"].data["kind"]) if kind == "beam_modes"
                 else list(c.result.attrs["kinds"].value))
        mat = stored_material(c.result)       # the material the case recorded
        E, rho = (mat.E, mat.rho) if mat is not None else (inp.get("E"), inp.get("rho"))
        if E is None or rho is None:
            continue
        out.append(Point(c.case_id, inp["section"], inp["bc"], 2.0 * inp["R"],
                         inp["wall_ratio"], E, rho, inp["gap"],
                         _first(f, kinds, "in-plane"), _first(f, kinds, "out-of-plane")))
    return out


def _material_label(E: float, rho: float) -> str:
    return f"E = {E / 1e9:g} GPa, ρ = {rho:g} kg/m³"


#: The two columns of the chart: Point attribute and what it is.
_PLANES = (("f_ip", "first in-plane"), ("f_op", "first out-of-plane"))


def _figure(beams: list[Point], solids: list[Point], E: float, rho: float):
    """Small multiples: one row per section, a column per plane; in each panel one line
    per end condition (colour) and wall ratio (line style), the 3D solids as markers, a
    legend of its own, D on a linear axis in mm, plain frequency ticks in Hz."""
    from matplotlib.figure import Figure

    from ringsuite.display import plain_log_ticks

    bcs = sorted({p.bc for p in beams})
    sections = list(dict.fromkeys(p.section for p in beams))
    ratios = sorted({p.wall_ratio for p in beams})
    styles = ["-", "--", ":", "-."]
    colours = {bc: f"C{i % 10}" for i, bc in enumerate(bcs)}
    fig = Figure(figsize=(10, 0.6 + 2.6 * len(sections)), layout="constrained")
    fig.set_label(f"Design chart, {_material_label(E, rho)}: one row per section, lines the "
                  "beam model (colour = end condition, line style = D/a), markers 3D solid")
    fig.suptitle(f"Design chart, {_material_label(E, rho)}: the first in-plane and "
                 "out-of-plane frequencies against the outer diameter", fontsize=10)
    axes = fig.subplots(len(sections), 2, squeeze=False)
    for r, s in enumerate(sections):
        for col, (attr, label) in enumerate(_PLANES):
            ax = axes[r][col]
            for bc in bcs:
                for ratio, style in zip(ratios, styles * 4, strict=False):
                    pts = sorted((p for p in beams if p.bc == bc and p.section == s
                                  and p.wall_ratio == ratio), key=lambda p: p.D)
                    if pts:
                        ax.plot([1e3 * p.D for p in pts], [getattr(p, attr) for p in pts],
                                style, color=colours[bc], lw=1.2, label=f"{bc}, D/a = {ratio:g}")
                marks = [p for p in solids if p.bc == bc and p.section == s]
                if marks:
                    ax.plot([1e3 * p.D for p in marks], [getattr(p, attr) for p in marks],
                            "o", color=colours[bc], mfc="none", ms=7, mew=1.5,
                            label=f"{bc}, 3D solid")
            ax.set_yscale("log")
            plain_log_ticks(ax.yaxis)
            ax.set_xlabel("outer diameter D (mm)")
            ax.set_ylabel("frequency (Hz)")
            ax.set_title(f"{s}: {label}", fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=6, loc="upper right")
    return fig


def render_design_chart(store) -> Rendered:
    """The chart figures, the chart at the middle wall ratio, and the solid checks."""
    beams = chart_points(store, "beam_modes")
    solids = chart_points(store, "solid_modes")
    if not beams:
        return Rendered("No beam cases with section, R (outer), wall_ratio, E, ρ, gap and bc.")
    materials = sorted({(p.E, p.rho) for p in beams}, reverse=True)
    sections = list(dict.fromkeys(p.section for p in beams))
    ratios = sorted({p.wall_ratio for p in beams})
    diameters = sorted({p.D for p in beams})
    lines = [f"{len(beams)} beam cases: {len(sections)} sections × {len(diameters)} outer "
             f"diameters ({1e3 * diameters[0]:g}–{1e3 * diameters[-1]:g} mm) × "
             f"{len(ratios)} radial walls (D/a = {', '.join(f'{r:g}' for r in ratios)}) × "
             f"{len(materials)} materials × {len({p.bc for p in beams})} end conditions; "
             f"{len(solids)} 3D-solid checks.", ""]
    mid = ratios[len(ratios) // 2]
    show = [d for d in diameters if d in (diameters[0], diameters[len(diameters) // 2],
                                          diameters[-1])]
    for E, rho in materials:
        for bc in sorted({p.bc for p in beams}):
            rows = []
            for s in sections:
                at = {p.D: p for p in beams if p.section == s and p.bc == bc
                      and p.wall_ratio == mid and (p.E, p.rho) == (E, rho)}
                if all(d in at for d in show):
                    rows.append([s] + [f"{at[d].f_ip:.1f} / {at[d].f_op:.1f}" for d in show])
            lines += [f"First in-plane / out-of-plane frequency (Hz), {bc}, D/a = {mid:g}, "
                      f"{_material_label(E, rho)}:", "",
                      markdown_table(["Section"] + [f"D = {1e3 * d:g} mm" for d in show],
                                     rows), ""]
    by_key = {p.key(): p for p in beams}
    rows = []
    worst = 0.0
    for s in solids:
        b = by_key.get(s.key())
        if b is None:
            continue
        e_ip = 100.0 * (b.f_ip - s.f_ip) / s.f_ip
        e_op = 100.0 * (b.f_op - s.f_op) / s.f_op
        worst = max(worst, abs(e_ip), abs(e_op))
        rows.append([s.case_id, s.section, f"{1e3 * s.D:g}", f"{s.wall_ratio:g}", s.bc,
                     f"{b.f_ip:.2f}", f"{s.f_ip:.2f}", f"{e_ip:+.2f}",
                     f"{b.f_op:.2f}", f"{s.f_op:.2f}", f"{e_op:+.2f}"])
    if rows:
        lines += ["Beam against 3D solid at the grid's corners (error 100·(beam − solid)/solid; "
                  "the beam uses the material's G, the solid E/2(1+ν)):", "",
                  markdown_table(["Solid case", "Section", "D (mm)", "D/a", "Ends",
                                  "IP beam (Hz)", "IP solid (Hz)", "IP err (%)",
                                  "OP beam (Hz)", "OP solid (Hz)", "OP err (%)"], rows),
                  "", f"Largest beam-vs-solid difference at the corners: {worst:.2f} %."]
    figures = {}
    for E, rho in materials:
        mine = [p for p in beams if (p.E, p.rho) == (E, rho)]
        marks = [p for p in solids if (p.E, p.rho) == (E, rho)]
        figures[f"chart-E{E / 1e9:g}GPa"] = _figure(mine, marks, E, rho)
    return Rendered("\n".join(lines), figures)


register_renderer("design_chart", render_design_chart)
