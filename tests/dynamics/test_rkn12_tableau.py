"""Order conditions of the packaged RKN12(10)17M tableau, in exact rational arithmetic."""

from fractions import Fraction

import numpy as np
import pytest

from ringsuite.dynamics.rkn12_tableau import N_STAGES, rkn12_rationals, rkn12_tableau

R = rkn12_rationals()
TINY = Fraction(1, 10**50)  # rows 14-17 of a are ~53-digit rational approximations


def _dot(w, v):
    return sum((wi * vi for wi, vi in zip(w, v, strict=True)), Fraction(0))


def _a_times(vec):
    return [sum((aij * vec[j] for j, aij in enumerate(row)), Fraction(0)) for row in R.a]


def test_shapes_and_lower_triangular():
    t = rkn12_tableau()
    assert t.stages == N_STAGES == 17
    assert t.a.shape == (17, 17)
    assert np.all(np.triu(t.a) == 0.0)
    assert [len(row) for row in R.a] == list(range(17))
    assert not t.a.flags.writeable


def test_floats_are_the_rationals_rounded():
    t = rkn12_tableau()
    for name in ("c", "b", "bp", "bhat", "bphat"):
        np.testing.assert_array_equal(getattr(t, name), [float(v) for v in getattr(R, name)])
    for i, row in enumerate(R.a):
        np.testing.assert_allclose(t.a[i, :i], [float(v) for v in row], rtol=2e-16, atol=0)


def test_row_sums():
    for i, row in enumerate(R.a):
        residual = sum(row, Fraction(0)) - R.c[i] ** 2 / 2
        if i < 13:
            assert residual == 0, i  # exact
        else:
            assert abs(residual) < TINY, i


def test_weight_sums_and_b_from_bp():
    assert sum(R.b) == Fraction(1, 2) and sum(R.bhat) == Fraction(1, 2)
    assert sum(R.bp) == 1 and sum(R.bphat) == 1
    for b, bp, c in zip(R.b, R.bp, R.c, strict=True):
        assert b == bp * (1 - c)
    for b, bp, c in zip(R.bhat, R.bphat, R.c, strict=True):
        assert b == bp * (1 - c)


@pytest.mark.parametrize("k", range(12))
def test_velocity_quadrature_order12(k):
    assert _dot(R.bp, [c**k for c in R.c]) == Fraction(1, k + 1)


@pytest.mark.parametrize("k", range(11))
def test_position_quadrature_order12(k):
    assert _dot(R.b, [c**k for c in R.c]) == Fraction(1, (k + 1) * (k + 2))


def test_quadrature_is_not_order13():
    # the conditions must fail one order higher, or the tests above prove nothing
    assert _dot(R.bp, [c**12 for c in R.c]) != Fraction(1, 13)


@pytest.mark.parametrize("k", range(10))
def test_velocity_tree_bp_a_ck(k):
    # sum_i bp_i sum_j a_ij c_j^k = 1/((k+1)(k+2)(k+3)), trees of order k+3 <= 12
    value = _dot(R.bp, _a_times([c**k for c in R.c]))
    assert abs(value - Fraction(1, (k + 1) * (k + 2) * (k + 3))) < TINY


@pytest.mark.parametrize("k", range(10))
def test_embedded_order10_quadrature(k):
    assert _dot(R.bphat, [c**k for c in R.c]) == Fraction(1, k + 1)
    if k <= 8:
        assert _dot(R.bhat, [c**k for c in R.c]) == Fraction(1, (k + 1) * (k + 2))
    assert _dot(R.bphat, [c**10 for c in R.c]) != Fraction(1, 11)


def test_stage_order_conditions():
    # sum_j a_ij c_j = c_i^3/6 for the stages that feed the high-order weights
    ac = _a_times(list(R.c))
    for i in range(2, 17):
        assert abs(ac[i] - R.c[i] ** 3 / 6) < TINY, i
