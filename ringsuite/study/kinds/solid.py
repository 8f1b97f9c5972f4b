"""Study case kind ``solid_modes``: natural modes of the 3D solid ring.

``bc`` is ``free-free``, ``clamped-free`` or ``closed`` (the closed ring: ``gap = 0``,
which is required with it and refused without it). The section is a library name
(``section = "paper_table3"``) or a rectangle
(``rect_width`` radial × ``rect_height`` axial, m). ``R`` is the centroid
radius, or the outer radius with ``radius_is = "outer"`` (converted with the
section's exact centroid through :meth:`ringsuite.ring.Ring.from_section`,
as the beam kinds do). ``radial_wall`` / ``wall_ratio`` scale a library section as
in the beam kinds (:func:`ringsuite.study.kinds.beam.scaled_section`). The material is
``material`` (a library name) with ``E``, ``rho``, ``nu`` overrides, as in the beam kinds
(:func:`ringsuite.study.kinds.beam.material_of`). The solid's shear modulus is E/2(1+ν):
there is no ``G``, and the recorded ``material_G`` is that value.

Outputs: ``frequencies`` [Hz] and ``frequency_error``, the bound on their discretisation
error from the rung above the case's mesh [Hz]
(:func:`ringsuite.solid.refine.modes_with_error`), ``kinds``, ``fractions`` (k, 4: radial,
tangential, axial, twist kinetic-energy shares), the centroid-line samples ``s`` [m] and
``u``, ``v``, ``w`` [kg^-1/2], ``phi`` [rad kg^-1/2] (mass-normalised, k × stations),
``n_dof``, ``R_centroid``, ``rigid_body_modes``, the wall times ``time_mesh``,
``time_assemble``, ``time_solve``, ``time_post`` and a ``modes`` table.
"""

from __future__ import annotations

import numpy as np

from ringsuite.modal.fractions import FRACTION_KEYS
from ringsuite.ring import Ring
from ringsuite.section.library import library_version
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import MESH_PRESETS
from ringsuite.solid.modes import SOLID_BCS
from ringsuite.solid.refine import modes_with_error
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
    scaled_section,
)
from ringsuite.study.registry import Param, ParamError, register_case_kind

FRACTION_NAMES = ("radial", "tangential", "axial", "twist")

SOLID_PARAMS = {
    **{k: SECTION_PARAMS[k] for k in ("section", "R", "radius_is", "material", "E", "rho",
                                      "nu", "radial_wall", "wall_ratio")},
    **_GAP,
    "rect_width": Param("float", "m", None, "rectangle section: radial width", positive=True),
    "rect_height": Param("float", "m", None, "rectangle section: axial height", positive=True),
    "bc": Param("str", "", "free-free", "boundary condition (closed: the closed ring, "
                "gap = 0)", choices=SOLID_BCS),
    "mesh": Param("str", "", "medium", "mesh preset", choices=tuple(MESH_PRESETS)),
    "clamp_arc": Param("float", "m", None, "clamped arc length from the end (clamped-free)",
                       min=0.0),
    "n_modes": Param("int", "1", 8, "elastic modes", min=1, max=60),
    **FREE_SHAPE_PARAMS,
}


def _check(params: dict) -> None:
    check_material(params)
    if params.get("free_shape") and params.get("bc") == "closed":
        raise ParamError("a closed ring has no free shape (bc = 'closed')", "free_shape")
    rect = [k for k in ("rect_width", "rect_height") if k in params]
    if "section" in params and rect:
        raise ParamError(f"give either 'section' or the rectangle, not both ({rect})")
    if "section" not in params and len(rect) < 2:
        raise ParamError("name a library 'section' or give both 'rect_width' and "
                         "'rect_height'")
    scaling = [k for k in ("radial_wall", "wall_ratio") if k in params]
    if scaling and ("section" not in params or len(scaling) > 1):
        raise ParamError("'radial_wall' or 'wall_ratio' (one of them) scales a library "
                         "'section'")
    if "wall_ratio" in params and params.get("radius_is") != "outer":
        raise ParamError("'wall_ratio' reads R as the outer radius: set radius_is = 'outer'")
    if "clamp_arc" in params and params.get("bc") != "clamped-free":
        raise ParamError("clamp_arc applies to bc = 'clamped-free' only")
    closed = params.get("bc", "free-free") == "closed"
    gap = params.get("gap", _GAP["gap"].default)
    if closed and gap != 0:
        raise ParamError(f"bc = 'closed' is the closed ring: set gap = 0 (got gap = {gap!r})")
    if not closed and gap == 0:
        raise ParamError(f"gap = 0 is the closed ring: set bc = 'closed' (bc = "
                         f"{params.get('bc', 'free-free')!r} needs a gap > 0)")


def section_of(params: dict) -> Section:
    """The section polygon a case describes [m]."""
    if "section" in params:
        from ringsuite.section import library_section

        return scaled_section(library_section(params["section"]), params)
    return Section.rectangle(params["rect_width"], params["rect_height"])


def run_solid_modes(params: dict) -> CaseResult:
    """One 3D solid modal solve."""
    mat = material_of(params)
    ring = Ring.from_section(section_of(params), params["R"], params["gap"],
                             radius_is=params["radius_is"], material=mat)
    if params.get("free_shape"):  # the solid swept along it, as the beam kinds' rings
        ring = ring.with_free_shape(params["free_shape"], params["closed_gap"],
                                    params.get("bore"))
    res, err = modes_with_error(ring, params["bc"], params["n_modes"], mesh=params["mesh"],
                                clamp_arc=params.get("clamp_arc"))
    fr = res.fractions[:, [FRACTION_KEYS.index(k) for k in FRACTION_NAMES]]
    f = res.frequencies_hz
    ex, line = res.extras, res.centroid_line
    table = Table.from_columns([
        ("mode", np.arange(1, f.size + 1), "1"), ("frequency", f, "Hz"),
        ("kind", list(res.kinds), ""),
        *((name, fr[:, i], "1") for i, name in enumerate(FRACTION_NAMES)),
        ("in_plane", fr[:, 0] + fr[:, 1], "1")])
    attrs = {"n_dof": (int(res.n_dof), "1"), "R_centroid": (float(ex.mesh.radius), "m"),
             "rigid_body_modes": (int(res.rigid_body_modes), "1"),
             "element_type": (ex.element_type, ""), "kinds": (list(res.kinds), ""),
             **material_attrs(mat, G_used=mat.G_isotropic), **free_shape_attrs(ring)}
    attrs.update({f"time_{k}": (float(v), "s") for k, v in ex.timings.items()})
    arrays = {"frequencies": (f, "Hz"), "frequency_error": (err, "Hz"),
              "fractions": (fr, "1"), "s": (line.s, "m"),
              "u": (line.u, "kg^-1/2"), "v": (line.v, "kg^-1/2"), "w": (line.w, "kg^-1/2"),
              "phi": (line.phi, "rad kg^-1/2")}
    return CaseResult(attrs=attrs, arrays=arrays, tables={"modes": table})


register_case_kind(
    "solid_modes", run_solid_modes, SOLID_PARAMS, validate=_check, version=library_version(),
    outputs=("frequencies", "frequency_error", "kinds", "fractions", "s", "u", "v", "w", "phi",
             "n_dof",
             "R_centroid", "rigid_body_modes", "element_type", "time_mesh", "time_assemble",
             "time_solve", "time_post", "modes", *MATERIAL_OUTPUTS),
    doc="natural modes of the ring, 3D solid finite elements (quadratic)")
