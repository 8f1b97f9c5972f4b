"""The exact damped RKN12 propagator: ζ = 0 identity, closed forms, Duhamel and DOP853."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from ringsuite.dynamics.excitation import PAPER_ENVELOPE, paper_sweep
from ringsuite.dynamics.integrator import rkn_step
from ringsuite.dynamics.modal_propagation import propagate_modes
from ringsuite.dynamics.propagator import (
    accumulated_drift,
    choose_substeps,
    damped_step_error,
    per_step_drift,
    sample_matrices,
    step_matrices,
)
from ringsuite.dynamics.rkn12_tableau import rkn12_tableau
from ringsuite.errors import RingsuiteError
from tests import scalar_sweep
from tests.synthetic_records import damped_duhamel

SWEEP = paper_sweep()
RATE = 8000.0
N10 = 80000  # 10 s at 8 kHz


def undamped_reference(omega, h):
    """Today's undamped step matrices, verbatim from before damping existed (batched solve)."""
    tab = rkn12_tableau()
    w2 = np.asarray(omega, dtype=float)[:, None, None] ** 2
    s = tab.stages
    S = np.eye(s)[None] + w2 * h * h * tab.a[None]
    rhs = np.stack([h * h * tab.b, h * tab.bp], axis=1)
    Ft = np.linalg.solve(np.swapaxes(S, 1, 2), np.broadcast_to(rhs, (w2.shape[0], s, 2)))
    F = np.swapaxes(Ft, 1, 2)
    basis = np.stack([np.ones(s), h * tab.c], axis=1)
    T = np.array([[1.0, h], [0.0, 1.0]])[None] - w2 * (F @ basis)
    return T, F


def test_zero_damping_reproduces_the_undamped_matrices_bit_for_bit():
    omega = 2 * np.pi * np.array([24.5, 96.4, 700.0, 1900.0])
    h = 1 / RATE
    T0, F0 = undamped_reference(omega, h)
    T, F = step_matrices(omega, h, zeta=0.0)
    np.testing.assert_array_equal(T, T0)
    np.testing.assert_array_equal(F, F0)
    for k in (1, 3):
        Tk, Fk = sample_matrices(omega, h, k)
        Tz, Fz = sample_matrices(omega, h, k, zeta=np.zeros(4))
        np.testing.assert_array_equal(Tz, Tk)
        np.testing.assert_array_equal(Fz, Fk)


def test_damped_step_is_the_rkn12_step_of_the_exponentially_weighted_equation():
    """T, F equal one rkn_step of y'' = −ω_d² y + e^{σs} g mapped back to (η, η̇)."""
    omega, zeta, h = np.array([40.0, 300.0]), np.array([0.05, 0.3]), 0.01
    c = rkn12_tableau().c
    T, F = step_matrices(omega, h, zeta)

    def g(t):
        return np.cos(5 * t) + t**2

    t0, eta, etad = 0.7, 0.3, -1.2
    for j, (w, z) in enumerate(zip(omega, zeta, strict=True)):
        s, wd2 = z * w, w * w * (1 - z * z)
        y, yp, _, _ = rkn_step(lambda tt, y, s=s, wd2=wd2: -wd2 * y + np.exp(s * (tt - t0)) * g(tt),
                               t0, np.array([eta]), np.array([etad + s * eta]), h, rkn12_tableau())
        ref = np.exp(-s * h) * np.array([y[0], yp[0] - s * y[0]])
        np.testing.assert_allclose(T[j] @ [eta, etad] + F[j] @ g(t0 + c * h), ref, rtol=1e-13)


@pytest.mark.parametrize("zeta", [0.004, 0.3, 0.999, 1.0, 1.5, 8.0])
def test_homogeneous_map_is_the_matrix_exponential(zeta):
    omega, h = 2 * np.pi * 300.0, 1 / RATE
    T, _ = step_matrices([omega], h, zeta)
    E = expm(np.array([[0.0, 1.0], [-omega**2, -2 * zeta * omega]]) * h)
    D = np.diag([1.0, 1 / omega])
    # per-step error is what damped_step_error bounds (scaled state (η, η̇/ω))
    err = np.abs(D @ (T[0] - E) @ np.linalg.inv(D)).max()
    assert err <= max(4 * damped_step_error(omega, zeta, h), 4e-16)


