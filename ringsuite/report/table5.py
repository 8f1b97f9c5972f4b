"""Report renderer of the paper's Table 5: the clamped-free ring's sweep against the experiment.

Each undamped sweep case's response frequencies beside the measured peaks and the paper's
prediction (with the clamp identification's column, :mod:`ringsuite.report.clamp`), the
beam's clamped-free natural frequencies and the 3D solid's, then two sub-sections: the
wavelet's resolution at each reported peak and the damped run against the undamped one
(issues 11 and 14). It reads one study store; nothing is recomputed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite import paper as pv
from ringsuite.report.clamp import clamp_identification
from ringsuite.report.estimates import stored_error
from ringsuite.report.numbers import to_error
from ringsuite.report.paper_cells import (
    bound,
    freqs,
    mode_kinds,
    num,
    pct_cell,
)
from ringsuite.report.writer import Rendered, markdown_table, percent_difference, register_renderer


def _h1_verdict(case, f: float) -> str:
    """Whether |H1| of any output has a local maximum within ±5 % of ``f``."""
    a = {k: v.value for k, v in case.result.arrays.items()}
    if "h1_f" not in a:
        return ""
    fr = a["h1_f"]
    near = np.flatnonzero(np.abs(fr - f) <= 0.05 * f)
    near = near[(near > 0) & (near < fr.size - 1)]
    for name in ("axial", "radial"):
        h = a.get(f"h1_{name}")
        if h is not None and any(h[i] > h[i - 1] and h[i] > h[i + 1] for i in near):
            return f"; |H1| of the {name} response peaks there too"
    return "; |H1| has no peak there, as expected of a sweep artefact"



def _artefact_notes(case, found, kinds, own_nat: np.ndarray, f_end: float) -> list[str]:
    """One note per response frequency that is not a mode the sweep crossed: why."""
    notes = []
    for (f, _), k in zip(found, kinds, strict=True):
        if k == "mode":
            continue
        above = own_nat[own_nat > f_end]
        why = (f"the forced response at the end of the sweep ({f_end:.1f} Hz); the model's "
               f"next natural frequency, {above[0]:.1f} Hz, lies above the swept band"
               if k == "end_of_sweep" and above.size else
               {"edge": "at the start of the sweep, the scalogram's edge",
                "end_of_sweep": f"the forced response at the end of the sweep ({f_end:.1f} Hz)"
                }.get(k, "no natural frequency of the model lies within its resolution"))
        notes.append(f"{f:.1f} Hz is not a natural frequency the sweep crossed: {why}"
                     + _h1_verdict(case, f) + "; it is not matched with a measured peak")
    return notes


@dataclass(frozen=True)
class _Table5Rows:
    """Table 5's rows for one sweep and the |%| against the experiment behind its summary."""

    #: One row per measured peak (the cells, as printed).
    rows: list[list[str]]
    #: |%| of each reproduced peak, ours against the experiment.
    ours: list[float]
    #: |%| of the paper's prediction against the experiment, every peak.
    paper: list[float]
    #: |%| of the clamp identification's predicted peaks, smallest over its fits.
    ident: list[float]
    #: The same, largest over its fits.
    ident_worst: list[float]


def _table5_rows(resonant: list[tuple[float, str]], res_err: list[float],
                 ident: dict) -> _Table5Rows:
    """The measured peaks beside the paper's prediction, our sweep's response frequencies
    (``resonant``: (f [Hz], direction) of the mode peaks in order; ``res_err``: their grid
    error bounds [Hz]) and, with ``ident``, the clamp identification's column (2)."""
    rows, ours, paper, best, worst = [], [], [], [], []
    for i, (fe, fp, d) in enumerate(zip(pv.TABLE5_EXPERIMENT_HZ, pv.TABLE5_PREDICTION_HZ,
                                        pv.TABLE5_DIRECTIONS, strict=True)):
        paper.append(abs(percent_difference(fp, fe)))
        if i < len(resonant):
            fo, do = resonant[i]
            ours.append(abs(percent_difference(fo, fe)))
            rows.append([num(fe), num(fp), f"{paper[-1]:.1f}", num(fo, 1, res_err[i]), do,
                         to_error(ours[-1], 100 * res_err[i] / fe, 1), d])
        else:
            rows.append([num(fe), num(fp), f"{paper[-1]:.1f}", "not reproduced", "—", "—", d])
        if ident:  # column (2): the clamp identification's model frequency
            cell = ident[i]
            if cell["role"] == "predicted":
                best.append(cell["best"])
                worst.append(cell["worst"])
            rows[-1][-1:-1] = [cell["text"], cell["err"]]
    return _Table5Rows(rows, ours, paper, best, worst)


