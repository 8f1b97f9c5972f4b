"""Kinetic shares of the centroid line: closed-form integrals and their invariants."""

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.modal.fractions import FRACTION_KEYS, CentroidLine, kinetic_parts, kinetic_shares

L, AREA, POLAR = 0.25, 3e-6, 4e-12


def gauss_line(n_el=10, order=6):
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(0.0, L, n_el + 1)
    a, h = edges[:-1, None], np.diff(edges)[:, None]
    return (a + 0.5 * h * (x + 1)).ravel(), (0.5 * h * w).ravel()


def test_kinetic_parts_are_the_field_integrals():
    """u = sin(πs/L): A∫u² = A L/2; v = 1: A L; w = s/L: A L/3; φ = cos(2πs/L): I L/2."""
    s, wts = gauss_line()
    u, v, w, phi = (np.sin(np.pi * s / L), np.ones_like(s), s / L, np.cos(2 * np.pi * s / L))
    parts = kinetic_parts(u[None], v[None], w[None], phi[None], wts, AREA, POLAR)
    np.testing.assert_allclose(parts[0], [AREA * L / 2, AREA * L, AREA * L / 3, POLAR * L / 2],
                               rtol=1e-10)


def test_shares_sum_to_one_and_carry_the_plane_sums():
    rng = np.random.default_rng(3)
    parts = rng.uniform(0.0, 1.0, (5, 4))
    fr = kinetic_shares(parts)
    assert fr.shape == (5, len(FRACTION_KEYS))
    np.testing.assert_allclose(fr[:, :4].sum(axis=1), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(fr[:, 4], fr[:, 0] + fr[:, 1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(fr[:, 5], fr[:, 2] + fr[:, 3], rtol=0, atol=1e-15)
    # shares do not depend on the amplitude of a mode
    np.testing.assert_allclose(kinetic_shares(7.0 * parts), fr, rtol=1e-14)


def test_a_pure_twist_mode_is_out_of_plane():
    s, wts = gauss_line()
    zero = np.zeros((1, s.size))
    line = CentroidLine(s=s, u=zero, v=zero, w=zero, phi=np.ones((1, s.size)), weights=wts,
                        area=AREA, polar_moment=POLAR)
    np.testing.assert_allclose(line.fractions()[0], [0, 0, 0, 1, 0, 1], atol=1e-15)


def test_bad_input():
    s, wts = gauss_line()
    f = np.ones((2, s.size))
    with pytest.raises(RingsuiteError, match="one shape"):
        kinetic_parts(f, f, f, f[:, :-1], wts, AREA, POLAR)
    with pytest.raises(RingsuiteError, match="positive"):
        kinetic_parts(f, f, f, f, wts, 0.0, POLAR)
    with pytest.raises(RingsuiteError, match="no kinetic energy"):
        kinetic_shares(np.zeros((1, 4)))


def test_circumferential_orders_of_closed_ring_fields():
    """cos nθ / sin nθ fields on non-uniform stations of a closed circle read their n."""
    edges = np.sort(np.random.default_rng(1).uniform(0, 2 * np.pi, 40))
    edges = np.concatenate([[0.0], edges, [2 * np.pi]])
    x, gw = np.polynomial.legendre.leggauss(6)
    th = (edges[:-1, None] + 0.5 * np.diff(edges)[:, None] * (x + 1)).ravel()
    w = (0.5 * np.diff(edges)[:, None] * gw).ravel()
    zero = np.zeros(th.size)
    u = np.stack([np.cos(2 * th), zero, zero, 0.3 * np.sin(5 * th), zero + 1.0])
    v = np.stack([0.5 * np.sin(2 * th), zero, zero, np.cos(5 * th), zero])
    ww = np.stack([zero, np.cos(3 * th), zero, zero, zero])
    phi = np.stack([zero, zero, np.sin(4 * th), zero, zero])
    line = CentroidLine(s=th, u=u, v=v, w=ww, phi=phi, weights=w, area=1.0, polar_moment=2.0)
    assert line.circumferential_orders().tolist() == [2, 3, 4, 5, 0]


def test_a_share_below_round_off_is_zero():
    """An out-of-plane mode's radial share came out 2e-28 (the eigenvector's residual,
    squared) and was printed by --json as a number: below SHARE_ROUND_OFF it is 0; a
    real small share (1e-6) is kept, and the four still sum to 1."""
    from ringsuite.modal.fractions import SHARE_ROUND_OFF, kinetic_shares

    sh = kinetic_shares(np.array([[2e-28, 3e-23, 0.999, 1e-6 * 0.999]]))[0]
    assert sh[0] == 0.0 and sh[1] == 0.0 and sh[4] == 0.0
    assert sh[3] == pytest.approx(1e-6, rel=1e-6)
    assert abs(sh[:4].sum() - 1.0) < 4 * SHARE_ROUND_OFF
