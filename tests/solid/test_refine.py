"""Error estimates of the refinement ladder: exact on geometric sequences, bounds on the ring."""

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import mesh_level
from ringsuite.solid.refine import (
    RATIO_MAX,
    RATIO_MIN,
    Rung,
    converged_modes,
    estimate_errors,
    next_rung_seconds,
)

B, H, R, GAP = 3.244e-3, 1.067e-3, 42.878e-3, 11.92e-3


@pytest.mark.parametrize("rho", [0.25, 0.5, 0.8])
def test_three_rung_estimate_is_exact_on_a_geometric_sequence(rho):
    exact = np.array([80.0, 170.0])
    c = np.array([3.0, -1.0])  # from above and from below
    f = [exact + c * rho**n for n in range(4)]
    est = estimate_errors(f)
    np.testing.assert_allclose(est, np.abs(c) * rho**3, rtol=1e-9)
    # two rungs: the last difference, an upper bound for rho <= 1/2
    two = estimate_errors(f[-2:])
    np.testing.assert_allclose(two, np.abs(c) * rho**2 * (1 - rho), rtol=1e-9)


def test_ratio_is_clipped_and_input_checked():
    f = [np.array([10.0]), np.array([9.0]), np.array([8.999])]  # ratio 1e-3 -> RATIO_MIN
    assert estimate_errors(f)[0] == pytest.approx(1e-3 * RATIO_MIN / (1 - RATIO_MIN))
    f = [np.array([10.0]), np.array([9.0]), np.array([8.0])]  # ratio 1 -> RATIO_MAX
    assert estimate_errors(f)[0] == pytest.approx(RATIO_MAX / (1 - RATIO_MAX))
    with pytest.raises(RingsuiteError, match="two meshes"):
        estimate_errors([np.array([1.0])])


@pytest.fixture(scope="module")
def ladder():
    """Rungs 0-2 with an estimate, and rung 4 as the reference (closer than 2e-5)."""
    conv = converged_modes(
        Ring.from_section(Section.rectangle(B, H), R, GAP), n_modes=4, mesh="medium"
    )
    ref = converged_modes(
        Ring.from_section(Section.rectangle(B, H), R, GAP), n_modes=4, mesh=mesh_level(4)
    )
    return conv, ref


def test_ladder_converges_from_above_and_estimate_bounds_the_error(ladder):
    conv, ref = ladder
    f = np.array([r.frequencies_hz[:4] for r in conv.rungs + ref.rungs[-1:]])
    # nested spaces: every frequency falls rung by rung (min-max principle)
    assert np.all(np.diff(f, axis=0) < 0)
    true = conv.frequencies_hz - ref.frequencies_hz
    assert np.all(true > 0)
    # the estimate is not below the true error, nor more than 20 times above it
    assert np.all(conv.error_estimate_hz >= true)
    assert np.all(conv.error_estimate_hz <= 20 * true + 1e-6 * conv.frequencies_hz)
    js = conv.to_dict()
    assert set(js) == set(conv.result.to_dict()) | {"error_estimate"}
    assert len(js["error_estimate"]["rungs"]) == 3
    assert js["error_estimate"]["error_estimate_hz"][0] == pytest.approx(conv.error_estimate_hz[0])
    assert len(js["error_estimate"]["relative_error_estimate"]) == len(js["modes"])


