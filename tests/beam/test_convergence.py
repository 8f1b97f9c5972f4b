"""beam.convergence: the observed order is fitted on the resolved, asymptotic sizes only."""

import numpy as np

from ringsuite.beam.convergence import convergence_table
from ringsuite.ring import BeamSection, Ring

RING = Ring(BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12),
            radius=44.5e-3, gap=10e-3)


def test_the_order_stops_where_the_error_reaches_the_round_off_floor():
    """Quintic Hermite elements converge as h⁸ to h¹⁰ in frequency until the eigen solver's
    floor (~1e-7 against the 20-element reference); past it the 'error' is round-off, which
    grows with n (24 elements read 1.4e-6, above the fit's 1e-6 window) and pulled the
    fitted order to 2.7 (the beam bench's order > 6 failed). The order over the resolved
    sizes lies above 6; the sizes past the floor are not in it."""
    t = convergence_table(RING, "clamped-free", "paper", "hermite5", (3, 4, 6, 8, 12, 16, 24),
                          n_modes=6, repeat=1)
    worst = t.errors.max(axis=1)
    first_floor = int(np.flatnonzero(worst <= 1e-6)[0])
    assert first_floor < len(worst) - 1                    # sizes beyond the floor exist
    assert t.order > 6.0, t.order
