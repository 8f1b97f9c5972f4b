"""Shared cases of the free-shape tests: the paper's ring section and a thin one."""

import pytest

from ringsuite.free_shape.design import DesignSection
from ringsuite.section import library_section


@pytest.fixture(scope="session")
def paper_section() -> DesignSection:
    """The shipped paper_table3 section (outer face 1.628 mm outside the centroid)."""
    return DesignSection.from_section(library_section("paper_table3"))


#: A section of the paper ring's Izz whose faces are 1 µm from the centroid: the thin
#: ring (D/2 = R to 2e-5) in which the closed forms of docs/free_shape.md hold.
THIN = DesignSection(Izz=3.0738e-12, outer=1e-6, inner=1e-6, axial_height=1.0717e-3)
E = 180e9
BORE = 89e-3
