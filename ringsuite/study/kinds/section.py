"""Case kind ``section_properties``: all properties of one shipped library section.

One case computes :func:`ringsuite.section.section_properties` of
``library_section(section)`` and stores every key of
:meth:`~ringsuite.section.SectionProperties.to_dict` as a scalar output with
its unit (pairs such as ``centroid`` as two-element lists), plus the polygon
(``outer`` and the holes concatenated in ``holes`` with their vertex counts in
``hole_sizes``) and the section file's description. The renderer lives in
:mod:`ringsuite.report.section` (so re-wording the report recomputes nothing).

The shipped drawings are data files, invisible to the code-version hash, so
the kind's ``version`` is a hash of the section library's files: editing a
drawing recomputes the cases that read the library.
"""

from __future__ import annotations

import numpy as np

from ringsuite.materials import PAPER_MATERIAL
from ringsuite.section import library_names, library_section, section_properties
from ringsuite.section.library import library_version
from ringsuite.study.case_result import CaseResult
from ringsuite.study.registry import Param, register_case_kind

#: Unit of every key of ``SectionProperties.to_dict()`` (each one: no key defaults to "1").
PROPERTY_UNITS = {
    "area": "m^2", "centroid": "m", "Iyy": "m^4", "Izz": "m^4", "Iyz": "m^4",
    "I11": "m^4", "I22": "m^4", "principal_angle": "rad", "J": "m^4",
    "shear_centre": "m", "y_alpha": "m", "z_alpha": "m", "Is": "m^4",
    "shear_centre_trefftz": "m", "J_error_estimate": "m^4",
    "shear_centre_error_estimate": "m", "Gamma": "m^6", "shear_area_y": "m^2",
    "shear_area_z": "m^2", "shear_coupling": "1", "Iyyy": "m^5", "Iyyz": "m^5",
    "Iyzz": "m^5", "Izzz": "m^5", "dJ_dk": "m^5", "nu": "1",
    "mesh_nodes": "1", "mesh_elements": "1", "name": "",
}


def section_polygon_arrays(section) -> dict:
    """The polygon of a section as storable arrays: outer, holes (stacked), hole_sizes."""
    holes = [np.asarray(h, float) for h in section.holes]
    stacked = np.vstack(holes) if holes else np.zeros((0, 2))
    return {"outer": (np.asarray(section.outer, float), "m"), "holes": (stacked, "m"),
            "hole_sizes": (np.array([len(h) for h in holes], dtype=np.int64), "1")}


def run_section_properties(params: dict) -> CaseResult:
    """All properties of the library section ``params['section']`` (SI)."""
    sec = library_section(params["section"])
    props = section_properties(sec, rtol=params["rtol"], nu=params["nu"])
    data = props.to_dict()
    attrs = {}
    for key, value in data.items():
        if isinstance(value, np.generic):
            value = value.item()
        attrs[key] = (value, PROPERTY_UNITS[key])     # a new field needs its unit here
    attrs["J_relative_error_estimate"] = (float(props.J_error_estimate / props.J), "1")
    attrs["description"] = (sec.description or "", "")
    return CaseResult(attrs=attrs, arrays=section_polygon_arrays(sec))


register_case_kind(
    "section_properties", run_section_properties,
    {"section": Param("str", "", doc="library section name", choices=tuple(library_names())),
     "rtol": Param("float", "1", 1e-6, "target relative error of J", min=1e-12, max=0.1),
     "nu": Param("float", "1", PAPER_MATERIAL.nu, "Poisson's ratio (elasticity shear centre)",
                 min=-0.99, max=0.49)},
    outputs=(*PROPERTY_UNITS, "J_relative_error_estimate", "description", "outer", "holes",
             "hole_sizes"),
    version=library_version(),
    doc="geometric and torsion properties of a shipped section",
)
