"""Meshes of a section: linear quality meshes, grading, P2 elements."""

import math

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.section import Section, library_section, section_properties
from ringsuite.section.mesh import (
    graded_mesh,
    quadratic_mesh,
    reentrant_corners,
    singular_corners,
    triangulate_section,
)


def _areas_angles(p, t):
    v = p[t]
    d1, d2 = v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]
    area = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    angles = []
    for i in range(3):
        a = v[:, (i + 1) % 3] - v[:, i]
        b = v[:, (i + 2) % 3] - v[:, i]
        cos = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        angles.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return area, np.min(angles, axis=0)


def test_triangulate_section_quality_area_and_orientation():
    s = library_section("napier")
    max_area = 2e-9  # m²
    p, t = triangulate_section(s, max_area=max_area, min_angle=30.0)
    area, min_ang = _areas_angles(p, t)
    assert np.all(area > 0)  # counter-clockwise
    assert area.max() <= max_area * (1 + 1e-9)
    assert min_ang.min() >= 30.0 - 1e-6
    assert area.sum() == pytest.approx(s.to_shapely().area, rel=1e-12)
    # every polygon vertex is a mesh node
    for v in s.outer:
        assert np.min(np.linalg.norm(p - v, axis=1)) < 1e-15


def test_triangulate_section_with_hole_leaves_hole_empty():
    outer = [(0, 0), (4, 0), (4, 2), (0, 2)]
    hole = [(1, 0.5), (3, 0.5), (3, 1.5), (1, 1.5)]
    s = Section.from_points(outer, [hole], units="mm")
    p, t = triangulate_section(s)
    cen = p[t].mean(axis=1) * 1e3
    inside = (cen[:, 0] > 1) & (cen[:, 0] < 3) & (cen[:, 1] > 0.5) & (cen[:, 1] < 1.5)
    assert not inside.any()
    assert _areas_angles(p, t)[0].sum() == pytest.approx(6e-6, rel=1e-12)


def test_triangulate_section_bad_arguments():
    s = library_section("paper_rectangle")
    with pytest.raises(RingsuiteError, match="max_area"):
        triangulate_section(s, max_area=-1.0)
    with pytest.raises(RingsuiteError, match="min_angle"):
        triangulate_section(s, min_angle=40.0)
    with pytest.raises(RingsuiteError, match="mesh size"):
        graded_mesh(s, 0.0)


def test_triangulate_section_is_scale_invariant_for_tiny_si_areas():
    """Triangle reads "a1e-15" as "a1": the area must reach it as a plain decimal of the
    unit-size section. A 1000x smaller copy gives the same mesh, scaled."""
    s = library_section("napier")
    small = s.transformed(np.eye(2) * 1e-3)  # µm-sized section, triangle areas ~1e-15 m²
    p, t = triangulate_section(s, max_area=2e-9)
    ps, ts = triangulate_section(small, max_area=2e-15)
    assert len(ts) == len(t) > 1000
    np.testing.assert_allclose(ps, p * 1e-3, rtol=0, atol=1e-15)
    assert _areas_angles(ps, ts)[0].max() <= 2e-15 * (1 + 1e-9)


def test_triangulate_section_refuses_absurd_triangle_counts():
    s = library_section("paper_rectangle")
    with pytest.raises(RingsuiteError, match="units"):
        triangulate_section(s, max_area=1e-15)
    with pytest.raises(RingsuiteError, match="units"):
        graded_mesh(s, 1e-9)


def test_corner_detection():
    pts, ang = reentrant_corners(library_section("internal_step"))
    assert len(pts) == 1 and math.degrees(ang[0]) == pytest.approx(270.0)
    assert np.allclose(pts[0], [0.7e-3, 0.667e-3])
    pts, ang = reentrant_corners(library_section("napier"))
    assert len(pts) == 1 and math.degrees(ang[0]) == pytest.approx(315.0)
    # rectangle: four right angles, λ = 2 = p, graded mildly; no re-entrant corner
    pts, lam, strength = singular_corners(library_section("paper_rectangle"))
    assert len(pts) == 4 and np.allclose(lam, 2.0) and np.allclose(strength, 1.0)


def test_graded_mesh_refines_toward_corner():
    s = library_section("internal_step")
    corner = reentrant_corners(s)[0][0]
    p, t = graded_mesh(s, 0.1e-3)
    area, min_ang = _areas_angles(p, t)
    r = np.linalg.norm(p[t].mean(axis=1) - corner, axis=1)
    near, far = area[r < 0.02e-3], area[r > 0.5e-3]
    assert near.max() < 0.02 * far.mean()
    assert near.min() < 1e-6 * far.mean()
    # size law h ~ r^β with β = 1 − λ/(p+1) = 1 − (2/3)/3 = 0.78 at the 270° corner
    band = (r > 1e-3 * 0.1e-3) & (r < 0.05e-3)
    slope = np.polyfit(np.log(r[band]), 0.5 * np.log(area[band]), 1)[0]
    assert 0.6 < slope < 0.95
    assert min_ang.min() >= 30.0 - 1e-6
    assert area.sum() == pytest.approx(s.to_shapely().area, rel=1e-12)


def test_quadratic_mesh_midpoints_shared():
    p, t = triangulate_section(library_section("paper_rectangle"), max_area=1e-7)
    nodes, elems = quadratic_mesh(p, t)
    n_edges = len(nodes) - len(p)
    # Euler for a disc: V − E + F = 1
    assert len(p) - n_edges + len(t) == 1
    for k, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        mid = 0.5 * (nodes[elems[:, i]] + nodes[elems[:, j]])
        assert np.allclose(nodes[elems[:, 3 + k]], mid, rtol=0, atol=1e-18)


def test_equilateral_triangle_torsion_closed_form():
    # Saint-Venant: J = √3 a⁴ / 80 for an equilateral triangle of side a
    a = 2e-3
    s = Section.from_points([(0, 0), (a, 0), (a / 2, a * math.sqrt(3) / 2)])
    p = section_properties(s, rtol=1e-7)
    assert p.J == pytest.approx(math.sqrt(3) * a**4 / 80, rel=1e-6)
    assert np.allclose(p.shear_centre, p.centroid, rtol=0, atol=1e-9 * a)
