"""Property-based tests (issue 20): the section readers and the polygon check raise
nothing but RingsuiteError on any input, and the section properties obey their
invariances on random valid polygons (translation, rotation, mirror, the scaling laws
A ∝ s², I ∝ s⁴, J ∝ s⁴).

Kept fast: few examples, a coarse J tolerance, no deadline."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ringsuite.errors import RingsuiteError
from ringsuite.section import Section, load_section, section_properties

FAST = settings(max_examples=25, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])
RTOL = 1e-3

coordinate = st.one_of(
    st.floats(-10, 10, allow_nan=False),
    st.floats(-1e-12, 1e-12, allow_nan=False),                # tiny
    st.floats(-1e300, 1e300, allow_nan=False),                # huge
    st.sampled_from([0.0, 1.0, 1.0 + 1e-15, float("nan"), float("inf")]),
)
points = st.lists(st.tuples(coordinate, coordinate), min_size=0, max_size=12)


@FAST
@given(data=st.binary(max_size=400), ext=st.sampled_from([".json", ".csv", ".dxf", ".svg"]))
def test_readers_fed_random_bytes_raise_only_ringsuite_errors(tmp_path, data, ext):
    path = tmp_path / f"random{ext}"
    path.write_bytes(data)
    try:
        load_section(path, units="mm")
    except RingsuiteError:
        pass


@FAST
@given(text=st.text(alphabet="0123456789.,-+e# \nunits:mmin", max_size=200))
def test_csv_point_lists_of_random_text_raise_only_ringsuite_errors(tmp_path, text):
    path = tmp_path / "random.csv"
    path.write_text(text)
    try:
        load_section(path, units="mm")
    except RingsuiteError:
        pass


@FAST
@given(outer=points, hole=st.one_of(st.just([]), points))
def test_random_polygons_raise_only_ringsuite_errors(outer, hole):
    """Self-touching, huge, tiny, near-collinear, non-finite: a Section or one clear error."""
    try:
        Section.from_points(outer, [hole] if hole else [])
    except RingsuiteError:
        pass


@FAST
@given(pts=st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=3, max_size=5),
       eps=st.sampled_from([0.0, 1e-14, 1e-9]))
def test_near_collinear_and_self_touching_polygons(pts, eps):
    """Points on a line (nudged by eps), bow ties and repeated vertices."""
    line = [(x, 2 * x + eps * y) for x, y in pts]
    bow = [(0, 0), (1, 1), (1, 0), (0, 1)]
    touch = [(0, 0), (2, 0), (1, 1), (2, 2), (0, 2), (1, 1)]
    for outer in (line, bow, touch, [*pts, *pts]):
        try:
            Section.from_points(outer)
        except RingsuiteError:
            pass


def _star(radii, centre=(0.0, 0.0)):
    """A star-shaped polygon (simple by construction) of the given radii [mm]."""
    n = len(radii)
    th = 2 * np.pi * np.arange(n) / n
    return np.column_stack([centre[0] + np.asarray(radii) * np.cos(th),
                            centre[1] + np.asarray(radii) * np.sin(th)])


star = st.lists(st.floats(0.6, 1.5), min_size=5, max_size=8).map(_star)


def _props(loop):
    return section_properties(Section.from_points(loop, units="mm"), rtol=RTOL)


def _close(a, b, rel, what):
    assert abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-30, (what, a, b)


@settings(max_examples=8, deadline=None)
@given(loop=star, shift=st.tuples(st.floats(-50, 50), st.floats(-50, 50)),
       angle=st.floats(0, 2 * math.pi), s=st.floats(0.2, 5.0))
def test_section_invariants_on_random_polygons(loop, shift, angle, s):
    p = _props(loop)
    c, sn = math.cos(angle), math.sin(angle)
    rotated = loop @ np.array([[c, sn], [-sn, c]])
    mirrored = loop * np.array([1.0, -1.0])
    moved, turned, flipped, scaled = (_props(x) for x in
                                      (loop + np.array(shift), rotated, mirrored, s * loop))
    j_tol = 10 * RTOL
    # translation: everything about the centroid is unchanged, the centroid moves
    for q in (moved,):
        _close(q.area, p.area, 1e-9, "A")
        _close(q.Iyy, p.Iyy, 1e-6, "Iyy")
        _close(q.J, p.J, j_tol, "J")
    assert np.allclose(np.subtract(moved.centroid, p.centroid), np.array(shift) * 1e-3,
                       atol=1e-9)
    # rotation: A, the polar moment, the principal moments and J
    _close(turned.area, p.area, 1e-9, "A")
    _close(turned.Iyy + turned.Izz, p.Iyy + p.Izz, 1e-6, "Ip")
    _close(turned.I11, p.I11, 1e-6, "I11")
    _close(turned.J, p.J, j_tol, "J")
    # mirror z -> -z: Iyz changes sign, the rest stays
    assert abs(flipped.Iyz + p.Iyz) <= 1e-9 * (p.Iyy + p.Izz), (flipped.Iyz, p.Iyz)
    _close(flipped.J, p.J, j_tol, "J")
    # scaling: A ∝ s², I ∝ s⁴, J ∝ s⁴
    _close(scaled.area, s**2 * p.area, 1e-9, "A")
    _close(scaled.Iyy, s**4 * p.Iyy, 1e-6, "Iyy")
    _close(scaled.J, s**4 * p.J, j_tol, "J")


def test_the_invariant_check_can_fail():
    """A wrong law is caught: J does not scale as s² (the test above could fail)."""
    loop = _star([1.0, 1.2, 0.9, 1.1, 1.0, 1.3])
    with pytest.raises(AssertionError):
        _close(_props(2 * loop).J, 4 * _props(loop).J, 10 * RTOL, "J")
