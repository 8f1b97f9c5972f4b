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


def test_degenerate_groups_by_relative_spread():
    from ringsuite.modal.mac import degenerate_groups

    f = np.array([10.0, 10.0 * (1 + 1e-9), 12.0, 15.0, 15.0, 15.0 * (1 + 1e-7), 20.0])
    groups = degenerate_groups(f)
    assert [g.tolist() for g in groups] == [[0, 1], [2], [3, 4, 5], [6]]
    assert [g.tolist() for g in degenerate_groups(f, rtol=1e-10)] == [
        [0], [1], [2], [3, 4], [5], [6]]
    assert degenerate_groups([]) == []


def test_subspace_mac_does_not_see_the_basis_of_a_pair():
    """cos nθ / sin nθ against the same pair rotated by an arbitrary angle: each member's
    MAC with one rotated member is cos² or sin² of the angle, with the pair's span 1."""
    from ringsuite.modal.mac import subspace_mac

    th = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    pair = np.stack([np.cos(2 * th), np.sin(2 * th)])
    a = 0.3
    rot = np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]]) @ pair
    other = np.cos(3 * th)[None]
    m = mac(pair, rot)
    np.testing.assert_allclose(m[0], [np.cos(a) ** 2, np.sin(a) ** 2], rtol=1e-12)
    sub = subspace_mac(pair, np.concatenate([rot, other]), [[0, 1], [2]])
    np.testing.assert_allclose(sub, [[1.0, 0.0], [1.0, 0.0]], atol=1e-12)
    # a group of one is the ordinary MAC
    np.testing.assert_allclose(subspace_mac(pair, rot, [[0], [1]]), m, rtol=1e-12)
    with pytest.raises(RingsuiteError, match="same points"):
        subspace_mac(pair, rot[:, :10], [[0, 1]])
