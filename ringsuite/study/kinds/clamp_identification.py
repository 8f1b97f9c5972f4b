"""Case kind ``clamp_identification``: clamp compliances fitted to some measured peaks,
the others predicted, for every split.

The model is the clamped-free curved beam with finite clamp springs (the point clamp's
``clamp springs``, :data:`ringsuite.beam.model.CLAMP_QUANTITIES`) for the
``compliances`` named (default one out-of-plane bending, ``rot_r``, and one torsional
stiffness, ``phi``, N·m/rad); every other clamp quantity stays rigid. The quantity
compared is the model's **natural frequency** (no sweep is run): measured peak i is the
model's k-th mode of family ``families[i]`` (``in-plane`` / ``out-of-plane`` by strain
energy), k counting the earlier peaks of that family, so a mode that changes place in
the spectrum keeps its peak.

Splits: every pair of peaks fitted with the other two predicted, every leave-one-out
(fit on the rest, predict one), and the fit on all (no prediction); all are reported,
none is selected. The fit minimises Σ (f_i / f_meas,i − 1)² over the fit peaks in
log10 of the stiffnesses within ``log10_bounds``, started from the best
:data:`STARTS` points of one grid shared by all splits (the lowest cost kept).

What the peaks determine is the set of equally good fits, {k : RMS ≤ floor +
:data:`PROFILE_TOL`}, reported for every split as the interval of each stiffness
(``k_<q>_lo``/``_hi``, open at a bound: ``k_<q>_open``) and the range of every peak's
frequency (``f_<i>_lo``/``_hi``). A split is identifiable when the smallest singular value
of the fit residuals' Jacobian in log10 k is at least :data:`RANK_TOL` of the largest and
the set, linearised about the best fit, is narrower than :data:`COARSE_STEP` in every
stiffness; its set is that ellipse. Otherwise (e.g. an in-plane peak does not depend on
``rot_r`` or ``phi``, and the two lowest out-of-plane peaks move nearly alike with both)
its best fit is an arbitrary point of a valley, which moves by decades with the last bits
of the input, and the set is taken on the shared grid of model evaluations, floor its
lowest RMS (:func:`_grid_set`). The derivation and the measured numbers: docs/clamp.md,
"What the peaks determine".
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
from scipy.optimize import least_squares

from ringsuite import paper as pv
from ringsuite.beam.clamp import CLAMP_QUANTITIES, CLAMP_UNITS, clamp_model_kwargs
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import frequencies_and_kinds
from ringsuite.section.library import library_version
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.kinds.beam import (
    _GAP,
    CLAMP_PARAMS,
    MATERIAL_OUTPUTS,
    MODEL_PARAMS,
    SECTION_PARAMS,
    _check_section,
    material_attrs,
    ring_of,
)
from ringsuite.study.progress import case_progress
from ringsuite.study.registry import Param, ParamError, register_case_kind

FAMILIES = ("in-plane", "out-of-plane")
#: Grid points per stiffness of the shared grid, evenly in log10 k over the bounds (0.125
#: decade apart on the default six decades): the fits' starts and, for a not-identifiable
#: split, the set of equally good fits (:func:`_grid_set`).
GRID_POINTS = 49
#: Local fits per split, from the best grid points (the lowest cost is kept).
STARTS = 4
#: How far the cut of the grid set may move from RMS_floor + PROFILE_TOL to sit in a gap
#: between the grid's RMS values (:func:`_cut`; 2 % of the tolerance).
CUT_ROOM = 1e-5
#: An identifiable split's linearised set must be narrower than this in every log10 k
#: [decades] (otherwise it is a valley, and the grid describes it).
COARSE_STEP = 0.75
#: Relative singular value of the fit Jacobian (in log10 k) below which a split counts as
#: not identifiable: along that direction a decade of stiffness moves the fit residuals
#: by less than 1 % of what a decade moves them along the best-determined one.
RANK_TOL = 1e-2
#: The fit's tolerance: the set of equally good fits is {k : RMS relative error ≤ the best
#: fit's + PROFILE_TOL} (absolute, 0.05 percentage points; docs/clamp.md, "What the
#: peaks determine").
PROFILE_TOL = 5e-4
#: The local fits' solver settings: converged to the model's noise (its frequencies carry
#: ~1e-8 relative noise, so a step of 1e-3 decade, central differences; a fit that
#: stops early stops where its path happened to be, which the last bits decide).
_SOLVER = {"jac": "3-point", "diff_step": 1e-3, "xtol": 1e-10, "ftol": 1e-10, "gtol": 1e-10,
           "max_nfev": 100}


class _SpringModel:
    """The clamped beam with the fitted clamp springs, built once.

    ``build_model`` with unit springs on ``names``; a spring k_q adds k_q Tᵀ c_qᵀ c_q T
    to the reduced K (``c_q`` the model's own clamp row of q), so other stiffnesses
    are the same model with K patched, not rebuilt.
    """

    def __init__(self, ring, params: dict, names: list[str]) -> None:
        self.model = build_model(ring, "clamped-free", params["formulation"],
                                 params["discretisation"], params.get("n"),
                                 clamp_springs={q: 1.0 for q in names},
                                 **{k: v for k, v in clamp_model_kwargs(params).items()
                                    if k == "clamp_arc"})
        m = self.model
        self.names = names
        self.unit = {q: (m.T.T @ (m.clamp_rows[q].T @ m.clamp_rows[q]) @ m.T).tocsr()
                     for q in names}
        self.K0 = (m.K - sum(self.unit.values())).tocsr()

    def modes(self, stiffness: dict[str, float], n_modes: int):
        """The frequencies [Hz] and kinds of the lowest ``n_modes`` (SI ``stiffness``)."""
        K = self.K0 + sum(float(stiffness[q]) * self.unit[q] for q in self.names)
        return frequencies_and_kinds(replace(self.model, K=K.tocsr(), springs=dict(stiffness)),
                                     n_modes)


def _peak_frequencies(modes: tuple[np.ndarray, tuple[str, ...]],
                      families: list[str]) -> np.ndarray:
    """The model frequency [Hz] of each peak (by family and order), NaN if missing;
    ``modes`` the frequencies [Hz] and kinds of :func:`frequencies_and_kinds`."""
    frequencies_hz, kinds = modes
    out = np.full(len(families), np.nan)
    seen = {f: 0 for f in FAMILIES}
    for i, fam in enumerate(families):
        idx = [j for j, k in enumerate(kinds) if k == fam]
        if seen[fam] < len(idx):
            out[i] = frequencies_hz[idx[seen[fam]]]
        seen[fam] += 1
    return out


def model_frequencies(ring, params: dict, stiffness: dict[str, float],
                      families: list[str], n_modes: int) -> np.ndarray:
    """The frequency [Hz] of each peak's mode with clamp springs ``stiffness`` (SI)."""
    model = build_model(ring, "clamped-free", params["formulation"], params["discretisation"],
                        params.get("n"), clamp_springs=stiffness,
                        **{k: v for k, v in clamp_model_kwargs(params).items()
                           if k == "clamp_arc"})
    return _peak_frequencies(frequencies_and_kinds(model, n_modes), families)


def splits(n: int) -> list[tuple[str, tuple[int, ...]]]:
    """Every split of ``n`` peaks: pairs fitted, leave-one-out, all (0-based fit indices)."""
    out = [(f"pair {a + 1},{b + 1}", (a, b)) for a, b in itertools.combinations(range(n), 2)]
    out += [(f"leave out {i + 1}", tuple(j for j in range(n) if j != i)) for i in range(n)]
    out.append(("all", tuple(range(n))))
    return out


def _jacobian(freqs, x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """d f_i / d log10 k_j [Hz] of every peak at ``x`` (central differences, one-sided at
    a bound)."""
    h = 1e-3
    cols = []
    for e in np.eye(x.size):
        a, b = np.clip(x - h * e, lo, hi), np.clip(x + h * e, lo, hi)
        cols.append((freqs(b) - freqs(a)) / float(np.sum(b - a)))
    return np.stack(cols, axis=1)


def _linear_ranges(x: np.ndarray, jac_f: np.ndarray, peaks: np.ndarray, fit: np.ndarray,
                   room: float, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """An identifiable split's set {rms ≤ rms_best + PROFILE_TOL}, linearised: the residual
    r(x*+δ) ≈ r* + Jδ with Jᵀr* = 0 gives |r|² = |r*|² + δᵀJᵀJδ ≤ n (rms_best + tol)² =:
    |r*|² + c², an ellipse; its extent along log10 k_j is c √(C_jj) and along peak i
    c √(g_i C g_iᵀ), C = (JᵀJ)⁻¹, g_i = ∂f_i/∂log10 k (docs/clamp.md).
    Returns the half-widths of log10 k [decades] and of every frequency [Hz]."""
    jac = jac_f[fit] / peaks[fit][:, None]
    cov = np.linalg.pinv(jac.T @ jac)
    c = math.sqrt(room)
    dx = c * np.sqrt(np.diag(cov))
    df = c * np.sqrt(np.einsum("ij,jk,ik->i", jac_f, cov, jac_f))
    return np.minimum(dx, hi - lo), df


def _cut(values: np.ndarray, nominal: float) -> float:
    """The threshold near ``nominal``, moved to the middle of the widest gap between the
    ``values`` within ±:data:`CUT_ROOM` of it: the model's round-off (up to ~1e-6 in a
    grid point's RMS where a stiff spring dwarfs the ring's stiffness) must not decide on
    which side of the cut a value falls."""
    near = np.sort(values[np.abs(values - nominal) <= CUT_ROOM])
    edges = np.r_[nominal - CUT_ROOM, near, nominal + CUT_ROOM]
    k = int(np.argmax(np.diff(edges)))
    return float(0.5 * (edges[k] + edges[k + 1]))


def _half_cell_spread(values: np.ndarray, n: int, m: int) -> np.ndarray:
    """For every point of the (n,)*m grid: how much ``values`` (one per point, a column
    each) can change within the point's cell, bounded linearly by half the largest step
    to a neighbour along each axis, summed over the axes."""
    v = values.reshape((n,) * m + values.shape[1:])
    out = np.zeros_like(v)
    for ax in range(m):
        d = np.abs(np.diff(v, axis=ax))
        pad = [(0, 0)] * v.ndim
        left, right = list(pad), list(pad)
        left[ax], right[ax] = (1, 0), (0, 1)
        out += 0.5 * np.maximum(np.pad(d, left), np.pad(d, right))
    return out.reshape(values.shape)


def _grid_set(grid: list[np.ndarray], grid_f: list[np.ndarray], cost: list[float],
              n_fit: int, bounds, floor: float) -> dict:
    """A not-identifiable split's set of equally good fits, on the shared grid of model
    evaluations (no fit: a fit in a valley stops wherever the model's round-off lets it):
    the grid cells that may hold a point of S, i.e. whose lowest RMS, bounded linearly
    from the point and its neighbours (:func:`_half_cell_spread`), is within PROFILE_TOL of
    ``floor`` (a narrow valley passes between grid points: the points themselves would
    miss it). Each stiffness's interval is the hull of those cells (open where it reaches
    a bound); each frequency's range is over them, widened the same way. A superset of S
    at the grid's resolution."""
    lo_b, hi_b = bounds
    n = round(len(grid) ** (1.0 / grid[0].size))
    m = grid[0].size
    rms = np.sqrt(np.asarray(cost) / n_fit)
    low = rms - _half_cell_spread(rms, n, m)
    inside = np.flatnonzero(low <= _cut(low, floor + PROFILE_TOL))
    half = 0.5 * (hi_b - lo_b) / (n - 1)
    xs = np.array([grid[i] for i in inside])
    f = np.array(grid_f)
    spread = _half_cell_spread(np.nan_to_num(f), n, m)
    k_lo, k_hi = np.maximum(xs.min(axis=0) - half, lo_b), np.minimum(xs.max(axis=0) + half,
                                                                       hi_b)
    k_open = [("below" if k_lo[j] <= lo_b else "") + ("above" if k_hi[j] >= hi_b else "")
              for j in range(m)]
    return {"k_lo": k_lo, "k_hi": k_hi, "open": k_open, "members": int(inside.size),
            "f_lo": np.nanmin(f[inside] - spread[inside], axis=0),
            "f_hi": np.nanmax(f[inside] + spread[inside], axis=0)}


def _fit_split(resid, freqs, grid, grid_f, peaks, fit, names, bounds) -> dict:
    """One split: the best fit, whether it is identifiable (the Jacobian's conditioning at
    least RANK_TOL and the linearised set less than a grid step, 0.75 decade, wide in
    every stiffness) and the set of equally good fits {RMS ≤ floor + PROFILE_TOL} (module
    doc): the interval of every log10 k and the range of every frequency."""
    lo, hi = bounds
    cost = [float(np.sum(np.nan_to_num(f[fit] / peaks[fit] - 1.0, nan=1.0) ** 2))
            for f in grid_f]
    opt = min((least_squares(resid, grid[j], bounds=(lo, hi), **_SOLVER)
               for j in np.argsort(cost, kind="stable")[:STARTS]), key=lambda o: o.cost)
    x = opt.x
    rms_best = float(np.sqrt(np.mean(resid(x) ** 2)))
    jac_f = _jacobian(freqs, x, lo, hi)
    sv = np.linalg.svd(jac_f[fit] / peaks[fit][:, None], compute_uv=False)
    sv = np.r_[sv, np.zeros(len(names) - sv.size)]
    cond = float(sv[-1] / sv[0]) if sv[0] > 0 else 0.0
    threshold = rms_best + PROFILE_TOL
    dx, df = _linear_ranges(x, jac_f, peaks, fit, fit.size * (threshold**2 - rms_best**2),
                            lo, hi)
    f = freqs(x)
    step = COARSE_STEP
    row = {"x": x, "f": f, "identifiable": cond >= RANK_TOL and bool(np.all(dx < step)),
           "conditioning": cond, "rms": rms_best, "members": 0,
           "at_bound": bool(np.any(np.isclose(x, lo) | np.isclose(x, hi)))}
    if row["identifiable"]:
        row.update(k_lo=np.maximum(x - dx, lo), k_hi=np.minimum(x + dx, hi),
                   open=[("below" if x[j] - dx[j] <= lo else "")
                         + ("above" if x[j] + dx[j] >= hi else "") for j in range(x.size)],
                   f_lo=f - df, f_hi=f + df)
    else:
        row.update(_grid_set(grid, grid_f, cost, fit.size, (lo, hi),
                             min(rms_best, float(np.sqrt(min(cost) / fit.size)))))
    return row


def run_clamp_identification(params: dict) -> CaseResult:
    """Fit the clamp compliances on every split of the measured peaks (see module doc)."""
    ring = ring_of(params)
    peaks = np.asarray(params["peaks"], dtype=float)
    families = list(params["families"])
    names = list(params["compliances"])
    lo, hi = params["log10_bounds"]
    n_modes = 2 * len(peaks) + 2
    cache: dict[tuple, np.ndarray] = {}
    springs = _SpringModel(ring, params, names)

    def freqs(x: np.ndarray) -> np.ndarray:
        key = tuple(np.round(x, 12))
        if key not in cache:
            cache[key] = _peak_frequencies(
                springs.modes(dict(zip(names, 10.0 ** x, strict=True)), n_modes), families)
        return cache[key]

    rigid = model_frequencies(ring, params, {}, families, n_modes)
    axes = np.linspace(lo, hi, GRID_POINTS)
    grid = [np.array(p) for p in itertools.product(axes, repeat=len(names))]
    # progress: the grid, a row of it at a time, then the splits
    bar = case_progress(len(grid) // axes.size + len(splits(len(peaks))),
                        "clamp identification", "steps")
    grid_f = []
    for start in range(0, len(grid), axes.size):
        grid_f += [freqs(x) for x in grid[start:start + axes.size]]
        bar.update(1, note="grid")
    rows = []
    for label, fit in splits(len(peaks)):
        fit = np.array(fit)

        def resid(x: np.ndarray, fit=fit) -> np.ndarray:
            r = freqs(x)[fit] / peaks[fit] - 1.0
            return np.where(np.isfinite(r), r, 1.0)

        row = _fit_split(resid, freqs, grid, grid_f, peaks, fit, names, (lo, hi))
        rows.append({"split": label, "fit_on": fit,
                     "predict": np.setdiff1d(np.arange(len(peaks)), fit), **row})
        bar.update(1, note=label)
    bar.close()
    return CaseResult(
        attrs={"compliances": (" ".join(names), ""), "families": (" ".join(families), ""),
               "model_evaluations": (len(cache) + 1, "1"),
               "R_centroid": (float(ring.radius), "m"), **material_attrs(ring.material)},
        arrays={"peaks": (peaks, "Hz"), "rigid_frequencies": (rigid, "Hz")},
        tables={"splits": _splits_table(rows, peaks, names)})


def _splits_table(rows: list[dict], peaks: np.ndarray, names: list[str]) -> Table:
    """The stored table of every split (docs/clamp.md lists its columns)."""
    cols: list = [
        ("split", [r["split"] for r in rows], ""),
        ("fit_on", [" ".join(f"{peaks[i]:g}" for i in r["fit_on"]) for r in rows], "Hz"),
        ("predict", [" ".join(f"{peaks[i]:g}" for i in r["predict"]) for r in rows], "Hz"),
        ("identifiable", ["yes" if r["identifiable"] else "no" for r in rows], ""),
        ("conditioning", np.array([r["conditioning"] for r in rows]), "1"),
        ("rms_error", np.array([r["rms"] for r in rows]), "1"),
        ("set_points", np.array([r["members"] for r in rows]), "1"),
        ("at_bound", ["yes" if r["at_bound"] else "no" for r in rows], ""),
    ]
    unit = {q: CLAMP_UNITS[q].replace("*", "·") for q in names}
    for j, q in enumerate(names):
        cols.append((f"k_{q}", np.array([10.0 ** r["x"][j] for r in rows]), unit[q]))
        cols.append((f"k_{q}_lo", np.array([10.0 ** r["k_lo"][j] for r in rows]), unit[q]))
        cols.append((f"k_{q}_hi", np.array([10.0 ** r["k_hi"][j] for r in rows]), unit[q]))
        cols.append((f"k_{q}_open", [r["open"][j] or "no" for r in rows], ""))
    for i in range(len(peaks)):
        cols.append((f"f_{i + 1}", np.array([r["f"][i] for r in rows]), "Hz"))
        cols.append((f"f_{i + 1}_lo", np.array([r["f_lo"][i] for r in rows]), "Hz"))
        cols.append((f"f_{i + 1}_hi", np.array([r["f_hi"][i] for r in rows]), "Hz"))
        cols.append((f"role_{i + 1}", ["fit" if i in r["fit_on"] else "predict"
                                       for r in rows], ""))
    pred_err = [np.abs(r["f"][r["predict"]] / peaks[r["predict"]] - 1.0) for r in rows]
    cols.append(("predict_mean_abs_error", np.array([e.mean() if e.size else np.nan
                                                     for e in pred_err]), "1"))
    cols.append(("predict_max_abs_error", np.array([e.max() if e.size else np.nan
                                                    for e in pred_err]), "1"))
    return Table.from_columns(cols)


def _check(params: dict) -> None:
    _check_section(params)
    n = len(params["peaks"])
    if len(params["families"]) != n:
        raise ParamError(f"families must name one mode family per peak ({n}), got "
                         f"{len(params['families'])}", "families")
    if n < len(params["compliances"]) + 1:
        raise ParamError("need more peaks than compliances to predict anything", "peaks")
    if len(set(params["compliances"])) != len(params["compliances"]):
        raise ParamError("compliances must be distinct", "compliances")
    bounds = params["log10_bounds"]
    if len(bounds) != 2 or not bounds[0] < bounds[1]:
        raise ParamError("log10_bounds must be [low, high] with low < high", "log10_bounds")
    labels = [label for label, _ in splits(n)]
    if params["headline_split"] not in labels:
        raise ParamError(f"headline_split must be one of {', '.join(labels)}", "headline_split")
    if any(k.startswith("foundation_") for k in params):
        raise ParamError("the identification fits point clamp springs; a foundation is not "
                         "fitted here", next(k for k in params if k.startswith("foundation_")))


#: Table 5's peaks: two axial, one radial and (our model's reading) an out-of-plane fourth,
#: the model's next mode above the in-plane one (docs/clamp.md).
_DEFAULT_FAMILIES = ["out-of-plane", "out-of-plane", "in-plane", "out-of-plane"]
register_case_kind(
    "clamp_identification", run_clamp_identification,
    {**SECTION_PARAMS, **_GAP, **{k: v for k, v in MODEL_PARAMS.items() if k != "n_modes"},
     "clamp_arc": CLAMP_PARAMS["clamp_arc"],
     "peaks": Param("float[]", "Hz", list(pv.TABLE5_EXPERIMENT_HZ),
                    "measured peaks (default: the paper's Table 5 experiment)",
                    positive=True),
     "families": Param("str[]", "", _DEFAULT_FAMILIES,
                       "mode family of each peak (its k-th peak of a family is the "
                       "model's k-th mode of that family)", choices=FAMILIES),
     "compliances": Param("str[]", "", ["rot_r", "phi"], "clamp springs fitted",
                          choices=CLAMP_QUANTITIES),
     "log10_bounds": Param("float[]", "1", [-1.0, 5.0],
                           "bounds of log10 of each stiffness (SI)"),
     "headline_split": Param("str", "", "pair 1,2", "the split the report's Table 5 column "
                             "shows (chosen before fitting; every split is tabled)")},
    validate=_check, version=library_version(),
    outputs=("peaks", "rigid_frequencies", "splits", "compliances", "families",
             "model_evaluations", "R_centroid", *MATERIAL_OUTPUTS),
doc="fit clamp springs on some measured peaks, predict the rest, every split")
