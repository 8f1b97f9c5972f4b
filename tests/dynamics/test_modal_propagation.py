"""Modal propagation: the RKN12 sample maps, the blocked scan, the propagator against
Duhamel's integral and the RKN12 stepper."""

import numpy as np
import pytest
from scipy.signal import lfilter

from ringsuite.dynamics.excitation import paper_sweep
from ringsuite.dynamics.integrator import rkn_step
from ringsuite.dynamics.modal_propagation import _scan, propagate_modes
from ringsuite.dynamics.propagator import choose_substeps, sample_matrices, step_matrices
from ringsuite.dynamics.rkn12_tableau import rkn12_tableau

SWEEP = paper_sweep()
RATE = 8000.0


def duhamel(omega, g, t, order=16):
    """q'' + ω² q = g, q(0) = q'(0) = 0 by the Duhamel integral, Gauss–Legendre per interval."""
    x, w = np.polynomial.legendre.leggauss(order)
    h = np.diff(t)
    nodes = 0.5 * (t[:-1] + t[1:])[:, None] + 0.5 * h[:, None] * x
    ww = 0.5 * h[:, None] * w
    G = g(nodes)
    cc = np.concatenate([[0.0], np.cumsum(np.sum(np.cos(omega * nodes) * G * ww, axis=1))])
    ss = np.concatenate([[0.0], np.cumsum(np.sum(np.sin(omega * nodes) * G * ww, axis=1))])
    q = (np.sin(omega * t) * cc - np.cos(omega * t) * ss) / omega
    qd = np.cos(omega * t) * cc + np.sin(omega * t) * ss
    return q, qd


def test_step_matrices_reproduce_the_rkn12_step():
    omega, h = np.array([3.0, 40.0]), 0.02

    def g(t):
        return np.cos(5 * t) + t**2

    T, F = step_matrices(omega, h)
    c = rkn12_tableau().c
    for j, w in enumerate(omega):
        y, yp, t0 = 0.3, -1.2, 0.7
        yn, ypn, _, _ = rkn_step(lambda t, y, w=w: -w * w * y + g(t), t0, np.array([y]),
                                 np.array([yp]), h, rkn12_tableau())
        pred = T[j] @ [y, yp] + F[j] @ g(t0 + c * h)
        np.testing.assert_allclose(pred, [yn[0], ypn[0]], rtol=1e-13, atol=1e-15)


def test_sample_matrices_compose_substeps():
    omega, period, k = np.array([700.0]), 1e-3, 3
    T1, F1 = step_matrices(omega, period / k)
    Tk, Fk = sample_matrices(omega, period, k)
    np.testing.assert_allclose(Tk[0], np.linalg.matrix_power(T1[0], k), rtol=1e-13)
    G = np.random.default_rng(0).normal(size=17 * k)
    x = np.zeros(2)
    for j in range(k):
        x = T1[0] @ x + F1[0] @ G[17 * j:17 * (j + 1)]
    np.testing.assert_allclose(Fk[0] @ G, x, rtol=1e-12)


def test_scan_matches_lfilter():
    rng = np.random.default_rng(1)
    lam = np.exp(1j * rng.uniform(0.01, 2.0, 4)) * (1 - 1e-7)
    w = rng.normal(size=(5000, 4)) + 1j * rng.normal(size=(5000, 4))
    z0 = rng.normal(size=4) + 0j
    z = _scan(lam, w, z0)
    for i in range(4):
        ref = lfilter([1.0], [1.0, -lam[i]], w[:, i], zi=[lam[i] * z0[i]])[0]
        np.testing.assert_allclose(z[1:, i], ref, rtol=1e-10, atol=1e-10 * np.abs(ref).max())


def test_substep_choice():
    period, n = 1 / RATE, 80000
    k = choose_substeps(2 * np.pi * np.array([25.0, 96.0, 1000.0, 2000.0]), period, n)
    assert k[0] == 1 and k[1] == 1
    assert k[3] >= 2  # ωΔ = 1.57 is too coarse for a 10 s run at 1e-10 drift
    assert np.all(np.diff(k) >= 0)


