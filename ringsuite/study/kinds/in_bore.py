"""Study case kind ``in_bore_modes``: the ring installed in its bore, its modes beside the
free ring's (docs/bore.md, "In-bore modes").

The keys of ``ringsuite bore`` / ``ringsuite modes --in-bore``: ``bore`` (the bore diameter
the ring is installed in; a ``free_shape`` pattern is designed for it), ``distortion``
(``"2:10:0,4:3:45"``, order:amplitude µm:phase deg), ``contact_stiffness`` (the liner's
[N/m²]; default the cast-iron liner estimate), ``gas_pressure`` [Pa], ``groove_stiffness``
[N/m²] (0: the groove holds the ring's mean plane only), ``prestress``, ``liner_load``
(``patch``, the default, ``central`` or ``point``: ``modes --in-bore --liner-load``; the
installed state's second-order twist takes it too), ``bore_profile`` (a measured bore file,
``--bore-profile``: its orders 0..12 instead of ``distortion``; the path read from the
working directory, its SHA-256 set into ``bore_profile_sha256``).

Outputs: ``frequencies`` (in the bore) and ``free_frequencies`` (the same ring free-free)
[Hz] with the bounds on their discretisation errors ``frequency_error`` (their
change from half the elements and multiplier intervals) and ``free_frequency_error`` (the
beam's, :func:`ringsuite.beam.convergence.modes_with_error`) [Hz], a ``modes`` table
(mode, in-bore Hz and kind, free Hz and kind), and the installed state's
``tangential_force``, ``p0``, ``largest_gap``, ``contact_fraction`` with the resolved
``liner_stiffness``, ``groove_stiffness``, ``gas_pressure``, ``bore_diameter``.
"""

from __future__ import annotations

import numpy as np

from ringsuite.bore.face import DEFAULT_LINER_LOAD, IN_BORE_LINER_LOADS
from ringsuite.section.library import library_version
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.kinds.beam import (
    _GAP,
    BORE_PROFILE_PARAMS,
    FREE_SHAPE_PARAMS,
    MATERIAL_OUTPUTS,
    SECTION_PARAMS,
    _check_section,
    check_bore_profile,
    check_free_shape,
    free_shape_attrs,
    material_attrs,
    ring_of,
)
from ringsuite.study.registry import Param, ParamError, register_case_kind

PARAMS = {
    **SECTION_PARAMS, **_GAP,
    "free_shape": FREE_SHAPE_PARAMS["free_shape"],
    "closed_gap": FREE_SHAPE_PARAMS["closed_gap"],
    "bore": Param("float", "m", doc="bore diameter the ring is installed in (and a free shape "
                  "designed for)", positive=True),
    "distortion": Param("str", "", "", "bore distortion order:amplitude_um:phase_deg,... "
                        "('' round)"),
    "contact_stiffness": Param("float", "N/m^2", None, "liner's radial stiffness per length "
                               "(default: the grey cast-iron liner estimate)", positive=True),
    "gas_pressure": Param("float", "Pa", 0.0, "gauge gas pressure behind the ring", min=0.0),
    "groove_stiffness": Param("float", "N/m^2", 0.0, "groove's axial line support (0: the "
                              "groove holds the mean plane only)", min=0.0),
    "prestress": Param("bool", "", True, "the installed hoop force's and moments' geometric "
                       "stiffness and the loads' stiffness"),
    "liner_load": Param("str", "", DEFAULT_LINER_LOAD, "where the liner's load acts as the section "
                        "twists: patch (the face's contact patch: a crown rolls), central or "
                        "point (modes --in-bore --liner-load)"),
    "n_modes": Param("int", "1", 8, "elastic modes", min=1, max=40),
    **BORE_PROFILE_PARAMS,
}


