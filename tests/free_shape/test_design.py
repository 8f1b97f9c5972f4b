"""Pattern → free shape → pattern: thin-ring closed forms (docs/free_shape.md) and an
independent quadrature of M(θ) = R (D/2) ∫ q(α) sin(θ − α) dα."""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.interpolate import PchipInterpolator

from ringsuite import RingsuiteError
from ringsuite.free_shape.design import (
    DesignSection,
    design_free_shape,
    free_ovality,
)
from ringsuite.free_shape.installed import installed_pattern
from ringsuite.free_shape.pattern import UNIFORM, parse_pattern, read_table
from tests.free_shape.conftest import BORE, THIN, E


def _K(q, sec=THIN):
    """q R³ (D/2) / (E I) [m]: the scale of every thin-ring deflection."""
    R = BORE / 2 - sec.outer
    return q * R**3 * (BORE / 2) / (E * sec.Izz)


@pytest.mark.parametrize("ft", [0.2, 2.0])
def test_uniform_free_gap_tends_to_3_pi_q_R4_over_EI(ft):
    """m → 3π q R⁴/(E I) as the load → 0 (first order; the exact integration of κ
    differs at the next order, the error halves with the load); Ft = q D/2."""
    d = design_free_shape(BORE, 0.0, UNIFORM, THIN, E, ft=ft)
    q = 2 * ft / BORE
    assert d.mean_line_load == pytest.approx(q, rel=1e-12)
    assert d.tangential_force == pytest.approx(q * BORE / 2, rel=1e-12)
    assert d.p0 == pytest.approx(q / THIN.axial_height, rel=1e-12)
    R = BORE / 2 - THIN.outer
    m_lin = 3 * math.pi * q * R**4 / (E * THIN.Izz)
    err = abs(d.free_shape.gap() / m_lin - 1)
    assert err < 0.4 * m_lin / R          # second order: the ratio is 1 + O(m/R)
    assert d.equilibrium_correction < 1e-12


def test_the_first_order_errors_vanish_linearly_with_the_load():
    """The free gap against 3πK and the free ovality against −πK/2 (below): their
    relative errors are second order, so they halve with the load."""
    errs = []
    for ft in (0.05, 0.1):
        d = design_free_shape(BORE, 0.0, UNIFORM, THIN, E, ft=ft)
        K = _K(2 * ft / BORE)
        errs.append((d.free_shape.gap() / (3 * math.pi * K) - 1,
                     free_ovality(d.free_shape, 0.0) / (-math.pi * K / 2) - 1))
    assert abs(errs[0][0]) < 2e-4 and abs(errs[0][1]) < 2e-3
    assert errs[1][0] / errs[0][0] == pytest.approx(2.0, rel=0.02)
    assert errs[1][1] / errs[0][1] == pytest.approx(2.0, rel=0.1)


@pytest.mark.parametrize("c2, c4", [(-0.336, 0.0), (0.336, 0.0), (-0.2, 0.05)])
def test_fourier_band_force_and_band_ovality_closed_forms(c2, c4):
    """s₁ = 0: the band closing the ring to the same gap presses q_b = q̄ (1 − Σ cₙ /
    (3 (n² − 1))); closed in it the ring's ovality is c₂ (4 + π)/9 K + c₄ (…) (n = 4:
    derived the same way, docs/free_shape.md)."""
    pat = parse_pattern(f"fourier:c2={c2},c4={c4}")
    d = design_free_shape(BORE, 0.0, pat, THIN, E, ft=10.0)
    qb = 2 * 10.0 / BORE
    qbar = qb / (1 - c2 / 9 - c4 / 45)
    assert d.mean_line_load == pytest.approx(qbar, rel=1e-10)
    u2 = c2 * (4 + math.pi) / 9
    u4 = c4 * _u4()
    assert d.ovality_band == pytest.approx((u2 + u4) * _K(qbar), rel=1e-8, abs=1e-15)


