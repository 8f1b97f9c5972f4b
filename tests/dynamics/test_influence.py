"""Influence vector of a clamp translation: rigid-body check and its errors."""

import numpy as np
import pytest

from ringsuite.dynamics.influence import influence_vector
from ringsuite.errors import RingsuiteError
from tests.synthetic_models import spring_chain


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
