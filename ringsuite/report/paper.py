"""Report renderers of the paper's tables: identify, Table 1, Table 4 (Table 5:
:mod:`ringsuite.report.table5`, re-exported here).

Each renderer reads one study store (nothing is recomputed) and writes the
paper's table with our values beside it and the percentage differences
100·(ours − paper)/paper. Solid-FE cases (kind ``solid_modes``) are shown when
the study has them.
"""

from __future__ import annotations

import math

from ringsuite import paper as pv
from ringsuite.report.estimates import stored_error
from ringsuite.report.numbers import fixed
from ringsuite.report.paper_cells import bound, freqs, mode_kinds, num, pct_cell
from ringsuite.report.table5 import render_table5 as render_table5  # its home since the split
from ringsuite.report.writer import Rendered, markdown_table, percent_difference, register_renderer
from ringsuite.study.case_result import stored_material


def _pct(ours: float | None, paper: float | None) -> str:
    d = percent_difference(ours, paper) if ours is not None and paper is not None else math.nan
    return "—" if not math.isfinite(d) else fixed(d, 1, sign=True)   # no "-0.0"


def _mode(case, m: int) -> tuple[float | None, float]:
    """Mode ``m``'s frequency of ``case`` and its stored error bound [Hz] (None: no case)."""
    if case is None:
        return None, math.nan
    return float(freqs(case)[m]), float(stored_error(case)[m])


def _find(store, kind: str, **inputs):
    for c in store.cases_of_kind(kind):
        if all(c.inputs.get(k) == v for k, v in inputs.items()):
            return c
    return None


# ------------------------------------------------------------------------------ identify
def _g_note(beam_case) -> str:
    """Which shear modulus each model of a table used (they differ: 69.8 vs 69.2 GPa)."""
    mat = stored_material(beam_case.result) if beam_case is not None else None
    g = mat.G if mat is not None else (beam_case.inputs.get("G") if beam_case else None)
    beam = f"G = {g / 1e9:.1f} GPa" if g else "the study's G"
    return (f"Shear modulus: beam columns {beam} (the paper's Table 3 value); the 3D solid "
            "knows only E and ν, so G = E/2(1+ν) = 69.2 GPa there.")


def render_identify(store) -> Rendered:
    parts = []
    for c in store.cases_of_kind("beam_identify"):
        a = {k: v.value for k, v in c.result.attrs.items()}
        rows = []
        e_gap = 1e3 * a.get("gap_error", math.nan)   # the chosen reading's bound [mm]
        for reading in c.inputs["readings"]:
            rows.append([reading, num(1e3 * a[f"gap_{reading}"], 3,
                                      e_gap if reading == a["reading"] else math.nan),
                         f"{100 * a[f'rms_{reading}']:.2f}"])
        fit = c.result.tables["fit"]
        frows = [[str(r["mode"]), num(r["target"]), num(r["fitted"], 2, r.get("fitted_error",
                                                                                    math.nan)),
                  pct_cell(r["fitted"], r["target"], r.get("fitted_error", 0.0))]
                 for r in fit.rows()]
        parts += [
            f"Case `{c.case_id}` (section `{c.inputs.get('section', 'properties')}`, "
            f"R = {1e3 * c.inputs['R']:.2f} mm): for each reading of R the free gap is fitted "
            "to the targets (least squares on relative errors, curved beam model).",
            "",
            markdown_table(["Reading of R", "Fitted gap (mm)", "RMS error (%)"], rows),
            "",
            f"**Identified: R is the {a['reading']} radius** (centroid radius "
            f"{1e3 * a['R_centroid']:.3f} mm), **gap = {num(1e3 * a['gap'], 3, e_gap)} mm**, "
            "RMS error "
            f"{100 * a['rms_error']:.2f} %. One parameter (the gap) fits three frequencies, "
            "so the readings are told apart by how well the best gap fits all three: "
            "in-plane and out-of-plane modes scale differently with radius and length.",
            "",
            markdown_table(["Mode", "Target (Hz)", "Fitted model (Hz)", "Diff (%)"], frows),
            "",
        ]
    return Rendered("\n".join(parts))


