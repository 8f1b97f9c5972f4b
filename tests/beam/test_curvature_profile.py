"""The curved beam along a free shape whose curvature varies (issue 21).

Expected values: the circle (a constant curvature is today's ring, bit for bit), exact
rigid motions of the non-circular centroid line (they must cost no strain energy: the
κ' terms of the strain measures are what makes that so), convergence under refinement,
and the polynomial exactness of the section matrices in κ.
"""

import dataclasses

import numpy as np
import pytest
from numpy.polynomial import Chebyshev

from ringsuite.beam.curvature_profile import with_free_shape
from ringsuite.beam.hermite import hermite_discretisation
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.beam.strain_operators import beam_coefficients, section_coefficients
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import PressurePattern, fourier_pattern
from ringsuite.free_shape.shape import FreeShape
from ringsuite.ring import Ring
from ringsuite.section import library_section


def designed(section: str, pattern: PressurePattern) -> FreeShape:
    """The free shape that presses on an 89 mm bore with ``pattern``, free gap 11.92 mm."""
    sec = library_section(section)
    return design_free_shape(89e-3, 0.3e-3, pattern, DesignSection.from_section(sec), 180e9,
                             free_gap=11.92e-3).free_shape


@pytest.fixture(scope="module")
def uniform():
    return designed("paper_rectangle", PressurePattern("uniform", name="uniform"))


def test_a_circle_free_shape_is_todays_ring_bit_for_bit():
    sec = library_section("paper_table3")
    circle = Ring.from_section(sec, 42.878e-3, 11.92e-3)
    shaped = Ring.from_section(sec, None, None,
                               free_shape=FreeShape.circle(circle.radius, circle.gap))
    for bc in ("free-free", "clamped-free"):
        a = solve_modes(build_model(circle, bc), 6).frequencies_hz
        b = solve_modes(build_model(shaped, bc), 6).frequencies_hz
        assert np.array_equal(a, b)


def test_varying_assembly_of_a_constant_curvature_equals_the_circles():
    """The per-point path (curvature, its derivative and the interpolated section matrices at
    every quadrature point) on a constant κ gives the constant path's matrices to round-off."""
    sec = library_section("l_headland")
    ring = Ring.from_section(sec, 42.878e-3, 11.92e-3)
    flat = FreeShape(ring.length, np.array([1.0 / ring.radius, 0.0, 0.0]), "design")
    coef = beam_coefficients(ring, shear=True)
    varying = with_free_shape(coef, dataclasses.replace(ring, free_shape=flat), shear=True)
    a = hermite_discretisation(coef, 12)
    b = hermite_discretisation(varying, 12)
    for A, B in ((a.K, b.K), (a.M, b.M)):
        assert abs(A - B).max() < 1e-12 * abs(A).max()


def test_section_matrices_are_cubic_in_the_curvature(uniform):
    """Four knots reproduce section_coefficients at any curvature of the shape exactly."""
    ring = Ring.from_section(library_section("l_headland"), None, None, free_shape=uniform)
    coef = with_free_shape(beam_coefficients(ring, shear=True), ring, shear=True)
    s = np.linspace(0.0, ring.length, 7)
    pt = coef.profile.at(s)
    for i, k in enumerate(pt["k"]):
        ref = section_coefficients(ring.section, ring.material, 1.0 / k, ring.length,
                                   shear=True)
        np.testing.assert_allclose(pt["C"][i], ref.C, rtol=1e-10, atol=1e-12 * abs(ref.C).max())
        np.testing.assert_allclose(pt["m"][i], ref.m, rtol=1e-10, atol=1e-12 * abs(ref.m).max())


def _rigid_fields(shape: FreeShape, motion: str, a=(0.6, 0.8)):
    """Fields (u, v, w, φ) and their derivatives of a rigid motion of the centroid line."""
    dk = Chebyshev(np.asarray(shape.coefficients), domain=[0, shape.length]).deriv()  # own
    ax, ay = a

    def geometry(s):
        p = shape.tangent_angle(s)
        t, n = np.array([np.cos(p), np.sin(p)]), np.array([np.sin(p), -np.cos(p)])
        return shape.points(s).T, t, n, shape.kappa(s), dk(s)

    def inplane(s, order, which):
        X, t, n, k, kp = geometry(s)
        if motion == "translation":
            U = np.array([ax, ay])[:, None]
            u, v, du = (U * n).sum(0), (U * t).sum(0), None
            du = k * v
        else:  # rotation about the axis
            U = np.array([-X[1], X[0]])
            u, v = (U * n).sum(0), (U * t).sum(0)
            du = -1.0 + k * v
        dv = -k * u
        d2u, d2v = kp * v + k * dv, -kp * u - k * du
        table = {"u": (u, du, d2u), "v": (v, dv, d2v)}
        return table[which][order]

    def outofplane(s, order, which):
        X, t, n, k, kp = geometry(s)
        at, an = ax * t[0] + ay * t[1], ax * n[0] + ay * n[1]
        w = (ax * X[1] - ay * X[0], ax * t[1] - ay * t[0], k * at)
        phi = (at, -k * an, -kp * an - k * k * at)
        return {"w": w, "phi": phi}[which][order]

    if motion == "tilt":
        return {f: (lambda s, o, f=f: outofplane(s, o, f)) for f in ("w", "phi")}
    return {f: (lambda s, o, f=f: inplane(s, o, f)) for f in ("u", "v")}


