"""The beam's installed load on the 3D solid (docs/bore.md, "The 3D solid check"), coarse.

The expected values are the bore (the loaded solid's running face on D/2) and the beam's
twist, an independent model; the bounds are the coarsest rung's measured errors with a
margin (4.8e-4 of the free gap, 1.9e-3 of the twist; converged: 4.8e-5 and 1.4e-4), far
below what a wrong load, a wrong sign of it or of the twist would give (the free ring is
3.7 mm off the bore; a twist of the wrong sign is 200 % off). The converged mesh and the
issue's bounds: tests/validation/test_bore_solid.py (slow).
"""

import math

import numpy as np
import pytest

from ringsuite.bore.solid_check import solid_check
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.solid.mesh import mesh_level

D = 89e-3
MAT = Material()


@pytest.fixture(scope="module")
def bevel():
    sec = library_section("internal_bevel")
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E, ft=12.0)
    ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    return solid_check(ring, D, mesh_level(1))


@pytest.mark.parametrize("shear", [False, True])
def test_the_installed_load_brings_the_solid_onto_the_bore(bevel, shear):
    c = bevel[shear]
    assert c.free_gap == pytest.approx(18.97e-3, rel=1e-3)
    assert c.face_error < 1e-3                                     # measured 4.3-4.8e-4
    assert np.abs(c.face_deviation_raw).max() < 1e-3 * c.free_gap  # without the fit too


@pytest.mark.parametrize("shear", [False, True])
def test_the_solids_twist_is_the_beams_sign_included(bevel, shear):
    c = bevel[shear]
    assert np.all(c.twist_solid < -math.radians(20 / 60))          # −24 … −58 arcmin
    assert c.twist_error < 5e-3                                    # measured 1.9e-3
    assert c.twist_error_raw < 5e-3
    solid, beam = c.at_back()
    assert solid == pytest.approx(beam, rel=5e-3)                  # −40.7 arcmin


def test_a_closed_ring_or_a_faceless_section_is_one_error():
    from ringsuite.section import Section

    closed = Ring.from_section(library_section("internal_bevel"), 42.9e-3, 0.0, material=MAT)
    with pytest.raises(RingsuiteError, match="closed"):
        solid_check(closed, D, mesh_level(1))
    pointed = Section.from_points([[0, 0], [3e-3, 0], [3.2e-3, 0.5e-3], [3e-3, 1e-3], [0, 1e-3]],
                                  name="pointed")
    ring = Ring.from_section(pointed, 43.5e-3, 10e-3, material=MAT)
    with pytest.raises(RingsuiteError, match="running face"):
        solid_check(ring, D, mesh_level(1), shears=(False,))
