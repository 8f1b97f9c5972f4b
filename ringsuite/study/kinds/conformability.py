"""Study case kind ``conformability``: the largest bore distortion per order a ring follows.

One case is one ring design in one round bore of diameter ``bore``: a library ``section``
whose free shape presses on that bore with the pattern ``free_shape`` (default uniform),
its level set either by the tangential force ``ft`` [N] (:func:`design_free_shape`'s
``ft``) or, without ``ft``, by the circle of ``R`` and ``gap`` (the same developed length
and running-face free gap, :meth:`Ring.with_free_shape`); ``free_shape = "circle"`` keeps
that circle with a gap (whose tips lift off in the round bore already). For every order of
``orders`` it runs :func:`ringsuite.bore.conformability.conformability_limit` at the two
phases φ = 0 (a crest of the distortion at the gap's centre) and φ = 180°/n (a trough),
on the classical beam unless ``shear`` (docs/bore.md, "Conformability of the split ring").

Outputs: the ``orders`` table (order; Dunaevsky's A_n [m]; per phase the amplitude [m],
the tip light arc [deg] and gap [m] at it; the worse phase's amplitude ``worst`` [m] and its
ratio to A_n), ``q0`` (the pre-load, mean line load [N/m]), ``tangential_force`` [N],
``R_centroid`` [m], ``EI`` [N m²], ``design`` (a label), the free shape and the material.
With ``bore_profile`` (a measured bore file, :mod:`ringsuite.bore.profile`; its SHA-256
enters the case hash) the ring is also installed in that bore: the ``profile`` table
(order, fitted amplitude [m], phase [deg], amplitude / the worse phase's limit) and
``profile_rms_residual``, ``profile_largest_gap`` [m], ``profile_light_arcs``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ringsuite.free_shape.design import DEFAULT_CLOSED_GAP
from ringsuite.section.library import library_version
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.kinds.beam import (
    BORE_PROFILE_PARAMS,
    MATERIAL_OUTPUTS,
    SECTION_PARAMS,
    check_bore_profile,
    check_material,
    free_shape_attrs,
    material_attrs,
    material_of,
)
from ringsuite.study.registry import Param, ParamError, register_case_kind

PARAMS = {
    "section": Param("str", "", doc="section library name"),
    **{k: SECTION_PARAMS[k] for k in ("material", "E", "nu")},
    # ft designs the ring whole (its length and free gap): R, radius_is and gap unused
    **{k: dataclasses.replace(SECTION_PARAMS[k], unused_with="ft") for k in ("R", "radius_is")},
    "gap": Param("float", "m", 10e-3, "free gap of the circle the free shape keeps (without "
                 "ft)", min=0.0, unused_with="ft"),
    "bore": Param("float", "m", doc="round bore diameter", positive=True),
    "free_shape": Param("str", "", "uniform", "pressure pattern of the free shape ('uniform', "
                        "'fourier:c2=-0.336', a table file) or 'circle' (the circle with a "
                        "gap)"),
    "closed_gap": Param("float", "m", DEFAULT_CLOSED_GAP,
                        "gap closed in the bore (running face)", min=0.0),
    "ft": Param("float", "N", None, "tangential force the free shape is designed for "
                "(default: the circle's free gap sets the level)", positive=True),
    "orders": Param("int[]", "1", list(range(2, 13)), "distortion orders", min=2, max=12),
    "shear": Param("bool", "", False, "the shear beam (default the classical one, "
                   "Dunaevsky's)"),
    "rtol": Param("float", "1", 1e-2, "relative width of the search's last bracket",
                  positive=True, max=0.1),
    **BORE_PROFILE_PARAMS,
}


def _check(params: dict) -> None:
    check_material(params)
    if params.get("free_shape") == "circle" and params.get("ft") is not None:
        raise ParamError("ft designs a free shape: not with free_shape = 'circle'", "ft")
    orders = params.get("orders", [])
    if not orders or len(set(orders)) < len(orders):
        raise ParamError(f"parameter 'orders' must list each order once, at least one, got "
                         f"{orders!r}", "orders")
    check_bore_profile(params)


def ring_of_design(params: dict):
    """The :class:`Ring` of one case (see the module docstring)."""
    from ringsuite.free_shape.design import DesignSection, design_free_shape
    from ringsuite.free_shape.pattern import parse_pattern
    from ringsuite.ring import Ring
    from ringsuite.section import library_section

    mat, section = material_of(params), library_section(params["section"])
    pattern = params["free_shape"]
    if params.get("ft") is not None:
        des = design_free_shape(params["bore"], params["closed_gap"], parse_pattern(pattern),
                                DesignSection.from_section(section), mat.E, ft=params["ft"])
        return Ring.from_section(section, None, None, material=mat,
                                 free_shape=des.free_shape)
    ring = Ring.from_section(section, params["R"], params["gap"], material=mat,
                             radius_is=params.get("radius_is", "centroid"))
    if pattern == "circle":
        return ring
    return ring.with_free_shape(pattern, params["closed_gap"], params["bore"])


def run_conformability(params: dict) -> CaseResult:
    """A_n per order and phase of one ring design (see the module docstring)."""
    from ringsuite.bore.bore import Bore
    from ringsuite.bore.conformability import conformability_limit, preload
    from ringsuite.bore.install import Installation

    ring = ring_of_design(params)
    D = params["bore"]
    inst = Installation(ring, D, shear=params["shear"])
    round_bore = Bore(D)
    installed = inst.solve(round_bore, second_order=False)      # the contact state
    q0 = preload(inst, round_bore)
    orders = [int(n) for n in params["orders"]]
    rows = {p: [conformability_limit(inst, round_bore, n, p * math.pi / n, q0=q0,
                                     rtol=params["rtol"]) for n in orders] for p in (0, 1)}
    amp = {p: np.array([c.amplitude for c in rows[p]]) for p in (0, 1)}
    dun = np.array([c.dunaevsky for c in rows[0]])
    worst = np.minimum(amp[0], amp[1])
    cols = [("order", np.array(orders), "1"), ("dunaevsky", dun, "m")]
    for p, name in ((0, "crest"), (1, "trough")):
        cols += [(f"amplitude_{name}", amp[p], "m"),
                 (f"tip_arc_{name}", np.degrees([c.tip_arc for c in rows[p]]), "deg"),
                 (f"tip_gap_{name}", np.array([c.tip_gap for c in rows[p]]), "m")]
    cols += [("worst", worst, "m"), ("worst_to_dunaevsky", worst / dun, "1")]
    label = ("circle with a gap" if params["free_shape"] == "circle" else
             f"{params['free_shape']}, " + (f"Ft {params['ft']:g} N" if params.get("ft")
                                             else f"free gap of R {params['R'] * 1e3:g} mm, "
                                                  f"gap {params['gap'] * 1e3:g} mm"))
    tables = {"orders": Table.from_columns(cols)}
    attrs = {} if params.get("bore_profile") is None else _measured(
        inst, params, dict(zip(orders, worst, strict=True)), tables)
    attrs |= {"design": (f"{params['section']}: {label}", ""), "q0": (q0, "N/m"),
             "tangential_force": (float(installed.tangential_force), "N"),
             "light_in_round_bore": (bool(installed.light_gaps), ""),
             "R_centroid": (float(inst.ref.radius), "m"),
             "EI": (float(ring.material.E * ring.section.Izz), "N*m^2"),
             "shear_used": (bool(inst.ref.model.shear), ""),
             **material_attrs(ring.material), **free_shape_attrs(ring)}
    return CaseResult(attrs=attrs, tables=tables)


def _measured(inst, params: dict, worst: dict, tables: dict) -> dict:
    """The ring in the measured bore: the fitted orders with their share of the
    conformability (``profile`` table) and the light there (attributes)."""
    from ringsuite.bore.bore import Bore
    from ringsuite.bore.profile import read_bore_profile

    prof = read_bore_profile(params["bore_profile"], params["bore"])
    r = inst.solve(Bore(params["bore"], prof.distortion), warm=False, second_order=False)
    n = np.array([k for k, _, _ in prof.distortion])
    a = np.array([x for _, x, _ in prof.distortion])
    share = np.array([a[i] / worst[k] if k in worst else np.nan for i, k in enumerate(n)])
    tables["profile"] = Table.from_columns([
        ("order", n, "1"), ("amplitude", a, "m"),
        ("phase", np.degrees([ph for _, _, ph in prof.distortion]), "deg"),
        ("of_conformability", share, "1")])
    return {"profile_rms_residual": (prof.rms_residual, "m"),
            "profile_largest_gap": (float(r.largest_gap), "m"),
            "profile_light_arcs": (len(r.light_gaps), "1")}


register_case_kind(
    "conformability", run_conformability, PARAMS, validate=_check, version=library_version(),
    outputs=("orders", "profile", "profile_rms_residual", "profile_largest_gap",
             "profile_light_arcs", "design", "q0", "tangential_force", "light_in_round_bore",
             "R_centroid", "EI", "shear_used", "free_shape", *MATERIAL_OUTPUTS),
    doc="largest bore distortion per order a ring design follows without light away from "
        "its tips, against Dunaevsky's closed ring")
