"""Table 5's clamp identification in the report: what the peaks determine, and no more.

Reads the ``clamp_identification`` case (nothing recomputed). A split's stiffnesses and
frequencies are printed as the set of equally good fits the case stored: an identifiable
split's values to the digits its linearised interval guarantees, a not-identifiable
split's as intervals (never its best fit, an arbitrary point of a valley that moves by
decades with the last bits of the input; docs/reproducibility.md).
"""

from __future__ import annotations

import math

import numpy as np

from ringsuite.report.numbers import fixed, interval, to_uncertainty
from ringsuite.report.writer import markdown_table, percent_difference

__all__ = ["clamp_identification"]


def _pct(f: float, fe: float) -> str:
    """100·(f − fe)/fe to 0.1, signed, a rounded zero always '+0.0' (a fitted peak's
    residual of 1e-9 has no sign worth printing)."""
    return fixed(percent_difference(f, fe), 1, sign=True)


def _range(r, i: int) -> tuple[float, float]:
    """The frequency range [Hz] of peak ``i``, rounded outward to 0.1 Hz."""
    lo, hi = float(r[f"f_{i + 1}_lo"]), float(r[f"f_{i + 1}_hi"])
    return math.floor(10 * lo + 1e-9) / 10, math.ceil(10 * hi - 1e-9) / 10


def _abs_pct_range(r, i: int, fe: float) -> tuple[float, float]:
    """Smallest and largest |%| against ``fe`` over the peak's range."""
    lo, hi = _range(r, i)
    ends = [abs(percent_difference(lo, fe)), abs(percent_difference(hi, fe))]
    return (0.0 if lo <= fe <= hi else min(ends)), max(ends)


def _cell(r, i: int, fe: float) -> str:
    """A peak's cell: 'Hz (% vs experiment)' if determined, else the range and its %."""
    if r["identifiable"] == "yes":
        f = float(r[f"f_{i + 1}"])
        half = 0.5 * (float(r[f"f_{i + 1}_hi"]) - float(r[f"f_{i + 1}_lo"]))
        text = f"{f:.1f}" + (f" ± {half:.1g}" if half >= 0.05 else "")
        return f"{text} ({_pct(f, fe)})"
    lo, hi = _range(r, i)
    if hi - lo < 0.05:
        return f"{lo:.1f} ({_pct(lo, fe)})"
    return f"[{lo:.1f}–{hi:.1f}] ({_pct(lo, fe)} to {_pct(hi, fe)})"


def _k_cell(r, q: str) -> str:
    """A stiffness: to its guaranteed digits if identifiable, else its interval."""
    k, lo, hi = (float(r[f"k_{q}{e}"]) for e in ("", "_lo", "_hi"))
    side = str(r[f"k_{q}_open"])
    if r["identifiable"] == "yes" and side == "no":
        return to_uncertainty(k, 0.5 * (hi - lo), max_decimals=3)
    return interval(lo, hi, "below" in side, "above" in side)


def _errors(r, peaks: np.ndarray) -> str:
    """The last column: mean / max |%| of the predicted peaks (identifiable), else the
    worst |%| over the range."""
    pred = [i for i in range(peaks.size) if r[f"role_{i + 1}"] == "predict"]
    if not pred:
        return "—"
    if r["identifiable"] == "yes":
        return f"{100 * r['predict_mean_abs_error']:.1f} / {100 * r['predict_max_abs_error']:.1f}"
    return f"up to {max(_abs_pct_range(r, i, float(peaks[i]))[1] for i in pred):.1f}"


def _column(head, peaks: np.ndarray) -> dict:
    """Table 5's column (2): peak index -> the headline split's cell, role and errors."""
    out = {}
    for i, fe in enumerate(peaks):
        role = "fitted" if head[f"role_{i + 1}"] == "fit" else "predicted"
        if head["identifiable"] == "yes":
            f = float(head[f"f_{i + 1}"])
            err = abs(percent_difference(f, float(fe)))
            out[i] = {"text": f"{f:.1f} ({role})", "err": f"{err:.1f}",
                      "best": err, "worst": err, "role": role}
        else:
            lo, hi = _range(head, i)
            best, worst = _abs_pct_range(head, i, float(fe))
            same = hi - lo < 0.05
            out[i] = {"text": (f"{lo:.1f}" if same else f"[{lo:.1f}–{hi:.1f}]") + f" ({role})",
                      "err": f"{worst:.1f}" if same else f"{best:.1f}–{worst:.1f}",
                      "best": best, "worst": worst, "role": role}
    return out


