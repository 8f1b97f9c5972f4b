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

**In the bore** (``in_bore`` [m] given): the ring installed in a bore of that diameter, the
beam's in-bore modes beside the 3D solid's on the rung ``mesh`` (no ladder), paired by MAC:
``ringsuite compare --in-bore D``, by the same function
(:func:`ringsuite.analysis.beam_vs_solid.compare_in_bore`), with its keys: ``distortion``
(``"2:10:0,4:3:45"``, order:amplitude µm:phase deg), ``contact_stiffness`` [N/m²] (default
the cast-iron liner estimate), ``gas_pressure`` [Pa], ``groove_stiffness`` [N/m²] (0: the
groove holds the mean plane), ``prestress``, ``solid_contact`` (``face`` or ``line``),
``liner_load`` (the beam's, ``--liner-load``; default the like-for-like one), ``bore_profile``
(a measured bore file instead of ``distortion``, ``--bore-profile``) — the names of the
``in_bore_modes`` kind and ``ringsuite bore``; ``bore`` stays the bore a
``free_shape`` is designed for (default ``in_bore``, as the command's ``--bore``). Without
``in_bore`` those keys are refused by name, as ``bc = "clamped-free"``, a ``tol`` or a
``max_dof`` with it. Outputs then: the ``pairs`` table (mode, plane, beam, solid_mode,
solid, difference, mac; no solid error column), ``frequencies``, ``solid_frequencies``,
``n_dof``, ``worst_difference``, ``worst_mode``, ``stop_reason`` ("one mesh in the bore"),
the installed state's ``tangential_force``, ``p0``, ``largest_gap``, ``contact_fraction``
and the resolved ``bore_diameter``, ``liner_stiffness``, ``groove_stiffness``,
``gas_pressure``, ``prestress``, ``solid_contact``.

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

from ringsuite.bore.face import IN_BORE_LINER_LOADS
from ringsuite.section.library import library_version
from ringsuite.solid.mesh import MESH_PRESETS
from ringsuite.solid.refine import MAX_DOF
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.kinds.beam import (
    _GAP,
    BORE_PROFILE_PARAMS,
    FREE_SHAPE_PARAMS,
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
    # the ring in its bore (compare --in-bore): all optional, no value unless given
    "in_bore": Param("float", "m", None, "bore diameter the ring is installed in: the in-bore "
                     "beam beside the in-bore solid (compare --in-bore)", positive=True),
    "distortion": Param("str", "", None, "bore distortion order:amplitude_um:phase_deg,... "
                        "(in_bore)"),
    "contact_stiffness": Param("float", "N/m^2", None, "liner's radial stiffness per length "
                               "(in_bore; default the grey cast-iron liner estimate)",
                               positive=True),
    "gas_pressure": Param("float", "Pa", None, "gauge gas pressure behind the ring (in_bore)",
                          min=0.0),
    "groove_stiffness": Param("float", "N/m^2", None, "groove's axial line support (in_bore; "
                              "0: the groove holds the mean plane only)", min=0.0),
    "prestress": Param("bool", "", None, "the installed pre-stress and the loads' stiffness "
                       "(in_bore; default true)"),
    "solid_contact": Param("str", "", None, "where the in-bore solid meets the liner (in_bore; "
                           "default face; patch: a crown's pressed patch)",
                           choices=("face", "line", "patch")),
    "liner_load": Param("str", "", None, "the beam's liner load as the section twists (in_bore; "
                        "default the like-for-like one: patch beside the face and the patch, "
                        "point beside the line; compare --in-bore --liner-load)",
                        choices=IN_BORE_LINER_LOADS),
    **{k: Param(p.type, p.unit, p.default, p.doc + " (in_bore)")
       for k, p in BORE_PROFILE_PARAMS.items()},
}
#: The keys of the installed ring (refused without ``in_bore``).
IN_BORE_KEYS = ("distortion", "contact_stiffness", "gas_pressure", "groove_stiffness",
                "prestress", "solid_contact", "liner_load", "bore_profile",
                "bore_profile_sha256")


def run_beam_vs_solid(params: dict) -> CaseResult:
    """One ring, one boundary condition: beam and converged solid, modes paired by MAC
    (with ``in_bore``: installed, :func:`run_in_bore`)."""
    from ringsuite.analysis.beam_vs_solid import compare_beam_solid, pair_with_solid
    from ringsuite.section import library_section

    if params.get("in_bore") is not None:
        return run_in_bore(params)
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
        *_pair_columns(pairs),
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


def _pair_columns(pairs) -> list:
    """The ``pairs`` table's first columns: mode, plane, beam [Hz], solid_mode, solid [Hz]."""
    return [("mode", np.arange(1, pairs.beam_hz.size + 1), "1"),
            ("plane", list(pairs.beam_kinds), ""), ("beam", pairs.beam_hz, "Hz"),
            ("solid_mode", pairs.solid_index + 1, "1"), ("solid", pairs.solid_hz, "Hz")]


def run_in_bore(params: dict) -> CaseResult:
    """The ring installed in the bore ``in_bore``: the beam's in-bore modes beside the 3D
    solid's on the rung ``mesh``, as ``compare --in-bore``."""
    from ringsuite.analysis.beam_vs_solid import compare_in_bore
    from ringsuite.bore.bore import Bore, parse_distortion
    from ringsuite.bore.modes import liner_stiffness
    from ringsuite.ring import Ring
    from ringsuite.section import library_section

    D = params["in_bore"]
    ring = Ring.from_section(library_section(params["section"]), params["R"], params["gap"],
                             material=material_of(params))
    if params.get("free_shape"):     # designed for the bore it goes in unless ``bore`` says
        ring = ring.with_free_shape(params["free_shape"], params["closed_gap"],
                                    params.get("bore") or D)
    k = params.get("contact_stiffness") or liner_stiffness(D)
    dist = parse_distortion(params["distortion"]) if params.get("distortion") else ()
    if params.get("bore_profile") is not None:
        from ringsuite.bore.profile import read_bore_profile

        dist = read_bore_profile(params["bore_profile"], D).distortion
    bore = Bore(D, dist, k, params.get("gas_pressure") or 0.0)
    groove = params.get("groove_stiffness") or 0.0
    prestress = params.get("prestress", True)
    contact = params.get("solid_contact") or "face"
    liner = params.get("liner_load")
    cmp = compare_in_bore(ring, bore, params["n_modes"], spec=MESH_PRESETS[params["mesh"]],
                          groove_stiffness=groove, prestress=prestress, contact=contact,
                          liner=liner)
    pairs, state = cmp.pairs, cmp.installed
    d = pairs.difference
    table = Table.from_columns([*_pair_columns(pairs), ("difference", d, "1"),
                                ("mac", pairs.mac, "1")])
    i = int(np.argmax(np.abs(d)))
    attrs = {
        "n_dof": (int(pairs.solid.n_dof), "1"),
        "stop_reason": (f"one mesh in the bore ({params['mesh']})", ""),
        "worst_difference": (float(d[i]), "1"), "worst_mode": (i + 1, "1"),
        "bore_diameter": (float(D), "m"), "liner_stiffness": (float(k), "N/m^2"),
        "groove_stiffness": (float(groove), "N/m^2"),
        "gas_pressure": (float(bore.gas_pressure), "Pa"),
        "prestress": (int(bool(prestress)), "1"), "solid_contact": (contact, ""),
        "liner_load": (cmp.liner_load, ""),
        "not_like_for_like": ("\n".join(cmp.not_like_for_like), ""),
        "tangential_force": (float(state.tangential_force), "N"),
        "p0": (float(state.p0), "Pa"), "largest_gap": (float(state.largest_gap), "m"),
        "contact_fraction": (float(np.mean(state.line_load > 0.0)), "1"),
        **material_attrs(cmp.installation.ring.material),
        **free_shape_attrs(cmp.installation.ring),
    }
    arrays = {"frequencies": (pairs.beam_hz, "Hz"), "solid_frequencies": (pairs.solid_hz, "Hz")}
    return CaseResult(attrs=attrs, arrays=arrays, tables={"pairs": table})


def _check(params: dict) -> None:
    """The material; the bore keys only with ``in_bore``, and nothing of the free solid's
    error ladder or clamp with it (one ``error:`` line naming the key)."""
    from ringsuite.bore.bore import parse_distortion
    from ringsuite.errors import RingsuiteError

    check_material(params)
    if params.get("in_bore") is None:
        given = [k for k in IN_BORE_KEYS if params.get(k) is not None]
        if given:
            raise ParamError(f"{given[0]!r} belongs to the installed ring: give 'in_bore' (the "
                             "bore diameter) or leave it out", given[0])
        from ringsuite.solid.refine import check_tolerance

        try:                    # when the file is read, not when the case runs
            check_tolerance(params["tol"], "'tol'")
        except RingsuiteError as exc:
            raise ParamError(str(exc), "tol") from None
        return
    for key, default, why in (("bc", "free-free", "the installed ring's ends are the bore's"),
                              ("tol", PARAMS["tol"].default, "the in-bore solid has no error "
                               "ladder (one mesh: 'mesh')"),
                              ("max_dof", PARAMS["max_dof"].default, "the in-bore solid has no "
                               "error ladder (one mesh: 'mesh')")):
        if params.get(key) != default:
            raise ParamError(f"'in_bore' with {key!r} = {params[key]!r}: {why}", key)
    if params.get("distortion"):
        from ringsuite.bore.bore import Bore

        try:
            Bore(params["in_bore"], parse_distortion(params["distortion"]))
        except RingsuiteError as exc:
            raise ParamError(str(exc), "distortion") from None
        if params.get("bore_profile") is not None:
            raise ParamError("bore_profile is a measured bore: not with distortion (give one)",
                             "bore_profile")
    check_bore_profile(params, "in_bore")


register_case_kind(
    "beam_vs_solid", run_beam_vs_solid, PARAMS, validate=_check,
    version=library_version(),
    outputs=("pairs", "frequencies", "solid_frequencies", "n_dof", "stop_reason", "converged",
             "worst_difference", "worst_mode", "worst_difference_classical",
             "worst_mode_classical", "free_shape", "kappa_min", "kappa_max",
             "free_gap_running_face", "bore_diameter", "liner_stiffness",
             "groove_stiffness", "gas_pressure", "prestress", "solid_contact", "liner_load",
             "not_like_for_like", "tangential_force", "p0", "largest_gap", "contact_fraction",
             *MATERIAL_OUTPUTS),
    doc="curved beam vs the 3D solid refined to a tolerance, modes paired by MAC "
        "(both with G = E/2(1+nu))")
