"""The initial-stress stiffness against the closed ring's eversion (docs/bore.md).

A closed ring with a uniform eigen-curvature Δκ stays a circle and carries the moment
M = E Izz Δκ; through Iyz it twists (everts) by φ₀ = −R Iyz Δκ / Iyy (linear). The section
turned by φ about the tangent moves a fibre at (η, ζ) radially by ζ sin φ − η (1 − cos φ),
so the prestress works −M φ² / (2R) per unit length against the eversion stiffness
½ E Iyy φ² / R²: to second order φ = φ₀ / (1 − M R / (E Iyy)).
"""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.properties import section_properties
from ringsuite.solid.loads import eigenstrain_load
from ringsuite.solid.mesh import build_mesh, mesh_level
from ringsuite.solid.model import assemble, assemble_upper
from ringsuite.solid.modes import centroid_line
from ringsuite.solid.prestress import initial_stress_stiffness
from ringsuite.solid.statics import solve_static

MAT = Material()
R = 42.9e-3


@pytest.fixture(scope="module")
def closed_bevel():
    sec = library_section("internal_bevel")
    mesh = build_mesh(Ring.from_section(sec, R, 0.0, material=MAT), mesh_level(1), "closed")
    return section_properties(sec), mesh, assemble_upper(mesh, MAT), assemble(mesh, MAT)[0]


@pytest.mark.parametrize("ratio", [0.25, 0.5])
def test_the_prestress_amplifies_the_closed_rings_eversion(closed_bevel, ratio):
    props, mesh, (U, Ms), K = closed_bevel
    dk = ratio * props.Iyy / (props.Izz * R)          # M R / (E Iyy) = ratio

    def strain(s, eta, zeta):
        return -eta * dk / (1.0 + eta / R)

    f, _ = eigenstrain_load(mesh, MAT, strain)
    u0 = solve_static(mesh, U, Ms, f).displacement
    Ks, peak = initial_stress_stiffness(mesh, MAT, u0, strain)
    assert abs(Ks - Ks.T).max() < 1e-12 * abs(Ks).max()
    assert peak == pytest.approx(MAT.E * dk * 1.7e-3, rel=0.2)   # ~ E Δκ × outer fibre
    u1 = solve_static(mesh, sp.triu(K + Ks).tocsr(), Ms, f).displacement
    phi0 = centroid_line(mesh, u0.reshape(1, -1, 3)).phi[0]
    phi1 = centroid_line(mesh, u1.reshape(1, -1, 3)).phi[0]
    closed = -R * props.Iyz * props.Izz * dk / (props.Iyy * props.Izz - props.Iyz**2)
    assert phi0.mean() == pytest.approx(closed, rel=5e-2)   # thin ring; e/R = 0.038: 2.7 %
    assert phi1.mean() / phi0.mean() == pytest.approx(1.0 / (1.0 - ratio), rel=1e-2)  # 3e-3
    assert math.degrees(abs(phi0.mean())) * 60 > 10.0


def test_no_stress_no_initial_stress_stiffness(closed_bevel):
    _, mesh, _, _ = closed_bevel
    Ks, peak = initial_stress_stiffness(mesh, MAT, np.zeros(mesh.n_dof))
    assert peak == 0.0 and abs(Ks).max() == 0.0