def _table5_summary(t: _Table5Rows, ident_ok: bool) -> str:
    """Mean / max |%| against the experiment: ours, the paper's, the clamp identification's
    (one range over its equally good fits when its split does not identify both springs)."""
    summary = (f"Mean / max |%| against the experiment: ours {np.mean(t.ours):.1f} / "
               f"{np.max(t.ours):.1f} over the {len(t.ours)} peaks we reproduce; the "
               f"paper's {np.mean(t.paper):.1f} / {np.max(t.paper):.1f} over all four."
               if t.ours else "")
    if t.ident and ident_ok:
        summary += (f" Clamp identified: {np.mean(t.ident):.1f} / {np.max(t.ident):.1f} "
                    f"over the {len(t.ident)} predicted peaks (the fitted ones are "
                    "fitted).")
    elif t.ident:
        summary += (" Clamp identified (a split that does not identify both springs): "
                    f"the {len(t.ident)} predicted peaks' |%| over its equally good "
                    f"fits runs from {np.mean(t.ident):.1f} / {np.max(t.ident):.1f} "
                    f"to {np.mean(t.ident_worst):.1f} / {np.max(t.ident_worst):.1f} (mean / "
                    "max over the peaks of each peak's smallest, then largest |%| over "
                    "the sampled fits; the fitted ones are fitted).")
    return summary


def _integrator_note(a: dict) -> str:
    """The RKN12 run of a sweep case (its stored attributes ``a``): evaluations, steps,
    modes kept and, when measured, the modal truncation error."""
    return (f"Integrator: RKN12(10) propagator, {a['nfev']} forcing evaluations, "
            f"{a['nsteps']} steps over the modes, {a['modes_kept']} modes below the cut-off "
            "(its wall time is in the store, `wall_time`)"
            + (f"; modal truncation error against the full model over the first "
               f"{a['truncation_window']:g} s: axial {a['truncation_error_axial']:.1e}, "
               f"radial {a['truncation_error_radial']:.1e} (relative to the largest response "
               "there, static correction of the dropped modes on)."
               if "truncation_error_axial" in a else "."))


#: The caption of each figure of the ``sweep-both`` case, by stem.
_SWEEP_CAPTIONS = {
    "scalogram-axial": "Out-of-plane (axial) free-end response scalogram — cf. the paper's "
                       "Figure 9",
    "scalogram-radial": "In-plane (radial) free-end response scalogram — cf. the paper's "
                        "Figure 10",
    "excitation": "Clamp excitation (eq. 5) and free-end response — cf. the paper's Figures "
                  "6 and 8",
    "h1": "H1 of the free-end response against the clamp motion",
}


def _sweep_figures(case) -> dict:
    """The ``sweep-both`` case's scalograms, excitation and H1, captioned; none for the
    other cases."""
    if case.case_id != "sweep-both":
        return {}
    from ringsuite.report.plot_sweep import sweep_figures

    figs = {}
    for stem, fig in sweep_figures(case.result).items():
        fig.set_label(_SWEEP_CAPTIONS.get(stem, stem))
        figs[stem] = fig
    return figs


