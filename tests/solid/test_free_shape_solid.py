"""The 3D solid swept along a free shape (issue 21): the mapping, the frame, the beam.

Expected values: a circle free shape is today's sweep (to round-off); the exact volume of
a section swept along a plane curve through its centroid is A L (the offset terms
∫ η dA vanish); the centroid line's gap and tangent come from the FreeShape's own exact
series; the element-by-element assembly is the reference of the grouped one; the beam
along the same free shape (an independent model) checks the frequencies and the frame.
"""

import math

import numpy as np
import pytest

from ringsuite.analysis.beam_vs_solid import compare_beam_solid
from ringsuite.free_shape import series
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM, fourier_pattern
from ringsuite.free_shape.shape import FreeShape
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, library_section
from ringsuite.solid.mesh import MESH_PRESETS, MeshSpec, build_mesh, station_frames, sweep_mesh
from ringsuite.solid.model import assemble, assemble_elementwise, assemble_upper
from ringsuite.solid.modes import centroid_line

B, H = 3.244e-3, 1.067e-3
R, GAP = 42.87e-3, 11.8e-3


def _oval(section=None) -> Ring:
    """A ring whose curvature varies by ±8 % (κ = κ₀ (1 + 0.08 cos 2πs/L))."""
    L = 2 * math.pi * R - GAP
    k = (2 * math.pi - GAP / R) / L * (1 + 0.08 * np.cos(2 * math.pi * series.nodes(0, L) / L))
    shape = FreeShape.from_curvature(k, L, "test oval")
    return Ring.from_section(section or Section.rectangle(B, H), None, None, free_shape=shape)


def _paper_design(pattern, section="paper_table3"):
    """The paper's ring design (89 mm bore, closed gap 0.3 mm, free gap 11.92 mm)."""
    sec = library_section(section)
    d = design_free_shape(89e-3, 0.3e-3, pattern, DesignSection.from_section(sec),
                          Material().E, free_gap=11.92e-3)
    return sec, d.free_shape


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_a_circle_free_shape_is_todays_mesh(bc):
    sec = Section.rectangle(B, H)
    today = Ring.from_section(sec, R, GAP)
    circle = Ring.from_section(sec, None, None, free_shape=FreeShape.circle(R, GAP))
    a, b = (build_mesh(r, MESH_PRESETS["coarse"], bc) for r in (today, circle))
    assert not b.circular and a.circular
    assert np.abs(a.nodes - b.nodes).max() < 1e-14 * R
    assert np.allclose(b.station_angle(), a.theta, rtol=0, atol=1e-14)
    np.testing.assert_allclose(b.arc, a.arc, rtol=1e-13, atol=0)
    (Ka, Ma), (Kb, Mb) = assemble_upper(a), assemble_upper(b)
    assert abs(Ka - Kb).max() < 1e-11 * abs(Ka).max()
    assert abs(Ma - Mb).max() < 1e-11 * abs(Ma).max()


def test_station_frames_of_a_circle_are_the_sweep():
    s = np.linspace(0.0, 2 * math.pi * R - GAP, 9)
    x, psi = station_frames(FreeShape.circle(R, GAP), s)
    np.testing.assert_allclose(psi, s / R, rtol=0, atol=1e-14)
    np.testing.assert_allclose(x, R * np.column_stack([np.cos(s / R), np.sin(s / R)]),
                               rtol=0, atol=1e-15)


def test_the_sweep_follows_the_free_centroid_line():
    ring = _oval()
    fs = ring.free_shape
    m = sweep_mesh(ring, n_arc=24, size=H / 2, arc_order=3)
    _, M = assemble(m, Material(rho=1.0))
    one = np.zeros(m.n_dof)
    one[0::3] = 1.0
    assert one @ M @ one == pytest.approx(B * H * fs.length, rel=1e-6)   # ∫∫(1 − κη) = A L
    n_st, k = len(m.theta), len(m.section_points)
    nodes = m.nodes.reshape(n_st, k, 3)
    # the section's centroid (the mean of its symmetric grid) lies on X(s); the tips keep
    # the shape's centroid gap; the face normal (outer minus inner node) is n(s)
    cen = nodes.mean(axis=1)[:, :2]
    assert np.hypot(*(cen[0] - cen[-1])) == pytest.approx(fs.gap(), rel=1e-12)
    out, inn = np.argmax(m.section_points[:, 0]), np.argmin(m.section_points[:, 0])
    d = nodes[:, out, :2] - nodes[:, inn, :2]
    psi = m.station_angle()
    np.testing.assert_allclose(np.arctan2(d[:, 1], d[:, 0]), np.arctan2(np.sin(psi),
                               np.cos(psi)), rtol=0, atol=1e-12)
    # ψ' = κ(s): the frame turns with the shape's curvature, and n(0) = e_X
    assert psi[0] == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(psi - psi[0], fs.tangent_angle(m.radius * m.theta)
                               - fs.tangent_angle(0.0), rtol=0, atol=1e-12)


