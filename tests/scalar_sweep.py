"""A linear sweep's clamp motion at one float t, written out (math module, Horner in
plain floats): the forcing of the tests' DOP853 references, which call it ~10⁵ times a
run. The library's vectorised ``LinearSweep`` methods cost ~33 µs a call on a 0-d array
(ten numpy temporaries), a few seconds of every reference; this costs ~2 µs.

z = A(t) sin φ(t), φ = φ0 + 2π (f0 t + k t²/2), k the sweep rate [Hz/s], A the envelope
polynomial in ascending powers of t (the sweep's definition, docs/base_excitation.md).
"""

import math

from ringsuite.dynamics.excitation import LinearSweep


def _envelope(c: tuple[float, ...], t: float) -> tuple[float, float, float]:
    """A, A′, A″ at ``t`` by one Horner pass over the coefficients ``c``."""
    a, da, dda = c[-1], 0.0, 0.0
    for coef in c[-2::-1]:
        dda = dda * t + 2.0 * da
        da = da * t + a
        a = a * t + coef
    return a, da, dda


def motion(sweep: LinearSweep, t: float) -> tuple[float, float, float]:
    """Clamp displacement [m], velocity [m/s] and acceleration [m/s²] at ``t`` [s]."""
    assert type(sweep) is LinearSweep
    k = (sweep.f1_hz - sweep.f0_hz) / sweep.duration
    ph = sweep.phase0 + 2.0 * math.pi * (sweep.f0_hz * t + 0.5 * k * t * t)
    w, dw = 2.0 * math.pi * (sweep.f0_hz + k * t), 2.0 * math.pi * k
    a, da, dda = _envelope(sweep.envelope, t)
    s, c = math.sin(ph), math.cos(ph)
    return a * s, da * s + a * w * c, (dda - a * w * w) * s + (2.0 * da * w + a * dw) * c


def displacement(sweep: LinearSweep, t: float) -> float:
    """Clamp displacement z(t) [m]."""
    return motion(sweep, t)[0]


def acceleration(sweep: LinearSweep, t: float) -> float:
    """Clamp acceleration z̈(t) [m/s²]."""
    return motion(sweep, t)[2]
