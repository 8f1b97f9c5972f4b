"""How the report prints a number whose uncertainty is known: only determined digits.

Three rules (docs/reproducibility.md, "Every printed digit determined" and
"What the report's digits mean"):

* a value with an error estimate printed bare has its last digit where the estimate is
  below half a unit of it (:func:`decimals_for`, :func:`to_error`): rounding adds at most
  another half unit, so the printed value is within one unit of its last digit of the
  converged one; where that leaves too few digits to read, ``x ± e`` (:func:`plus_minus`);
* a fitted value with the half-width of its linearised interval (the clamp
  identification) is printed to the finest decimal unit that exceeds that half-width
  (:func:`to_uncertainty`);
* a set of equally good values is printed as its interval, each end rounded *outward* to
  two significant figures (:func:`interval`), an end at a search bound as "≥ …" / "≤ …",
  both as "not determined".
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["decimals_for", "fixed", "interval", "plain", "plus_minus", "resolved", "snapped",
           "to_error", "to_uncertainty"]

#: Significant digits a value is snapped to before it is rounded for print (:func:`fixed`).
SNAP_DIGITS = 10


def fixed(x: float, decimals: int, sign: bool = False) -> str:
    """``x`` to ``decimals`` decimals, after snapping it to :data:`SNAP_DIGITS` significant
    digits.

    A value computed from a drawing often sits exactly on a rounding tie of the printed
    precision (a centroid at h/2 = 0.53585 mm printed to 4 decimals): the last bit then
    decides between 0.5358 and 0.5359, and another machine's last bit prints the other.
    Snapped first, both land on the same double (the one nearest 0.53585) and print
    alike; the snap only moves a value that lies within 1e-10 of a 10-digit half-step.
    ``sign`` prints + for positive values; -0 prints as 0.
    """
    if not math.isfinite(x):
        return f"{x}"
    v = float(f"{x:.{SNAP_DIGITS - 1}e}")
    v = round(v, decimals) + 0.0   # no "-0.000"
    return f"{v:+.{decimals}f}" if sign else f"{v:.{decimals}f}"


#: Exact powers of ten 10⁰ … 10²² (parsed, not computed: a vector pow may be 1 ulp off).
_POW10 = np.array([float(f"1e{i}") for i in range(23)])


def snapped(a, digits: int = SNAP_DIGITS) -> np.ndarray:
    """Every element of ``a`` rounded to ``digits`` significant digits, vectorised (the
    figures' coordinates, :mod:`ringsuite.report.figures`): what :func:`fixed` does to one
    value before it prints it. A value within its last bits of a decimal one (a
    crossing at 60 · 455.7 / 12 = 2278.5 rpm) becomes the same double on every machine, so
    a later rounding at that decimal's tie goes one way. Scaled by exact powers of ten;
    non-finite values, zeros and magnitudes outside 1e-13 … 1e22 pass unchanged."""
    a = np.array(a, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.floor(np.log10(np.abs(a)))
    k = digits - 1 - e
    ok = np.isfinite(a) & (a != 0) & (np.abs(k) <= 22)
    kk = k[ok].astype(int)
    p = _POW10[np.abs(kk)]
    a[ok] = np.where(kk >= 0, np.round(a[ok] * p) / p, np.round(a[ok] / p) * p)
    return a


def plain(x: float, sig: int = 2) -> str:
    """``x`` to ``sig`` significant figures, positional between 1e-3 and 1e5 ("1600", not
    "1.6e+03"), in exponent form outside."""
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    e = math.floor(math.log10(abs(x)))
    if not -3 <= e < 5:
        return f"{x:.{sig - 1}e}"
    return f"{x:.{max(0, sig - 1 - e)}f}"


def _outward(x: float, sig: int, up: bool) -> float:
    """``x`` (> 0) rounded to ``sig`` significant figures, up or down."""
    unit = 10.0 ** (math.floor(math.log10(x)) - sig + 1)
    q = x / unit
    # a quotient within 1e-9 of an integer is that integer (no spurious step outward)
    n = round(q) if abs(q - round(q)) < 1e-9 * q else (math.ceil(q) if up else math.floor(q))
    return n * unit


def interval(lo: float, hi: float, open_below: bool = False, open_above: bool = False,
             sig: int = 2) -> str:
    """The interval [lo, hi] of positive values, ends rounded outward to ``sig``
    significant figures; an open end (the set reaches the search bound) is left out.

    >>> interval(17.3, 2.4e3)
    '17–2400'
    >>> interval(17.3, 1e5, open_above=True)
    '≥ 17'
    """
    if open_below and open_above:
        return "not determined"
    a, b = _outward(lo, sig, up=False), _outward(hi, sig, up=True)
    if open_above:
        return f"≥ {plain(a, sig)}"
    if open_below:
        return f"≤ {plain(b, sig)}"
    return f"{plain(a, sig)}–{plain(b, sig)}"


def to_uncertainty(x: float, halfwidth: float, max_decimals: int = 6) -> str:
    """``x`` rounded to the finest decimal unit that exceeds ``halfwidth`` (its
    uncertainty), at most ``max_decimals`` decimals: the printed value is off by less than
    one unit of its last digit, and a value within its convergence error (~1e-4 of the
    half-width for a fitted stiffness) of a rounding boundary is that much less likely.

    >>> to_uncertainty(4.7213, 0.03)
    '4.7'
    >>> to_uncertainty(13.05, 0.88)
    '13'
    """
    if not (halfwidth > 0 and math.isfinite(halfwidth)):
        return f"{x:.{max_decimals}f}"
    place = math.floor(math.log10(halfwidth)) + 1
    if place >= 0:
        step = 10.0 ** place
        return f"{round(x / step) * step:.0f}"
    return f"{x:.{min(max_decimals, -place)}f}"


def decimals_for(error: float, most: int) -> int:
    """The decimals a value with the error estimate ``error`` is printed to: the most, at
    most ``most``, whose unit 10⁻ᵈ is at least twice ``error`` (negative: tens, hundreds).

    An unknown (NaN) or zero error keeps ``most``: the table's own precision.

    >>> decimals_for(0.004, 2), decimals_for(0.006, 2), decimals_for(3.0, 2)
    (2, 1, -1)
    """
    if not (math.isfinite(error) and error > 0):
        return most
    return min(most, math.floor(-math.log10(2.0 * error)))


def _rounded(x: float, d: int, sign: bool = False) -> str:
    """``x`` to ``d`` decimals (snapped, :func:`fixed`); to tens, hundreds for d < 0."""
    if d >= 0:
        return fixed(x, d, sign)
    step = 10.0 ** -d
    v = round(float(fixed(x, 0)) / step) * step + 0.0
    return f"{v:+.0f}" if sign else f"{v:.0f}"


def to_error(x: float, error: float, most: int, sign: bool = False) -> str:
    """``x`` printed to :func:`decimals_for` (``error``, ``most``) decimals, snapped first
    (:func:`fixed`); to tens or hundreds as "190" where the error asks for it."""
    return _rounded(x, decimals_for(error, most), sign)


def _error_decimals(error: float) -> int:
    """Decimals of ``error`` to one significant figure, two when that figure is 1."""
    e = math.floor(math.log10(error))
    return (2 if f"{error:e}"[0] == "1" else 1) - 1 - e


def plus_minus(x: float, error: float, most: int) -> str:
    """``x ± error``: the error rounded up to one significant figure (two when that figure
    is 1), the value to the same decimal, at most ``most`` decimals; ``x`` alone to ``most``
    decimals when the error is unknown or below half a unit there.

    >>> plus_minus(188.63, 1.886, 3), plus_minus(1.0312, 0.0103, 3), plus_minus(2.5, 1e-9, 2)
    ('188.6 ± 1.9', '1.031 ± 0.011', '2.50')
    >>> plus_minus(188.3, 9.9, 3), plus_minus(1234.0, 27.0, 3)
    ('188 ± 10', '1230 ± 30')
    """
    if not (math.isfinite(error) and error > 0) or 2.0 * error <= 10.0 ** -most:
        return fixed(x, most)
    d = min(most, _error_decimals(error))
    up = math.ceil(round(error * 10.0 ** d, 6)) / 10.0 ** d
    d = min(most, _error_decimals(up))      # 9.9 rounded up is 10: two figures now
    up = math.ceil(round(error * 10.0 ** d, 6)) / 10.0 ** d
    return f"{_rounded(x, d)} ± {_rounded(up, d)}"


def resolved(x: float, resolution: float, most: int = 6) -> str:
    """``x`` against what the method resolves, ``resolution`` (> 0): "0" when ``|x|`` is
    below it (never round-off printed as a number, never "-0"), else ``x ± resolution``
    (:func:`plus_minus`, at most ``most`` decimals).

    >>> resolved(-1.5e-08, 3e-06), resolved(8.27178, 0.0013), resolved(185.9, 151.3)
    ('0', '8.2718 ± 0.0013', '190 ± 160')
    """
    if abs(x) <= resolution:
        return "0"
    return plus_minus(x, resolution, most)
