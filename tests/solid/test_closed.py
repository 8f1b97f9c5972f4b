"""The closed 3D solid ring (bc "closed", gap 0) against the thin-ring closed forms.

In-plane (Hoppe 1871) and out-of-plane (bending-torsion, twist rotary inertia neglected)
frequencies of the closed thin ring, order n ≥ 2:

    ω_n² = (E I_zz / ρ A R⁴) n² (n² − 1)² / (n² + 1),
    ω_n² = (E I_yy / ρ A R⁴) n² (n² − 1)² / (n² + E I_yy / (G J)),

with I_zz the in-plane and I_yy the out-of-plane second moment and J the Saint-Venant
constant (the rectangle's series). 3D elasticity differs from them by the terms thin-ring
theory drops: rotary inertia and shear (and, out of plane, the twist's rotary inertia),
O((h/R)²) relative with a coefficient growing like n². The straight-beam Timoshenko
correction, Δf/f ≈ −½ (n r_g / R)² (1 + E/κG), is −0.17 n² (h/R)² for a rectangle of
radial depth h (r_g² = h²/12, κ = 5/6, ν = 0.3); the tests allow |Δf/f| ≤ ½ n² (h/R)²,
three times that, and ask the sign (3D is softer). That the gap is the O((h/R)²) term
and not a discretisation error shows in its quartering as h/R halves.
"""

import math

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, section_properties
from ringsuite.solid.mesh import MeshSpec, build_mesh, closed_n_arc, mesh_level, sweep_mesh
from ringsuite.solid.modes import centroid_line, solid_modes

MAT = Material(E=200e9, G=200e9 / 2.6, rho=8000.0, nu=0.3)
R = 0.1
ASPECT = 0.75  # axial height / radial depth of the thin rectangles
#: Q5 sections (the rectangle's torsion warping is odd in y and z: Q3 -> Q5 is the step
#: that resolves it), nine arc elements of order 6
THIN = MeshSpec(section_order=5, arc_order=6, n_arc=9)


def thin_ring_hz(area, izz, iyy, j, radius, n):
    """(in-plane, out-of-plane) closed-form frequencies [Hz] of order n (module doc)."""
    c = MAT.E / (MAT.rho * area * radius**4) * n**2 * (n**2 - 1) ** 2
    f_ip = math.sqrt(c * izz / (n**2 + 1)) / (2 * math.pi)
    f_op = math.sqrt(c * iyy / (n**2 + MAT.E * iyy / (MAT.G_isotropic * j))) / (2 * math.pi)
    return f_ip, f_op


def rectangle_hz(br, ha, n):
    """The closed forms for a br (radial) x ha (axial) rectangle, J by its series."""
    a, b = max(br, ha), min(br, ha)
    series = sum(math.tanh(k * math.pi * a / (2 * b)) / k**5 for k in range(1, 60, 2))
    j = a * b**3 / 3 * (1 - 192 / math.pi**5 * b / a * series)
    return thin_ring_hz(br * ha, br**3 * ha / 12, br * ha**3 / 12, j, R, n)


def thin_ring(h_over_r):
    br = h_over_r * R
    return Ring.from_section(Section.rectangle(br, ASPECT * br), R, 0.0, material=MAT)


def by_kind(res, kind):
    return res.frequencies_hz[np.array(res.kinds) == kind]


def relative_gaps(res, h_over_r, orders=(2, 3)):
    """(solid/formula − 1) in-plane and out-of-plane for each order, from the pairs."""
    br = h_over_r * R
    ip, op = by_kind(res, "in-plane")[0::2], by_kind(res, "out-of-plane")[0::2]
    ref = np.array([rectangle_hz(br, ASPECT * br, n) for n in orders])
    return ip[: len(orders)] / ref[:, 0] - 1, op[: len(orders)] / ref[:, 1] - 1


@pytest.fixture(scope="module")
def thin():
    return solid_modes(thin_ring(0.02), "closed", 8, mesh=THIN)


def test_closed_mesh_shares_the_seam():
    """No station at θ = 2π: the last arc element ends on the first station's nodes."""
    ring = thin_ring(0.02)
    m = build_mesh(ring, mesh_level(2), bc="closed")
    assert m.closed and m.n_arc == closed_n_arc(8) == 9 and m.arc_angle == 2 * math.pi
    n_st, n_sec = len(m.theta), len(m.section_points)
    assert n_st == m.arc_order * m.n_arc and m.n_nodes == n_st * n_sec
    assert m.theta.max() < 2 * math.pi - 1e-9
    last = m.elements[-1].reshape(m.arc_order + 1, -1)  # (arc layer, section node)
    assert np.all(m.station[last[-1]] == 0) and np.all(m.station[last[0]] == n_st - m.arc_order)
    # every node is used, and the arc weights integrate the whole circle
    assert np.unique(m.elements).size == m.n_nodes
    rot = np.cross(np.array([0.0, 0.0, 1.0]), m.nodes)  # rigid rotation about the axis
    line = centroid_line(m, rot[None])
    assert line.weights.sum() == pytest.approx(2 * math.pi * R, rel=1e-12)
    np.testing.assert_allclose(line.v[0], R, rtol=1e-12)
    np.testing.assert_allclose(line.u[0], 0.0, atol=1e-15)


