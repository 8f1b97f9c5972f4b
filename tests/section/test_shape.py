"""Validation and normalisation of Section polygons."""

import math

import numpy as np
import pytest
from shapely.geometry import Polygon

from ringsuite.errors import RingsuiteError
from ringsuite.section import Section
from ringsuite.section.shape import signed_area

SQUARE = [(0, 0), (1, 0), (1, 1), (0, 1)]


def test_orientation_normalised_and_units_converted():
    cw = SQUARE[::-1]
    hole_ccw = [(0.25, 0.25), (0.75, 0.25), (0.75, 0.75), (0.25, 0.75)]
    s = Section.from_points(cw, [hole_ccw], units="mm")
    assert signed_area(s.outer) == pytest.approx(1e-6)
    assert signed_area(s.holes[0]) == pytest.approx(-0.25e-6)
    assert np.ptp(s.outer[:, 0]) == pytest.approx(1e-3)


def test_closing_point_and_duplicates_dropped():
    s = Section.from_points([*SQUARE, SQUARE[0]])
    assert len(s.outer) == 4
    s2 = Section.from_points([(0, 0), (0, 0), (1, 0), (1, 1), (0, 1)])
    assert len(s2.outer) == 4


def test_from_shapely_keeps_holes():
    poly = Polygon(SQUARE, [[(0.4, 0.4), (0.6, 0.4), (0.6, 0.6), (0.4, 0.6)]])
    s = Section.from_shapely(poly, units="mm")
    assert len(s.holes) == 1
    assert s.to_shapely().area == pytest.approx(poly.area * 1e-6)


def test_section_is_frozen():
    s = Section.from_points(SQUARE)
    with pytest.raises(AttributeError):
        s.outer = np.zeros((3, 2))
    with pytest.raises(ValueError):
        s.outer[0, 0] = 5.0


@pytest.mark.parametrize(
    ("outer", "holes", "units", "message"),
    [
        ([(0, 0), (1, 1), (1, 0), (0, 1)], [], "m", "self-intersecting"),
        ([(0, 0), (1, 1), (2, 2)], [], "m", "zero area"),
        ([(0, 0), (1, 0)], [], "m", "at least 3"),
        ([(0, 0), (1, math.nan), (1, 1)], [], "m", "non-finite"),
        ([(0, 0), (1, math.inf), (1, 1)], [], "m", "non-finite"),
        (SQUARE, [[(2, 2), (3, 2), (3, 3)]], "m", "not strictly inside"),
        (SQUARE, [[(0.5, 0.5), (1.5, 0.5), (1.5, 0.7)]], "m", "not strictly inside"),
        (SQUARE, [[(0.1, 0.1), (0.5, 0.1), (0.5, 0.5), (0.1, 0.5)],
                  [(0.3, 0.3), (0.8, 0.3), (0.8, 0.8), (0.3, 0.8)]], "m", "overlap"),
        (SQUARE, [[(0.2, 0.2), (0.8, 0.8), (0.8, 0.2), (0.2, 0.8)]], "m", "self-intersecting"),
        (SQUARE, [], "furlong", "unknown length units"),
        ([[0, 0, 0], [1, 0, 0], [1, 1, 0]], [], "m", "(y, z) pairs"),
        ([("a", 0), (1, 0), (1, 1)], [], "m", "sequence of (y, z) numbers"),
    ],
)
def test_bad_polygons_raise_clear_errors(outer, holes, units, message):
    with pytest.raises(RingsuiteError, match=message.replace("(", r"\(").replace(")", r"\)")):
        Section.from_points(outer, holes, units=units)


def test_shapely_multipolygon_rejected():
    from shapely.geometry import MultiPolygon

    mp = MultiPolygon([Polygon(SQUARE), Polygon([(3, 0), (4, 0), (4, 1)])])
    with pytest.raises(RingsuiteError, match="one connected polygon"):
        Section.from_shapely(mp)
