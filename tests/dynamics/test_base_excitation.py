"""Base excitation: propagator exactness, relative coordinates, modal truncation, errors."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.signal import lfilter

from ringsuite.dynamics.base_excitation import (
    _scan,
    influence_vector,
    modal_basis,
    propagate_modes,
    run_base_excitation,
)
from ringsuite.dynamics.excitation import LinearSweep, paper_sweep
from ringsuite.dynamics.integrator import rkn_step
from ringsuite.dynamics.propagator import choose_substeps, sample_matrices, step_matrices
from ringsuite.dynamics.rkn12_tableau import rkn12_tableau
from ringsuite.errors import RingsuiteError
from tests.synthetic_models import diagonal_modal_system, hermite_beam, spring_chain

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


def _chain_absolute_reference(Mf, Kf, n_free, excitation, t_eval, initial_velocity):
    """Chain in absolute coordinates, clamp node 0 prescribed, integrated by DOP853."""
    m = np.diag(Mf)[1:]
    Kff, kfc = Kf[1:, 1:], Kf[1:, 0]

    def rhs(t, s):
        x, xd = s[:n_free], s[n_free:]
        return np.concatenate([xd, -(Kff @ x + kfc * excitation.displacement(t)) / m])

    s0 = np.concatenate([np.zeros(n_free), initial_velocity])
    sol = solve_ivp(rhs, (0, t_eval[-1]), s0, method="DOP853", t_eval=t_eval,
                    rtol=1e-12, atol=1e-16)
    return sol.y[:n_free], sol.y[n_free:]


@pytest.mark.parametrize("initial", ["relative_rest", "absolute_rest"])
def test_chain_absolute_response_matches_independent_dop853(initial):
    Mf, Kf = spring_chain(6)
    r = influence_vector(Kf, [0])
    np.testing.assert_allclose(r, 1.0, rtol=1e-12)  # a chain translates rigidly
    M, K = Mf[1:, 1:], Kf[1:, 1:]
    tip = np.zeros(6)
    tip[-1] = 1.0
    mid = np.zeros(6)
    mid[2] = 1.0
    res = run_base_excitation(M, K, r, {"tip": tip, "both": np.stack([mid, tip])}, SWEEP,
                              duration=0.5, cutoff_hz=np.inf, initial=initial)
    v0 = np.ones(6) * SWEEP.velocity(0.0) if initial == "relative_rest" else np.zeros(6)
    x, xd = _chain_absolute_reference(Mf, Kf, 6, SWEEP, res.t, v0)
    assert res.displacement["tip"].shape == (4000,)
    assert res.displacement["both"].shape == (2, 4000)
    for got, ref in ((res.displacement["tip"], x[-1]), (res.velocity["tip"], xd[-1]),
                     (res.displacement["both"][0], x[2])):
        assert np.abs(got - ref).max() <= 1e-8 * np.abs(ref).max()
    np.testing.assert_allclose(res.displacement_relative["tip"],
                               res.displacement["tip"] - SWEEP.displacement(res.t), atol=1e-18)
    assert res.nfev_model == 0 and res.nfev > 0 and res.nsteps >= 6 * 3999


class ConstantVelocity:
    """Clamp moving at constant velocity: a rigid motion with no inertial load."""

    def __init__(self, v):
        self.v = v

    def displacement(self, t):
        return self.v * np.asarray(t, dtype=float)

    def velocity(self, t):
        return np.full(np.shape(t), self.v)

    def acceleration(self, t):
        return np.zeros(np.shape(t))


def test_rigid_clamp_motion_gives_zero_relative_response():
    Mf, Kf, _ = hermite_beam(8)
    r = influence_vector(Kf, [0, 1], [1.0, 0.0])
    M, K = Mf[2:, 2:], Kf[2:, 2:]
    tip = np.zeros(M.shape[0])
    tip[-2] = 1.0
    res = run_base_excitation(M, K, r, {"tip": tip}, ConstantVelocity(0.01), duration=0.5,
                              cutoff_hz=np.inf)
    assert np.all(res.displacement_relative["tip"] == 0.0)
    assert np.all(res.velocity_relative["tip"] == 0.0)
    np.testing.assert_allclose(res.displacement["tip"], 0.01 * res.t, rtol=1e-12)


def test_stiff_structure_follows_the_clamp():
    # relative response of a stiffened structure falls like 1/stiffness (quasi-static)
    Mf, Kf = spring_chain(4)
    r = influence_vector(Kf, [0])
    tip = np.eye(4)[-1]
    rel = []
    for scale in (1.0, 100.0):
        res = run_base_excitation(Mf[1:, 1:], scale * Kf[1:, 1:], r, {"tip": tip}, SWEEP,
                                  duration=0.2, cutoff_hz=np.inf)
        rel.append(np.abs(res.displacement_relative["tip"]).max())
    assert rel[1] / rel[0] == pytest.approx(0.01, rel=0.1)


def test_beam_consistent_mass_load_and_two_directions():
    Mf, Kf, _ = hermite_beam(8)
    r, load = influence_vector(Kf, [0, 1], [1.0, 0.0], M_full=Mf)
    M, K = Mf[2:, 2:], Kf[2:, 2:]
    tip = np.zeros(M.shape[0])
    tip[-2] = 1.0
    sweep2 = LinearSweep(5.0, 60.0, 1.0, envelope=(2e-4,))
    one = run_base_excitation(M, K, r, {"tip": tip}, SWEEP, duration=0.5, cutoff_hz=1500.0,
                              loads={"base": load})
    two = run_base_excitation(M, K, {"a": r, "b": r}, {"tip": tip}, {"a": SWEEP, "b": sweep2},
                              duration=0.5, cutoff_hz=1500.0, loads={"a": load, "b": load})
    only2 = run_base_excitation(M, K, r, {"tip": tip}, sweep2, duration=0.5, cutoff_hz=1500.0,
                                loads={"base": load})
    # linearity: two directions superpose
    np.testing.assert_allclose(two.displacement["tip"],
                               one.displacement["tip"] + only2.displacement["tip"],
                               rtol=0, atol=1e-12 * np.abs(two.displacement["tip"]).max())
    # consistent-mass load differs from M_ff r (the clamp node's mass couples in)
    assert not np.allclose(load, M @ r)
    # independent check: modal superposition by DOP853 with the same load
    # (independent of modal_basis: Cholesky reduction to a standard eigenproblem)
    Lc = np.linalg.cholesky(M)
    Li = np.linalg.inv(Lc)
    lam, phi = np.linalg.eigh(Li @ K @ Li.T)
    keep = np.sqrt(lam) / (2 * np.pi) <= 1500.0
    w2, shapes = lam[keep], (Li.T @ phi)[:, keep]
    assert w2.size == one.modal_frequencies_hz.size >= 5
    p = shapes.T @ load

    def rhs(t, s):
        q, qd = s[:w2.size], s[w2.size:]
        return np.concatenate([qd, -w2 * q - p * SWEEP.acceleration(t)])

    sol = solve_ivp(rhs, (0, one.t[-1]), np.zeros(2 * w2.size), method="DOP853",
                    t_eval=one.t, rtol=1e-12, atol=1e-18)
    ref = (tip @ shapes) @ sol.y[:w2.size]
    got = one.displacement_relative["tip"]
    assert np.abs(got - ref).max() <= 1e-8 * np.abs(ref).max()


def test_truncation_error_measured_and_shrinks_with_cutoff():
    Mf, Kf, _ = hermite_beam(12)
    r = influence_vector(Kf, [0, 1], [1.0, 0.0])
    M, K = Mf[2:, 2:], Kf[2:, 2:]
    tip = np.zeros(M.shape[0])
    tip[-2] = 1.0
    errs = []
    for cutoff in (200.0, 1500.0):
        res = run_base_excitation(M, K, r, {"tip": tip}, SWEEP, duration=0.05,
                                  cutoff_hz=cutoff, truncation_window=0.05)
        assert res.truncation.n_modes_kept == np.sum(res.modal_frequencies_hz <= cutoff)
        assert res.truncation.n_dof == M.shape[0]
        errs.append(res.truncation.relative_error["tip"])
    assert errs[1] < errs[0] < 1e-1
    assert errs[1] > 0


def test_modal_basis_is_mass_normalised():
    M, K = diagonal_modal_system([10.0, 20.0, 3000.0])
    b = modal_basis(M * 2.0, K * 2.0, 2000.0)
    np.testing.assert_allclose(b.frequencies_hz, [10.0, 20.0], rtol=1e-12)
    np.testing.assert_allclose(b.shapes.T @ (2 * M) @ b.shapes, np.eye(2), atol=1e-12)


def test_influence_vector_rejects_non_rigid_clamp_motion():
    _Mf, Kf = spring_chain(5)
    with pytest.raises(RingsuiteError, match="not a rigid-body motion"):
        influence_vector(Kf, [0, 5], [1.0, 0.0])  # both ends clamped, moved differently
    with pytest.raises(RingsuiteError, match="fixed_motion"):
        influence_vector(Kf, [0], [1.0, 2.0])
    with pytest.raises(RingsuiteError, match="fixed_dofs"):
        influence_vector(Kf, [9])
    r = influence_vector(Kf, [0, 5], [1.0, 1.0])  # both ends moved together: rigid
    np.testing.assert_allclose(r, 1.0)


@pytest.mark.parametrize(
    "change, match",
    [
        ({"r": np.ones(3)}, "entries"),
        ({"r": np.zeros(4)}, "non-zero"),
        ({"outputs": {}}, "non-empty"),
        ({"outputs": {"x": np.ones(3)}}, "columns"),
        ({"excitation": {"axial": SWEEP}}, "dict of directions"),
        ({"r": {"axial": np.ones(4), "radial": np.ones(4)}, "excitation": {"axial": SWEEP}},
         "no excitation"),
        ({"excitation": object()}, "displacement"),
        ({"duration": -1.0}, "duration"),
        ({"rate": 0.0}, "rate"),
        ({"initial": "moving"}, "initial"),
        ({"cutoff_hz": 1.0}, "no modes"),
        ({"M": -np.eye(4)}, "positive definite"),
        ({"K": np.zeros((4, 4))}, "rigid-body"),
        ({"K": np.eye(3)}, "differ in shape"),
        ({"K": np.triu(np.ones((4, 4))) + 4 * np.eye(4)}, "not symmetric"),
    ],
)
def test_bad_input(change, match):
    Mf, Kf = spring_chain(4)
    args = {"M": Mf[1:, 1:], "K": Kf[1:, 1:], "r": np.ones(4), "outputs": {"tip": np.eye(4)[-1]},
            "excitation": SWEEP, "duration": 0.01}
    args.update(change)
    with pytest.raises(RingsuiteError, match=match):
        run_base_excitation(**args)


def test_static_correction_reduces_truncation_error():
    Mf, Kf, _ = hermite_beam(6)
    r = influence_vector(Kf, [0, 1], [1.0, 0.0])
    M, K = Mf[2:, 2:], Kf[2:, 2:]
    tip = np.zeros(M.shape[0])
    tip[-2] = 1.0
    errs = {}
    for sc in (False, True):
        res = run_base_excitation(M, K, r, {"tip": tip}, SWEEP, duration=2.0, rate=2000.0,
                                  cutoff_hz=500.0, truncation_window=2.0, static_correction=sc)
        assert res.truncation.static_correction is sc
        errs[sc] = res.truncation.relative_error["tip"]
    # the dropped modes respond quasi-statically to the slow sweep: the correction removes
    # most of the truncation error
    assert errs[True] < errs[False] / 20


def test_static_correction_needs_jerk():
    Mf, Kf = spring_chain(4)
    with pytest.raises(RingsuiteError, match="jerk"):
        run_base_excitation(Mf[1:, 1:], Kf[1:, 1:], np.ones(4), {"tip": np.eye(4)[-1]},
                            ConstantVelocity(1.0), duration=0.01, cutoff_hz=100.0,
                            static_correction=True)


def test_sparse_input_matches_dense():
    import scipy.sparse as sp

    Mf, Kf, _ = hermite_beam(8)
    r = influence_vector(sp.csr_matrix(Kf), [0, 1], [1.0, 0.0])
    np.testing.assert_allclose(r, influence_vector(Kf, [0, 1], [1.0, 0.0]), atol=1e-9)
    M, K = Mf[2:, 2:], Kf[2:, 2:]
    tip = np.zeros(M.shape[0])
    tip[-2] = 1.0
    kw = {"duration": 0.2, "cutoff_hz": 1000.0, "static_correction": True}
    dense = run_base_excitation(M, K, r, {"tip": tip}, SWEEP, **kw)
    sparse = run_base_excitation(sp.csr_matrix(M), sp.csr_matrix(K), r,
                                 {"tip": sp.csr_matrix(tip)}, SWEEP, **kw)
    np.testing.assert_allclose(sparse.displacement["tip"].ravel(), dense.displacement["tip"],
                               rtol=1e-10, atol=1e-16)


def test_two_directions_with_own_excitations_match_absolute_dop853():
    from tests.synthetic_models import zigzag_truss

    Mf, Kf = zigzag_truss(6, ea=5.0e3)
    clamp = [0, 1, 2, 3]  # nodes 0 and 1 move together with the clamp
    r_x = influence_vector(Kf, clamp, [1.0, 0.0, 1.0, 0.0])
    r_y = influence_vector(Kf, clamp, [0.0, 1.0, 0.0, 1.0])
    np.testing.assert_allclose(r_x[0::2], 1.0, atol=1e-12)
    np.testing.assert_allclose(r_y[0::2], 0.0, atol=1e-12)
    free = np.arange(4, Mf.shape[0])
    M, K = Mf[np.ix_(free, free)], Kf[np.ix_(free, free)]
    sx = paper_sweep()
    sy = LinearSweep(3.0, 80.0, 1.0, envelope=(2e-4, -5e-5))
    tip_x, tip_y = np.zeros(free.size), np.zeros(free.size)
    tip_x[-2], tip_y[-1] = 1.0, 1.0
    res = run_base_excitation(M, K, {"axial": r_x, "radial": r_y},
                              {"x": tip_x, "y": tip_y}, {"axial": sx, "radial": sy},
                              duration=0.25, cutoff_hz=np.inf, initial="absolute_rest")
    # independent: absolute coordinates, clamp DOFs prescribed, DOP853
    Kfc = Kf[np.ix_(free, clamp)]
    m = np.diag(M)
    ex, ey = np.array([1.0, 0, 1, 0]), np.array([0, 1.0, 0, 1])

    def rhs(t, s):
        x, xd = s[:free.size], s[free.size:]
        uc = ex * sx.displacement(t) + ey * sy.displacement(t)
        return np.concatenate([xd, -(K @ x + Kfc @ uc) / m])

    sol = solve_ivp(rhs, (0, res.t[-1]), np.zeros(2 * free.size), method="DOP853",
                    t_eval=res.t, rtol=1e-12, atol=1e-15)
    for name, row in (("x", -2), ("y", -1)):
        ref = sol.y[free.size:][row]  # tip velocity
        assert np.abs(res.velocity[name] - ref).max() <= 1e-8 * np.abs(ref).max()
        refd = sol.y[:free.size][row]
        assert np.abs(res.displacement[name] - refd).max() <= 1e-8 * np.abs(refd).max()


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
