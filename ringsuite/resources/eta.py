"""The estimate of the remaining time of a step from the steps done: the one scaling law
behind the ETAs the progress lines print (the solid's ladder, ``fea --tol``; the section's
J meshes, ``section --rtol``).

A step of size n (DOF, mesh nodes) is taken to cost the last step's time scaled by
(n / its size)^p, p the log-log slope of the last two steps, clipped to [1, 3] (a sparse
factorisation of a 2D or 3D mesh lies between), or ``p_default`` after a single step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

#: The exponents a fitted slope is clipped to.
P_RANGE = (1.0, 3.0)


def scaled_seconds(done: Sequence[tuple[float, float]], size: float,
                   p_default: float = 1.5) -> float | None:
    """The estimated time [s] of a step of ``size`` from the ``done`` steps, each
    ``(size, seconds)`` in order; None when none is done.

    Parameters
    ----------
    done : sequence of (float, float)
        The steps so far: their size (DOF, nodes) and wall time [s].
    size : float
        The next step's size.
    p_default : float
        The exponent with a single step (or two of one size).
    """
    if not done:
        return None
    n_last, s_last = done[-1]
    p = p_default
    if len(done) > 1:
        n_prev, s_prev = done[-2]
        if n_prev != n_last and s_prev > 0 and s_last > 0:
            p = math.log(s_last / s_prev) / math.log(n_last / n_prev)
            p = min(max(p, P_RANGE[0]), P_RANGE[1])
    return s_last * (size / n_last) ** p
