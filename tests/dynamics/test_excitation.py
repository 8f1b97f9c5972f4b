"""Sweeps: analytic derivatives, the paper's eq. 5/6, frequencies, bad input."""

import numpy as np
import pytest

from ringsuite.dynamics.excitation import (
    PAPER_ENVELOPE,
    PAPER_ENVELOPE_DERIVATIVE_PRINTED,
    LinearSweep,
    LogSweep,
    paper_sweep,
    paper_velocity_printed,
)
from ringsuite.errors import RingsuiteError

T = np.linspace(0.0, 10.0, 2001)[1:-1]


def central_derivative(fun, t, h=1e-5):
    """Fourth-order central difference."""
    return (-fun(t + 2 * h) + 8 * fun(t + h) - 8 * fun(t - h) + fun(t - 2 * h)) / (12 * h)


def gauss_integral(fun, t0, t1, panels=400, order=16):
    """Composite Gauss–Legendre quadrature (independent of the code under test)."""
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(t0, t1, panels + 1)
    half = 0.5 * np.diff(edges)
    nodes = (0.5 * (edges[:-1] + edges[1:]))[:, None] + half[:, None] * x
    return float(np.sum(fun(nodes) * w * half[:, None]))


SWEEPS = [
    paper_sweep(),
    LinearSweep(2.0, 150.0, 10.0, envelope=(1e-3, 2e-4, -1e-5), phase0=0.3),
    LogSweep(1.0, 100.0, 10.0, envelope=(5e-4, -3e-5)),
]


@pytest.mark.parametrize("sweep", SWEEPS)
def test_velocity_and_acceleration_are_derivatives(sweep):
    v = sweep.velocity(T)
    a = sweep.acceleration(T)
    np.testing.assert_allclose(v, central_derivative(sweep.displacement, T),
                               atol=1e-9 * np.abs(v).max())
    np.testing.assert_allclose(a, central_derivative(sweep.velocity, T),
                               atol=1e-8 * np.abs(a).max())
    j = sweep.jerk(T)
    np.testing.assert_allclose(j, central_derivative(sweep.acceleration, T),
                               atol=1e-7 * np.abs(j).max())


@pytest.mark.parametrize("sweep", SWEEPS)
def test_acceleration_integrates_to_velocity(sweep):
    for t1 in (0.37, 2.9, 7.5):
        dv = gauss_integral(sweep.acceleration, 0.0, t1)
        assert dv == pytest.approx(sweep.velocity(t1) - sweep.velocity(0.0), abs=1e-10)


def test_paper_sweep_numbers():
    s = paper_sweep()
    np.testing.assert_allclose(s.instantaneous_frequency([0.0, 5.0, 10.0]),
                               [0.5, 50.0, 99.5], rtol=1e-14)
    assert s.amplitude(0.0) == pytest.approx(0.576e-3, rel=1e-12)
    assert s.amplitude(10.0) == pytest.approx(0.086e-3, rel=1e-9)
    # eq. 5 literally
    t = T
    z = ((1.11e-7 * t**4 - 3.32e-6 * t**3 + 3.80e-5 * t**2 - 2.08e-4 * t + 5.76e-4)
         * np.sin(9.9 * np.pi * t**2 + np.pi * t))
    np.testing.assert_allclose(s.displacement(t), z, rtol=1e-12, atol=1e-15)


def test_printed_eq6_is_the_derivative_up_to_two_rounded_coefficients():
    s = paper_sweep()
    exact_coeffs = [k * c for k, c in enumerate(PAPER_ENVELOPE)][1:]
    printed = PAPER_ENVELOPE_DERIVATIVE_PRINTED
    # the discrepancy: t^3 and t^2 coefficients (4.43e-7 vs 4.44e-7, 9.95e-6 vs 9.96e-6)
    assert printed[0] == exact_coeffs[0] and printed[1] == exact_coeffs[1]
    assert printed[3] == pytest.approx(4.43e-7) and exact_coeffs[3] == pytest.approx(4.44e-7)
    assert printed[2] == pytest.approx(-9.95e-6) and exact_coeffs[2] == pytest.approx(-9.96e-6)
    diff = np.abs(paper_velocity_printed(T) - s.velocity(T))
    vmax = np.abs(s.velocity(T)).max()
    assert 1e-7 < diff.max() / vmax < 5e-6  # small but real


def test_log_sweep_frequency():
    s = LogSweep(1.0, 100.0, 10.0)
    np.testing.assert_allclose(s.instantaneous_frequency([0.0, 5.0, 10.0]), [1, 10, 100],
                               rtol=1e-12)
    # a phase of the right frequency: numerical derivative of the phase/2π
    ph = np.unwrap(np.angle(np.exp(1j * s._phase(T)[0])))
    f_num = np.gradient(ph, T) / (2 * np.pi)
    np.testing.assert_allclose(f_num[5:-5], s.instantaneous_frequency(T)[5:-5], rtol=1e-3)


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: LinearSweep(1.0, 10.0, 0.0), "duration"),
        (lambda: LinearSweep(1.0, np.inf, 1.0), "finite"),
        (lambda: LinearSweep(1.0, 10.0, 1.0, envelope=()), "envelope"),
        (lambda: LogSweep(0.0, 10.0, 1.0), "positive"),
        (lambda: LogSweep(5.0, 5.0, 1.0), "different"),
        (lambda: LogSweep(1.0, 5.0, -1.0), "duration"),
    ],
)
def test_bad_sweeps(make, match):
    with pytest.raises(RingsuiteError, match=match):
        make()


def test_frozen():
    with pytest.raises(AttributeError):
        paper_sweep().f0_hz = 3.0


@pytest.mark.parametrize("sweep", SWEEPS[:2])
def test_the_references_scalar_sweep_is_the_sweep(sweep):
    """tests/scalar_sweep.py, the DOP853 references' forcing, is the library's sweep at
    every t to round-off (1e-12 of each quantity's largest value)."""
    from tests import scalar_sweep

    got = np.array([scalar_sweep.motion(sweep, float(t)) for t in T]).T
    for g, want in zip(got, (sweep.displacement(T), sweep.velocity(T),
                             sweep.acceleration(T)), strict=True):
        np.testing.assert_allclose(g, want, rtol=0, atol=1e-12 * np.abs(want).max())