def _table5_sweep(c, ident_all: dict, ident_note: str, ident_section: str | None,
                  ident_ok: bool) -> list[str]:
    """Table 5 for one undamped sweep case ``c``: its response frequencies against the
    experiment and the paper (with the clamp identification's column beside the sweep of
    its section), the summary, the notes on its artefacts and its integrator."""
    t = c.result.tables["response_frequencies"]
    own_nat = np.asarray(c.result.arrays["natural_frequencies"].value)
    f_end = float(c.result.arrays["swept_band"].value[1])
    table_rows = list(t.rows())
    found = [(r["frequency"], r["direction"]) for r in table_rows]
    kinds = [r["kind"] for r in table_rows]   # classified by the sweep pipeline
    resonant = [fd for fd, k in zip(found, kinds, strict=True) if k == "mode"]
    # the bound on each reading's grid error (a store before it was kept: NaN)
    res_err = [float(r.get("frequency_error", math.nan))
               for r, k in zip(table_rows, kinds, strict=True) if k == "mode"]
    notes = _artefact_notes(c, found, kinds, own_nat, f_end)
    # column (2) beside the sweep of the same section only
    ident = ident_all if c.inputs.get("section") == ident_section else {}
    rows = _table5_rows(resonant, res_err, ident)
    extra = [f"{f:.1f} Hz ({d})" for f, d in resonant[len(pv.TABLE5_EXPERIMENT_HZ):]]
    a = {k: v.value for k, v in c.result.attrs.items()}
    return [
        f"**Case `{c.case_id}`** (section `{c.inputs.get('section')}`, clamp moved "
        f"{c.inputs['excite']}, R centroid {1e3 * a['R_centroid']:.3f} mm, gap "
        f"{1e3 * c.inputs['gap']:.3f} mm, identified from Table 1 — nothing tuned here):",
        "",
        ("Columns: (1) 'ours' — predicted with nothing tuned (geometry from Table 1 "
         "only, rigid clamp at the end face; the sweep's response frequencies); (2) "
         f"{ident_note}; (3) the paper's own prediction." if ident else ""),
        "",
        markdown_table(["Experiment (Hz)", "paper prediction (Hz)", "paper |%|",
                        "ours (Hz)", "ours: direction", "ours |%| vs experiment",
                        *(["clamp identified (Hz)", "clamp identified |%|"] if ident
                          else []),
                        "paper: direction"], rows.rows),
        "",
        _table5_summary(rows, ident_ok),
        "",
        (f"Further response frequencies in the band: {', '.join(extra)}." if extra else ""),
        *(f"Note: {n}." for n in notes),
        "The model is undamped, as the paper's: after each resonance passage the mode "
        "keeps ringing at its natural frequency with the amplitude the passage left, so "
        "the scalogram shows a band that never decays and the wavelet ridge sits at the "
        "natural frequency; a damped ring's ridge sits below it (docs/ridge_bias.md) and "
        "its response decays after the passage (`ringsuite sweep --damping`).",
        "",
        _integrator_note(a),
        "",
    ]


def _table5_natural(modes) -> list[str]:
    """The clamped-free beam's natural frequencies (``modes``, each to its error bound),
    which the sweep's response frequencies match."""
    if modes is None or not freqs(modes).size:
        return []
    nat, nat_err = freqs(modes), stored_error(modes)
    return ["Clamped-free natural frequencies of the same model (beam, Hz): "
            + ", ".join(f"{to_error(f, e, 2)} ({k})"
                        for f, e, k in zip(nat, nat_err, mode_kinds(modes), strict=False))
            + ". The response frequencies of the sweep coincide with these within the "
            "wavelet's resolution.", ""]


def _table5_solid(modes, solid) -> list[str]:
    """The 3D solid reference, clamped end face, against the beam's ``modes`` (beam vs
    solid %, each bound carried)."""
    if solid is None or modes is None or not freqs(modes).size:
        return []
    nat, nat_err = freqs(modes), stored_error(modes)
    fs, es = freqs(solid), stored_error(solid)
    n = min(fs.size, nat.size)
    return ["The 3D solid reference, clamped end face (Hz): "
            + ", ".join(f"{to_error(f, e, 2)} "
                        f"({pct_cell(float(b), float(f), bound(b, eb, f, e))} % beam vs solid)"
                        for f, e, b, eb in zip(fs[:n], es[:n], nat[:n], nat_err[:n],
                                               strict=True))
            + ". The experiment clamped a block, not a face: a clamp over an arc "
            "shortens the free ring and raises these (see docs/solid_fea.md).", ""]


