"""Case kind ``section_convergence``: the torsion constant J versus the section mesh.

One case solves the P2 warping problem (:mod:`ringsuite.section.warping`) of a
shipped section on a sequence of meshes of size h0 = ``h_over_t`` × t away
from corners (t = 2A/P, the section's characteristic thickness), uniform or
graded toward singular corners (:func:`ringsuite.section.mesh.graded_mesh`),
and reports the relative error of J against

* ``reference = "series"`` — the Saint-Venant series of a rectangle
  (the section must be an axis-aligned rectangle a × b, b ≤ a)::

      J = a b³/3 · [1 − (192/π⁵)(b/a) Σ_{n odd} tanh(nπa/2b)/n⁵]

  summed to n = 3999 (the tail beyond N is ≈ (192/π⁵)(b/a)/(8N⁴) relative:
  < 1e-15 here; n = 199 would leave 1.6e-11);
* ``reference = "fine"`` — :func:`ringsuite.section.section_properties`
  at ``reference_rtol`` (corner-graded, Richardson-controlled), for sections
  without a closed form.

The observed rate q is the least-squares slope of log(error) against
log(P2 nodes) over the three finest meshes whose error lies in [1e-9, 1e-1]
(the asymptotic range; for the ``fine`` reference the floor is raised to
3 × ``reference_rtol``: on the internal step the references at rtol 1e-8 and
1e-9 differ by 2e-9, so errors above 3e-8 are measured to a few per cent)
(error ∝ N^−q; N ∝ h0^−2, so the order in h0 is 2q). J is an energy, so
its error is the squared energy-norm error of the warping function: P2 on a
smooth solution gives J − J* ∝ h⁴ (q = 2); near a re-entrant corner of
interior angle α the warping function behaves like r^λ, λ = π/α < 1, which
limits uniform meshes to h^{2λ} — h^{4/3}, q = 2/3, at a 270° corner — and
grading toward the corner restores q ≈ 2.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.section import library_names, library_section, section_properties
from ringsuite.section.geometry import geometric_properties
from ringsuite.section.library import library_version
from ringsuite.section.mesh import graded_mesh, quadratic_mesh, thickness_scale
from ringsuite.section.warping import solve_warping
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.registry import Param, ParamError, register_case_kind

#: Error window used for the observed rate (below: reference/round-off floor).
RATE_WINDOW = (1e-9, 1e-1)


def rectangle_sides(section) -> tuple[float, float] | None:
    """(a, b), a ≥ b, if ``section`` is an axis-aligned rectangle (no holes), else None."""
    pts = np.asarray(section.outer, float)
    if section.holes or len(pts) != 4:
        return None
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    on_corner = np.all(np.isclose(pts, lo) | np.isclose(pts, hi), axis=1)
    if not on_corner.all():
        return None
    a, b = sorted(hi - lo, reverse=True)
    return float(a), float(b)


def rectangle_torsion_constant(a: float, b: float, terms: int = 2000) -> float:
    """Saint-Venant J of an a × b rectangle (b ≤ a) by the series [m⁴]."""
    if not (a >= b > 0):
        raise RingsuiteError(f"rectangle sides must satisfy a >= b > 0, got {a}, {b}")
    n = np.arange(1, 2 * terms, 2, dtype=float)
    s = float(np.sum(np.tanh(n * math.pi * a / (2 * b)) / n**5))
    return a * b**3 / 3.0 * (1.0 - 192.0 / math.pi**5 * (b / a) * s)


def observed_rate(nodes: np.ndarray, errors: np.ndarray,
                  window: tuple[float, float] = RATE_WINDOW, last: int = 3) -> float:
    """Slope q of error ∝ N^−q over the ``last`` finest meshes whose error lies in
    ``window`` (the asymptotic range; NaN if fewer than 2 such meshes)."""
    e = np.abs(np.asarray(errors, float))
    use = np.flatnonzero(np.isfinite(e) & (e > window[0]) & (e < window[1]))[-last:]
    if use.size < 2:
        return math.nan
    return float(-np.polyfit(np.log(np.asarray(nodes, float)[use]), np.log(e[use]), 1)[0])


def _check(params: dict) -> None:
    if params.get("reference") == "series":
        if rectangle_sides(library_section(params["section"])) is None:
            raise ParamError(f"reference = 'series' needs a rectangle; section "
                             f"{params['section']!r} is not one (use reference = 'fine')",
                             "reference")


def run_section_convergence(params: dict) -> CaseResult:
    """J error and cost versus mesh size for one section and one grading."""
    sec = library_section(params["section"])
    geo = geometric_properties(sec)
    t = thickness_scale(sec)
    if params["reference"] == "series":
        sides = rectangle_sides(sec)
        if sides is None:
            raise RingsuiteError(f"section {params['section']!r} is not a rectangle")
        j_ref = rectangle_torsion_constant(*sides)
    else:
        j_ref = section_properties(sec, rtol=params["reference_rtol"]).J
    h0 = np.asarray(params["h_over_t"], float) * t
    nodes, elems, J, secs = [], [], [], []
    for h in h0:
        best = math.inf
        for _ in range(params["repeat"]):
            t0 = time.perf_counter()
            xy, el = quadratic_mesh(*graded_mesh(sec, float(h), grade=params["grade"]))
            w = solve_warping(xy, el, geo.centroid, geo.Iyy, geo.Izz, geo.Iyz)
            best = min(best, time.perf_counter() - t0)
            if best > 0.2:                       # large meshes: one timing is enough
                break
        nodes.append(len(xy))
        elems.append(len(el))
        J.append(w.J)
        secs.append(best)
    nodes_a, J_a = np.array(nodes), np.array(J)
    err = np.abs(J_a / j_ref - 1.0)
    floor = RATE_WINDOW[0] if params["reference"] == "series" else max(
        RATE_WINDOW[0], 3.0 * params["reference_rtol"])
    q = observed_rate(nodes_a, err, (floor, RATE_WINDOW[1]))
    ok = np.flatnonzero(err < 1e-3)
    ok6 = np.flatnonzero(err < 1e-6)
    table = Table.from_columns([
        ("h0", h0, "m"), ("nodes", nodes_a, "1"), ("J", J_a, "m^4"), ("error", err, "1"),
        ("ms_per_solve", 1e3 * np.array(secs), "ms")])
    return CaseResult(
        attrs={"J_reference": (float(j_ref), "m^4"), "thickness_scale": (float(t), "m"),
               "rate_in_nodes": (q, "1"), "order_in_h": (2.0 * q, "1"),
               "nodes_for_0.1pct": (int(nodes_a[ok[0]]) if ok.size else -1, "1"),
               "nodes_for_1e-6": (int(nodes_a[ok6[0]]) if ok6.size else -1, "1")},
        arrays={"h0": (h0, "m"), "nodes": (nodes_a, "1"), "elements": (np.array(elems), "1"),
                "J": (J_a, "m^4"), "errors": (err, "1"), "seconds": (np.array(secs), "s")},
        tables={"J_convergence": table})


register_case_kind(
    "section_convergence", run_section_convergence,
    {"section": Param("str", "", doc="library section name", choices=tuple(library_names())),
     "grade": Param("bool", "", True, "grade the mesh toward singular corners"),
     "h_over_t": Param("float[]", "1", [1.0, 0.5, 0.25, 0.125, 0.0625],
                       "mesh sizes h0 / (2A/P), coarse to fine", positive=True, max=2.0),
     "reference": Param("str", "", "fine", "reference J", choices=("series", "fine")),
     "reference_rtol": Param("float", "1", 1e-8, "rtol of the 'fine' reference J",
                             min=1e-10, max=1e-4),
     "repeat": Param("int", "1", 3, "timing repeats per mesh (best of)", min=1, max=10)},
    validate=_check,
    outputs=("h0", "nodes", "elements", "J", "errors", "seconds", "J_convergence", "J_reference",
             "thickness_scale", "rate_in_nodes", "order_in_h", "nodes_for_0.1pct",
             "nodes_for_1e-6"),
    version=library_version(),
    doc="torsion constant J versus the section mesh (uniform or graded)",
)
