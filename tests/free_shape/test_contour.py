"""A measured contour → FreeShape: a design's running face sampled at 1° gives the design
back, exactly without noise and within the noise's propagated bound with 2 µm of it."""

import math

import numpy as np
import pytest
from numpy.polynomial import chebyshev as C

from ringsuite import RingsuiteError
from ringsuite.free_shape.contour import contour_free_shape, read_contour
from ringsuite.free_shape.design import design_free_shape
from ringsuite.free_shape.pattern import parse_pattern
from tests.free_shape.conftest import BORE, E

NOISE = 2e-6


def _design(section, text="uniform"):
    return design_free_shape(BORE, 0.3e-3, parse_pattern(text), section, E, free_gap=11.92e-3)


def _sampled(shape, outer):
    """(ψ, r) of the running face every 1° about the shape's origin, the tips included."""
    s = np.linspace(0.0, shape.length, 40001)
    face = shape.offset_points(s, outer)
    ang = np.unwrap(np.arctan2(face[:, 1], face[:, 0]))
    inner = np.radians(np.arange(math.ceil(math.degrees(ang[0])), math.degrees(ang[-1]), 1.0))
    psi = np.concatenate([[ang[0]], inner[inner > ang[0]], [ang[-1]]])
    return psi, np.interp(psi, ang, np.hypot(face[:, 0], face[:, 1]))


def _kappa_error(fit, shape, u):
    return fit.free_shape.kappa(u * fit.free_shape.length) - shape.kappa(u * shape.length)


def test_a_noise_free_contour_gives_the_design_back(paper_section):
    d = _design(paper_section)
    psi, r = _sampled(d.free_shape, paper_section.outer)
    fit = contour_free_shape(np.column_stack([r * np.cos(psi), r * np.sin(psi)]),
                             paper_section.outer, degree=20)
    u = np.linspace(0, 1, 401)
    assert np.abs(_kappa_error(fit, d.free_shape, u)).max() < 1e-6 / d.radius
    assert fit.free_shape.length == pytest.approx(d.free_shape.length, rel=1e-9)


def _noise_std(psi, n, radius):
    """Pointwise standard deviation [1/m] of κ at ψ(u) from white radial noise NOISE,
    propagated through the least-squares fit of degree n: δκ_face = −(δr + δr'')/R_f²
    (the circle's linearisation), times (R_f/R_c)² on the centroid line."""
    a, b = psi[0], psi[-1]
    P = np.linalg.pinv(C.chebvander((2 * psi - a - b) / (b - a), n))
    xe = np.linspace(-1, 1, 401)
    V = C.chebvander(xe, n)
    D2 = np.column_stack([C.chebval(xe, C.chebder(np.eye(n + 1)[k], 2)) for k in range(n + 1)])
    return NOISE * np.linalg.norm((V + D2 * (2 / (b - a)) ** 2) @ P, axis=1) / radius**2


@pytest.mark.parametrize("text, seed", [("uniform", 1), ("fourier:c2=-0.336", 2),
                                        ("fourier:c2=0.336", 3)])
def test_a_noisy_contour_gives_the_design_within_the_noise_bound(paper_section, text, seed):
    """1° sampling, 2 µm noise: |κ error| ≤ 5σ(s) (σ: the noise through the fit, derived
    above) plus the fit's own truncation at its degree (the noise-free error there)."""
    d = _design(paper_section, text)
    psi, r = _sampled(d.free_shape, paper_section.outer)
    noisy = r + NOISE * np.random.default_rng(seed).standard_normal(r.size)
    fit = contour_free_shape(np.column_stack([noisy * np.cos(psi), noisy * np.sin(psi)]),
                             paper_section.outer)
    assert fit.residual_rms == pytest.approx(NOISE, rel=0.15)
    clean = contour_free_shape(np.column_stack([r * np.cos(psi), r * np.sin(psi)]),
                               paper_section.outer, degree=fit.degree)
    u = np.linspace(0, 1, 401)
    bound = 5 * _noise_std(psi, fit.degree, d.radius) + np.abs(
        _kappa_error(clean, d.free_shape, u))
    assert np.all(np.abs(_kappa_error(fit, d.free_shape, u)) <= bound)
    # and the bound is a fraction of the design's own variation of κ (5.5 %)
    assert bound[40:-40].max() < 0.05 * d.curvature_variation / d.radius


