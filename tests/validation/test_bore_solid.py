"""Issue 22's 3D solid check of the installed ring (slow, opt-in: pytest -m slow).

The beam's installed line load and tip forces (uniform pattern, Ft = 12 N, closed gap
0.3 mm, 89 mm bore) on the 3D solid of the same free ring, linear about the installed
circle with the free shape's eigenstrain (docs/bore.md, "The 3D solid check"): the running
face comes onto the bore within 1 % of the free gap and the static twist is the beam's
within 2 %, sign included, on the internal bevel and the internal step, for the beam with
and without shear deformation. The meshes are the converged rungs of docs/bore.md's table
(from rung 2 to 3 the face measure changes by ≤ 1e-3 of itself with the Euler beam's
load, 1.1–1.6 % with the shear beam's); the tighter bounds are
the measured levels with a margin (4.8e-5 / 8.7e-5 of the free gap, 1.4e-4 of the twist).
"""

import math

import numpy as np
import pytest

from ringsuite.bore.solid_check import solid_check
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.solid.mesh import mesh_level

pytestmark = pytest.mark.slow

D = 89e-3
MAT = Material()
#: The converged rung of each section (rung 3 of the step peaks at 2.5 GB: rung 2 here).
RUNGS = {"internal_bevel": 3, "internal_step": 2}
#: The beam's back twist quoted in docs/bore.md [arcmin]: the flat faces on their lower
#: edges (at the face's middle, the former contact line: −40.7 and −97.4).
BACK = {"internal_bevel": -29.60, "internal_step": -87.13}


@pytest.fixture(scope="module", params=sorted(RUNGS))
def check(request):
    sec = library_section(request.param)
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E, ft=12.0)
    ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    return request.param, solid_check(ring, D, mesh_level(RUNGS[request.param]))


@pytest.mark.parametrize("shear", [False, True])
def test_the_running_face_is_on_the_bore_within_1_percent_of_the_free_gap(check, shear):
    _, out = check
    c = out[shear]
    assert c.face_error < 1e-2
    assert c.face_error < 2e-4                       # measured 4.8e-5 (no shear), 8.7e-5


@pytest.mark.parametrize("shear", [False, True])
def test_the_static_twist_is_the_beams_within_2_percent(check, shear):
    name, out = check
    c = out[shear]
    assert np.all(np.sign(c.twist_solid) == np.sign(c.twist_beam))
    assert c.twist_error < 2e-2
    # measured 7.4e-3 (bevel, rung 3), 2.3e-3 (step, rung 2): the beam's load on the
    # pressed edge's node line, whose local indentation the solid's section rotation
    # sees (1.4e-4 with the load spread over the face at its middle, edges=False)
    assert c.twist_error < 1e-2
    assert c.twist_error_raw < 1.5e-2                # measured 9.9e-3, 3.2e-3
    solid, beam = c.at_back()
    assert math.degrees(beam) * 60 == pytest.approx(BACK[name], abs=0.05)  # shear: -87.10
    assert solid == pytest.approx(beam, rel=1.5e-2)  # measured 9.9e-3, 3.5e-3


#: The rung of the prestressed comparison (bevel rung 2: 11 k DOF; step rung 2: 36 k DOF).
PRESTRESS_RUNGS = {"internal_bevel": 2, "internal_step": 2}


@pytest.mark.parametrize("name", sorted(PRESTRESS_RUNGS))
def test_the_prestressed_twist_is_the_solids_within_2_percent(name):
    """The beam's K_σ (hoop force, moments, shear forces, the dead loads' height) against
    the solid's initial-stress stiffness, the same problem (docs/bore.md, "The second-order
    twist"): the linear installed loads held fixed, the rigid motions mass-orthogonal."""
    from ringsuite.bore.solid_check import prestressed_check

    sec = library_section(name)
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E, ft=12.0)
    ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    c = prestressed_check(ring, D, mesh_level(PRESTRESS_RUNGS[name]))
    assert np.all(np.sign(c.twist_solid) == np.sign(c.twist_beam))
    assert c.twist_error < 2e-2                     # measured 6.6e-3 (bevel), 5.9e-3
    solid, beam = c.back_factors()
    assert beam == pytest.approx(solid, rel=2e-2)   # 2.327 / 2.323; 3.272 / 3.244
    assert 2.0 < solid < 4.0                        # the pre-stress matters


@pytest.fixture(scope="module", params=sorted(RUNGS))
def gas(request):
    """5 bar behind the ring on both models, the same converged rungs."""
    from ringsuite.bore.solid_check import gas_contact_load

    sec = library_section(request.param)
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E, ft=12.0)
    ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    spec = mesh_level(RUNGS[request.param])
    # both on the face's middle: 5 bar turn the face back about its lower edge, no edge
    # holds and the statics keep the middle (docs/bore.md, "The flat face rests on an
    # edge"); the gas's own twist on one contact line
    return (gas_contact_load(ring, D, 5e5, spec),
            solid_check(ring, D, spec, shears=(False,), edges=False)[False],
            solid_check(ring, D, spec, shears=(False,), gas_pressure=5e5, edges=False)[False])


def test_the_gas_adds_p_h_to_the_contact_and_keeps_the_face_and_twist(gas):
    """docs/bore.md, "The gas on the solid": the solid's added contact line load is the
    closed form p ∫ r |dz| / (D/2) and the beam's mean (measured within 1.4e-5); with
    5 bar the face and twist bounds of the converged rungs hold (measured 4.4-4.5e-5 and
    1.4-1.5e-4), and the gas's own back twist is the beam's within 1 % (0.1-0.3 %)."""
    load, dry, wet = gas
    assert load.solid == pytest.approx(load.closed_form, rel=5e-5)
    assert load.solid == pytest.approx(float(np.mean(load.beam)), rel=5e-5)
    assert load.solid_residual < 5e-5
    assert wet.face_error < 2e-4
    assert wet.twist_error < 1e-3
    (s0, b0), (s1, b1) = dry.at_back(), wet.at_back()
    assert abs(b1 - b0) > math.radians(0.03 / 60)
    assert s1 - s0 == pytest.approx(b1 - b0, rel=1e-2)