def run_in_bore_modes(params: dict) -> CaseResult:
    """Install the ring, solve its in-bore modes and the free ring's."""
    from ringsuite.beam.convergence import modes_with_error
    from ringsuite.bore.bore import Bore, parse_distortion
    from ringsuite.bore.install import Installation
    from ringsuite.bore.modes import in_bore_modes, liner_stiffness
    from ringsuite.bore.mortar import DEFAULT_INTERVALS
    from ringsuite.bore.reference import DEFAULT_ELEMENTS

    ring = ring_of(params)
    D = params["bore"]
    k = params.get("contact_stiffness") or liner_stiffness(D)
    dist = parse_distortion(params["distortion"]) if params.get("distortion") else ()
    if params.get("bore_profile") is not None:
        from ringsuite.bore.profile import read_bore_profile

        dist = read_bore_profile(params["bore_profile"], D).distortion
    bore = Bore(D, dist, k, params["gas_pressure"])
    n = params["n_modes"]

    def solved(inst: Installation):
        state = inst.solve(bore, groove_stiffness=params["groove_stiffness"],
                           second_order=params["prestress"], liner=params["liner_load"])
        return state, in_bore_modes(inst, state, n, groove_stiffness=params["groove_stiffness"],
                                    prestress=params["prestress"], liner=params["liner_load"])

    inst = Installation(ring, D)
    state, res = solved(inst)
    # the bound on the in-bore frequencies' discretisation error: their change from half
    # the elements and multiplier intervals (an error that at least halves when they
    # double is at most that change; docs/reproducibility.md)
    _, coarse = solved(Installation(ring, D, elements=DEFAULT_ELEMENTS // 2,
                                    intervals=DEFAULT_INTERVALS // 2))
    free, free_err = modes_with_error(ring, "free-free", "curved", "hermite5", None, n)
    f, ff = res.frequencies_hz, free.frequencies_hz
    m = min(f.size, coarse.frequencies_hz.size)
    err = np.full(f.size, np.nan)
    err[:m] = np.abs(f[:m] - coarse.frequencies_hz[:m])
    table = Table.from_columns([
        ("mode", np.arange(1, f.size + 1), "1"), ("frequency", f, "Hz"),
        ("kind", list(res.kinds), ""), ("free_frequency", ff[:f.size], "Hz"),
        ("free_kind", list(free.kinds)[:f.size], "")])
    touching = float(np.mean(state.line_load > 0.0))
    attrs = {"bore_diameter": (D, "m"), "liner_stiffness": (float(k), "N/m^2"),
             "groove_stiffness": (float(params["groove_stiffness"]), "N/m^2"),
             "gas_pressure": (float(params["gas_pressure"]), "Pa"),
             "prestress": (int(bool(params["prestress"])), "1"),
             "liner_load": (params["liner_load"], ""),
             "tangential_force": (float(state.tangential_force), "N"),
             "p0": (float(state.p0), "Pa"), "largest_gap": (float(state.largest_gap), "m"),
             "contact_fraction": (touching, "1"),
             "rigid_body_modes": (int(res.rigid_body_modes), "1"),
             "R_centroid": (float(ring.radius), "m"), **material_attrs(ring.material),
             **free_shape_attrs(ring)}
    arrays = {"frequencies": (f, "Hz"), "frequency_error": (err, "Hz"),
              "free_frequencies": (ff, "Hz"), "free_frequency_error": (free_err, "Hz")}
    return CaseResult(attrs=attrs, arrays=arrays,
                      tables={"modes": table})


def _check(params: dict) -> None:
    from ringsuite.bore.bore import parse_distortion
    from ringsuite.errors import RingsuiteError

    _check_section(params)
    check_free_shape({**params, "bc": "free-free"})
    if params.get("distortion"):
        try:
            parse_distortion(params["distortion"])
        except RingsuiteError as exc:
            raise ParamError(str(exc), "distortion") from None
    if params.get("distortion") and params.get("bore_profile") is not None:
        raise ParamError("bore_profile is a measured bore: not with distortion (give one)",
                         "bore_profile")
    check_bore_profile(params)
    if params.get("liner_load", DEFAULT_LINER_LOAD) not in IN_BORE_LINER_LOADS:
        raise ParamError(f"liner_load must be one of {', '.join(IN_BORE_LINER_LOADS)}, got "
                         f"{params['liner_load']!r}", "liner_load")


register_case_kind("in_bore_modes", run_in_bore_modes, PARAMS, validate=_check,
                   version=library_version(),
                   outputs=("frequencies", "frequency_error", "free_frequencies",
                            "free_frequency_error", "modes", "bore_diameter",
                            "liner_stiffness", "groove_stiffness", "gas_pressure", "prestress",
                            "liner_load", "tangential_force", "p0", "largest_gap",
                            "contact_fraction",
                            "rigid_body_modes", "R_centroid", "free_shape", *MATERIAL_OUTPUTS),
                   doc="the ring installed in its bore: its modes beside the free ring's")