def test_contour_files_polar_and_cartesian(tmp_path, paper_section):
    d = _design(paper_section)
    psi, r = _sampled(d.free_shape, paper_section.outer)
    polar = tmp_path / "polar.csv"
    polar.write_text("# format: polar\n# units: mm\nangle_deg,r\n" + "".join(
        f"{math.degrees(p):.9f},{x * 1e3:.9f}\n" for p, x in zip(psi, r, strict=True)))
    cart = tmp_path / "cart.csv"
    cart.write_text("# format: cartesian\nx,y\n" + "".join(
        f"{x * 1e6:.6f},{y * 1e6:.6f}\n"
        for x, y in zip(r * np.cos(psi), r * np.sin(psi), strict=True)))
    a = read_contour(polar)
    b = read_contour(cart, units="um")
    assert np.abs(a - b).max() < 1e-11
    assert np.hypot(*a[0]) == pytest.approx(r[0], rel=1e-9)


@pytest.mark.parametrize("body, what", [
    ("# units: mm\n" + "1,2\n" * 30, "format"),
    ("# format: polar\n" + "1,2\n" * 30, "units"),
    ("# format: polar\n# units: mm\n" + "1,2\n" * 5, "at least 24"),
    ("# format: polar\n# units: mm\n1,2\nx,y\n" + "1,2\n" * 30, "line 4"),
])
def test_bad_contour_files(tmp_path, body, what):
    f = tmp_path / "c.csv"
    f.write_text(body)
    with pytest.raises(RingsuiteError, match=what):
        read_contour(f)


def test_a_closed_contour_has_no_gap(paper_section):
    t = np.radians(np.arange(0, 360, 1.0))
    with pytest.raises(RingsuiteError, match="no gap"):
        contour_free_shape(np.column_stack([0.0445 * np.cos(t), 0.0445 * np.sin(t)]),
                           paper_section.outer)


def _installed(points, section):
    from ringsuite.free_shape.contour import installed_resolution
    from ringsuite.free_shape.installed import installed_pattern

    fit = contour_free_shape(points, section.outer)
    inst = installed_pattern(fit.free_shape, BORE, section, E)
    return inst, installed_resolution(points, fit, inst, section, E)


@pytest.mark.parametrize("decimals", [None, 6])
def test_the_bore_s_own_circle_presses_with_nothing_the_inverse_resolves(paper_section,
                                                                         decimals):
    """A contour of the bore's radius (exact, or written to 1 nm as a file would: Ft
    −1.5e-08 N, q up to 2.5e-04 N/m before) presses on nothing: Ft, q and the tip moments
    all lie within their resolution, and the resolutions are far below the ring's scale
    (Ft of a real ring ~10 N, q ~200 N/m)."""
    psi = np.linspace(0.15, 2 * math.pi - 0.15, 201)
    pts = 0.0445 * np.column_stack([np.cos(psi), np.sin(psi)])
    if decimals is not None:
        pts = np.round(pts * 1e3, decimals) * 1e-3
    inst, res = _installed(pts, paper_section)
    th = np.linspace(inst.theta_tip, 2 * math.pi - inst.theta_tip, 721)
    assert abs(inst.tangential_force) <= res.tangential_force < 1e-5
    assert np.abs(inst.line_load(th)).max() <= res.line_load < 1e-3
    assert np.abs(inst.tip_moments).max() <= res.tip_moment < 1e-5


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_the_resolution_bounds_the_noise_s_error_on_ft(paper_section, seed):
    """2 µm of noise on the design's face at 1°: the installed Ft is the design's within
    its resolution (3σ of the noise propagated through the fit; measured: errors 1.8e-4 to
    9.6e-4 N against resolutions 1.3e-3 to 1.4e-3 N), itself a 1e-3 share of Ft."""
    d = _design(paper_section)
    psi, r = _sampled(d.free_shape, paper_section.outer)
    noisy = r + NOISE * np.random.default_rng(seed).standard_normal(r.size)
    inst, res = _installed(np.column_stack([noisy * np.cos(psi), noisy * np.sin(psi)]),
                           paper_section)
    assert abs(inst.tangential_force - d.tangential_force) <= res.tangential_force
    assert res.tangential_force < 1e-3 * d.tangential_force
