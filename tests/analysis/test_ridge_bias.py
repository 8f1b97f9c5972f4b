"""The wavelet-ridge bias on damped sweep responses: sign, trend, and the unbiased LSCF."""

import numpy as np
import pytest

from ringsuite.analysis.ridge_bias import measure_bias, one_mode_sweep_record


def test_one_mode_record_lasts_until_the_sweep_ends():
    t, z, eta = one_mode_sweep_record(42.1, 0.01, 9.9, rate=500.0)
    assert t[-1] == pytest.approx(99.5 / 9.9, abs=2 / 500.0)
    assert z.shape == eta.shape == t.shape and np.abs(eta).max() > 0


@pytest.fixture(scope="module")
def paper_rate_24hz():
    return {z: measure_bias(24.5, z, 9.9) for z in (0.0, 0.002, 0.007, 0.015)}


def test_ridge_is_low_and_more_so_with_damping_at_the_papers_rate(paper_rate_24hz):
    """Transient regime (rate / (4π ζ² f_n²) ≫ 1): the analyse reading is below f_n, by more
    the more damped the mode; undamped it is within 0.1 %."""
    b = {z: r.wavelet for z, r in paper_rate_24hz.items()}
    assert abs(b[0.0]) < 1e-3
    assert b[0.002] < 0 and b[0.007] < b[0.002] and b[0.015] < b[0.007]
    assert b[0.015] < -3e-3  # a bias that matters against the paper's 0.2-0.5 % agreements


def test_modal_identification_has_no_such_bias(paper_rate_24hz):
    """(An undamped mode is no physical pole for the LSCF: Re λ = 0; left out.)"""
    for z, r in paper_rate_24hz.items():
        if z > 0:
            assert abs(r.lscf) < 1e-4
            assert abs(r.lscf_damping) < 1e-2


def test_faster_sweeps_bias_less_at_fixed_damping():
    b = [measure_bias(24.5, 0.01, rate).wavelet for rate in (5.0, 9.9, 20.0)]
    assert b[0] < b[1] < b[2] < 0


def test_quasi_steady_sweep_flips_the_bias_sign():
    """Slow sweep of a well-damped mode (rate / (4π ζ² f_n²) ≈ 0.3): the reading follows
    the steady-state response, weighted up by the f² of the base acceleration: above f_n."""
    assert measure_bias(76.2, 0.02, 2.5).wavelet > 0