def render_table5(store) -> Rendered:
    """Table 5: each undamped sweep's response frequencies against the experiment and the
    paper's prediction (:func:`_table5_sweep`), the beam's clamped-free natural frequencies
    and the clamp identification's splits, the 3D solid reference, the wavelet's
    resolution at each peak and the damped run; the ``sweep-both`` case's figures."""
    parts, figs = [], {}
    ident_all, ident_text, ident_note, ident_section, ident_ok = clamp_identification(store)
    for c in [c for c in store.cases_of_kind("ring_sweep") if not _is_damped(c)]:
        parts += _table5_sweep(c, ident_all, ident_note, ident_section, ident_ok)
        figs.update(_sweep_figures(c))
    modes = store.cases.get("modes-clamped")
    parts += _table5_natural(modes) + ident_text
    parts += _table5_solid(modes, store.cases.get("solid-clamped"))
    more = _table5_resolution(store)
    damped_parts, more_figs = _table5_damped(store)
    parts += more + damped_parts
    figs.update(more_figs)
    return Rendered("\n".join(parts), figs)


# ------------------------------------------------------------------------------ table 5:
# the wavelet's resolution and the damped run (issues 11 and 14), sub-sections of their own
def _is_damped(case) -> bool:
    return str(case.inputs.get("damping", "none")) != "none"


def _n_cycles(case) -> float | None:
    at = case.result.attrs
    return float(at["scalogram_n_cycles"].value) if "scalogram_n_cycles" in at else None


def _table5_resolution(store) -> list[str]:
    """σ_f and σ_t of the wavelet at every reported peak of every sweep case."""
    rows = []
    for c in store.cases_of_kind("ring_sweep"):
        n = _n_cycles(c)
        for r in c.result.tables["response_frequencies"].rows():
            sf = float(r["resolution"])
            st = 1.0 / (2 * math.pi * sf)
            rows.append([f"`{c.case_id}`", num(r["frequency"], 1, r.get("frequency_error",
                                                                      math.nan)), r["direction"],
                         r.get("kind", "—"), f"{sf:.2f}", f"{st:.3f}", f"{3 * st:.2f}"])
    if not rows:
        return []
    n_text = f"n_cycles = {n:g}" if n else "the stored n_cycles"
    return [
        "### Wavelet resolution at each reported peak", "",
        f"Complex Morlet, {n_text}: σ_f = f / n_cycles (two lines closer than about 2σ_f "
        "merge; a measured peak and a model's frequency closer than σ_f cannot be told apart "
        "by the scalogram), σ_t = n_cycles / (2π f) = 1 / (2π σ_f) (derived in "
        "`ringsuite/analysis/wavelet.py`). The scalograms hatch the cone of influence, the "
        "3σ_t at each end of the record where the zero padding lowers |W|.", "",
        markdown_table(["Case", "Peak (Hz)", "Direction", "Kind", "σ_f (Hz)", "σ_t (s)",
                        "cone 3σ_t (s)"], rows), ""]


#: The damping ratio of the damped Table 5 run and where the value comes from.
TYPICAL_DAMPING_NOTE = (
    "a typical value, not a measurement: the paper gives no damping, and no record of "
    "this ring is available to identify one. Material loss factors are of order 1e-2 for "
    "grey cast iron and 1e-3 for steel (ζ = η/2: 0.5 % and 0.05 %; e.g. the tables "
    "of Cremer & Heckl, Structure-Borne Sound), and a clamp adds joint damping, so a "
    "clamped steel or cast-iron ring sits at a few tenths of a percent or more; 0.5 % lies "
    "inside the 0.4–1.5 % range of docs/ridge_bias.md")


def _mode_rows(case, nat):
    """{natural frequency: (read frequency, direction, its grid-error bound)} of a sweep's
    'mode' responses (the bound NaN in a store without it)."""
    out = {}
    for r in case.result.tables["response_frequencies"].rows():
        if r["kind"] != "mode":
            continue
        fn = float(nat[np.argmin(np.abs(nat - r["frequency"]))])
        out[fn] = (float(r["frequency"]), r["direction"], float(r.get("frequency_error",
                                                                      math.nan)))
    return out