def free_decay(omega, zeta, eta0, etad0, t):
    """Closed-form free decay of η̈ + 2ζωη̇ + ω²η = 0 for any ζ (complex roots)."""
    r = omega * (-zeta + np.sqrt(complex(zeta * zeta - 1)))
    s = omega * (-zeta - np.sqrt(complex(zeta * zeta - 1)))
    if abs(r - s) < 1e-12 * omega:  # critical
        eta = np.exp(-omega * t) * (eta0 + (etad0 + omega * eta0) * t)
        etad = np.exp(-omega * t) * (etad0 - omega * (etad0 + omega * eta0) * t)
        return eta, etad
    a = (etad0 - s * eta0) / (r - s)
    b = eta0 - a
    return ((a * np.exp(r * t) + b * np.exp(s * t)).real,
            (a * r * np.exp(r * t) + b * s * np.exp(s * t)).real)


@pytest.mark.parametrize("f_hz, zeta", [(24.5, 0.004), (96.4, 0.02), (700.0, 0.01),
                                        (1900.0, 0.05), (300.0, 0.9)])
def test_free_decay_matches_closed_form_over_10s(f_hz, zeta):
    omega = 2 * np.pi * f_hz
    t = np.arange(N10) / RATE
    d, v, _ = propagate_modes([omega], np.zeros((1, 1)), [SWEEP.acceleration], 1 / RATE, N10,
                              [[1.0]], q0=[1.0], qd0=[0.3 * omega], zeta=zeta, drift_tol=1e-10)
    eta, etad = free_decay(omega, zeta, 1.0, 0.3 * omega, t)
    scale = np.abs(eta).max()
    assert np.abs(d[0] - eta).max() <= 1e-10 * scale
    assert np.abs(v[0] - etad).max() <= 1e-10 * omega * scale


@pytest.mark.parametrize("zeta", [1.0, 2.5])
def test_critical_and_overdamped_sample_maps_match_closed_form(zeta):
    omega, h, n = 2 * np.pi * 50.0, 1 / RATE, 4000
    k = int(choose_substeps([omega], h, n, 1e-10, zeta=[zeta])[0])
    Tk, _ = sample_matrices([omega], h, k, zeta)
    x, out = np.array([1.0, 2.0 * omega]), []
    for _ in range(n):
        out.append(x)
        x = Tk[0] @ x
    eta, etad = free_decay(omega, zeta, 1.0, 2.0 * omega, np.arange(n) * h)
    np.testing.assert_allclose(np.array(out)[:, 0], eta, atol=1e-12)
    np.testing.assert_allclose(np.array(out)[:, 1], etad, atol=1e-12 * omega)


@pytest.mark.parametrize("f_hz, zeta", [(24.5, 0.004), (500.0, 0.02)])
def test_step_forcing_matches_closed_form(f_hz, zeta):
    omega, f0 = 2 * np.pi * f_hz, 3.0
    t = np.arange(N10) / RATE
    d, v, _ = propagate_modes([omega], [[-1.0]], [lambda s: np.full_like(s, f0)],
                                     1 / RATE, N10, [[1.0]], zeta=zeta, drift_tol=1e-10)
    eta_h, etad_h = free_decay(omega, zeta, -f0 / omega**2, 0.0, t)
    eta, etad = f0 / omega**2 + eta_h, etad_h
    assert np.abs(d[0] - eta).max() <= 1e-10 * np.abs(eta).max()
    assert np.abs(v[0] - etad).max() <= 1e-10 * np.abs(etad).max()


