"""Study case kind ``beam_vs_solid``: the curved beam beside the converged 3D solid.

One case is one ring (a library ``section`` at centroid radius ``R`` with free gap
``gap``) and one boundary condition; it runs
:func:`ringsuite.analysis.beam_vs_solid.compare_beam_solid` with the solid refined up
the preset ladder until every paired frequency's error estimate is below ``tol``
(:func:`ringsuite.solid.refine.converged_modes`; or until ``max_dof``). Both models
use E, ν, ρ of the case and the solid's shear modulus G = E/2(1+ν) — not the paper's
G — so the differences measure the beam model, not a material mismatch.

Two beams meet the one solid: the default (shear-deformable, the section's shear areas)
and the classical one (``build_model(..., shear=False)``, Euler-Bernoulli bending).

Outputs: a ``pairs`` table (beam mode, plane, beam Hz, paired solid mode, solid Hz,
solid error estimate [Hz] and relative, beam/solid − 1, MAC; then the classical
beam's Hz, paired solid mode, beam/solid − 1 and MAC), ``frequencies`` (beam)
and ``solid_frequencies`` (paired) [Hz], the solid's ``n_dof``, ``stop_reason`` and
``converged``, ``worst_difference`` (largest |beam/solid − 1|, signed; and
``worst_difference_classical``, with ``worst_mode`` / ``worst_mode_classical``) and the
material (``material``, ``material_E``, ``material_G``, ``material_rho``, ``material_nu``).
"""

from __future__ import annotations

import numpy as np

from ringsuite.section.library import library_version
from ringsuite.solid.mesh import MESH_PRESETS
from ringsuite.solid.refine import MAX_DOF
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.kinds.beam import (
    _GAP,
    FREE_SHAPE_PARAMS,
    MATERIAL_OUTPUTS,
    SECTION_PARAMS,
    check_material,
    free_shape_attrs,
    material_attrs,
    material_of,
)
from ringsuite.study.registry import Param, register_case_kind

PARAMS = {
    "section": Param("str", "", doc="section library name"),
    **{k: SECTION_PARAMS[k] for k in ("R", "material", "E", "rho", "nu")},
    **_GAP,
    "bc": Param("str", "", "free-free", "boundary condition",
                choices=("free-free", "clamped-free")),
    "n_modes": Param("int", "1", 6, "beam modes to pair", min=1, max=30),
    "mesh": Param("str", "", "medium", "starting rung of the solid's preset ladder",
                  choices=tuple(MESH_PRESETS)),
    "tol": Param("float", "1", 5e-4, "relative tolerance of the solid's error estimate",
                 positive=True),
    "max_dof": Param("int", "1", MAX_DOF, "largest solid mesh to solve [free DOF]", min=1000),
    **FREE_SHAPE_PARAMS,
}


def run_beam_vs_solid(params: dict) -> CaseResult:
    """One ring, one boundary condition: beam and converged solid, modes paired by MAC."""
    from ringsuite.analysis.beam_vs_solid import compare_beam_solid, pair_with_solid
    from ringsuite.section import library_section

    mat = material_of(params)
    section = library_section(params["section"])
    circle, shape = (params["R"], params["gap"]), None
    if params.get("free_shape"):  # both models along the free shape of the same ring
        from ringsuite.ring import Ring

        shape = Ring.from_section(section, *circle, material=mat).with_free_shape(
            params["free_shape"], params["closed_gap"], params.get("bore")).free_shape
        circle = (None, None)
    pairs = compare_beam_solid(
        section, *circle, params["bc"], n_beam=params["n_modes"], material=mat,
        mesh=params["mesh"], tol=params["tol"], max_dof=params["max_dof"], free_shape=shape)
    # the classical beam (Euler-Bernoulli bending, --no-shear) against the same solid
    classical = pair_with_solid(pairs.beam.extras.model.ring, params["bc"], pairs.solid,
                                params["n_modes"], shear=False)
    d = pairs.difference
    err = pairs.solid_error_hz
    table = Table.from_columns([
        ("mode", np.arange(1, d.size + 1), "1"),
        ("plane", list(pairs.beam_kinds), ""),
        ("beam", pairs.beam_hz, "Hz"),
        ("solid_mode", pairs.solid_index + 1, "1"),
        ("solid", pairs.solid_hz, "Hz"),
        ("solid_error", err, "Hz"),
        ("solid_relative_error", err / pairs.solid_hz, "1"),
        ("difference", d, "1"),
        ("mac", pairs.mac, "1"),
        ("beam_classical", classical.beam_hz, "Hz"),
        ("solid_mode_classical", classical.solid_index + 1, "1"),
        ("difference_classical", classical.difference, "1"),
        ("mac_classical", classical.mac, "1"),
    ])
    est = pairs.solid_estimate
    i = int(np.argmax(np.abs(d)))
    j = int(np.argmax(np.abs(classical.difference)))
    attrs = {
        "n_dof": (int(pairs.solid.n_dof), "1"),
        "stop_reason": (est["stop_reason"], ""),
        "converged": (bool(est["converged"]), ""),
        "worst_difference": (float(d[i]), "1"),
        "worst_mode": (i + 1, "1"),
        "worst_difference_classical": (float(classical.difference[j]), "1"),
        "worst_mode_classical": (j + 1, "1"),
        **material_attrs(mat, G_used=mat.G_isotropic),
        **free_shape_attrs(pairs.beam.extras.model.ring),
    }
    arrays = {"frequencies": (pairs.beam_hz, "Hz"), "solid_frequencies": (pairs.solid_hz, "Hz")}
    return CaseResult(attrs=attrs, arrays=arrays, tables={"pairs": table})


register_case_kind(
    "beam_vs_solid", run_beam_vs_solid, PARAMS, validate=check_material,
    version=library_version(),
    outputs=("pairs", "frequencies", "solid_frequencies", "n_dof", "stop_reason", "converged",
             "worst_difference", "worst_mode", "worst_difference_classical",
             "worst_mode_classical", "free_shape", *MATERIAL_OUTPUTS),
    doc="curved beam vs the 3D solid refined to a tolerance, modes paired by MAC "
        "(both with G = E/2(1+nu))")
