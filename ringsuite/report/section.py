"""Renderer of ``section_properties`` studies: the section library table, Table 3, outlines.

Reads the store only. Registered for the kind ``section_properties``.
"""

from __future__ import annotations

import math

import numpy as np

from ringsuite.display import display_unit
from ringsuite.report.numbers import fixed, to_error
from ringsuite.report.writer import Rendered, markdown_table, percent_difference, register_renderer

#: The paper's Table 3 section properties [SI]: key -> (paper symbol, value).
PAPER_TABLE3 = {"area": ("A", 3.461e-6), "Iyy": ("Jyy", 3.356e-13),
                "Izz": ("Jzz", 3.097e-12), "J": ("Jp", 1.051e-12)}

FIT_NOTE = (
    "How `paper_table3` was made (`tools/fit_paper_table3.py`, and the section file's "
    "description): for every rectangle Iyy·Izz/A⁴ = 1/144, while Table 3 gives 1.043/144, "
    "so no rectangle of the paper's area matches all four numbers, and chamfers or a "
    "barrel face only lower that measure (a free least-squares fit over width, height, "
    "chamfer and barrel collapses to a bare rectangle). The shipped shape therefore fixes "
    "realistic features — 45° edge breaks of 0.05 mm at both inner corners and a 5 µm "
    "barrel running face — and fits only the radial width a and axial height h by "
    "minimising the largest of the four relative residuals (Nelder–Mead): a = 3.2518 mm, "
    "h = 1.0717 mm. The residuals in the table are therefore the best a realistic rectangle-like "
    "section can do, all within 1 %; `paper_rectangle` is the paper's equivalent "
    "rectangle 3.244 × 1.067 mm for comparison."
)

#: SI to mm² and mm⁴, the display units of every figure and table (ringsuite.display).
_MM2, _MM4 = display_unit("m^2")[1], display_unit("m^4")[1]


def _v(case, key):
    return case.result.attrs[key].value


def _shear_centre_error(case) -> tuple[float, float]:
    """The stored bound on the shear centre's (y, z) error [m]; NaN in an older store."""
    a = case.result.attrs.get("shear_centre_error_estimate")
    return (math.nan, math.nan) if a is None else tuple(float(x) for x in a.value)


def section_rows(store) -> list[list[str]]:
    """One row per section: mm², mm⁴, mm, degrees (the library table's cells). The exact
    polygon integrals (A, centroid, I) to the table's digits; J, the shear centre and Is
    to the digits their stored bounds determine (:func:`to_error`)."""
    rows = []
    for c in store.cases_of_kind("section_properties"):
        yc, zc = _v(c, "centroid")
        ys, zs = _v(c, "shear_centre")
        ey, ez = (1e3 * e for e in _shear_centre_error(c))
        ya, za = 1e3 * _v(c, "y_alpha"), 1e3 * _v(c, "z_alpha")
        e_is = 2 * _MM2 * _v(c, "area") * (abs(ya) * ey + abs(za) * ez)   # mm⁴
        e_j = _MM4 * _v(c, "J_error_estimate") if "J_error_estimate" in c.result.attrs else (
            math.nan)
        rows.append([
            f"`{c.inputs['section']}`", fixed(_MM2 * _v(c, 'area'), 4),
            fixed(1e3 * yc, 4), fixed(1e3 * zc, 4),
            fixed(_MM4 * _v(c, 'Iyy'), 5), fixed(_MM4 * _v(c, 'Izz'), 5),
            fixed(_MM4 * _v(c, 'Iyz'), 5, sign=True), fixed(_MM4 * _v(c, 'I11'), 5),
            fixed(_MM4 * _v(c, 'I22'), 5), fixed(math.degrees(_v(c, 'principal_angle')), 3),
            to_error(_MM4 * _v(c, 'J'), e_j, 6), f"{_v(c, 'J_relative_error_estimate'):.1e}",
            to_error(1e3 * ys, ey, 4), to_error(1e3 * zs, ez, 4),
            to_error(ya, ey, 4, sign=True), to_error(za, ez, 4, sign=True),
            to_error(_MM4 * _v(c, 'Is'), e_is, 5), str(_v(c, "mesh_nodes"))])
    return rows


SECTION_HEADER = ["Section", "A (mm²)", "y_c (mm)", "z_c (mm)", "Iyy (mm⁴)", "Izz (mm⁴)",
                  "Iyz (mm⁴)", "I11 (mm⁴)", "I22 (mm⁴)", "principal angle (°)", "J (mm⁴)",
                  "J est. rel. error", "y_s (mm)", "z_s (mm)", "y_α (mm)", "z_α (mm)",
                  "Is (mm⁴)", "P2 nodes"]


