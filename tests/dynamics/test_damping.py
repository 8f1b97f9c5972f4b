"""Modal damping specification: ratios per mode, text form, Rayleigh, validation."""

import numpy as np
import pytest

from ringsuite.dynamics.damping import ModalDamping
from ringsuite.errors import RingsuiteError

F = np.array([24.5, 42.1, 76.2, 96.4])


def test_uniform_and_per_mode_ratios():
    np.testing.assert_array_equal(ModalDamping.uniform(0.01).ratios_for(F), [0.01] * 4)
    np.testing.assert_array_equal(ModalDamping.per_mode([1e-3, 2e-3, 3e-3, 4e-3]).ratios_for(F),
                                  [1e-3, 2e-3, 3e-3, 4e-3])
    np.testing.assert_array_equal(ModalDamping.per_mode([1e-3], rest=5e-3).ratios_for(F),
                                  [1e-3, 5e-3, 5e-3, 5e-3])
    assert ModalDamping().is_undamped and not ModalDamping.uniform(0.01).is_undamped
    np.testing.assert_array_equal(ModalDamping().ratios_for(F), np.zeros(4))


def test_rayleigh_ratios_follow_alpha_over_2w_plus_beta_w_over_2():
    d = ModalDamping.rayleigh(2.0, 1e-5)
    w = 2 * np.pi * F
    np.testing.assert_allclose(d.ratios_for(F), 2.0 / (2 * w) + 1e-5 * w / 2, rtol=1e-15)


def test_rayleigh_through_two_points_reproduces_them():
    d = ModalDamping.rayleigh_through(24.5, 0.004, 96.4, 0.01)
    np.testing.assert_allclose(d.ratios_for([24.5, 96.4]), [0.004, 0.01], rtol=1e-12)
    # minimum of α/2ω + βω/2 lies at ω* = sqrt(α/β) with ζ* = sqrt(αβ)
    w_star = np.sqrt(d.alpha / d.beta)
    assert d.ratios_for([w_star / (2 * np.pi)])[0] == pytest.approx(np.sqrt(d.alpha * d.beta))
    with pytest.raises(RingsuiteError, match="no Rayleigh damping"):
        ModalDamping.rayleigh_through(10.0, 0.05, 20.0, 0.001)  # would need β < 0


@pytest.mark.parametrize("text, expect", [
    ("zeta=0.01", ModalDamping.uniform(0.01)),
    ("modes=0.004, 0.006,0.01", ModalDamping.per_mode([0.004, 0.006, 0.01])),
    ("modes=0.004,rest=0.02", ModalDamping.per_mode([0.004], rest=0.02)),
    ("rayleigh=1.5,2e-6", ModalDamping.rayleigh(1.5, 2e-6)),
    ("none", ModalDamping()),
])
def test_parse_and_round_trips(text, expect):
    d = ModalDamping.parse(text)
    assert d == expect
    assert ModalDamping.parse(d.describe()) == d
    assert ModalDamping.from_dict(d.to_dict()) == d


@pytest.mark.parametrize("text, match", [
    ("zeta=-0.1", r"\[0, 1\)"),
    ("zeta=1.2", r"\[0, 1\)"),
    ("zeta=abc", "not a number"),
    ("zeta=0.1,0.2", "one ratio"),
    ("rayleigh=1", "ALPHA,BETA"),
    ("rayleigh=-1,0", ">= 0"),
    ("viscous=3", "unknown damping"),
    ("0.01", "zeta=Z"),
])
def test_parse_errors_name_the_problem(text, match):
    with pytest.raises(RingsuiteError, match=match):
        ModalDamping.parse(text)


def test_too_few_mode_ratios_and_overdamping_are_reported():
    with pytest.raises(RingsuiteError, match=r"2 modal ratio.*4 mode"):
        ModalDamping.per_mode([0.01, 0.02]).ratios_for(F)
    with pytest.raises(RingsuiteError, match=r"over-damped.*24\.5"):
        ModalDamping.rayleigh(400.0, 0.0).ratios_for(F)  # ζ = 400/(2·2π·24.5) > 1
    with pytest.raises(RingsuiteError, match="unknown damping kind"):
        ModalDamping("hysteretic")
    with pytest.raises(RingsuiteError, match="rayleigh' only"):
        ModalDamping("ratio", (0.01,), alpha=1.0)


def test_more_ratios_than_modes_is_refused():
    """Ratios past the last mode below the cut-off were dropped without a word (a sweep
    given 10 with 7 modes exited 0)."""
    with pytest.raises(RingsuiteError, match=r"5 modal ratios but the model has only 4 .*the "
                                             "last 1 would not be used"):
        ModalDamping.per_mode([1e-3] * 5).ratios_for(F)
    np.testing.assert_array_equal(ModalDamping.per_mode([1e-3] * 4, rest=5e-3).ratios_for(F),
                                  [1e-3] * 4)    # the rest is for a larger model's modes