# ------------------------------------------------------------------------------ table 1
def render_table1(store) -> Rendered:
    cols = []  # (heading, frequencies, paper column)
    for sec, paper, label in (("paper_rectangle", pv.TABLE1_RECTANGLE_HZ, "rectangle"),
                              ("paper_table3", pv.TABLE1_ACTUAL_HZ, "real section")):
        curved = _find(store, "beam_modes", section=sec, formulation="curved")
        straight = _find(store, "beam_modes", section=sec, formulation="paper")
        solid = _find(store, "solid_modes", section=sec)
        cols.append((label, paper, curved, straight, solid))
    header = ["Mode"]
    for label, *_ in cols:
        header += [f"paper FEA, {label}", "curved beam", "%", "straight beam (eqs. 1–4)", "%",
                   "3D solid", "%"]
    rows = []
    for m in range(3):
        row = [str(m + 1)]
        for _, paper, curved, straight, solid in cols:
            row.append(num(paper[m]))
            for case in (curved, straight, solid):
                f, e = _mode(case, m)
                row += [num(f, 1, e), pct_cell(f, paper[m], e)]
        rows.append(row)
    parts = ["Free-free, lowest three elastic modes, at the geometry identified from the "
             "rectangle's column (studies/identify.toml). The rectangle column was fitted "
             "(one parameter, the gap, for three modes); the real-section column is a "
             "prediction.", _g_note(cols[0][2]), "", markdown_table(header, rows), ""]
    curved_rect, curved_real = cols[0][2], cols[1][2]
    if curved_rect is not None and curved_real is not None:
        fr, fa = freqs(curved_rect)[:3], freqs(curved_real)[:3]
        paper_shift = [100 * (a / r - 1) for a, r in zip(pv.TABLE1_ACTUAL_HZ,
                                                          pv.TABLE1_RECTANGLE_HZ, strict=True)]
        ours_shift = 100 * (fa / fr - 1)
        parts += [
            "Shift from rectangle to real section, paper FEA vs ours (curved beam): " + ", ".join(
                f"mode {m + 1}: {paper_shift[m]:+.1f} % vs {ours_shift[m]:+.1f} %"
                for m in range(3)) + ".",
            "",
            "The paper's Table 3 properties (which our real section matches within 1 %) "
            "differ from the rectangle's by about 2 % in Jyy and Jzz at the same area, so "
            "they cannot produce the +5.6 % shift of the paper's in-plane mode 2: the paper's "
            "FEA of the 'actual ring' used a section (its Figure 5, not available) whose "
            "properties are not those of Table 3.",
            "",
        ]
    figs = {}
    for label, _, curved, _, _ in cols:
        if curved is not None:
            figs[f"modes-{label.replace(' ', '-')}"] = _mode_figure(
                curved, f"Free-free modes, {label} (curved beam) — cf. the paper's Figure 3")
    return Rendered("\n".join(parts), figs)


def _mode_figure(case, title: str):
    from ringsuite.report.plot_modes import mode_shape_figure

    a = {k: v.value for k, v in case.result.arrays.items()}
    at = {k: v.value for k, v in case.result.attrs.items()}
    fig = mode_shape_figure(a["s"], a["shapes"], a["frequencies"], mode_kinds(case),
                            at["R_centroid"], at["gap_used"], count=6, title=title)
    fig.set_label(title)
    return fig


# ------------------------------------------------------------------------------ table 4
def render_table4(store) -> Rendered:
    euler = store.cases.get("paper-euler")
    curved = store.cases.get("curved-table3")
    solid = store.cases_of_kind("solid_modes")
    solid = solid[0] if solid else None
    rows = []
    for m in range(2):
        (fe, ee), (fc, ec), (fs, es) = _mode(euler, m), _mode(curved, m), _mode(solid, m)
        rows.append([str(m + 1), num(pv.TABLE4_EULER_HZ[m]), num(fe, 2, ee),
                     pct_cell(fe, pv.TABLE4_EULER_HZ[m], ee), num(pv.TABLE4_FEA_HZ[m]),
                     _pct(pv.TABLE4_EULER_HZ[m], pv.TABLE4_FEA_HZ[m]), num(fc, 1, ec),
                     pct_cell(fc, pv.TABLE4_FEA_HZ[m], ec), num(fs, 1, es),
                     pct_cell(fc, fs, bound(fc, ec, fs, es))])
    L = euler.result.attrs["length"].value if euler else math.nan
    parts = [
        f"The paper's Euler ring model is its straight-beam formulation (eqs. 1–4, Table 3 "
        f"properties) at the developed length L = {L:.5f} m that its 77.2 Hz implies; the "
        "second mode is then a genuine check. Our curved beam (real section, identified "
        "geometry) against the paper's FEA and against our 3D solid:", "",
        markdown_table(["Mode", "paper Euler (Hz)", "ours, eqs. 1–4 (Hz)", "% vs paper Euler",
                        "paper FEA (Hz)", "paper Euler vs FEA %", "ours, curved (Hz)",
                        "% vs paper FEA", "ours, 3D solid (Hz)", "curved vs solid %"], rows),
        "",
        "The straight beam has no curvature: it misses the FEA by −11 % / +10 %, "
        "the curved model closes most of that gap with no parameter fitted to Table 4.",
        "",
        _g_note(curved),
    ]
    return Rendered("\n".join(parts))


register_renderer("paper_identify", render_identify)
register_renderer("paper_table1", render_table1)
register_renderer("paper_table4", render_table4)