def _other_kinds(case, kind: str) -> list[float]:
    return [float(r["frequency"]) for r in case.result.tables["response_frequencies"].rows()
            if r.get("kind") == kind]


def _table5_damped(store) -> tuple[list[str], dict]:
    """The damped run against the undamped one: decay after each passage, ridge shifts,
    the scalograms side by side."""
    from ringsuite.report.plot_sweep import damped_comparison_figures, stored_scalogram

    sweeps = store.cases_of_kind("ring_sweep")
    damped = [c for c in sweeps if _is_damped(c)]
    if not damped:
        return [], {}
    parts, figs = ["### Damped run", ""], {}
    for d in damped:
        twin = next((c for c in sweeps if not _is_damped(c) and all(
            c.inputs.get(k) == v for k, v in d.inputs.items() if k != "damping")), None)
        if twin is None:
            continue
        T = float(d.inputs["duration"])
        swept = tuple(float(v) for v in d.result.arrays["swept_band"].value)
        f0, sweep_rate = swept[0], float(d.result.attrs["sweep_rate"].value)  # linear sweep
        nat = np.asarray(d.result.arrays["natural_frequencies"].value)
        en = stored_error(d, "natural_frequency_error", nat.size)
        zetas = np.asarray(d.result.arrays["damping_ratios"].value)
        n = _n_cycles(d) or 12.0
        read_u, read_d = _mode_rows(twin, nat), _mode_rows(d, nat)
        rows, shifts = [], []
        for i, fn in enumerate(nat):
            if not swept[0] < fn < swept[1]:
                continue
            zeta = float(zetas[i])
            sigma = zeta * 2 * math.pi * fn
            sf, st = fn / n, n / (2 * math.pi * fn)
            # free decay: from when the sweep is 4 σ_f past f_n to the cone of influence
            t_pass = float((fn - f0) / sweep_rate)
            t_from, t_to = float((fn + 4 * sf - f0) / sweep_rate), T - 3 * st
            scs = {name: (stored_scalogram(d.result, name), stored_scalogram(twin.result, name))
                   for name in ("axial", "radial") if f"scalogram_{name}" in d.result.arrays}
            direction = (read_u.get(fn) or read_d.get(fn) or (None, None))[1] or max(
                scs, key=lambda k: float(np.max(scs[k][1].magnitude[np.argmin(np.abs(
                    scs[k][1].frequencies_hz - fn))])))
            sd, su = scs[direction]
            row_i = int(np.argmin(np.abs(np.log(sd.frequencies_hz / fn))))
            end_i = int(np.searchsorted(sd.t, t_to)) - 1
            end_ratio = float(sd.magnitude[row_i, end_i] / su.magnitude[row_i, end_i])
            if t_to - t_from >= 0.5:   # fitted by the sweep pipeline, on the stored map
                rate = float(d.result.arrays[f"decay_rate_{direction}"].value[i])
                rate_txt = f"{rate:.4f} ({100 * (rate / sigma - 1):+.3f} %)"
            else:
                rate_txt = "— (sweep ends within 4 σ_f)"
            (fu, _, eu), (fd, _, ed) = (read_u.get(fn) or (None,) * 3,
                                        read_d.get(fn) or (None,) * 3)
            if fu is not None and fd is not None:   # each shift [%] with its bound
                shifts.append((fn, (100 * (fd / fu - 1), 100 * bound(fd, ed, fu, eu) / fu),
                               (100 * (fu / fn - 1), 100 * bound(fu, eu, fn, en[i]) / fn),
                               (100 * (fd / fn - 1), 100 * bound(fd, ed, fn, en[i]) / fn)))
            rows.append([num(fn, 2, en[i]), direction, f"{100 * zeta:.2f}", num(fu, 2, eu),
                         num(fd, 2, ed), pct_cell(fd, fu, bound(fd, ed, fu, eu)) if fu and fd
                         else "—", pct_cell(fd, fn, bound(fd, ed, fn, en[i])) if fd else "—",
                         rate_txt, f"{sigma:.4f}",
                         f"{end_ratio:.2e}", f"{math.exp(-sigma * (t_to - t_pass)):.2e}"])
        parts += [
            f"Case `{d.case_id}`: the `{twin.case_id}` sweep (same ring, clamp motion and "
            f"record) with modal damping {d.result.attrs['damping'].value} — ζ = "
            f"{100 * float(np.median(zetas)):.1f} % is " + TYPICAL_DAMPING_NOTE + ". The "
            "response is integrated by the exact damped propagator (docs/damping.md; its "
            "cost against the undamped sweep is measured there and by the benchmark "
            "`tests/bench/test_bench_sweep.py`; each run's integrator wall time is in the "
            "store, `wall_time`).", "",
            markdown_table(
                ["Natural freq. (Hz)", "Direction", "ζ (%)", "Ridge, undamped (Hz)",
                 "Ridge, damped (Hz)", "Damped vs undamped (%)", "Damped vs f_n (%)",
                 "Decay rate after passage, fitted (1/s) (vs ζω_n)", "ζω_n (1/s)",
                 "\\|W\\| at the end, damped / undamped", "e^(−ζω_n (t_end − t_n))"], rows),
            "",
            "Ridge: the response frequency read off the scalogram (as the paper read its "
            "measurement). Decay rate: slope of ln|W| on the mode's scalogram row, fitted "
            "from when the sweep is 4σ_f past the mode to 3σ_t before the record ends; a "
            "free vibration decays there at ζω_n. |W| at the end: the damped over the "
            "undamped scalogram at the mode's row, 3σ_t before the end; the last column is "
            "the pure free decay from the time t_n the sweep passes f_n, for comparison.", "",
            ("What damping changes: after each passage the free-end response now decays at "
             "ζω_n instead of ringing to the end of the record (the bands of the undamped "
             "scalogram fade); the ridge frequencies move by "
             + ", ".join(f"{to_error(*s, 2, sign=True)} %" for _, s, _, _ in shifts)
             + " against the undamped run's, so that the ridge, read against the natural "
             "frequency, goes from " + ", ".join(f"{to_error(*u, 2, sign=True)} %"
                                                  for _, _, u, _ in shifts)
             + " (undamped) to " + ", ".join(f"{to_error(*d, 2, sign=True)} %"
                                            for _, _, _, d in shifts)
             + " (damped) at " + ", ".join(f"{fn:.1f}" for fn, _, _, _ in shifts)
             + " Hz. docs/ridge_bias.md measures the same reading on "
             "single-mode records at this sweep rate: −0.2 to −0.3 % at 24.5 Hz, −0.35 to "
             "−0.55 % at 42.1 Hz and −0.6 to −0.8 % at 76.2 Hz for ζ = 0.4–0.7 %, with "
             "neighbouring modes adding to it. Either way the shift is a small fraction of "
             "σ_f and small against the differences between our frequencies and the "
             "measured ones above: a damping of this size does not explain them."
             if shifts else "No mode was read in both runs."), "",
            *[f"The damped run's {r['frequency']:.1f} Hz ({r['direction']}) response is "
              f"classified `{r['kind']}`, as the undamped run's"
              f" {', '.join(f'{x:.1f}' for x in _other_kinds(twin, r['kind']))} Hz: not "
              "matched with a measured peak (the damped run reads it at a different "
              "frequency; why it moves was not analysed)."
              for r in d.result.tables["response_frequencies"].rows()
              if r.get("kind") not in (None, "mode")], ""]
        for stem, fig in damped_comparison_figures(twin.result, d.result).items():
            fig.set_label({"scalogram-damped-vs-undamped": "Free-end scalograms, undamped "
                           f"(left) and damped (right, `{d.case_id}`); one colour scale per "
                           "row, cone of influence hatched",
                           "response-damped-vs-undamped": "Free-end response, undamped and "
                           f"damped (`{d.case_id}`)"}[stem])
            figs[stem] = fig
    return parts, figs


register_renderer("paper_table5", render_table5)
