import math

import numpy as np
import pytest

from ringsuite.beam.euler import bending_frequencies, beta_l_roots, length_for_frequency
from ringsuite.errors import RingsuiteError
from ringsuite.study.kinds.euler import PAPER_A, PAPER_JYY, run_euler_case

# Published roots (Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1).
FREE_FREE = [4.73004074, 7.85320462, 10.9956078, 14.1371655]
CLAMPED_FREE = [1.87510407, 4.69409113, 7.85475744, 10.9955407]
E, RHO = 180e9, 7850.0


def test_roots_match_published_values():
    # the published values carry 9 significant digits: agree to half the last digit
    np.testing.assert_allclose(beta_l_roots("free-free", 4), FREE_FREE, rtol=0, atol=5e-8)
    np.testing.assert_allclose(beta_l_roots("clamped-free", 4), CLAMPED_FREE, rtol=0, atol=5e-8)


def test_roots_satisfy_characteristic_equation_and_asymptote():
    x = beta_l_roots("free-free", 20)
    # cos x cosh x = ±1 written as cos x ∓ sech x = 0 (well conditioned)
    np.testing.assert_allclose(np.cos(x) - 1 / np.cosh(x), 0.0, atol=1e-14)
    y = beta_l_roots("clamped-free", 20)
    np.testing.assert_allclose(np.cos(y) + 1 / np.cosh(y), 0.0, atol=1e-14)
    # large-n asymptotes (n + 1/2)π and (n − 1/2)π
    assert abs(x[-1] - 20.5 * math.pi) < 1e-12
    assert abs(y[-1] - 19.5 * math.pi) < 1e-12


def test_frequency_formula_scales_as_one_over_length_squared():
    f1 = bending_frequencies(E, PAPER_JYY, RHO, PAPER_A, 0.2, "free-free", 2)
    f2 = bending_frequencies(E, PAPER_JYY, RHO, PAPER_A, 0.4, "free-free", 2)
    np.testing.assert_allclose(f1 / f2, 4.0, rtol=1e-14)
    c = math.sqrt(E * PAPER_JYY / (RHO * PAPER_A))
    np.testing.assert_allclose(f1, np.array(FREE_FREE[:2]) ** 2 / (2 * math.pi * 0.04) * c,
                               rtol=1e-8)


def test_paper_table4_euler_model_is_a_free_free_beam_of_0262_m():
    """Fit L to 77.2 Hz; mode 2 must then be the paper's 212.8 Hz (ratio is L-free)."""
    L = length_for_frequency(77.2, 1, E, PAPER_JYY, RHO, PAPER_A, "free-free")
    assert 0.2615 < L < 0.2630
    f = bending_frequencies(E, PAPER_JYY, RHO, PAPER_A, L, "free-free", 2)
    assert f[0] == pytest.approx(77.2, rel=1e-12)
    assert f[1] == pytest.approx(212.8, abs=0.05)   # the paper's value to its last digit
    assert f[1] / f[0] == pytest.approx((FREE_FREE[1] / FREE_FREE[0]) ** 2, rel=1e-8)


def test_case_function_outputs():
    r = run_euler_case({"E": E, "I": PAPER_JYY, "rho": RHO, "A": PAPER_A,
                        "f1_target": 77.2, "bc": "free-free", "n_modes": 3})
    assert r.attrs["fitted"].value is True
    assert r.attrs["L"].unit == "m"
    assert r.arrays["frequencies"].unit == "Hz"
    np.testing.assert_allclose(r.tables["modes"]["beta_L"], FREE_FREE[:3], rtol=0, atol=5e-8)


@pytest.mark.parametrize("call", [
    lambda: beta_l_roots("pinned-pinned", 2),
    lambda: beta_l_roots("free-free", 0),
    lambda: bending_frequencies(-1.0, 1e-13, 7850, 1e-6, 0.2, "free-free", 2),
    lambda: bending_frequencies(E, 1e-13, 7850, 1e-6, 0.0, "free-free", 2),
    lambda: length_for_frequency(-5.0, 1, E, 1e-13, 7850, 1e-6, "free-free"),
])
def test_bad_input_raises(call):
    with pytest.raises(RingsuiteError):
        call()