@pytest.mark.parametrize("f_hz", [24.5, 42.1, 96.4, 700.0, 1900.0])
def test_propagator_matches_duhamel_over_10s(f_hz):
    omega = 2 * np.pi * f_hz
    n = 80000
    t = np.arange(n) / RATE
    d, v, stats = propagate_modes([omega], [[1.0]], [SWEEP.acceleration], 1 / RATE, n, [[1.0]])
    q, qd = duhamel(omega, lambda s: -SWEEP.acceleration(s), t)
    assert np.abs(d[0] - q).max() <= 1e-8 * np.abs(q).max()
    assert np.abs(v[0] - qd).max() <= 1e-8 * np.abs(qd).max()
    k = stats["substeps"][0]
    d2, _, fixed = propagate_modes([omega], [[1.0]], [SWEEP.acceleration], 1 / RATE, n, [[1.0]],
                                   substeps=[k])
    np.testing.assert_array_equal(d2, d)
    assert fixed["nfev"] == (n - 1) * 15 * k + 1  # no evaluation beyond the stage times


def test_propagator_initial_conditions_free_vibration():
    omega = np.array([2 * np.pi * 30.0, 2 * np.pi * 300.0])
    t = np.arange(4000) / RATE
    d, v, _ = propagate_modes(omega, np.zeros((2, 1)), [SWEEP.acceleration], 1 / RATE, t.size,
                              np.eye(2), q0=[1.0, 0.0], qd0=[0.0, omega[1]])
    np.testing.assert_allclose(d[0], np.cos(omega[0] * t), atol=1e-12)
    np.testing.assert_allclose(d[1], np.sin(omega[1] * t), atol=1e-12)
    np.testing.assert_allclose(v[1], omega[1] * np.cos(omega[1] * t), atol=1e-12 * omega[1])


def test_propagator_equals_the_rkn12_stepper_run_end_to_end():
    from ringsuite.dynamics.integrator import solve_rkn

    omega = 2 * np.pi * np.array([24.5, 700.0])
    p = np.array([0.7, -0.2])
    n, period = 801, 1 / RATE
    d, v, stats = propagate_modes(omega, p[:, None], [SWEEP.acceleration], period, n, np.eye(2),
                                  substeps=1)
    sol = solve_rkn(lambda t, y: -omega**2 * y - p * SWEEP.acceleration(t), (0, (n - 1) * period),
                    np.zeros(2), np.zeros(2), step=period)
    assert sol.nsteps == n - 1
    np.testing.assert_allclose(d, sol.y, rtol=0, atol=1e-12 * np.abs(sol.y).max())
    np.testing.assert_allclose(v, sol.yp, rtol=0, atol=1e-12 * np.abs(sol.yp).max())
    assert stats["nfev"] == 15 * (n - 1) + 1 < sol.nfev


def _progress_run(omega, n_samples=200, **kw):
    """propagate_modes on the paper's sweep with one unit load per mode, and the fractions
    its progress hook received."""
    seen = []
    out = propagate_modes(omega, np.ones(omega.size), [SWEEP.acceleration], 1.0 / RATE,
                          n_samples, np.ones((1, omega.size)), progress=seen.append, **kw)
    return out, seen


def test_progress_is_monotone_from_zero_to_one_and_changes_nothing():
    omega = 2 * np.pi * np.geomspace(10.0, 2.0e4, 40)    # 3 blocks, sub-steps 1 to 8+
    (disp, vel, _), seen = _progress_run(omega)
    assert seen[0] == 0.0 and seen[-1] == 1.0
    assert np.all(np.diff(seen) >= 0)
    assert len({f for f in seen if 0 < f < 1}) >= 2       # it reports as it goes
    d0, v0, _ = propagate_modes(omega, np.ones(omega.size), [SWEEP.acceleration], 1.0 / RATE,
                                200, np.ones((1, omega.size)))
    assert np.array_equal(disp, d0) and np.array_equal(vel, v0)   # bit for bit


