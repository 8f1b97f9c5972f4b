"""FreeShape: a constant curvature is today's circle with a gap; the frame and identity."""

import math

import numpy as np
import pytest

from ringsuite import RingsuiteError
from ringsuite.free_shape import FreeShape, series

R, GAP = 42.872e-3, 11.8e-3


@pytest.mark.parametrize("shape", [FreeShape.circle(R, GAP),
                                   FreeShape.from_curvature(np.full(64, 1 / R),
                                                            2 * math.pi * R - GAP, "const")])
def test_constant_curvature_is_the_circle_with_a_gap(shape):
    s = np.linspace(0.0, shape.length, 2001)
    theta = GAP / (2 * R) + s / R                    # ringsuite's circle: gap centred on +x
    expect = R * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    assert np.abs(shape.points(s) - expect).max() < 1e-12 * R
    assert np.abs(shape.tangent_angle(s) - (theta + math.pi / 2)).max() < 1e-12
    assert shape.equivalent_radius == pytest.approx(R, rel=1e-12)
    assert shape.equivalent_gap == pytest.approx(GAP, rel=1e-10)
    assert shape.gap() == pytest.approx(2 * R * math.sin(GAP / (2 * R)), rel=1e-12)
    e = 1.6e-3
    assert shape.gap(e) == pytest.approx(2 * (R + e) * math.sin(GAP / (2 * R)), rel=1e-12)


def test_series_integral_and_sine_convolution_closed_forms():
    a, b = 0.1, 2 * math.pi - 0.1
    th = series.nodes(a, b, 64)
    F, Ic, _ = series.sine_convolution(np.cos(2 * th), a, b, np.array([1.0, 3.0, 5.5]))
    # F'' + F = cos 2θ, F(a) = F'(a) = 0
    t = np.array([1.0, 3.0, 5.5])
    part = -np.cos(2 * t) / 3
    # A cos a + B sin a = cos 2a / 3 and −A sin a + B cos a = −2 sin 2a / 3
    A = np.cos(a) * np.cos(2 * a) / 3 + 2 * np.sin(a) * np.sin(2 * a) / 3
    B = np.sin(a) * np.cos(2 * a) / 3 - 2 * np.cos(a) * np.sin(2 * a) / 3
    assert F == pytest.approx(part + A * np.cos(t) + B * np.sin(t), abs=1e-14)
    exact_c = ((np.sin(3 * b) - np.sin(3 * a)) / 3 + (np.sin(b) - np.sin(a))) / 2
    assert Ic == pytest.approx(exact_c, abs=1e-14)


def test_to_dict_round_trip_and_the_curvature_derivative():
    """from_dict(to_dict()) is the same shape; κ' against a central difference of κ."""
    from ringsuite.free_shape.design import DesignSection, design_free_shape
    from ringsuite.free_shape.pattern import parse_pattern

    d = design_free_shape(89e-3, 0.3e-3, parse_pattern("fourier:c2=-0.336"),
                          DesignSection(3.07e-12, 1.63e-3, 1.63e-3, 1.07e-3), 180e9, ft=8.0)
    fs = d.free_shape
    assert FreeShape.from_dict(fs.to_dict()) == fs
    s, h = np.linspace(0.01, fs.length - 0.01, 9), 1e-5   # truncation h² κ'''/6 ~ 2e-7
    fd = (fs.kappa(s + h) - fs.kappa(s - h)) / (2 * h)
    assert fs.kappa_derivative(s) == pytest.approx(fd, rel=1e-6, abs=1e-9)
    assert np.abs(FreeShape.circle(R, GAP).kappa_derivative(s)).max() == 0.0
    with pytest.raises(RingsuiteError, match="length_m"):
        FreeShape.from_dict({"kappa_chebyshev_per_m": [1.0]})


def test_a_free_shape_is_hashable_and_equal_by_value():
    a, b = FreeShape.circle(R, GAP), FreeShape.circle(R, GAP)
    assert a == b and hash(a) == hash(b) and a != FreeShape.circle(R, 2 * GAP)
    assert "circle" in repr(a) and a.to_dict()["length_m"] == pytest.approx(a.length)


@pytest.mark.parametrize("length, coef, what", [
    (-1.0, [1 / R], "length"), (0.2, [np.nan], "finite"), (0.3, [1 / R], "turns by")])
def test_bad_free_shapes_are_refused(length, coef, what):
    with pytest.raises(RingsuiteError, match=what):
        FreeShape(length, np.array(coef))