def test_grouped_assembly_equals_the_elementwise_reference_along_a_free_shape():
    m = sweep_mesh(_oval(), n_arc=6, size=H)
    K, M = assemble(m)
    Ke, Me = assemble_elementwise(m)
    assert abs(K - Ke).max() < 1e-10 * abs(K).max()
    assert abs(M - Me).max() < 1e-12 * abs(M).max()
    # and K annihilates the rigid translations and the rotation about the axis
    X = m.nodes
    rigid = np.zeros((3, m.n_dof))
    rigid[0, 0::3] = rigid[1, 1::3] = 1.0
    rigid[2, 0::3], rigid[2, 1::3] = -X[:, 1], X[:, 0]
    scale = abs(K).max() * R
    assert np.abs(K @ rigid.T).max() < 1e-8 * scale


def test_centroid_line_reads_the_shapes_frame():
    m = sweep_mesh(_oval(), n_arc=6, size=H)
    psi = m.station_angle()[m.station]
    n = np.column_stack([np.cos(psi), np.sin(psi), 0 * psi])
    t = np.column_stack([-np.sin(psi), np.cos(psi), 0 * psi])
    ex = np.tile([1.0, 0.0, 0.0], (m.n_nodes, 1))
    line = centroid_line(m, np.stack([n, t, ex]))
    np.testing.assert_allclose(line.u[0], 1.0, atol=1e-12)
    np.testing.assert_allclose(line.v[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(line.v[1], 1.0, atol=1e-12)
    np.testing.assert_allclose(line.u[2], np.cos(m.station_angle()), atol=1e-12)
    np.testing.assert_allclose(line.v[2], -np.sin(m.station_angle()), atol=1e-12)
    np.testing.assert_allclose(line.s, m.radius * m.theta, rtol=1e-15)
    assert line.s[-1] == pytest.approx(m.radius * m.arc_angle)


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_beam_and_coarse_solid_along_a_free_shape(bc):
    """A coarse solid (the paper's rectangle, 1 x 1 cubic cells, cubic arc elements): the
    beam within 2 %, the same plane, MAC > 0.99; and the free shape's effect on the
    frequencies (against the equivalent circle, same length and turning) the same in
    both models within 0.1 % (the coarse mesh's error cancels in the ratio), where the
    effect itself reaches 1.6 to 2 %."""
    sec, fs = _paper_design(fourier_pattern({2: 0.336}), "paper_rectangle")
    spec = MeshSpec(level=1, section_order=3, arc_order=3)
    free = compare_beam_solid(sec, None, None, bc, n_beam=6, free_shape=fs, mesh=spec)
    assert np.all(np.abs(free.difference) < 0.02)
    assert np.all(free.mac > 0.99)
    assert tuple(free.solid.kinds[j] for j in free.solid_index) == free.beam_kinds
    circle = compare_beam_solid(sec, fs.equivalent_radius, fs.equivalent_gap, bc,
                                n_beam=6, mesh=spec)
    assert circle.beam_kinds == free.beam_kinds
    beam_effect = free.beam_hz / circle.beam_hz - 1
    solid_effect = free.solid_hz / circle.solid_hz - 1
    assert np.abs(beam_effect).max() > 0.015          # the free shape does change them
    np.testing.assert_allclose(beam_effect, solid_effect, rtol=0, atol=1e-3)


@pytest.mark.slow
@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
@pytest.mark.parametrize("pattern", [UNIFORM, fourier_pattern({2: -0.336}),
                                     fourier_pattern({2: 0.336})],
                         ids=["uniform", "minus", "plus"])
def test_beam_within_0p3_percent_of_the_converged_solid(pattern, bc):
    """Issue 21: the first six modes, beam within 0.3 % of the solid refined to 5e-4
    (free-free at 93k DOF, clamped-free at 137k; docs/free_shape.md has the table and
    tools/free_shape_measure.py the same calls; ~10-20 min per case on a loaded 2-core
    machine)."""
    sec, fs = _paper_design(pattern)
    p = compare_beam_solid(sec, None, None, bc, n_beam=6, free_shape=fs, tol=5e-4,
                           max_dof=150_000, mesh="medium")
    assert np.all(np.abs(p.difference) < 3e-3)
    assert np.all(p.solid_relative_error < 1e-3)
    assert np.all(p.mac > 0.99)
    assert tuple(p.solid.kinds[j] for j in p.solid_index) == p.beam_kinds
