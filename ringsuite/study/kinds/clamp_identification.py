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
:data:`STARTS` points of one grid shared by all splits (the lowest cost kept). A
split whose fit peaks do not determine every stiffness (the smallest singular value of
the fit residuals' Jacobian in log10 k is below :data:`RANK_TOL` of the largest; e.g. an
in-plane peak does not depend on ``rot_r`` or ``phi``, and the two lowest out-of-plane
peaks move nearly alike with both) is marked ``identifiable = False``: its fitted values
are one point of a family of equally good fits, and its predictions are given as the
range over that family (:data:`PROFILE_TOL`).
"""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
from scipy.optimize import least_squares

from ringsuite import paper as pv
from ringsuite.beam.clamp import CLAMP_QUANTITIES, CLAMP_UNITS, clamp_model_kwargs
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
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
from ringsuite.study.registry import Param, ParamError, register_case_kind

FAMILIES = ("in-plane", "out-of-plane")
#: Grid points per stiffness of the shared starting grid.
GRID_POINTS = 9
#: Local fits per split, from the best grid points (the lowest cost is kept).
STARTS = 4
#: Relative singular value of the fit Jacobian (in log10 k) below which a split counts as
#: not identifiable: along that direction a decade of stiffness moves the fit residuals
#: by less than 1 % of what a decade moves them along the best-determined one.
RANK_TOL = 1e-2
#: A not-identifiable split's prediction range: the fits, with each stiffness in turn
#: held at each of :data:`PROFILE_POINTS` values and the others refitted,
#: whose RMS relative error is within this much (absolute, 0.05 percentage points) of
#: the best fit's.
PROFILE_TOL = 5e-4
#: Values of the held stiffness along a profile (evenly in log10 k over the bounds).
PROFILE_POINTS = 9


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
        K = self.K0 + sum(float(stiffness[q]) * self.unit[q] for q in self.names)
        return solve_modes(replace(self.model, K=K.tocsr(), springs=dict(stiffness)), n_modes)


def _peak_frequencies(res, families: list[str]) -> np.ndarray:
    """The model frequency [Hz] of each peak (by family and order), NaN if missing."""
    out = np.full(len(families), np.nan)
    seen = {f: 0 for f in FAMILIES}
    for i, fam in enumerate(families):
        idx = [j for j, k in enumerate(res.kinds) if k == fam]
        if seen[fam] < len(idx):
            out[i] = res.frequencies_hz[idx[seen[fam]]]
        seen[fam] += 1
    return out


def model_frequencies(ring, params: dict, stiffness: dict[str, float],
                      families: list[str], n_modes: int) -> np.ndarray:
    """The frequency [Hz] of each peak's mode with clamp springs ``stiffness`` (SI)."""
    model = build_model(ring, "clamped-free", params["formulation"], params["discretisation"],
                        params.get("n"), clamp_springs=stiffness,
                        **{k: v for k, v in clamp_model_kwargs(params).items()
                           if k == "clamp_arc"})
    return _peak_frequencies(solve_modes(model, n_modes), families)


def _profile_fit(resid, x0: np.ndarray, j: int, fixed: float, lo: float,
                 hi: float) -> np.ndarray:
    """The fit with stiffness ``j`` held at log10 k = ``fixed``, the others refitted."""
    free = [i for i in range(x0.size) if i != j]

    def full(y: np.ndarray) -> np.ndarray:
        x = x0.copy()
        x[j] = fixed
        x[free] = y
        return x

    if not free:
        return full(np.array([]))
    opt = least_squares(lambda y: resid(full(y)), x0[free], bounds=(lo, hi), diff_step=1e-3,
                        xtol=1e-8, max_nfev=40)
    return full(opt.x)


