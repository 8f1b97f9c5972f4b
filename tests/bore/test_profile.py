"""A measured bore profile file fitted to its Fourier orders (ringsuite.bore.profile).

The expected amplitudes and phases are the ones the synthetic profile is made from."""

import math

import numpy as np
import pytest

from ringsuite.bore.bore import Bore
from ringsuite.bore.profile import read_bore_profile
from ringsuite.errors import RingsuiteError

D = 89e-3
#: (order, amplitude [m], phase [rad]): every order 0..12, order 0 negative
KNOWN = ((0, -3e-6, 0.0), (1, 1.5e-6, 0.3), (2, 8e-6, 0.2), (3, 2e-6, -0.4), (4, 3e-6, 0.1),
         *((n, 0.1e-6 * n, 0.05 * n) for n in range(5, 13)))


def _write(path, deg, values, header):
    path.write_text(header + "".join(f"{a:.12f}, {v:.15g}\n" for a, v in zip(deg, values,
                                                                              strict=True)))
    return path


def _angles(seed=1):
    """Uneven angles, at most 12 deg apart (the 15 deg limit), from 0.7 deg."""
    rng = np.random.default_rng(seed)
    deg = np.cumsum(rng.uniform(2.0, 12.0, 80))
    deg = 0.7 + deg - deg[0]
    return deg[deg < 355.0]


def _bore_radius(deg):
    th = np.radians(deg)
    return D / 2 + sum(a * np.cos(n * (th - ph)) for n, a, ph in KNOWN)


def _same(fit, known, tol):
    got = {n: (a, ph) for n, a, ph in fit}
    assert sorted(got) == [n for n, _, _ in known]
    for n, a, ph in known:
        ga, gph = got[n]
        assert ga == pytest.approx(a, rel=tol), n
        if n:   # the phase to within a period 2π/n
            d = (gph - ph) * n
            assert abs(math.remainder(d, 2 * math.pi)) < tol, n


def test_radius_profile_gives_its_orders_back(tmp_path):
    deg = _angles()
    f = _write(tmp_path / "r.csv", deg, 1e3 * _bore_radius(deg),
               "# units: mm\n# values: radius\nangle_deg, radius_mm\n")
    prof = read_bore_profile(f, D)
    _same(prof.distortion, KNOWN, 1e-9)
    assert prof.rms_residual < 1e-15
    Bore(D, prof.distortion)          # a valid bore (order 0 may be negative)


def test_deviation_profile_in_micrometres(tmp_path):
    deg = _angles(2)
    dev_um = 1e6 * (_bore_radius(deg) - D / 2)
    prof = read_bore_profile(_write(tmp_path / "d.csv", deg, dev_um,
                                    "# units: um\n# values: deviation\n"), D)
    _same(prof.distortion, KNOWN, 1e-9)


@pytest.mark.parametrize("rows, header, words", [
    (lambda r: r[:20], "# units: mm\n", ["20 points", "at least 25"]),
    (lambda r: [*r[:6], "400,44.5\n", *r[6:]], "# units: mm\n", ["line 8", "outside"]),
    (lambda r: [*r[:6], "nan,44.5\n", *r[6:]], "# units: mm\n", ["line 8", "finite"]),
    (lambda r: [*r[:6], "55,abc\n", *r[6:]], "# units: mm\n", ["line 8", "two numbers"]),
    (lambda r: r, "# values: radius\n", ["no length units"]),
    (lambda r: r, "# units: mm\n# values: slope\n", ["slope", "neither"]),
    (lambda r: r[:1] + r[3:], "# units: mm\n", ["lines 2 and 3", "30 deg", "15 deg"]),
    (lambda r: r[2:-2], "# units: mm\n", ["lines 33 and 2", "50 deg", "330 and 20"]),
])
def test_bad_profiles_name_the_file_and_row(tmp_path, rows, header, words):
    base = [f"{a},44.5\n" for a in range(0, 360, 10)]
    f = tmp_path / "bad.csv"
    f.write_text(header + "".join(rows(base)))
    with pytest.raises(RingsuiteError) as exc:
        read_bore_profile(f, D)
    msg = str(exc.value)
    assert "bad.csv" in msg
    for w in words:
        assert w in msg, msg
