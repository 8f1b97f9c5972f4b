"""Section room: a drawing becomes a :class:`Section`, then :class:`SectionProperties`.

    >>> from ringsuite.section import library_section, section_properties
    >>> props = section_properties(library_section("paper_rectangle"))

Modules, in the order the data flows through them:

* :mod:`~ringsuite.section.shape` -- :class:`Section`, the validated SI polygon;
* :mod:`~ringsuite.section.readers` -- JSON, CSV, DXF and SVG drawings into a Section;
* :mod:`~ringsuite.section.library` -- the shipped drawings, by name;
* :mod:`~ringsuite.section.geometry` -- exact polygon integrals (A, centroid, I);
* :mod:`~ringsuite.section.mesh` -- graded quadratic triangle meshes of a section;
* :mod:`~ringsuite.section.warping` -- P2 warping and shear functions (J, shear centre);
* :mod:`~ringsuite.section.properties` -- :func:`section_properties`, the pipeline;
* :mod:`~ringsuite.section.plot` -- outline and mesh figures.
"""

from ringsuite.section.library import library_names, library_section
from ringsuite.section.mesh import triangulate_section
from ringsuite.section.properties import (
    PROPERTY_KEYS,
    SectionProperties,
    load_section_properties,
    section_properties,
)
from ringsuite.section.readers import load_section
from ringsuite.section.shape import Section

__all__ = [
    "PROPERTY_KEYS",
    "Section",
    "SectionProperties",
    "library_names",
    "library_section",
    "load_section",
    "load_section_properties",
    "section_properties",
    "triangulate_section",
]