def test_tolerance_climbs_the_ladder_until_met():
    said = []
    conv = converged_modes(
        Ring.from_section(Section.rectangle(B, H), R, GAP), n_modes=3, mesh="coarse", tol=2e-3,
        progress=said.append,
    )
    assert conv.converged and conv.stop_reason == "tolerance met"
    assert np.all(conv.relative_error_estimate < 2e-3)
    assert len(conv.rungs) >= 3
    # it stops at the first rung whose estimate meets the tolerance: the one below did not
    below = estimate_errors([r.frequencies_hz for r in conv.rungs[:-1]])[:3]
    assert np.any(below > 2e-3 * conv.rungs[-2].frequencies_hz[:3])
    # the ladder's cost as it goes: one line per rung, its DOF, time and worst estimate
    cost = [m for m in said if m.startswith("ladder: ")]
    assert len(cost) == len(conv.rungs)
    for line, rung in zip(cost, conv.rungs, strict=True):
        assert f" {rung.n_dof} DOF {rung.seconds:.1f} s, CPU {rung.cpu_seconds:.1f} s" in line
        assert 0 < rung.cpu_seconds
    cpu = sum(r.cpu_seconds for r in conv.rungs)
    assert f"CPU {cpu:.1f} s)" in cost[-1]
    assert "no estimate yet" in cost[0]
    # before each rung the climb adds, its DOF and the estimated time (issue 20: an ETA)
    eta = [m for m in said if m.startswith("next rung: ")]
    assert eta and all(" DOF, ETA " in m and m.split()[2].isdigit() for m in eta)
    worst = float(conv.relative_error_estimate.max())
    assert f"worst estimate {worst:.2g} (tol 0.002)" in cost[-1]
    capped = converged_modes(
        Ring.from_section(Section.rectangle(B, H), R, GAP),
        n_modes=3,
        mesh="coarse",
        tol=1e-9,
        max_dof=3000,
    )
    assert not capped.converged and capped.stop_reason == "max_dof"
    assert max(r.n_dof for r in capped.rungs) <= 3000


def test_closed_rungs_are_matched_by_kind_and_rank():
    """A coarse rung that sorts an out-of-plane pair above the in-plane pair of the same
    order meets the fine rung pair to pair (kind and rank), not index to index."""
    from ringsuite.solid.refine import Rung, matched_frequencies

    ip, op = "in-plane", "out-of-plane"
    coarse = Rung(None, 1, 0.0, np.array([10.0, 10.0, 21.0, 21.0, 22.0, 22.0]),
                  (op, op, ip, ip, op, op))
    fine = Rung(None, 2, 0.0, np.array([9.9, 9.9, 20.5, 20.5, 20.8, 20.8]),
                (op, op, op, op, ip, ip))
    by_index, by_kind = (matched_frequencies([coarse, fine], k) for k in (False, True))
    np.testing.assert_array_equal(by_index[0], coarse.frequencies_hz)
    np.testing.assert_array_equal(by_kind[0], [10.0, 10.0, 22.0, 22.0, 21.0, 21.0])
    np.testing.assert_array_equal(by_kind[1], fine.frequencies_hz)
    # without kinds (or too few of one kind) the index stands
    bare = Rung(None, 1, 0.0, coarse.frequencies_hz)
    np.testing.assert_array_equal(matched_frequencies([bare, fine], True)[0],
                                  coarse.frequencies_hz)


def test_next_rung_time_scales_with_the_measured_power_of_dof():
    def rung(n_dof, seconds):
        return Rung(spec=None, n_dof=n_dof, seconds=seconds, frequencies_hz=np.zeros(1))

    assert next_rung_seconds([], 1000) is None
    # one rung: DOF^1.5; two: the slope between them (1 s -> 8 s over 2x DOF: p = 3)
    assert next_rung_seconds([rung(100, 2.0)], 400) == pytest.approx(2.0 * 4**1.5)
    assert next_rung_seconds([rung(100, 1.0), rung(200, 8.0)], 400) == pytest.approx(64.0)
    # p clipped to [1, 3]: a nearly flat time (start-up dominated) still grows linearly
    assert next_rung_seconds([rung(100, 1.0), rung(200, 1.01)], 400) == pytest.approx(2.02)


# --- per-direction estimates and the `directions` ladder (issue 24) -------------------

F_EXACT = np.array([80.0, 170.0, 240.0])
S_AMP, S_RHO = np.array([5.0, 0.5, 3.0]), 0.3  # section error S(q) = s rho_s^q
A_AMP, A_RHO = np.array([2.0, 40.0, 9.0]), 0.4  # arc error A(p) = a rho_a^p


def _additive(q, p):
    """Frequencies whose error is exactly S(q) + A(p), both geometric (ratios in
    [RATIO_MIN, RATIO_MAX], where the estimate is exact)."""
    return F_EXACT + S_AMP * S_RHO**q + A_AMP * A_RHO**p


