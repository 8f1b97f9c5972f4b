"""bore/plot: the twist picture turns the section the way the twist's sign says."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from ringsuite.bore.plot import twist_figure


def _result(phi: float):
    angle = np.radians(np.linspace(10.0, 350.0, 69))
    return SimpleNamespace(angle=angle, twist=np.full(angle.size, phi), twist_order="linear")


def test_a_positive_twist_turns_the_axial_top_outward():
    """φ right-handed about e_θ, (e_r, e_θ, e_z) right-handed: e_z turns toward e_r, so the
    top centre (0, h/2) of a 3 × 1 mm section (centroid at the origin) drawn turned by 10°
    lands at (h/2 sin 10°, h/2 cos 10°); the negative twist turns it inward."""
    w, h = 3e-3, 1e-3
    outline = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, 0.0], [w / 2, h / 2],
                        [0.0, h / 2], [-w / 2, h / 2]])
    for sign in (1.0, -1.0):
        fig = twist_figure(_result(sign * 2e-3), outline)
        ax_twist, ax_sec = fig.axes
        assert ax_twist.get_ylabel().startswith("twist φ [arcmin]")
        np.testing.assert_allclose(ax_twist.lines[0].get_ydata(),
                                   sign * math.degrees(2e-3) * 60, rtol=1e-12)
        turned = ax_sec.lines[1]
        y, z = turned.get_xdata()[4], turned.get_ydata()[4]     # the top centre
        a = math.radians(10.0) * sign
        assert (y, z) == (pytest.approx(0.5 * math.sin(a), abs=1e-12),
                          pytest.approx(0.5 * math.cos(a), abs=1e-12))
        assert "× " in turned.get_label() and "drawn ×" in ax_sec.get_title()
        assert ax_sec.get_xlabel() == "radial y [mm] (outward)"


def test_without_an_outline_one_panel():
    assert len(twist_figure(_result(-1e-3)).axes) == 1


def test_the_contact_line_is_drawn_on_the_turned_face():
    """The statics' contact line on the turned section: the running face's lower corner
    (w/2, −h/2) turned by the drawn 10° where the line is on the lower edge (φ < 0 turns
    it outward), the face's middle (w/2, 0) without a line."""
    w, h = 3e-3, 1e-3
    outline = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    a = -math.radians(10.0)
    for line, (cy, cz), where in ((-h / 2, (1.5, -0.5), "lower edge"), (None, (1.5, 0.0),
                                                                         "middle")):
        res = _result(-2e-3)
        if line is not None:
            res.contact_line_m = np.full(res.angle.size, line)
        mark = twist_figure(res, outline).axes[1].lines[2]
        assert mark.get_label() == f"contact line (face's {where})"
        assert (mark.get_xdata()[0], mark.get_ydata()[0]) == (
            pytest.approx(cy * math.cos(a) + cz * math.sin(a), abs=1e-12),
            pytest.approx(-cy * math.sin(a) + cz * math.cos(a), abs=1e-12))


def test_a_round_off_twist_is_drawn_as_none():
    """A mirror-symmetric section's twist in its bore is round-off (paper_table3: 9.6e-10
    arcmin, 2.8e-13 rad): it was drawn as a 10° turn (× 6.25e+11) on an axis labelled in
    units of 1e-9. Below TWIST_FLOOR_ARCMIN the title says there is none, the axis spans
    at least ± the floor and the section is drawn as it is; 6.9 arcmin is still turned."""
    from ringsuite.bore.plot import TWIST_FLOOR_ARCMIN

    w, h = 3e-3, 1e-3
    outline = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    res = _result(2.8e-13)
    res.twist = res.twist * np.cos(res.angle)
    ax_twist, ax_sec = twist_figure(res, outline).axes
    assert ax_twist.get_title().startswith("no static twist: |φ| ≤ 9.6e-10 arcmin, below")
    lo, hi = ax_twist.get_ylim()
    assert lo <= -TWIST_FLOOR_ARCMIN and hi >= TWIST_FLOOR_ARCMIN
    free, drawn = ax_sec.lines[0].get_xydata(), ax_sec.lines[1].get_xydata()
    np.testing.assert_array_equal(free, drawn)
    assert "not turned" in ax_sec.get_title() and "drawn ×" not in ax_sec.get_title()
    assert ax_sec.lines[1].get_label() == "not turned (no twist)"
    ax_twist, ax_sec = twist_figure(_result(2e-3), outline).axes
    assert ax_twist.get_title().startswith("static twist 6.88")
    assert "drawn × 87.3" in ax_sec.get_title()
