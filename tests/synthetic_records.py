"""Synthetic response records with known modes, built without the code under test."""

import numpy as np
from scipy.signal import lfilter

from ringsuite.dynamics.excitation import paper_sweep


def damped_duhamel(omega, zeta, g, t, order=16):
    """η̈ + 2ζωη̇ + ω²η = g from rest at the uniform samples ``t``, by the exact flow.

    ``z(t) = ∫ e^{μ(t−s)} g(s) ds`` with μ = −ζω + iω_d obeys ``z_{n+1} = e^{μh} z_n + Σ_q
    w_q e^{μ(h−s_q)} g(t_n + s_q)`` (Gauss–Legendre nodes s_q per interval); then
    η = Im z / ω_d and η̇ = Im(μ z) / ω_d.
    """
    sigma, wd = zeta * omega, omega * np.sqrt(1 - zeta**2)
    mu = -sigma + 1j * wd
    x, w = np.polynomial.legendre.leggauss(order)
    h = t[1] - t[0]
    s = 0.5 * h * (1 + x)
    kern = 0.5 * h * w * np.exp(mu * (h - s))
    G = g(t[:-1, None] + s[None, :])
    z = np.concatenate([[0j], lfilter([1.0], [1.0, -np.exp(mu * h)], G @ kern)])
    return z.imag / wd, (mu * z).imag / wd


def sweep_record(frequencies_hz, zeta, outputs, rate=1000.0, snr_db=40.0, seed=0,
                 sweep=None, duration=10.0):
    """Relative responses of modes driven by a clamp sweep, with white noise at ``snr_db``.

    Each mode obeys ``η̈ + 2ζωη̇ + ω²η = −z̈(t)``; response o is ``Σ_m outputs[o, m] η_m``.
    Returns (t, clamp displacement z, responses (n_out, n)); the noise is Gaussian with a
    standard deviation of 10^(−snr/20) times each response's.
    """
    sweep = paper_sweep() if sweep is None else sweep
    t = np.arange(round(duration * rate)) / rate
    q = np.array([damped_duhamel(2 * np.pi * f, z, lambda s: -sweep.acceleration(s), t)[0]
                  for f, z in zip(frequencies_hz, zeta, strict=True)])
    y = np.asarray(outputs, dtype=float) @ q
    rng = np.random.default_rng(seed)
    y = y + rng.normal(size=y.shape) * y.std(axis=1, keepdims=True) * 10 ** (-snr_db / 20)
    return t, sweep.displacement(t), y