def test_progress_counts_rkn12_steps_per_sample():
    """Fixed sub-steps: 16 modes at k = 1, then 16 at k = 4: after the first block
    16·1 of 16·1 + 16·4 steps per sample are done (0.2), then all."""
    omega = 2 * np.pi * np.linspace(10.0, 50.0, 32)
    _, seen = _progress_run(omega, substeps=np.repeat([1, 4], 16))
    assert seen == [0.0, pytest.approx(0.2, rel=1e-15), 1.0, 1.0]


def test_stage_forcing_drops_the_windows_no_later_block_needs(monkeypatch):
    """Blocks come in ascending frequency and a mode only moves to a larger k: the windows
    of smaller k are dropped as the blocks pass them (memory), none is evaluated twice
    (the same nfev as keeping them all) and not a bit of the response changes."""
    from ringsuite.dynamics import modal_propagation as mp

    # three blocks of 16 modes: k = 1; k from 2; k from 6 (and what the drift asks)
    omega = 2 * np.pi * np.concatenate([np.linspace(10.0, 50.0, 16),
                                        np.linspace(3.0e3, 5.0e3, 16),
                                        np.linspace(1.5e4, 2.0e4, 16)])
    live = []
    windows = mp._StageForcing.windows

    def spy(self, k):
        out = windows(self, k)
        live.append(sorted(self.cache))
        return out

    monkeypatch.setattr(mp._StageForcing, "windows", spy)
    (d, v, stats), _ = _progress_run(omega)
    monkeypatch.setattr(mp._StageForcing, "release_below", lambda self, k: None)
    live_kept = len(live)
    (d0, v0, stats0), _ = _progress_run(omega)
    assert stats["nfev"] == stats0["nfev"]
    assert np.array_equal(d, d0) and np.array_equal(v, v0)
    assert min(live[live_kept - 1]) > 1                       # k = 1 dropped by the end
    assert max(len(c) for c in live[:live_kept]) < len(live[-1])   # all kept: more live


def test_stable_substeps_is_the_smallest_ladder_step_inside_the_periodicity_interval():
    from ringsuite.dynamics.propagator import SUBSTEP_LADDER, stable_substeps

    period = 1 / 8000.0
    # ωΔ/k ≤ 2: ωΔ = 2 exactly takes k = 1; just above, k = 2; 2.55 MHz (the paper's
    # full beam model's top mode) takes 2π·2.55e6/8000/2 = 1001.5 -> 1024
    omega = np.array([2.0 / period, 2.0001 / period, 2 * np.pi * 2.55e6, 1e12])
    assert list(stable_substeps(omega, period)) == [1, 2, 1024, SUBSTEP_LADDER[-1]]


def test_stage_forcing_floats_bound_the_propagation_s_peak_memory():
    """The estimate the sweep's budget counts for a full-model propagation, against the
    peak NumPy allocation that tracemalloc sees (modes whose shares fall as 1/ω², as a
    beam's do, so that no top mode is promoted above its stable k: 1, 12, 96, 192)."""
    import tracemalloc

    from ringsuite.dynamics.modal_propagation import stage_forcing_floats

    period, n = 1 / 8000.0, 2000
    omega = 2 * np.pi * np.array([50.0, 3e4, 2e5, 4e5])
    tracemalloc.start()
    try:
        _, _, stats = propagate_modes(omega, np.ones((4, 1)), [lambda t: np.sin(40 * t)],
                                      period, n, (omega[0] / omega)[None, :] ** 2)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert list(stats["substeps"]) == [1, 12, 96, 192]
    assert 0.8 < peak / (8 * stage_forcing_floats(omega.max(), period, n)) < 1.2