def _u4() -> float:
    """The n = 4 band ovality per c₄ and K (s₁ = 0), by hand: the design's M/(q̄ R D/2)
    less the band's is (cos θ − cos 4θ)/15 + δ (1 − cos θ), δ = 1 − q_b/q̄ = 1/45 per
    c₄; w'' + w = that, w(0) = w'(0) = 0, from the solutions of f = 1, cos θ, cos nθ:
    1 − cos θ, θ sin θ / 2, (cos θ − cos nθ)/(n² − 1)."""
    n, d = 4, 1 / 45

    def w(t):
        part4 = (np.cos(t) - np.cos(n * t)) / (n * n - 1)
        return (t * np.sin(t) / 2 - part4) / 15 + d * (1 - np.cos(t) - t * np.sin(t) / 2)

    tips = 0.5 * (w(0.0) + w(2 * math.pi))
    return float(tips + w(math.pi) - w(math.pi / 2) - w(1.5 * math.pi))


def _table_file(tmp_path, text):
    p = tmp_path / "pattern.csv"
    p.write_text(text)
    return p


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
@pytest.mark.parametrize("half", [True, False])
def test_curvature_against_a_direct_quadrature(tmp_path, half):
    """A table pattern (its own level) with a closed gap, symmetric (half a table, mirrored)
    or not: κ = 1/R − M/(E I) with M from scipy's quad of the PCHIP table, less the first
    harmonic that balances it, to 1e-6 of the curvature change."""
    deg = np.arange(0, 181 if half else 361, 15.0)
    load = 150 + 60 * np.cos(np.radians(deg)) ** 2 + (0 if half else
                                                       40 * np.sin(np.radians(deg) / 2) ** 3)
    path = _table_file(tmp_path, "# units: deg, N/m\nangle,load\n"
                       + "".join(f"{a:g},{q:.9g}\n" for a, q in zip(deg, load, strict=True)))
    sec, s1 = DesignSection(3.07e-12, 1.63e-3, 1.63e-3, 1.07e-3), 0.3e-3
    d = design_free_shape(BORE, s1, read_table(path), sec, E)
    if half:
        deg, load = np.concatenate([deg, 360 - deg[-2::-1]]), np.concatenate([load,
                                                                              load[-2::-1]])
    f = PchipInterpolator(np.radians(deg), load)
    a = math.asin(s1 / BORE)
    b = 2 * math.pi - a
    G = np.array([[quad(lambda t, u=u, v=v: u(t) * v(t), a, b, limit=200)[0]
                   for v in (np.cos, np.sin)] for u in (np.cos, np.sin)])
    rhs = [quad(lambda t, u=u: f(t) * u(t), a, b, limit=200)[0] for u in (np.cos, np.sin)]
    A, B = np.linalg.solve(G, rhs)
    R = BORE / 2 - sec.outer

    def M(th):
        return R * BORE / 2 * quad(lambda t: (f(t) - A * np.cos(t) - B * np.sin(t))
                                   * math.sin(th - t), a, th, limit=400, epsabs=1e-12)[0]

    th = np.linspace(a + 0.01, b - 0.01, 13)
    dk = np.array([-M(t) / (E * sec.Izz) for t in th])
    got = d.free_shape.kappa(R * (th - a)) - 1 / R
    assert np.abs(got - dk).max() < 1e-6 * np.abs(dk).max()


@pytest.mark.parametrize("text", ["uniform", "fourier:c2=-0.336", "fourier:c2=0.3,c4=0.05"])
def test_pattern_free_shape_pattern_round_trip(text, paper_section):
    d = design_free_shape(BORE, 0.3e-3, parse_pattern(text), paper_section, E,
                          free_gap=11.92e-3)
    back = installed_pattern(d.free_shape, BORE, paper_section, E)
    th = np.linspace(d.theta_tip, 2 * math.pi - d.theta_tip, 721)
    assert np.abs(back.line_load(th) - d.line_load(th)).max() < 1e-6 * d.mean_line_load
    assert back.closed_gap == pytest.approx(0.3e-3, rel=1e-9)
    assert back.tangential_force == pytest.approx(d.tangential_force, rel=1e-6)
    assert max(map(abs, back.tip_moments)) < 1e-9 * np.abs(d.moment(th)).max()
    assert d.free_gap == pytest.approx(11.92e-3, rel=1e-9)


