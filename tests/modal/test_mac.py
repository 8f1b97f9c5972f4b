"""Modal assurance criterion: invariants of its definition."""

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.modal.mac import mac


def test_scale_invariant_symmetric_and_bounded():
    a = np.random.default_rng(2).normal(size=(3, 4, 10))
    np.testing.assert_allclose(np.diag(mac(a, -2.5 * a)), 1.0, rtol=1e-14)
    m = mac(a, a[::-1])
    np.testing.assert_allclose(m, mac(a[::-1], a).T, rtol=1e-14)
    assert np.all((m >= 0) & (m <= 1 + 1e-14))


def test_orthogonal_shapes_and_the_angle_between_them():
    s = np.linspace(0, np.pi, 201)[:-1]
    a = np.stack([np.sin(s), np.cos(s)])
    m = mac(a, a)
    assert abs(m[0, 1]) < 1e-14
    # cos² of the angle between two vectors at 30°
    x, y = np.array([1.0, 0.0]), np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
    assert mac(x, y)[0, 0] == pytest.approx(0.75, rel=1e-14)


def test_a_1d_array_is_one_shape():
    """(Not n one-point shapes, whose MAC would be 1 whatever they are.)"""
    a, b = np.array([1.0, 0.0, 0.0]), np.array([1.0, 1.0, 0.0])
    m = mac(a, b)
    assert m.shape == (1, 1) and m[0, 0] == pytest.approx(0.5, rel=1e-14)


def test_bad_input():
    with pytest.raises(RingsuiteError, match="same points"):
        mac(np.ones((2, 5)), np.ones((2, 6)))
    with pytest.raises(RingsuiteError, match="zero shape"):
        mac(np.zeros(3), np.ones(3))
