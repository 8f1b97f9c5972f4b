"""Warping constant Γ and shear areas against thin-walled closed forms, exact limits,
tensor invariance and mesh convergence."""

import math

import numpy as np
import pytest

from ringsuite.section import Section, section_properties
from ringsuite.section.geometry import geometric_properties
from ringsuite.section.mesh import graded_mesh, quadratic_mesh
from ringsuite.section.warping import solve_warping


def rect(b: float, t: float) -> Section:
    return Section.from_points([(0, 0), (b, 0), (b, t), (0, t)])


def channel(h: float, b: float, t: float) -> Section:
    """Web centreline at y = 0 (height h between flange centrelines), flanges of
    centreline length b toward +y, wall t."""
    yo, zt, zi = -t / 2, h / 2 + t / 2, h / 2 - t / 2
    return Section.from_points([(yo, -zt), (b, -zt), (b, -zi), (t / 2, -zi), (t / 2, zi),
                                (b, zi), (b, zt), (yo, zt)])


def angle(b1: float, b2: float, t: float) -> Section:
    """Equal-thickness angle, leg centrelines along +y (length b1) and +z (length b2)."""
    h = t / 2
    return Section.from_points([(-h, -h), (b1, -h), (b1, h), (h, h), (h, b2), (-h, b2)])


def _thin_limit_errors(make, exact, ts):
    return np.array([abs(section_properties(make(t), rtol=1e-5).Gamma / exact(t) - 1)
                     for t in ts])


def _assert_second_order_to_zero(errs, last):
    """Thick-wall corrections of a thin-walled formula are O(t²): halving t quarters them."""
    ratios = errs[:-1] / errs[1:]
    assert np.all((ratios > 3.0) & (ratios < 5.0)), ratios
    assert errs[-1] < last


def test_channel_gamma_tends_to_thin_walled_formula():
    h, b = 1.0, 0.5
    errs = _thin_limit_errors(
        lambda t: channel(h, b, t),
        lambda t: t * b**3 * h**2 * (3 * b + 2 * h) / (12 * (6 * b + h)),
        (0.1, 0.05, 0.025))
    _assert_second_order_to_zero(errs, 5e-3)


def test_angle_gamma_is_the_through_thickness_warping():
    """An angle has no sectorial warping about its corner; what remains is each leg's
    through-thickness warping about the corner, Γ → t³ (b₁³ + b₂³) / 36."""
    b1, b2 = 1.0, 0.6
    errs = _thin_limit_errors(lambda t: angle(b1, b2, t),
                              lambda t: t**3 * (b1**3 + b2**3) / 36, (0.1, 0.05, 0.025))
    _assert_second_order_to_zero(errs, 4e-3)


def test_thin_strip_gamma():
    errs = np.array([abs(section_properties(rect(r, 1.0), rtol=1e-6).Gamma / (r**3 / 144) - 1)
                     for r in (10.0, 20.0, 40.0)])
    _assert_second_order_to_zero(errs, 4e-3)


@pytest.mark.parametrize("aspect", [1.0, 3.0])
def test_rectangle_shear_area_is_five_sixths_without_poisson(aspect):
    """ν = 0: the shear flow is the parabolic one of elementary theory, A_s = 5A/6 exactly,
    in both directions and for any aspect ratio."""
    p = section_properties(rect(aspect, 1.0), rtol=1e-6, nu=0.0)
    assert p.shear_area_y == pytest.approx(5 * p.area / 6, rel=1e-6)
    assert p.shear_area_z == pytest.approx(5 * p.area / 6, rel=1e-6)
    assert abs(p.shear_coupling) < 1e-8


def test_rectangle_shear_area_thin_limit_with_poisson():
    """ν = 0.3: shear along the long side of a thin rectangle tends to 5A/6 (the Poisson
    stresses live across the short side); across a wide one the area is smaller."""
    errs = []
    for r in (2.0, 4.0, 8.0):
        p = section_properties(rect(r, 1.0), rtol=1e-6, nu=0.3)
        errs.append(abs(p.shear_area_y / (5 * p.area / 6) - 1))
        assert p.shear_area_z < p.shear_area_y
    assert errs[0] > errs[1] > errs[2]
    assert errs[-1] < 1e-5


def test_shear_flexibility_rotates_as_a_tensor_and_gamma_is_invariant():
    """F' = Q F Qᵀ under a rotation Q of the section; Γ (about the shear centre) does not
    change under rotation or translation."""
    sec = Section.from_points([(0, 0), (3.0, 0), (3.0, 0.6), (0.6, 0.6), (0.6, 1.8),
                               (0, 1.8)], units="mm")  # an unequal angle
    base = section_properties(sec, rtol=1e-6)
    th = 0.6
    Q = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    moved = section_properties(sec.transformed(Q, offset=(0.01, -0.02)), rtol=1e-6)
    F0 = _flexibility(base)
    F1 = _flexibility(moved)
    np.testing.assert_allclose(F1, Q @ F0 @ Q.T, rtol=2e-5, atol=2e-5 * abs(F0).max())
    assert moved.Gamma == pytest.approx(base.Gamma, rel=2e-5)
    assert abs(base.shear_coupling) > 0.01  # an unsymmetric section couples the two shears
    assert abs(moved.shear_coupling) > 0.1  # and so does rotating unequal shear areas


def _flexibility(p):
    fy, fz = 1 / p.shear_area_y, 1 / p.shear_area_z
    c = p.shear_coupling * math.sqrt(fy * fz)
    return np.array([[fy, c], [c, fz]])


def test_gamma_and_shear_areas_converge_with_the_mesh():
    """Uniform P2 meshes of a rectangle: Γ and A_s converge at a high order (h⁴ for
    energies of P2 fields) toward the finest mesh."""
    s = rect(2.0e-3, 1.0e-3)
    g = geometric_properties(s)

    def run(h):
        nodes, elems = quadratic_mesh(*graded_mesh(s, h, grade=False))
        return solve_warping(nodes, elems, g.centroid, g.Iyy, g.Izz, g.Iyz, nu=0.3)

    ref = run(0.025e-3)
    hs = np.array([0.2, 0.1, 0.05]) * 1e-3
    for attr in ("Gamma", "shear_area_z"):
        errs = [abs(getattr(run(h), attr) / getattr(ref, attr) - 1) for h in hs]
        slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
        assert slope > 3.0, (attr, slope)
