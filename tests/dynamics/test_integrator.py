"""RKN12(10) driver: observed order, tolerance, output landing, bad input."""

import numpy as np
import pytest

from ringsuite.dynamics.integrator import solve_rkn
from ringsuite.errors import RingsuiteError

E = 0.5  # Kepler eccentricity


def kepler_rhs(t, y):
    return -y / (y[0] ** 2 + y[1] ** 2) ** 1.5


def kepler_exact(t):
    """Exact Kepler orbit from periapsis (a = 1, GM = 1) via Kepler's equation."""
    m = np.asarray(t, dtype=float)
    ecc = m.copy()
    for _ in range(60):
        ecc = ecc - (ecc - E * np.sin(ecc) - m) / (1 - E * np.cos(ecc))
    edot = 1.0 / (1 - E * np.cos(ecc))
    q = np.sqrt(1 - E * E)
    pos = np.array([np.cos(ecc) - E, q * np.sin(ecc)])
    vel = np.array([-np.sin(ecc) * edot, q * np.cos(ecc) * edot])
    return pos, vel


KEPLER_Y0 = [1 - E, 0.0]
KEPLER_YP0 = [0.0, np.sqrt((1 + E) / (1 - E))]


def observed_order(hs, errs):
    return np.polyfit(np.log(hs), np.log(errs), 1)[0]


def test_order12_harmonic_oscillator():
    w, t_end = 1.0, 8 * np.pi
    hs, errs = [], []
    for n in (16, 20, 24, 28):
        r = solve_rkn(lambda t, y: -w * w * y, (0, t_end), [1.0], [0.0], step=t_end / n)
        assert r.nsteps == n and r.nfev == 17 * n
        hs.append(t_end / n)
        errs.append(abs(r.y[0, -1] - np.cos(w * t_end)) + abs(r.yp[0, -1] + np.sin(w * t_end)))
    assert min(errs) > 1e-14  # above round-off
    assert observed_order(hs, errs) == pytest.approx(12.0, abs=0.4)


def test_order12_kepler():
    hs, errs = [], []
    for n in (30, 35, 40, 45, 50):
        r = solve_rkn(kepler_rhs, (0, 2 * np.pi), KEPLER_Y0, KEPLER_YP0, step=2 * np.pi / n)
        pos, vel = kepler_exact(r.t[-1])
        hs.append(2 * np.pi / n)
        errs.append(np.abs(r.y[:, -1] - pos).max() + np.abs(r.yp[:, -1] - vel).max())
    assert min(errs) > 1e-13
    assert observed_order(hs, errs) == pytest.approx(12.0, abs=0.8)


@pytest.mark.parametrize("tol", [1e-6, 1e-8, 1e-10, 1e-12])
def test_adaptive_kepler_meets_tolerance(tol):
    t_eval = np.linspace(0, 6 * np.pi, 41)
    r = solve_rkn(kepler_rhs, (0, t_eval[-1]), KEPLER_Y0, KEPLER_YP0, t_eval=t_eval,
                  rtol=tol, atol=tol)
    assert r.success and r.status == 0
    np.testing.assert_array_equal(r.t, t_eval)  # exact landing
    pos, vel = kepler_exact(t_eval)
    assert np.abs(r.y - pos).max() < 10 * tol
    assert np.abs(r.yp - vel).max() < 10 * tol


def test_adaptive_harmonic_oscillator_vectorised():
    w = np.array([1.0, 2.5, 7.0])
    r = solve_rkn(lambda t, y: -(w**2) * y, (0, 10.0), np.ones(3), np.zeros(3),
                  rtol=1e-10, atol=1e-12)
    assert r.y.shape == (3, r.t.size) and r.njev == 0
    exact = np.cos(np.outer(w, r.t))
    assert np.abs(r.y - exact).max() < 1e-9
    assert np.abs(r.yp + w[:, None] * np.sin(np.outer(w, r.t))).max() < 1e-8
    # fewer steps for a looser tolerance: the controller works
    loose = solve_rkn(lambda t, y: -(w**2) * y, (0, 10.0), np.ones(3), np.zeros(3),
                      rtol=1e-5, atol=1e-7)
    assert loose.nsteps < r.nsteps


def test_forced_oscillator_and_backward():
    # y'' = -y + cos(2t), y(0)=0, y'(0)=0 -> y = (cos t - cos 2t)/3
    def f(t, y):
        return -y + np.cos(2 * t)

    r = solve_rkn(f, (0, 5.0), [0.0], [0.0], rtol=1e-11, atol=1e-13)
    exact = (np.cos(r.t) - np.cos(2 * r.t)) / 3
    assert np.abs(r.y[0] - exact).max() < 1e-10
    y5, yp5 = r.y[0, -1], r.yp[0, -1]
    back = solve_rkn(f, (5.0, 0.0), [y5], [yp5], rtol=1e-11, atol=1e-13, t_eval=[5.0, 2.0, 0.0])
    np.testing.assert_allclose(back.y[0], [y5, (np.cos(2) - np.cos(4)) / 3, 0.0], atol=1e-10)


def test_fixed_step_with_t_eval_lands():
    r = solve_rkn(lambda t, y: -y, (0, 1.0), [1.0], [0.0], step=0.3, t_eval=[0.0, 0.5, 1.0])
    np.testing.assert_array_equal(r.t, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(r.y[0], np.cos(r.t), atol=1e-13)


def test_step_limit_reports_failure():
    r = solve_rkn(lambda t, y: -y, (0, 100.0), [1.0], [0.0], max_steps=3)
    assert not r.success and r.status == -1 and "Maximum" in r.message


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"t_span": (0, 0)}, "t_span"),
        ({"t_span": (0, 1, 2)}, "t_span"),
        ({"y0": [1.0, 2.0]}, "same shape"),
        ({"step": -0.1}, "fixed step"),
        ({"rtol": 0.0}, "rtol"),
        ({"t_eval": [0.5, 0.2]}, "monotonic"),
        ({"t_eval": [2.0]}, "inside"),
        ({"fun": lambda t, y: np.zeros(3)}, "shape"),
        ({"first_step": -1.0}, "first_step"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"fun": lambda t, y: -y, "t_span": (0, 1.0), "y0": [1.0], "yp0": [0.0]}
    args.update(kwargs)
    fun, span, y0, yp0 = args.pop("fun"), args.pop("t_span"), args.pop("y0"), args.pop("yp0")
    with pytest.raises(RingsuiteError, match=match):
        solve_rkn(fun, span, y0, yp0, **args)