@pytest.mark.parametrize("motion", ["translation", "rotation", "tilt"])
def test_rigid_motions_of_a_non_circular_ring_cost_no_strain_energy(uniform, motion):
    """A doubly symmetric section (shear-centre line = centroid line) along the designed
    free shape: the exact rigid fields store no energy, to the interpolation's order (without
    the −κ' v term of κ_ip the in-plane ones store κ'² v² EI)."""
    ring = Ring.from_section(library_section("paper_rectangle"), None, None,
                             free_shape=uniform)
    model = build_model(ring, "free-free", shear=False, n=24)
    q = model.disc.interpolate(_rigid_fields(uniform, motion))
    first = (2 * np.pi * solve_modes(model, 1).frequencies_hz[0]) ** 2
    assert (q @ (model.K @ q)) / (q @ (model.M @ q)) < 1e-8 * first


@pytest.mark.parametrize("pattern", ["uniform", "ovality"])
def test_non_circular_ring_converges_and_keeps_six_rigid_modes(pattern):
    pat = (PressurePattern("uniform", name="uniform") if pattern == "uniform" else
           fourier_pattern({2: -0.336}))
    shape = designed("l_headland", pat)
    ring = Ring.from_section(library_section("l_headland"), None, None, free_shape=shape)
    for bc, tol in (("free-free", 1e-6), ("clamped-free", 1e-4)):
        model = build_model(ring, bc)
        res = solve_modes(model, 6)
        fine = solve_modes(build_model(ring, bc, n=4 * model.size), 6).frequencies_hz
        assert np.max(np.abs(res.frequencies_hz / fine - 1)) < tol
        if bc == "free-free":
            assert np.all(np.abs(res.rigid_frequencies_hz) < 1e-3 * res.frequencies_hz[0])


def test_a_free_shape_needs_hermite_elements_and_the_curved_beam(uniform):
    ring = Ring.from_section(library_section("paper_rectangle"), None, None,
                             free_shape=uniform)
    with pytest.raises(RingsuiteError, match="Hermite"):
        build_model(ring, "free-free", discretisation="fd")
    with pytest.raises(RingsuiteError, match="curved formulation"):
        build_model(ring, "free-free", formulation="paper")


@pytest.mark.parametrize("pattern", ["uniform", "fourier:c2=-0.336"])
def test_a_measured_contour_has_the_modes_of_the_design_that_made_it(pattern):
    """Issue 21: the design's running face sampled every 1° with 2 µm of radial noise, smoothed
    back to a free shape (free_shape.contour): its beam's first six modes, both ends, equal
    the design's within 2e-4, below the solid's error estimates at the study tolerance (5e-4)
    (measured 0.4-1.5e-5 over four noise seeds)."""
    from ringsuite.free_shape.contour import contour_free_shape
    from ringsuite.free_shape.pattern import parse_pattern

    sec = library_section("paper_table3")
    ds = DesignSection.from_section(sec)
    design = design_free_shape(89e-3, 0.3e-3, parse_pattern(pattern), ds, 180e9,
                               free_gap=11.92e-3).free_shape
    s = np.linspace(0.0, design.length, 40001)
    face = design.offset_points(s, ds.outer)
    ang = np.unwrap(np.arctan2(face[:, 1], face[:, 0]))
    psi = np.concatenate([[ang[0]], np.radians(np.arange(np.ceil(np.degrees(ang[0])),
                                                         np.degrees(ang[-1]), 1.0)), [ang[-1]]])
    r = np.interp(psi, ang, np.hypot(face[:, 0], face[:, 1]))
    r = r + 2e-6 * np.random.default_rng(7).standard_normal(r.size)
    measured = contour_free_shape(np.column_stack([r * np.cos(psi), r * np.sin(psi)]),
                                  ds.outer).free_shape
    for bc in ("free-free", "clamped-free"):
        f_design = solve_modes(build_model(Ring.from_section(sec, None, None,
                                                             free_shape=design), bc), 6)
        f_measured = solve_modes(build_model(Ring.from_section(sec, None, None,
                                                               free_shape=measured), bc), 6)
        diff = f_measured.frequencies_hz / f_design.frequencies_hz - 1
        assert np.max(np.abs(diff)) < 2e-4, (bc, diff)