def splits(n: int) -> list[tuple[str, tuple[int, ...]]]:
    """Every split of ``n`` peaks: pairs fitted, leave-one-out, all (0-based fit indices)."""
    out = [(f"pair {a + 1},{b + 1}", (a, b)) for a, b in itertools.combinations(range(n), 2)]
    out += [(f"leave out {i + 1}", tuple(j for j in range(n) if j != i)) for i in range(n)]
    out.append(("all", tuple(range(n))))
    return out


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
    grid_f = [freqs(x) for x in grid]
    rows = []
    for label, fit in splits(len(peaks)):
        fit = np.array(fit)
        pred = np.setdiff1d(np.arange(len(peaks)), fit)

        def resid(x: np.ndarray, fit=fit) -> np.ndarray:
            r = freqs(x)[fit] / peaks[fit] - 1.0
            return np.where(np.isfinite(r), r, 1.0)

        cost = [np.sum(np.nan_to_num(f[fit] / peaks[fit] - 1.0, nan=1.0) ** 2) for f in grid_f]
        opt = min((least_squares(resid, grid[j], bounds=(lo, hi), diff_step=1e-3, xtol=1e-8,
                                 max_nfev=60) for j in np.argsort(cost)[:STARTS]),
                  key=lambda o: o.cost)
        x = opt.x
        # central-difference Jacobian of the fit residuals in log10 k at the solution
        h = 1e-3
        J = np.stack([(resid(np.clip(x + h * e, lo, hi)) - resid(np.clip(x - h * e, lo, hi)))
                      / (np.clip(x + h * e, lo, hi) - np.clip(x - h * e, lo, hi))[j]
                      for j, e in enumerate(np.eye(len(names)))], axis=1)
        _, sv, vt = np.linalg.svd(J, full_matrices=True)
        sv = np.r_[sv, np.zeros(len(names) - sv.size)]
        cond = float(sv[-1] / sv[0]) if sv[0] > 0 else 0.0
        f = freqs(x)
        lo_f, hi_f, profiled = f.copy(), f.copy(), ""
        if cond < RANK_TOL:  # the prediction over the valley of equally good fits
            profiled = names[int(np.argmax(np.abs(vt[-1])))]
            rms_best = float(np.sqrt(np.mean(resid(x) ** 2)))
            for j in range(len(names)):  # hold each stiffness in turn, refit the others
                for fixed in np.linspace(lo, hi, PROFILE_POINTS):
                    y = _profile_fit(resid, x, j, fixed, lo, hi)
                    if np.sqrt(np.mean(resid(y) ** 2)) <= rms_best + PROFILE_TOL:
                        fy = freqs(y)
                        lo_f, hi_f = np.fmin(lo_f, fy), np.fmax(hi_f, fy)
        rows.append({"split": label, "fit_on": fit, "predict": pred, "x": x, "f": f,
                     "identifiable": cond >= RANK_TOL, "conditioning": cond,
                     "profiled": profiled, "f_lo": lo_f, "f_hi": hi_f,
                     "at_bound": bool(np.any(np.isclose(x, lo) | np.isclose(x, hi)))})
    cols: list = [
        ("split", [r["split"] for r in rows], ""),
        ("fit_on", [" ".join(f"{peaks[i]:g}" for i in r["fit_on"]) for r in rows], "Hz"),
        ("predict", [" ".join(f"{peaks[i]:g}" for i in r["predict"]) for r in rows], "Hz"),
        ("identifiable", ["yes" if r["identifiable"] else "no" for r in rows], ""),
        ("conditioning", np.array([r["conditioning"] for r in rows]), "1"),
        ("profiled", [r["profiled"] for r in rows], ""),
        ("at_bound", ["yes" if r["at_bound"] else "no" for r in rows], ""),
    ]
    for j, q in enumerate(names):
        cols.append((f"k_{q}", np.array([10.0 ** r["x"][j] for r in rows]),
                     CLAMP_UNITS[q].replace("*", "·")))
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
    return CaseResult(
        attrs={"compliances": (" ".join(names), ""), "families": (" ".join(families), ""),
               "model_evaluations": (len(cache) + 1, "1"),
               "R_centroid": (float(ring.radius), "m"), **material_attrs(ring.material)},
        arrays={"peaks": (peaks, "Hz"), "rigid_frequencies": (rigid, "Hz")},
        tables={"splits": Table.from_columns(cols)})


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
