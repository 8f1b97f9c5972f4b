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

from ringsuite.bore.solid_check import gas_contact_load, solid_check
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.solid.mesh import mesh_level

D = 89e-3
MAT = Material()


#: Gauge gas pressure of the gas checks [Pa] (5 bar).
GAS = 5e5


@pytest.fixture(scope="module")
def bevel_ring():
    sec = library_section("internal_bevel")
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E, ft=12.0)
    return Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)


@pytest.fixture(scope="module")
def bevel(bevel_ring):
    return solid_check(bevel_ring, D, mesh_level(1))


@pytest.mark.parametrize("shear", [False, True])
def test_the_installed_load_brings_the_solid_onto_the_bore(bevel, shear):
    c = bevel[shear]
    assert c.free_gap == pytest.approx(18.97e-3, rel=1e-3)
    assert c.face_error < 1e-3                                     # measured 4.3-4.8e-4
    assert np.abs(c.face_deviation_raw).max() < 1e-3 * c.free_gap  # without the fit too


@pytest.mark.parametrize("shear", [False, True])
def test_the_solids_twist_is_the_beams_sign_included(bevel, shear):
    """The flat face rests on its lower edge (the beam's contact line there, the solid's
    load on that edge's node line): the twist runs from −1.4 arcmin at the tips (their
    forces on the edge) to −29.6 at the back; at the face's middle it was −24 … −58."""
    c = bevel[shear]
    assert np.all(c.twist_solid < 0.0)
    solid, beam = c.at_back()
    assert math.degrees(beam) * 60 == pytest.approx(-29.6, abs=0.05)
    assert c.twist_error < 2e-2                                    # measured 1.25e-2
    assert c.twist_error_raw < 2.5e-2                              # measured 1.67e-2
    assert solid == pytest.approx(beam, rel=5e-3)                  # measured 1e-4


def test_the_edge_line_load_is_the_face_loads_resultant_on_that_edge(bevel_ring):
    """The solid's line load on a face line at z carries the running-face traction's
    radial resultant (the same q, tips included) with its axial centre at z: at the face's
    middle the traction's own centre, at the edges ±h_f/2 from it."""
    from ringsuite.bore.face import face_profile
    from ringsuite.bore.reference import Geometry
    from ringsuite.bore.solid_check import face_line_load, installed_circle_ring
    from ringsuite.solid.loads import running_face_load
    from ringsuite.solid.mesh import build_mesh

    mesh = build_mesh(installed_circle_ring(bevel_ring, 43.5e-3), mesh_level(1), "free-free")
    X = mesh.nodes

    def radial(f):
        f = f.reshape(-1, 3)
        return (f[:, 0] * X[:, 0] + f[:, 1] * X[:, 1]) / np.hypot(X[:, 0], X[:, 1])

    def q(s):
        return 100.0 + 30.0 * np.cos(s / 43.5e-3)

    face = radial(running_face_load(mesh, q, (0.4, 0.7)))
    z0, h = Geometry.of(bevel_ring).z_contact, face_profile(bevel_ring).height
    assert float(face @ X[:, 2]) / face.sum() == pytest.approx(z0, abs=1e-9)
    for z in (z0, z0 - h / 2, z0 + h / 2):
        line = radial(face_line_load(mesh, q, z, (0.4, 0.7)))
        assert line.sum() == pytest.approx(face.sum(), rel=1e-9)
        assert float(line @ X[:, 2]) / line.sum() == pytest.approx(z, abs=1e-9)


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


def test_the_gas_adds_its_load_to_the_solids_contact_line_load(bevel_ring):
    """The line load on the running face that holds the solid's face still against 5 bar on
    its inner face is the gas's radial resultant p ∫ r |dz| / (D/2) (a closed form of the
    section; p h r_i / (D/2) but for the bevel, +2.4e-3) and the beam's q(gas) − q(no gas)
    over the whole contact (measured: 1.2e-5 apart, a uniform load leaves 6.8e-6 of the
    face's motion; a wrong area, sign or radius is >= 2.4e-3 off)."""
    g = gas_contact_load(bevel_ring, D, GAS, mesh_level(1))
    assert g.closed_form == pytest.approx(GAS * 1.067e-3 * 0.95, rel=0.05)   # → p h, thin
    assert g.solid == pytest.approx(g.closed_form, rel=1e-4)
    assert g.solid_residual < 1e-4
    assert g.beam.size > 1400                                   # touching all round
    # the beam's gas line is 0.9 µm above its contact line (the bevel's r-weighting): the
    # twist that leaves moves q near the tips by 3.6e-4
    assert g.beam_closed_form == pytest.approx(g.closed_form, rel=1e-9)
    assert np.abs(g.beam / g.beam_closed_form - 1.0).max() < 1e-3
    assert g.solid == pytest.approx(float(np.mean(g.beam)), rel=1e-4)


def test_the_gas_on_both_models_keeps_the_face_on_the_bore_and_the_twist(bevel_ring, bevel):
    """5 bar on the beam's installed state and on the solid's inner face: the face stays on
    the bore and the twist the beam's at the same bounds as without gas, and the gas's own
    twist at the back (its resultant's axial line, r-weighted on the bevel: +0.038 arcmin)
    is the beam's within 5 % (measured 1.6 %; 0.2 % at rung 2)."""
    gas = solid_check(bevel_ring, D, mesh_level(1), shears=(False,), gas_pressure=GAS)[False]
    assert gas.face_error < 1e-3                                   # measured 4.9e-4
    assert gas.twist_error < 5e-3                                  # measured 1.9e-3
    # 5 bar turn the face back about its lower edge: no edge holds, the face's middle is
    # kept (docs/bore.md, "The flat face rests on an edge"); the gas's own twist on that
    # one line
    dry = solid_check(bevel_ring, D, mesh_level(1), shears=(False,), edges=False)[False]
    (s0, b0), (s1, b1) = dry.at_back(), gas.at_back()
    assert b1 - b0 == pytest.approx(math.radians(0.0383 / 60), rel=0.02)
    assert s1 - s0 == pytest.approx(b1 - b0, rel=0.05)