def test_direction_estimates_are_exact_on_additive_geometric_errors():
    from ringsuite.solid.refine import direction_estimates

    # arc line at q = 2; section line at p = 5, not the p estimated: additivity carries it
    table = {(2, p): _additive(2, p) for p in range(2, 8)}
    table.update({(q, 5): _additive(q, 5) for q in (3, 4)})
    e_s, e_a = direction_estimates(table, 4, 7, 2)
    np.testing.assert_allclose(e_s, S_AMP * S_RHO**4, rtol=1e-9)
    np.testing.assert_allclose(e_a, A_AMP * A_RHO**7, rtol=1e-9)
    np.testing.assert_allclose(e_s + e_a, _additive(4, 7) - F_EXACT, rtol=1e-9)
    # two meshes on a line: the last step (an upper bound for ratios <= 1/2)
    e_s3, _ = direction_estimates(table, 3, 7, 2)
    np.testing.assert_allclose(e_s3, S_AMP * (S_RHO**2 - S_RHO**3), rtol=1e-9)
    assert np.all(e_s3 >= S_AMP * S_RHO**3)
    # a line with one mesh measures nothing
    e_s, e_a = direction_estimates({(2, 2): _additive(2, 2)}, 2, 2, 2)
    assert np.all(np.isinf(e_s)) and np.all(np.isinf(e_a))


def test_directions_ladder_stops_at_the_first_mesh_whose_summed_estimate_meets_tol(
        monkeypatch):
    """On additive geometric errors (a stand-in solver: the closed form above) the ladder
    refines the arc at the lowest section order until its estimate meets the tolerance,
    then the section at that arc order, and stops at the first (q, p) whose summed
    estimate meets it: the answer and the meshes solved follow from the closed form of
    the estimates (a line's last step with two meshes, its exact tail with three)."""
    import types

    import ringsuite.solid.ladder as ladder
    import ringsuite.solid.refine as refine

    def fake(ring, bc, n, *, mesh, progress=None, **kw):
        f = _additive(mesh.section_order, mesh.arc_order)
        return types.SimpleNamespace(n_dof=100 * mesh.section_order * mesh.arc_order,
                                     frequencies_hz=f, kinds=(), n_modes=1)

    def dof(ring, spec, bc, **kw):
        return 100 * spec.section_order * spec.arc_order

    monkeypatch.setattr(ladder, "solid_modes", fake)   # the ladder solves and counts,
    monkeypatch.setattr(ladder, "mesh_dof", dof)
    monkeypatch.setattr(refine, "mesh_dof", dof)       # converged_modes checks the first
    ring = Ring.from_section(Section.rectangle(B, H), R, GAP)
    tol = 2e-3
    conv = converged_modes(ring, n_modes=3, tol=tol, ladder="directions")
    solved = [(r.spec.section_order, r.spec.arc_order) for r in conv.rungs]

    def est(amp, rho, n):  # the estimate of the n-th mesh of a line starting at 2
        return amp * (rho**(n - 1) - rho**n if n == 3 else rho**n)

    p_end = next(p for p in range(3, 11) if np.max(est(A_AMP, A_RHO, p) / F_EXACT) <= tol)
    assert solved[:p_end - 1] == [(2, p) for p in range(2, p_end + 1)]
    q_end = next(q for q in range(3, 9)
                 if np.max((est(S_AMP, S_RHO, q) + est(A_AMP, A_RHO, p_end)) / F_EXACT) <= tol)
    assert q_end >= 4 and p_end >= 4  # (where the estimate is the exact error)
    assert solved[p_end - 1:] == [(q, p_end) for q in range(3, q_end + 1)]
    assert conv.converged and conv.stop_reason == "tolerance met"
    true = _additive(q_end, p_end) - F_EXACT
    np.testing.assert_allclose(conv.frequencies_hz, _additive(q_end, p_end))
    np.testing.assert_allclose(conv.error_estimate_hz, true, rtol=1e-9)  # exact here
    assert conv.estimate_dict()["method"] == "section + arc steps"
    capped = converged_modes(ring, n_modes=3, tol=tol, ladder="directions", max_dof=1500)
    assert capped.stop_reason == "max_dof" and not capped.converged
    with pytest.raises(RingsuiteError, match="ladder must be one of"):
        converged_modes(ring, tol=tol, ladder="diagonal")
    with pytest.raises(RingsuiteError, match="give tol"):
        converged_modes(ring, ladder="directions")
