"""Pressure patterns: how they are spelled, read and refused."""

import math

import numpy as np
import pytest

from ringsuite import RingsuiteError
from ringsuite.free_shape.pattern import UNIFORM, parse_pattern, read_table


def test_fourier_pattern_values():
    p = parse_pattern("fourier:c2=-0.336,c4=0.05")
    th = np.linspace(0, 2 * math.pi, 7)
    assert p.values(th) == pytest.approx(1 - 0.336 * np.cos(2 * th) + 0.05 * np.cos(4 * th))
    assert p.to_dict()["coefficients"] == {"c2": -0.336, "c4": 0.05}
    assert UNIFORM.values(th) == pytest.approx(np.ones(7))


def test_a_half_table_is_mirrored_and_read_in_its_units(tmp_path):
    f = tmp_path / "half.csv"
    f.write_text("# units: deg, N/mm\nangle,q\n0,0.2\n90,0.1\n180,0.3\n")
    p = read_table(f)
    assert p.has_level
    assert p.values(np.radians([0, 90, 180, 270, 360])) == pytest.approx(
        [200, 100, 300, 100, 200])


@pytest.mark.parametrize("text, what", [
    ("fourier:c1=0.1", "net force"), ("fourier:c30=0.1", "c2..c24"),
    ("fourier:c2=abc", "must be a number"), ("fourier:", "no coefficients"),
    ("fourier:x2=1", "cN=value"), ("elliptic", "no such table file"),
])
def test_bad_pattern_spellings(text, what):
    with pytest.raises(RingsuiteError, match=what):
        parse_pattern(text)


def test_a_pattern_negative_somewhere_is_refused():
    p = parse_pattern("fourier:c2=-1.2")
    with pytest.raises(RingsuiteError, match="negative at 0 deg"):
        p.check(0.0, 2 * math.pi)


@pytest.mark.parametrize("body, what", [
    ("0,1\n90,2\n180,3\n", "units"),
    ("# units: deg, N/m\n0,1\n90,-2\n180,3\n", "finite and >= 0"),
    ("# units: deg, N/m\n0,1\n180,2\n400,3\n", "0..360"),
    ("# units: deg, N/m\n0,1\n90,2\n60,3\n", "increase"),
    ("# units: deg, psi\n0,1\n90,2\n180,3\n", "line-load unit"),
    ("# units: deg, N/m\n0,1\n90,2\n", "at least 3"),
    ("# units: deg, N/m\n0,1\n90,2,3\n180,1\n", "2 numbers"),
])
def test_bad_tables(tmp_path, body, what):
    f = tmp_path / "t.csv"
    f.write_text(body)
    with pytest.raises(RingsuiteError, match=what):
        read_table(f)


def test_a_table_short_of_the_tips_is_refused(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("# units: deg, N/m\n30,1\n90,2\n180,3\n")
    with pytest.raises(RingsuiteError, match="within 10 deg"):
        read_table(f).check(0.01, 2 * math.pi - 0.01)
