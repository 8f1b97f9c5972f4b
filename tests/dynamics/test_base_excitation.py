"""Base excitation driver: relative coordinates, modal truncation and its static
correction, a given modal basis, errors (the propagation itself:
test_modal_propagation.py)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ringsuite.dynamics.base_excitation import ReducedProblem, run_base_excitation
from ringsuite.dynamics.excitation import LinearSweep, paper_sweep
from ringsuite.dynamics.influence import influence_vector
from ringsuite.errors import RingsuiteError
from ringsuite.modal.solve import solve_eigenproblem
from tests import scalar_sweep
from tests.synthetic_models import diagonal_modal_system, hermite_beam, spring_chain

SWEEP = paper_sweep()
RATE = 8000.0


def _chain_absolute_reference(Mf, Kf, n_free, excitation, t_eval, initial_velocity):
    """Chain in absolute coordinates, clamp node 0 prescribed, integrated by DOP853."""
    m = np.diag(Mf)[1:]
    Kff, kfc = Kf[1:, 1:], Kf[1:, 0]

    def rhs(t, s):
        x, xd = s[:n_free], s[n_free:]
        return np.concatenate([xd, -(Kff @ x + kfc * scalar_sweep.displacement(excitation, t))
                               / m])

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
        return np.concatenate([qd, -w2 * q - p * scalar_sweep.acceleration(SWEEP, t)])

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
        uc = ex * scalar_sweep.displacement(sx, t) + ey * scalar_sweep.displacement(sy, t)
        return np.concatenate([xd, -(K @ x + Kfc @ uc) / m])

    sol = solve_ivp(rhs, (0, res.t[-1]), np.zeros(2 * free.size), method="DOP853",
                    t_eval=res.t, rtol=1e-12, atol=1e-15)
    for name, row in (("x", -2), ("y", -1)):
        ref = sol.y[free.size:][row]  # tip velocity
        assert np.abs(res.velocity[name] - ref).max() <= 1e-8 * np.abs(ref).max()
        refd = sol.y[:free.size][row]
        assert np.abs(res.displacement[name] - refd).max() <= 1e-8 * np.abs(refd).max()


def test_a_given_basis_is_used_and_checked():
    """A basis solved beforehand replaces the eigen solve, must be complete to the cut-off
    and must have the model's size."""
    M, K = diagonal_modal_system([10.0, 20.0, 3000.0])
    r = np.ones(3)
    out = {"x": np.eye(3)[0]}
    kw = {"duration": 0.2, "rate": 1000.0, "cutoff_hz": 100.0}
    solved = run_base_excitation(M, K, r, out, SWEEP, **kw)
    full = solve_eigenproblem(K, M, cutoff_hz=np.inf)
    given = run_base_excitation(M, K, r, out, SWEEP, basis=full, **kw)
    # the modes above the cut-off are dropped from the given basis: the same answer
    np.testing.assert_array_equal(given.modal_frequencies_hz, [10.0, 20.0])
    np.testing.assert_allclose(given.displacement["x"], solved.displacement["x"], rtol=0,
                               atol=1e-15 * np.abs(solved.displacement["x"]).max())
    assert given.truncation.n_modes_kept == 2
    # it is used, not re-solved: the basis of 1.21 K (frequencies × 1.1, the same shapes)
    # gives the response of the structure with 1.21 K
    stiff = solve_eigenproblem(1.21 * K, M, cutoff_hz=100.0)
    used = run_base_excitation(M, K, r, out, SWEEP, basis=stiff, **kw)
    ref = run_base_excitation(M, 1.21 * K, r, out, SWEEP, **kw)
    np.testing.assert_allclose(used.modal_frequencies_hz, [11.0, 22.0], rtol=1e-14)
    np.testing.assert_allclose(used.displacement["x"], ref.displacement["x"], rtol=0,
                               atol=1e-14 * np.abs(ref.displacement["x"]).max())
    assert np.abs(used.displacement_relative["x"]
                  - solved.displacement_relative["x"]).max() > 0.01 * np.abs(
                      solved.displacement_relative["x"]).max()
    # a basis solved by number (one mode, complete to 10 Hz) does not reach the cut-off
    one = solve_eigenproblem(K, M, n_modes=1)
    with pytest.raises(RingsuiteError, match="complete only up to 10 Hz"):
        run_base_excitation(M, K, r, out, SWEEP, basis=one, **kw)
    with pytest.raises(RingsuiteError, match="one shape of 2 DOFs"):
        run_base_excitation(M[:2, :2], K[:2, :2], r[:2], {"x": np.eye(2)[0]}, SWEEP,
                            basis=full, **kw)


def test_reduced_problem_stacks_the_output_rows_in_order():
    rows = {"a": np.eye(3)[:1], "b": np.eye(3)[1:]}
    p = ReducedProblem(directions=("base",), influence={"base": np.ones(3)},
                       loads={"base": np.ones(3)}, excitations={"base": SWEEP}, rows=rows,
                       period=1e-3, initial="relative_rest", drift_tol=1e-9)
    np.testing.assert_array_equal(p.output_rows, np.eye(3))



def test_progress_names_each_phase_from_zero_to_one():
    """One hook for the whole solve: the eigen solve, the kept modes' propagation, the
    truncation check's full eigen solve and propagation, each told 0 first and 1 last,
    monotone in between; the result is the one computed without a hook."""
    Mf, Kf = spring_chain(6)
    M, K = Mf[1:, 1:], Kf[1:, 1:]
    tip = np.zeros(6)
    tip[-1] = 1.0
    calls = []
    kw = dict(duration=0.05, cutoff_hz=1000.0, truncation_window=0.01)
    res = run_base_excitation(M, K, np.ones(6), {"tip": tip}, SWEEP,
                              progress=lambda phase, f: calls.append((phase, f)), **kw)
    phases = list(dict.fromkeys(p for p, _ in calls))
    assert [p.split(" (")[0].split(",")[0] for p in phases] == [
        "eigen solve", f"integrating {res.truncation.n_modes_kept} modes",
        "truncation check: eigen solve of the full model",
        "truncation check: integrating all 6 modes"]
    for phase in phases:
        f = [x for p, x in calls if p == phase]
        assert f[0] == 0.0 and f[-1] == 1.0 and np.all(np.diff(f) >= 0)
    quiet = run_base_excitation(M, K, np.ones(6), {"tip": tip}, SWEEP, **kw)
    assert np.array_equal(res.displacement["tip"], quiet.displacement["tip"])
    assert res.truncation.relative_error == quiet.truncation.relative_error
