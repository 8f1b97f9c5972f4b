"""The reproducibility room: the fixed signs and the ``RINGSUITE_PERTURB`` hook
(docs/reproducibility.md). What the hook shows about the report: tests/report/
test_perturbation.py and test_figure_determinism.py."""

import hashlib

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.reproducibility import fixed_signs, perturb

EPS = "1e-12"


def test_fixed_signs_are_the_bits_of_sha256_in_counter_mode():
    """Against the definition, bit by bit in plain Python: block k is SHA-256 of
    ``key#k``, each byte read most significant bit first, 1 -> +1, 0 -> -1 (300 signs:
    three blocks, the last one cut)."""
    digest = b"".join(hashlib.sha256(f"modes#{k}".encode()).digest() for k in range(2))
    digest += hashlib.sha256(b"modes#2").digest()
    bits = [(byte >> (7 - i)) & 1 for byte in digest for i in range(8)][:300]
    np.testing.assert_array_equal(fixed_signs("modes", 300), [2.0 * b - 1.0 for b in bits])


def test_signs_are_fixed_and_amplitude_is_checked(monkeypatch):
    monkeypatch.setenv(perturb.ENV, EPS)
    x = np.linspace(1.0, 2.0, 64)
    a, b = perturb.perturb_array(x, "k"), perturb.perturb_array(x, "k")
    np.testing.assert_array_equal(a, b)                     # a fixed pattern
    s = np.round((a / x - 1.0) / 1e-12)
    assert set(s) == {-1.0, 1.0} and 16 < np.sum(s > 0) < 48   # both signs, mixed
    assert not np.array_equal(perturb.perturb_array(x, "other"), a)
    p = perturb.perturb_params({"R": 0.0445, "n": 6, "peaks": [27.3, 42.3], "bc": "x"})
    assert p["n"] == 6 and p["bc"] == "x" and p["R"] != 0.0445
    assert abs(p["peaks"][1] / 42.3 - 1.0) == pytest.approx(1e-12, rel=1e-3)
    monkeypatch.setenv(perturb.ENV, "lots")
    with pytest.raises(RingsuiteError, match="RINGSUITE_PERTURB"):
        perturb.amplitude()
    monkeypatch.delenv(perturb.ENV)
    assert perturb.perturb_array(x, "k") is x


