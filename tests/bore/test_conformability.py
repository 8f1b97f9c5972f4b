"""Conformability on the unilateral problem (ringsuite.bore.conformability, docs/bore.md).

References that do not come from the search under test: the closed ring's whole-contact
branch (linear in the amplitude, :func:`ringsuite.bore.install.conformability`), Dunaevsky's
closed form A_n = q₀ R⁴ / (E I (n² − 1)²), and the tip region's scaling derived in
docs/bore.md (a free tip cannot carry the moment the bore asks for: light at any amplitude,
its gap growing like a²).
"""

import math

import numpy as np
import pytest

from ringsuite.bore.bore import Bore
from ringsuite.bore.conformability import (
    conformability_chart,
    conformability_limit,
    dunaevsky,
    preload,
)
from ringsuite.bore.install import Installation, conformability
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, library_section

D = 89e-3
MAT = Material()


@pytest.fixture(scope="module")
def split():
    ring = Ring.from_section(library_section("paper_table3"), 44.5e-3, 11.9e-3,
                             material=MAT).with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D, shear=False)
    return inst, preload(inst, Bore(D))


@pytest.mark.parametrize("order", [2, 9])
def test_closed_ring_search_meets_the_whole_contact_branch(order):
    """On a closed ring the search on the unilateral problem and the linear branch agree
    (measured −0.4 % … −0.2 % for n = 2 … 12)."""
    a, h = 3.244e-3, 1.067e-3
    ring = Ring.from_section(Section.rectangle(a, h), D / 2 - a / 2, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False)
    bore = Bore(D, gas_pressure=1e5)
    c = conformability_limit(inst, bore, order)
    assert c.amplitude == pytest.approx(conformability(inst, bore, order), rel=1e-2)
    assert c.tip_arc == 0.0 and c.solves < 20


def test_split_ring_tips_lift_at_any_amplitude_with_a_gap_like_a_squared(split):
    inst, q0 = split
    A2 = dunaevsky(inst, q0, 2)
    gaps = []
    for f in (0.02, 0.04, 0.08):
        r = inst.solve(Bore(D, ((2, f * A2, 0.0),)), warm=False)
        tip = [g for a, b, g in r.light_gaps if a <= r.angle[0] + 0.1]
        assert tip, f
        gaps.append(max(tip))
    assert gaps[1] / gaps[0] == pytest.approx(4.0, rel=0.1)
    assert gaps[2] / gaps[1] == pytest.approx(4.0, rel=0.1)
    # the whole-contact branch asks the tip for a force it cannot give: (nearly) nothing
    assert conformability(inst, Bore(D), 2) < 1e-2 * A2


@pytest.mark.parametrize("phase_halfwaves", [0, 1])
def test_split_ring_away_from_the_tips_conforms_like_the_closed_ring(split, phase_halfwaves):
    """Order 4: within 6 % of Dunaevsky's (the thick closed ring is +3.6 % here), and the
    tips show light at that amplitude."""
    inst, q0 = split
    c = conformability_limit(inst, Bore(D), 4, phase_halfwaves * math.pi / 4, q0=q0)
    assert c.amplitude / c.dunaevsky == pytest.approx(1.0, abs=0.06)
    assert c.tip_arc > 0.0 and c.tip_gap > 0.0


def test_conformability_orders_outside_2_to_12_are_refused(split):
    inst, q0 = split
    with pytest.raises(RingsuiteError, match="order 1"):
        conformability_limit(inst, Bore(D), 1, q0=q0)
    with pytest.raises(RingsuiteError, match="already carries order 3"):
        conformability_limit(inst, Bore(D, ((3, 1e-6, 0.0),)), 3, q0=q0)


def test_chart_states_bracket_the_limit(split):
    """The chart's states (each from full contact) agree with the search: no light away
    from the tips just below its limit, light just above, the tips lit at both, and the
    least load away from the tips falling with the amplitude."""
    inst, q0 = split
    c = conformability_limit(inst, Bore(D), 6, q0=q0)
    rows = conformability_chart(inst, Bore(D), 6, c.amplitude * np.array([0.5, 0.99, 1.01]),
                                q0=q0)
    assert rows[:, 0].tolist() == [0.0, 0.0, 1.0]
    assert rows[0, 1] > rows[1, 1] > 0.0
    assert (rows[:, 2] > 0.0).all() and (rows[:, 3] > 0.0).all()
    assert rows[1, 3] == pytest.approx(c.tip_gap, rel=0.05)


def test_a_limit_not_found_is_a_lower_bound_solved_without_light():
    """The circular paper ring (light near its tips already) with an order-2 trough at the
    gap: the search extrapolates its limit past 8 A_n and stops. It printed "no limit"; it
    knows only that the largest amplitude solved shows no light away from the tips
    (``searched_to``): solved again, and again at the first amplitude that was not, the
    chart says so."""
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                             radius_is="outer", material=MAT)
    inst = Installation(ring, D)
    c = conformability_limit(inst, Bore(D), 2, math.pi / 2)
    assert math.isinf(c.amplitude) and 0 < c.searched_to <= 8 * c.dunaevsky
    rows = conformability_chart(inst, Bore(D), 2, np.array([c.searched_to]), phase=math.pi / 2)
    assert rows[0, 0] == 0.0                  # no light away from the tips there
    found = conformability_limit(inst, Bore(D), 2, 0.0)
    assert math.isfinite(found.amplitude) and found.searched_to == found.amplitude