@pytest.mark.parametrize("f_hz, zeta, f_drive", [(42.1, 0.005, 42.0), (300.0, 0.02, 90.0)])
def test_harmonic_forcing_matches_closed_form(f_hz, zeta, f_drive):
    omega, Om = 2 * np.pi * f_hz, 2 * np.pi * f_drive
    t = np.arange(N10) / RATE
    d, v, _ = propagate_modes([omega], [[-1.0]], [lambda s: np.cos(Om * s)],
                                     1 / RATE, N10, [[1.0]], zeta=zeta, drift_tol=1e-10)
    H = 1.0 / (omega**2 - Om**2 + 2j * zeta * omega * Om)
    eta_p, etad_p = (H * np.exp(1j * Om * t)).real, (1j * Om * H * np.exp(1j * Om * t)).real
    eta_h, etad_h = free_decay(omega, zeta, -eta_p[0], -etad_p[0], t)
    eta, etad = eta_p + eta_h, etad_p + etad_h
    assert np.abs(d[0] - eta).max() <= 1e-10 * np.abs(eta).max()
    assert np.abs(v[0] - etad).max() <= 1e-10 * np.abs(etad).max()


@pytest.mark.parametrize("f_hz, zeta", [(24.5, 0.004), (42.1, 0.015), (96.4, 0.01),
                                        (700.0, 0.02), (1900.0, 0.05)])
def test_sweep_response_matches_damped_duhamel_over_10s(f_hz, zeta):
    omega = 2 * np.pi * f_hz
    t = np.arange(N10) / RATE
    d, v, _ = propagate_modes([omega], [[1.0]], [SWEEP.acceleration], 1 / RATE,
                                     N10, [[1.0]], zeta=zeta, drift_tol=1e-10)
    q, qd = damped_duhamel(omega, zeta, lambda s: -SWEEP.acceleration(s), t)
    assert np.abs(d[0] - q).max() <= 1e-8 * np.abs(q).max()
    assert np.abs(v[0] - qd).max() <= 1e-8 * np.abs(qd).max()


def paper_acceleration_scalar(t):
    """Eq. 5's clamp acceleration for one float t, written out independently (math module)."""
    c = PAPER_ENVELOPE
    a = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])))
    da = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * 4 * c[4]))
    dda = 2 * c[2] + t * (6 * c[3] + t * 12 * c[4])
    ph, w = 9.9 * math.pi * t * t + math.pi * t, 19.8 * math.pi * t + math.pi
    return (dda - a * w * w) * math.sin(ph) + (2 * da * w + a * 19.8 * math.pi) * math.cos(ph)


def check_against_dop853(f, zeta, rate, rtol):
    """Modes f (Hz), ratios zeta, two directions and two outputs, 10 s of the paper's sweep."""
    m = f.size
    omega = 2 * np.pi * f
    rng = np.random.default_rng(3)
    P = rng.uniform(-1, 1, (m, 2))
    C = rng.uniform(-1, 1, (2, m))
    n = round(10 * rate)
    t = np.arange(n) / rate
    accs = [SWEEP.acceleration, lambda s: 0.5 * SWEEP.acceleration(s)]
    d, v, _ = propagate_modes(omega, P, accs, 1 / rate, n, C, zeta=zeta, drift_tol=1e-10)
    load, tz, w2 = P[:, 0] + 0.5 * P[:, 1], 2 * zeta * omega, omega**2

    def rhs(tt, y):
        out = np.empty(2 * m)
        out[:m] = y[m:]
        out[m:] = -load * paper_acceleration_scalar(tt) - tz * y[m:] - w2 * y[:m]
        return out

    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(2 * m), method="DOP853", t_eval=t, rtol=rtol,
                    atol=1e-16)
    assert sol.success
    for a, b in ((d, C @ sol.y[:m]), (v, C @ sol.y[m:])):
        rel = np.abs(a - b).max(axis=1) / np.abs(b).max(axis=1)
        assert np.all(rel <= 1e-8), rel


def test_multimode_damped_sweep_matches_dop853():
    """Three modes in the sweep band, 10 s at 1 kHz, DOP853 at rtol 1e-12."""
    check_against_dop853(np.array([24.5, 42.1, 76.2]), np.array([0.002, 0.005, 0.01]),
                         1000.0, 1e-12)


@pytest.mark.slow
def test_multimode_damped_sweep_with_modes_above_the_band_matches_dop853():
    """Five modes up to 330 Hz, ζ 0.2–5 %, 10 s at 2 kHz, DOP853 at rtol 1e-13."""
    check_against_dop853(np.array([24.5, 42.1, 76.2, 150.0, 330.0]),
                         np.array([0.002, 0.005, 0.01, 0.02, 0.05]), 2000.0, 1e-13)