def test_thin_closed_ring_against_the_thin_ring_formulas(thin):
    """h/R = 0.02: six rigid modes, exact double pairs, both planes within ½ n² (h/R)²."""
    assert thin.bc == "closed" and thin.rigid_body_modes == 6
    assert np.all(np.abs(thin.rigid_frequencies_hz) < 1e-3 * thin.frequencies_hz[0])
    f = thin.frequencies_hz
    np.testing.assert_allclose(f[0::2], f[1::2], rtol=1e-6)  # cos nθ / sin nθ
    assert thin.kinds[0::2] == thin.kinds[1::2]  # a pair is of one kind
    assert np.all(np.abs(f[2::2] / f[1:-1:2] - 1) > 1e-3)  # and the pairs are distinct
    d_ip, d_op = relative_gaps(thin, 0.02)
    bound = 0.5 * np.array([4, 9]) * 0.02**2
    assert np.all((d_ip < 0) & (-d_ip < bound)), d_ip
    assert np.all((d_op < 0) & (-d_op < bound)), d_op


def test_in_plane_gap_quarters_as_h_over_r_halves(thin):
    """The gap to Hoppe is the O((h/R)²) term: 0.02 -> 0.01 divides it by 4 (measured
    4.00 for n = 2 and 3, docs/solid_fea.md; Q3 sections suffice in plane)."""
    half = solid_modes(thin_ring(0.01), "closed", 8,
                       mesh=MeshSpec(section_order=3, arc_order=8, n_arc=9))
    ratio = relative_gaps(thin, 0.02)[0] / relative_gaps(half, 0.01)[0]
    np.testing.assert_allclose(ratio, 4.0, rtol=0.1)


@pytest.mark.slow
def test_out_of_plane_gap_quarters_as_h_over_r_halves():
    """Out of plane as in plane (measured 4.37 and 4.09 for n = 2, 3 at Q5, arc order 8)."""
    spec = MeshSpec(section_order=5, arc_order=8, n_arc=9)
    d = [relative_gaps(solid_modes(thin_ring(x), "closed", 8, mesh=spec), x)[1]
         for x in (0.02, 0.01)]
    np.testing.assert_allclose(d[0] / d[1], 4.0, rtol=0.15)


def circle(sides, diameter):
    th = 2 * np.pi * np.arange(sides) / sides
    return Section.from_points(0.5 * diameter * np.c_[np.cos(th), np.sin(th)], units="m",
                               name=f"circle{sides}")


def test_round_section_closed_ring():
    """The NAFEMS free thin ring (R = 1 m, solid circle d = 0.1 m, E = 200 GPa, ν = 0.3,
    ρ = 8000 kg/m³; NAFEMS R0015 "Selected Benchmarks for Natural Frequency Analysis",
    1987, Test 6) as a 16-sided polygon meshed with P2 triangles, against the closed forms
    with the polygon's own A, I and J (its section analysis): d/R = 0.1, so both planes lie
    below them by at most ½ n² (d/R)² (module doc). NAFEMS's target values (52.29, 53.97,
    149.7, 152.4 Hz for the exact circle) lie above the thin-ring formula, so they are not
    asserted here; docs/solid_fea.md lists them beside ours."""
    sec = circle(16, 0.1)
    props = section_properties(sec)
    ring = Ring.from_section(sec, 1.0, 0.0, material=MAT)
    res = solid_modes(ring, "closed", 8, mesh=MeshSpec(arc_order=4, n_arc=9))
    assert res.extras.element_type.startswith("wedge") and res.rigid_body_modes == 6
    f = res.frequencies_hz
    np.testing.assert_allclose(f[0::2], f[1::2], rtol=1e-6)
    assert res.kinds[:4] == ("out-of-plane",) * 2 + ("in-plane",) * 2  # EI/GJ = 1 + ν
    ip, op = by_kind(res, "in-plane")[0::2], by_kind(res, "out-of-plane")[0::2]
    for i, n in enumerate((2, 3)):
        f_ip, f_op = thin_ring_hz(props.area, props.Izz, props.Iyy, props.J, 1.0, n)
        for solid, ref in ((ip[i], f_ip), (op[i], f_op)):
            assert -0.5 * n**2 * 0.1**2 < solid / ref - 1 < 0.003  # 0.3 %: the arc order 4


def test_bad_closed_inputs():
    split = Ring.from_section(Section.rectangle(2e-3, 1.5e-3), R, 5e-3, material=MAT)
    with pytest.raises(RingsuiteError, match="needs gap 0"):
        solid_modes(split, "closed", 2, mesh="coarse")
    with pytest.raises(RingsuiteError, match="use bc 'closed'"):
        solid_modes(thin_ring(0.02), "free-free", 2, mesh="coarse")
    with pytest.raises(RingsuiteError, match="bc must be one of"):
        solid_modes(thin_ring(0.02), "periodic", 2, mesh="coarse")
    # the uniform (--size) path of a closed ring still needs a few arc elements
    with pytest.raises(RingsuiteError, match="at least 3"):
        sweep_mesh(thin_ring(0.02), n_arc=2, size=1e-3)