def table3_rows(store) -> tuple[list[list[str]], list[str]]:
    """Table 3 beside ``paper_table3`` (and ``paper_rectangle`` when stored), Δ in %."""
    by_name = {c.inputs["section"]: c for c in store.cases_of_kind("section_properties")}
    shown = [n for n in ("paper_table3", "paper_rectangle") if n in by_name]
    rows = []
    for key, (sym, paper) in PAPER_TABLE3.items():
        scale, unit = (_MM2, "mm²") if key == "area" else (_MM4, "mm⁴")
        row = [f"{sym} = {key} ({unit})", fixed(scale * paper, 4)]
        for n in shown:
            c = by_name[n]
            ours = float(_v(c, key))
            # J carries its stored bound; A, Iyy, Izz are exact polygon integrals
            e = (float(_v(c, "J_error_estimate")) if key == "J" and "J_error_estimate"
                 in c.result.attrs else math.nan)
            row += [to_error(scale * ours, scale * e, 4),
                    to_error(percent_difference(ours, paper), 100 * e / paper, 2, sign=True)]
        rows.append(row)
    return rows, shown


def render_sections(store) -> Rendered:
    """The library table, the Table 3 comparison with the fit note, and the outlines."""
    cases = store.cases_of_kind("section_properties")
    parts = ["All shipped sections (y radial outward, z axial; centroid (y_c, z_c), shear "
             "centre (y_s, z_s) and its offset (y_α, z_α) from the centroid; J by P2 finite "
             "elements with the stated Richardson error estimate; principal angle from +y "
             "to the I11 axis):", "",
             markdown_table(SECTION_HEADER, section_rows(store)), ""]
    rows, shown = table3_rows(store)
    if "paper_table3" in shown:
        header = ["Property", "paper Table 3"]
        for n in shown:
            header += [f"`{n}`", "Δ (%)"]
        parts += ["The paper's Table 3 beside the fitted section (Δ = 100·(ours − paper)/paper):",
                  "", markdown_table(header, rows), "", FIT_NOTE, ""]
    fig = outline_figure(cases)
    return Rendered("\n".join(parts), {"outlines": fig} if fig is not None else {})


def outline_figure(cases):
    """Small multiples: each section outline (mm) with its centroid (+) and shear centre (×)."""
    if not cases:
        return None
    from matplotlib.figure import Figure

    n = len(cases)
    ncol = min(3, n)
    nrow = math.ceil(n / ncol)
    fig = Figure(figsize=(3.3 * ncol, 1.5 * nrow + 0.5), layout="constrained")
    fig.set_label("Section library: outlines (mm), centroid (+) and shear centre (×)")
    fig.suptitle("Section library: outlines in mm (y radial outward, z axial), centroid "
                 "and shear centre", fontsize=10)
    axes = fig.subplots(nrow, ncol, squeeze=False)
    for ax, c in zip(axes.flat, cases, strict=False):
        outer = 1e3 * np.asarray(c.result.arrays["outer"].value)
        holes = 1e3 * np.asarray(c.result.arrays["holes"].value)
        sizes = np.asarray(c.result.arrays["hole_sizes"].value, dtype=int)
        ring = np.vstack([outer, outer[:1]])
        ax.fill(ring[:, 0], ring[:, 1], color="0.85", lw=0)
        ax.plot(ring[:, 0], ring[:, 1], "k-", lw=0.8)
        start = 0
        for k in sizes:
            h = holes[start:start + k]
            start += k
            hr = np.vstack([h, h[:1]])
            ax.fill(hr[:, 0], hr[:, 1], color="white", lw=0)
            ax.plot(hr[:, 0], hr[:, 1], "k-", lw=0.8)
        yc, zc = (1e3 * x for x in _v(c, "centroid"))
        ys, zs = (1e3 * x for x in _v(c, "shear_centre"))
        ax.plot(yc, zc, "b+", ms=9, mew=1.5, label="centroid")
        ax.plot(ys, zs, "rx", ms=7, mew=1.5, label="shear centre")
        ax.set_title(f"{c.inputs['section']}  (J {_MM4 * _v(c, 'J'):.3f} mm⁴)", fontsize=8)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.set_xlabel("y (mm)", fontsize=7)
        ax.set_ylabel("z (mm)", fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=8)
    return fig


register_renderer("section_properties", render_sections)