def test_zero_damping_equals_the_undamped_propagator():
    omega = 2 * np.pi * np.array([24.5, 76.2, 700.0, 1900.0])
    P, C = np.ones((4, 1)), np.array([[1.0, -0.5, 0.3, 0.2]])
    d0, v0, st = propagate_modes(omega, P, [SWEEP.acceleration], 1 / RATE, N10, C)
    d1, v1, _ = propagate_modes(omega, P, [SWEEP.acceleration], 1 / RATE, N10, C,
                                       substeps=st["substeps"], zeta=0.0, drift_tol=1e-10)
    assert np.abs(d1 - d0).max() <= 1e-12 * np.abs(d0).max()
    assert np.abs(v1 - v0).max() <= 1e-12 * np.abs(v0).max()


def test_damping_reduces_the_drift_bound_and_zero_damping_keeps_the_undamped_one():
    omega, h, n = 2 * np.pi * np.array([25.0, 1000.0, 2000.0]), 1 / RATE, N10
    undamped = choose_substeps(omega, h, n)
    np.testing.assert_array_equal(choose_substeps(omega, h, n, zeta=0.0), undamped)
    assert np.all(choose_substeps(omega, h, n, zeta=0.05) <= undamped)
    np.testing.assert_allclose(accumulated_drift(omega, 0.0, h, n), per_step_drift(omega * h) * n,
                               rtol=1e-12)
    assert np.all(accumulated_drift(omega, 0.05, h, n) < accumulated_drift(omega, 0.0, h, n))


@pytest.mark.parametrize("zeta, match", [(-0.1, r"\[0, 1\)"), (1.0, r"\[0, 1\)"),
                                         (np.nan, r"\[0, 1\)")])
def test_driver_rejects_bad_damping(zeta, match):
    with pytest.raises(RingsuiteError, match=match):
        propagate_modes([100.0], [[1.0]], [SWEEP.acceleration], 1e-3, 10, [[1.0]], zeta=zeta)


def test_matrices_reject_negative_damping():
    with pytest.raises(RingsuiteError, match=">= 0"):
        step_matrices([100.0], 1e-3, -0.01)


def test_damped_run_base_excitation_matches_the_physical_system_by_dop853():
    """``run_base_excitation(..., damping=Rayleigh α, β)`` on a spring chain against the
    physical relative-coordinate system ``M q̈ + (αM + βK) q̇ + K q = −M r z̈`` by DOP853
    (Rayleigh damping is exactly modal, so the two must agree to the integrators' error).
    """
    import ringsuite.dynamics.base_excitation as be
    from ringsuite.dynamics.damping import ModalDamping
    from ringsuite.dynamics.influence import influence_vector
    from tests.synthetic_models import spring_chain

    Mf, Kf = spring_chain(6)
    M, K = Mf[1:, 1:], Kf[1:, 1:]
    r = influence_vector(Kf, [0])
    alpha, beta = 3.0, 2e-5
    tip = np.zeros(6)
    tip[-1] = 1.0
    res = be.run_base_excitation(M, K, r, {"tip": tip}, SWEEP, duration=1.0, cutoff_hz=np.inf,
                                 damping=ModalDamping.rayleigh(alpha, beta))
    assert res.damping.kind == "rayleigh" and res.damping_ratios.size == 6
    assert np.all(res.damping_ratios > 0)
    Cd = alpha * M + beta * K
    mr = M @ r

    def rhs(t, s):
        q, qd = s[:6], s[6:]
        return np.concatenate([qd, np.linalg.solve(M, -mr * scalar_sweep.acceleration(SWEEP, t)
                                                   - Cd @ qd - K @ q)])

    sol = solve_ivp(rhs, (0, res.t[-1]), np.zeros(12), method="DOP853", t_eval=res.t,
                    rtol=1e-12, atol=1e-16)
    for got, ref in ((res.displacement_relative["tip"], sol.y[5]),
                     (res.velocity_relative["tip"], sol.y[11])):
        assert np.abs(got - ref).max() <= 1e-8 * np.abs(ref).max()