def clamp_identification(store) -> tuple[dict, list[str], str, str | None, bool]:
    """Column (2) of Table 5 (:func:`_column`), the table of every split, the column's
    heading note, the identification's section and whether the headline split is
    identifiable; empty without a ``clamp_identification`` case."""
    cases = store.cases_of_kind("clamp_identification")
    if not cases:
        return {}, [], "", None, False
    c = cases[0]
    rows = list(c.result.tables["splits"].rows())
    peaks = np.asarray(c.result.arrays["peaks"].value)
    names = str(c.result.attrs["compliances"].value).split()
    head = next(r for r in rows if r["split"] == c.inputs["headline_split"])
    table_rows = []
    for r in rows:
        cells = [r["split"], r["fit_on"] + " Hz", (r["predict"] + " Hz") if r["predict"] else "—"]
        cells += [_k_cell(r, q) for q in names]
        cells.append(f"yes ({r['conditioning']:.1g})" if r["identifiable"] == "yes"
                     else "no (< 0.01)")
        cells += [_cell(r, i, float(fe)) + ("" if r[f"role_{i + 1}"] == "fit" else " *")
                  for i, fe in enumerate(peaks)]
        cells.append(_errors(r, peaks))
        table_rows.append(cells)
    text = [_intro(c, peaks, names), "",
            markdown_table(["split", "fitted on", "predicting", *[f"k_{q}" for q in names],
                            "identifiable (conditioning)", *[f"{fe:g} Hz" for fe in peaks],
                            "predicted mean / max |%|"], table_rows), ""]
    ident = head["identifiable"] == "yes"
    note = (f"clamp identified: fitted on {head['fit_on']} Hz, predicting "
            f"{head['predict']} Hz (split '{head['split']}', chosen before fitting; "
            "natural frequencies"
            + (")" if ident else "; this split does not identify both springs: [lo–hi] is "
               "the range over its equally good fits, |%| its smallest–largest there)"))
    return _column(head, peaks), text, note, c.inputs.get("section"), ident


def _intro(c, peaks: np.ndarray, names: list[str]) -> str:
    """The paragraph above the table of every split."""
    rigid = np.asarray(c.result.arrays["rigid_frequencies"].value)
    fams = str(c.result.attrs["families"].value).split()
    lo_b, hi_b = (f"{10.0 ** b:g}" for b in c.inputs["log10_bounds"])
    return (
        "**Clamp identification** (case `clamp-identification`, every split): the clamp's "
        + " and ".join(f"`{q}`" for q in names) + " springs (N·m/rad; every other clamp "
        "quantity rigid) fitted by least squares on the relative errors of the fit peaks; "
        "the quantity compared is the clamped beam model's **natural frequency** (no sweep "
        "is run for this column). Peak i is matched with the model's mode of family "
        + ", ".join(f"{fe:g} Hz → {fa}" for fe, fa in zip(peaks, fams, strict=True))
        + " (the k-th peak of a family with the family's k-th mode), so 94.8 Hz, which "
        "the paper calls radial, is read as the model's third out-of-plane mode "
        f"({rigid[-1]:.1f} Hz with a rigid clamp): the model's second in-plane mode lies far "
        "above. What a split determines is the set of equally good fits, those whose RMS "
        "relative error is within 0.05 percentage points of the best (docs/clamp.md, "
        "\"What the peaks determine\"). 'identifiable: no' marks a split whose fit peaks "
        "do not fix both stiffnesses (the smallest singular value of the fit Jacobian in "
        "log k, 'conditioning', below 1 % of the largest, or that set, linearised, wider "
        "than 0.75 decade: 76.0 Hz, in-plane, depends on neither, and 27.3 and 42.3 Hz "
        "move nearly alike with both): its best fit is an "
        "arbitrary point of that set, so the table gives the set, taken on the grid of "
        "model evaluations (49 × 49 over the bounds, 0.125 decade apart; no fit; the "
        "cells that may hold a point of it, a superset at the grid's resolution): each "
        f"stiffness's interval (rounded outward to two figures; '≥' / '≤' where it "
        f"reaches a search bound, 'not determined' where it spans both, {lo_b}–{hi_b}) "
        "and each frequency's range [lo–hi] over those cells. An identifiable split's "
        "values are printed to the finest unit exceeding the half-width of "
        "their linearised interval (frequencies to 0.1 Hz, ± the half-width where it reaches "
        "0.05 Hz). "
        "Cells: model Hz (% vs experiment), * = predicted; the last column: mean / max |%| "
        "of the predicted peaks, or the worst over the range.")