def test_a_circular_free_ring_needs_tip_moments(paper_section):
    """The inverse of today's ring: a free circle of centroid radius R_f closed to R has
    M = E I (1/R − 1/R_f) everywhere, so q = M/(R D/2) uniform and the same M at both tips
    (concentrated moments no line load gives: the circular ring lifts off, issue 22)."""
    from ringsuite.free_shape import FreeShape

    R = BORE / 2 - paper_section.outer
    Rf = R + 2e-3
    shape = FreeShape.circle(Rf, 2 * math.pi * Rf - 2 * math.pi * R + 0.4e-3)
    back = installed_pattern(shape, BORE, paper_section, E)
    M = E * paper_section.Izz * (1 / R - 1 / Rf)
    th = np.linspace(back.theta_tip, 2 * math.pi - back.theta_tip, 11)
    assert back.line_load(th) == pytest.approx(np.full(11, M / (R * BORE / 2)), rel=1e-12)
    assert back.tip_moments == pytest.approx((M, M), rel=1e-12)
    assert back.closed_gap == pytest.approx(BORE * math.sin(0.2e-3 / R), rel=1e-9)


def test_closing_stress_is_the_largest_moment_over_the_section_modulus(paper_section):
    """Uniform: M = q R (D/2)(1 − cos(θ − θ_t)) + …, largest at the back: 2 q R D/2 / W."""
    d = design_free_shape(BORE, 0.0, UNIFORM, paper_section, E, p0=0.2e6)
    q = 0.2e6 * paper_section.axial_height
    R = d.radius
    assert d.max_stress == pytest.approx(2 * q * R * BORE / 2 / paper_section.section_modulus,
                                         rel=1e-9)
    assert d.max_stress_angle == pytest.approx(math.pi, abs=1e-3)
    assert d.free_gap > 0 and d.ovality_band == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("kwargs, what", [
    ({}, "exactly one load level"), ({"ft": 1.0, "p0": 1e5}, "exactly one"),
    ({"ft": -1.0}, "must be positive"), ({"free_gap": 0.1e-3}, "larger than the closed gap"),
])
def test_bad_levels(kwargs, what, paper_section):
    with pytest.raises(RingsuiteError, match=what):
        design_free_shape(BORE, 0.3e-3, UNIFORM, paper_section, E, **kwargs)


def test_bad_geometry(paper_section):
    with pytest.raises(RingsuiteError, match="closed gap"):
        design_free_shape(BORE, -1e-3, UNIFORM, paper_section, E, ft=5.0)
    with pytest.raises(RingsuiteError, match="too small"):
        design_free_shape(3e-3, 0.0, UNIFORM, paper_section, E, ft=5.0)
    d = design_free_shape(BORE, 0.3e-3, UNIFORM, paper_section, E, ft=5.0)
    with pytest.raises(RingsuiteError, match="overlap"):
        installed_pattern(d.free_shape, 0.8 * BORE, paper_section, E)
    with pytest.raises(RingsuiteError, match="Young's modulus"):
        design_free_shape(BORE, 0.3e-3, UNIFORM, paper_section, -E, ft=5.0)
    with pytest.raises(RingsuiteError, match="Young's modulus"):
        installed_pattern(d.free_shape, BORE, paper_section, 0.0)


class _Ellipse:
    """An offset line that is an ellipse x = a cos t, y = b sin t, t = 2π s / L (t = 0 at
    the gap): its samples at s = L/4, L/2, 3L/4 lie exactly on an axis."""

    length = 1.0

    def __init__(self, a: float, b: float):
        self.a, self.b = a, b

    def offset_points(self, s, offset):
        t = 2 * np.pi * np.asarray(s) / self.length
        x, y = self.a * np.cos(t), self.b * np.sin(t)
        for k in (1, 2, 3):              # exact zeros, as a symmetric shape's back gives
            on = np.isclose(t, k * np.pi / 2, rtol=0, atol=1e-15)
            x = np.where(on & (k != 2), 0.0, x)
            y = np.where(on & (k == 2), 0.0, y)
        return np.stack([x, y], axis=-1)


def test_free_ovality_counts_a_sample_exactly_on_an_axis():
    """The back's sample sits exactly on y = 0 and the 90° samples on x = 0 (241 samples:
    s = L/4, L/2, 3L/4 are samples): the crossings are found there, not missed (the
    sign-product test found none and min() of an empty array crashed)."""
    a, b = 0.05, 0.045
    # across the gap: tips (a) minus the back (−a) = 2a; at 90°: 2b
    assert free_ovality(_Ellipse(a, b), 0.0) == pytest.approx(2 * a - 2 * b, rel=1e-12)
