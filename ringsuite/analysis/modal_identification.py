"""Modal identification of a record: natural frequencies and damping ratios, LSCF + stability.

Method (input/output record): the least-squares complex-frequency (LSCF) common-denominator
estimator on H1, with a stability diagram and automatic selection of the stable poles,
then least-squares frequency-domain (LSFD) residues for the fitted model.

*FRF.* A sweep record is one deterministic transient, so H1 = S_xy/S_xx is taken over the
whole record as one rectangular-window segment, ``H1(f_k) = Y_k / X_k`` at the record's
DFT lines (f_k = k/T). Welch segments would cut each resonance passage into pieces and
their windows widen every peak (a bias of tens of percent in ζ at a 0.4 Hz resolution);
the Welch H1 and its coherence are still reported by ``ringsuite analyse``, the coherence
also per identified mode.

*Transient term.* A record that ends while a mode still rings (the modes the sweep
crosses last) breaks ``Y = H X`` by a leakage term; for a linear system sampled over a
finite window it is exactly ``T(Ω)/A(Ω)`` with the same denominator A and a polynomial T
(Pintelon & Schoukens, *System Identification: A Frequency Domain Approach*, ch. 6). The
LSCF equation error is therefore written for the DFTs,

    e_ok = A(Ω_k) Y_ok − B_o(Ω_k) X_k − T_o(Ω_k),    Ω_k = exp(i ω_k T_s),

with real polynomial coefficients, common A of order n, B_o of order n and T_o of order
n − 1 per response, T_s = 1/(2 f_max) for the fitted band. B_o, T_o are eliminated through
the reduced normal equations ``M = Σ_o (T_o − S_oᵀ R⁻¹ S_o)`` and A follows from
``M a = 0`` with its leading coefficient fixed to 1. The z-domain roots r give the poles
``λ = ln(r) / T_s``, ``f = |λ|/2π``, ``ζ = −Re λ / |λ|``.

*Output-only record* (no excitation column): the same estimator on the positive
half-spectra of the responses (operational LSCF, "PolyMAX on positive power spectra"):
correlation functions ``R_or(τ)`` of every response against every response over lags
``0 ≤ τ < T/2``, an exponential window ``e^{−βτ}`` (1 % at the last lag) whose added decay
is removed from every pole (``λ = λ_w + β``), one-sided DFT, no input term. It assumes a
forcing spectrum that is smooth across each resonance (for a sweep: the chirp's
autocorrelation is a short pulse), gives no scaling (no modal mass, no mode-shape
scaling, residues relative only), no coherence, and cannot tell a natural frequency from
a line of the excitation; a mode that rings past the end of the record is not recovered
(there is no transient term without the input).

*Stability diagram and selection.* Orders n = 2, 4, …, ``max_order``; a physical pole
(Im λ > 0, 0 < ζ < ``max_damping``, f in the fitted band) is *stable in frequency* if the
previous order has a pole within ``tol_frequency`` (relative) and *stable* if that pole's
ζ is also within ``tol_damping``. Stable poles are clustered in frequency (gaps above
``tol_frequency``); a cluster seen at ``min_orders`` orders or more is a mode, with the
median frequency and damping ratio of its poles.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.fft import irfft, next_fast_len, rfft, rfftfreq

from ringsuite.analysis.frf import (
    FRFRangeError,
    binary_scale,
    check_band,
    h1_estimate,
    rescale_to_range,
    times_power_of_two,
)
from ringsuite.errors import RingsuiteError, checked_call

#: Stability codes of a pole in the diagram.
NEW, STABLE_FREQUENCY, STABLE = 0, 1, 2


@dataclass(frozen=True)
class StabilityDiagram:
    """Poles of every model order and their stability.

    Attributes
    ----------
    orders : ndarray of int, shape (n_orders,)
        Model orders (number of poles of the common denominator).
    frequencies_hz : tuple of ndarray
        Physical poles' natural frequencies (Hz), one array per order.
    damping_ratios : tuple of ndarray
        Their damping ratios (dimensionless), one array per order.
    status : tuple of ndarray of int
        ``NEW`` (0), ``STABLE_FREQUENCY`` (1) or ``STABLE`` (2, frequency and damping) per pole.
    tol_frequency, tol_damping : float
        Relative tolerances of the stability tests.
    """

    orders: np.ndarray
    frequencies_hz: tuple
    damping_ratios: tuple
    status: tuple
    tol_frequency: float
    tol_damping: float


@dataclass(frozen=True)
class IdentifiedMode:
    """One identified mode.

    Attributes
    ----------
    frequency_hz : float
        Undamped natural frequency |λ|/2π (Hz).
    damping_ratio : float
        ζ = −Re λ / |λ| (dimensionless, fraction of critical).
    direction : str
        Response with the largest residue magnitude (the one that carries the mode).
    coherence : float or None
        Welch H1 coherence γ² of that response at the mode's frequency (None for an
        output-only record).
    stable_orders : int
        Number of model orders at which the mode's pole is stable.
    frequency_spread_hz : float
        Standard deviation of the stable poles' frequencies (Hz).
    damping_spread : float
        Standard deviation of their damping ratios.
    residues : dict[str, complex]
        Residue A_r of each response (response unit per excitation unit · rad/s for an
        input/output record; relative units for an output-only record).
    """

    frequency_hz: float
    damping_ratio: float
    direction: str
    coherence: float | None
    stable_orders: int
    frequency_spread_hz: float
    damping_spread: float
    residues: dict = field(default_factory=dict)

    @property
    def pole(self) -> complex:
        """Continuous-time pole λ = −ζω + iω√(1 − ζ²) (rad/s)."""
        w = 2 * np.pi * self.frequency_hz
        z = self.damping_ratio
        return complex(-z * w, w * np.sqrt(1 - z * z))

    def to_dict(self) -> dict:
        """JSON-ready dict (SI units)."""
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "direction": self.direction, "coherence": self.coherence,
                "stable_orders": self.stable_orders,
                "frequency_spread_hz": self.frequency_spread_hz,
                "damping_spread": self.damping_spread}


@dataclass(frozen=True)
class ModalIdentification:
    """Result of :func:`identify_modes`.

    Attributes
    ----------
    modes : list of IdentifiedMode
        Modes in the band, ascending frequency.
    method : str
        ``"lscf-h1"`` (input/output) or ``"lscf-output-only"``.
    frequencies_hz : ndarray, shape (nf,)
        Lines that were fitted (Hz).
    data : dict[str, ndarray]
        Fitted spectra per response on those lines: H1 (response unit per excitation
        unit) or the half-spectrum (response unit², output-only).
    model : dict[str, ndarray]
        The fitted modal model on the same lines (same units as ``data``).
    fit : dict[str, ndarray]
        The whole fit in the units of ``data``: the model plus the record's transient
        term over X (input/output); the model itself (output-only).
    stability : StabilityDiagram
    band : (float, float)
        Band (Hz) the modes were reported in.
    damping_shift_per_s : float
        Decay rate β (1/s) of the exponential window removed from the poles (0 for
        an input/output record).
    """

    modes: list
    method: str
    frequencies_hz: np.ndarray
    data: dict
    model: dict
    fit: dict
    stability: StabilityDiagram
    band: tuple
    damping_shift_per_s: float = 0.0


# --------------------------------------------------------------------------- LSCF


def _basis(freq_hz: np.ndarray, ts: float, order: int) -> np.ndarray:
    """Ω_k^j = exp(i ω_k T_s j), shape (nf, order + 1)."""
    return np.exp(1j * (2 * np.pi * freq_hz * ts)[:, None] * np.arange(order + 1)[None, :])


def lscf_poles(freq_hz, outputs, inputs=None, *, max_order: int = 40,
               transient: bool = True, ts: float | None = None,
               progress: Callable[[float], None] | None = None) -> list[np.ndarray]:
    """Poles of the LSCF common-denominator model for orders 2, 4, …, ``max_order``.

    Parameters
    ----------
    freq_hz : ndarray, shape (nf,)
        Lines to fit (Hz).
    outputs : ndarray, shape (n_out, nf), complex
        Output spectra Y_o (or FRFs when ``inputs`` is None).
    inputs : ndarray, shape (nf,), complex, optional
        Input spectrum X; then the equation error is ``A Y − B X − T`` (with the transient
        polynomial T if ``transient``), else ``A Y − B``.
    max_order : int
        Highest (even) model order.
    transient : bool
        Model the record's transient/leakage term (needs ``inputs``).
    ts : float, optional
        z-domain sampling time (s); default ``1 / (2 max(freq_hz))``.
    progress : callable(float), optional
        Told the share done after each order: order n costs least squares on an
        O(n)-square system, O(n³), so the share is Σ n³ over the orders done / over all
        (monotone, 1 last).

    Returns
    -------
    list of ndarray (complex, rad/s): the continuous-time poles of each order, all roots.
    """
    f = np.asarray(freq_hz, dtype=float)
    Y = np.atleast_2d(np.asarray(outputs, dtype=complex))
    if Y.shape[1] != f.size:
        raise RingsuiteError("outputs must have one column per frequency line")
    n_max = int(max_order) - int(max_order) % 2
    if n_max < 2:
        raise RingsuiteError(f"max_order must be at least 2, got {max_order}")
    ts = 1.0 / (2.0 * f.max()) if ts is None else float(ts)
    Y = _unit_rms(Y, axis=1)
    Om = _basis(f, ts, n_max)
    if inputs is None:
        G = Om
        num_cols = [np.arange(n + 1) for n in range(n_max + 1)]
    else:
        X = np.asarray(inputs, dtype=complex)
        X = _unit_rms(X, axis=None)
        blocks = [X[:, None] * Om] + ([Om[:, :n_max]] if transient else [])
        G = np.hstack(blocks)
        num_cols = [np.concatenate([np.arange(n + 1)]
                                   + ([n_max + 1 + np.arange(n)] if transient else []))
                    for n in range(n_max + 1)]
    Gh = G.conj().T
    R_full = (Gh @ G).real
    S_full = [-(Gh @ (y[:, None] * Om)).real for y in Y]
    T_full = sum(((y[:, None] * Om).conj().T @ (y[:, None] * Om)).real for y in Y)
    out = []
    cost = np.cumsum(np.arange(2, n_max + 1, 2, dtype=float) ** 3)
    for n in range(2, n_max + 1, 2):
        cols = num_cols[n]
        R = R_full[np.ix_(cols, cols)]
        M = T_full[:n + 1, :n + 1].copy()
        for S in S_full:
            Sn = S[np.ix_(cols, np.arange(n + 1))]
            M -= Sn.T @ np.linalg.lstsq(R, Sn, rcond=None)[0]
        a = np.linalg.lstsq(M[:n, :n], -M[:n, n], rcond=None)[0]
        roots = np.roots(np.append(a, 1.0)[::-1])
        with np.errstate(divide="ignore", invalid="ignore"):
            out.append(np.log(roots.astype(complex)) / ts)
        if progress is not None:
            progress(cost[n // 2 - 1] / cost[-1])
    return out


def _physical(lam: np.ndarray, f_range, max_damping: float):
    lam = lam[np.isfinite(lam)]
    lam = lam[(lam.imag > 0) & (lam.real < 0)]
    f = np.abs(lam) / (2 * np.pi)
    z = -lam.real / np.abs(lam)
    keep = (f >= f_range[0]) & (f <= f_range[1]) & (z < max_damping)
    order = np.argsort(f[keep])
    return f[keep][order], z[keep][order]


def stability_diagram(poles_by_order, orders, f_range, *, tol_frequency: float = 0.005,
                      tol_damping: float = 0.05, max_damping: float = 0.2
                      ) -> StabilityDiagram:
    """Classify the physical poles of each order against the previous order."""
    fs, zs, st = [], [], []
    prev_f, prev_z = np.empty(0), np.empty(0)
    for lam in poles_by_order:
        f, z = _physical(np.asarray(lam), f_range, max_damping)
        s = np.zeros(f.size, dtype=int)
        if prev_f.size and f.size:
            j = np.argmin(np.abs(f[:, None] - prev_f[None, :]), axis=1)
            ok_f = np.abs(f - prev_f[j]) <= tol_frequency * f
            ok_z = np.abs(z - prev_z[j]) <= tol_damping * z
            s[ok_f] = STABLE_FREQUENCY
            s[ok_f & ok_z] = STABLE
        fs.append(f)
        zs.append(z)
        st.append(s)
        prev_f, prev_z = f, z
    return StabilityDiagram(np.asarray(orders, dtype=int), tuple(fs), tuple(zs), tuple(st),
                            float(tol_frequency), float(tol_damping))


def select_stable_modes(diagram: StabilityDiagram, min_orders: int | None = None
                        ) -> list[tuple[float, float, int, float, float]]:
    """Clusters of stable poles seen at ``min_orders`` orders or more.

    Returns ``(frequency_hz, damping_ratio, n_orders, f_std, ζ_std)`` per mode, ascending;
    ``min_orders`` defaults to max(3, 30 % of the orders).
    """
    n_orders = diagram.orders.size
    need = max(3, int(np.ceil(0.3 * n_orders))) if min_orders is None else int(min_orders)
    f = np.concatenate([fo[s == STABLE] for fo, s in zip(diagram.frequencies_hz,
                                                          diagram.status, strict=True)])
    z = np.concatenate([zo[s == STABLE] for zo, s in zip(diagram.damping_ratios,
                                                          diagram.status, strict=True)])
    o = np.concatenate([np.full(int(np.sum(s == STABLE)), i)
                        for i, s in enumerate(diagram.status)])
    if f.size == 0:
        return []
    idx = np.argsort(f)
    f, z, o = f[idx], z[idx], o[idx]
    breaks = np.flatnonzero(np.diff(f) > diagram.tol_frequency * f[1:]) + 1
    out = []
    for cf, cz, co in zip(np.split(f, breaks), np.split(z, breaks), np.split(o, breaks),
                          strict=True):
        if np.unique(co).size >= need:
            out.append((float(np.median(cf)), float(np.median(cz)), int(np.unique(co).size),
                        float(np.std(cf)), float(np.std(cz))))
    return out


# --------------------------------------------------------------------------- LSFD


def _pole_columns(omega: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """Real-parameter columns of Σ_r [A_r/(iω − λ_r) + A_r*/(iω − λ_r*)] (A = a + ib)."""
    iw = 1j * omega[:, None]
    p = poles[None, :]
    re = 1 / (iw - p) + 1 / (iw - p.conj())
    im = 1j / (iw - p) - 1j / (iw - p.conj())
    return np.hstack([re, im])


def _unit_rms(Z: np.ndarray, axis: int | None) -> np.ndarray:
    """``Z`` divided by its RMS (over all of it, or along ``axis`` 1 row by row), the
    squares taken in units of a power of two near the peak
    (:func:`ringsuite.analysis.frf.binary_scale`; exact, the same bits as without it
    where neither over- nor underflows: lines near 1e300 overflowed)."""
    if axis is None:
        Z = times_power_of_two(Z, -binary_scale(Z))
        return Z / np.sqrt(np.mean(np.abs(Z) ** 2))
    Z = times_power_of_two(Z, -np.array([binary_scale(z) for z in Z])[:, None])
    return Z / np.sqrt(np.mean(np.abs(Z) ** 2, axis=1, keepdims=True))


def lsfd(freq_hz, outputs, poles, inputs=None, transient: bool = True):
    """Residues of the selected poles, with lower/upper residuals, by linear least squares.

    Model: ``Y_o = X (Σ_r modal_r + U_o + L_o/(iω)²) + Σ_r transient_r`` (input/output,
    transient terms with the same poles), or ``Y_o = Σ_r modal_r + U_o + L_o/(iω)²``
    without input. Returns residues (n_out, n_modes) complex, the model FRF
    ``Σ_r modal_r + U + L/(iω)²`` (n_out, nf) and the whole fit divided by X (the model
    plus the record's transient over X, comparable with ``Y/X``; equal to the model
    without input).
    """
    w = 2 * np.pi * np.asarray(freq_hz, dtype=float)
    Y = np.atleast_2d(np.asarray(outputs, dtype=complex))
    poles = np.asarray(poles, dtype=complex)
    m = poles.size
    modal = np.hstack([_pole_columns(w, poles), np.ones((w.size, 1)), -1 / w[:, None] ** 2])
    if inputs is None:
        A = modal
    else:
        X = np.asarray(inputs, dtype=complex)
        A = np.hstack([X[:, None] * modal] + ([_pole_columns(w, poles)] if transient else []))
    Ar = np.vstack([A.real, A.imag])
    res = np.zeros((Y.shape[0], m), dtype=complex)
    model = np.zeros_like(Y)
    whole = np.zeros_like(Y)
    for o, y in enumerate(Y):
        theta = np.linalg.lstsq(Ar, np.concatenate([y.real, y.imag]), rcond=None)[0]
        res[o] = theta[:m] + 1j * theta[m:2 * m]
        model[o] = modal @ theta[:2 * m + 2]
        whole[o] = A @ theta if inputs is None else (A @ theta) / X
    return res, model, whole


# --------------------------------------------------------------------------- driver


def half_spectra(responses: np.ndarray, fs: float, max_lag_s: float | None = None,
                 window_end: float = 0.01) -> tuple[np.ndarray, np.ndarray, float]:
    """Positive half-spectra of all response pairs (output-only LSCF input).

    Parameters
    ----------
    responses : ndarray, shape (n_resp, n)
        Response records.
    fs : float
        Sample rate (Hz).
    max_lag_s : float, optional
        Longest correlation lag (s); default half the record.
    window_end : float
        Exponential window value at the last lag (sets β = −ln(window_end) / max_lag).

    Returns
    -------
    freq_hz : ndarray (nf,)
    spectra : ndarray (n_resp², nf) complex, rows ordered (response, reference)
    beta : float
        Decay rate (1/s) the window adds to every pole.
    """
    y = np.atleast_2d(np.asarray(responses, dtype=float))
    y = y - y.mean(axis=1, keepdims=True)
    n = y.shape[1]
    lag = n // 2 if max_lag_s is None else min(n - 1, round(max_lag_s * fs))
    if lag < 16:
        raise RingsuiteError("record too short for correlation functions")
    nfft = next_fast_len(2 * n)
    Yf = rfft(y, nfft, axis=1)
    tau = np.arange(lag) / fs
    beta = -np.log(window_end) / (lag / fs)
    win = np.exp(-beta * tau)
    win[0] = 0.5  # one-sided transform of an even function: half weight at zero lag
    nhalf = next_fast_len(4 * lag)
    rows = []
    for o in range(y.shape[0]):
        for r in range(y.shape[0]):
            R = irfft(Yf[o] * Yf[r].conj(), nfft)[:lag] / n
            rows.append(rfft(R * win, nhalf))
    return rfftfreq(nhalf, 1 / fs), np.array(rows), float(beta)


@checked_call
def identify_modes(responses: Mapping[str, np.ndarray], fs: float, excitation=None,
                   band=(1.0, 100.0), *, fit_band=None, max_order: int = 40,
                   tol_frequency: float = 0.005, tol_damping: float = 0.05,
                   max_damping: float = 0.2, min_orders: int | None = None,
                   transient: bool = True, nperseg: int | None = None,
                   progress: Callable[[float], None] | None = None) -> ModalIdentification:
    """Natural frequencies and damping ratios of the modes in ``band``.

    Parameters
    ----------
    responses : dict[str, ndarray]
        Response records (same length and sampling), keyed by direction.
    fs : float
        Sample rate (Hz).
    excitation : ndarray, optional
        Excitation record; without it the output-only method is used.
    band : (float, float)
        Modes are reported inside this band (Hz).
    fit_band : (float, float), optional
        Lines fitted (Hz); default the band widened by 10 % below and 20 % above
        (within 0.45 fs), so that modes at the band edges are interior to the fit.
    max_order : int
        Highest model order of the stability diagram.
    tol_frequency, tol_damping, max_damping, min_orders
        Stability and selection criteria (see the module docstring).
    transient : bool
        Model the transient (leakage) term of an input/output record.
    nperseg : int, optional
        Welch segment length for the coherence reported per mode (default n/4).
    progress : callable(float), optional
        Told the share of the LSCF fits done (:func:`lscf_poles`).
    """
    band = check_band(band)
    if not responses:
        raise RingsuiteError("no responses to identify")
    if not (np.isfinite(fs) and fs > 0):
        raise RingsuiteError(f"sample rate must be positive, got {fs}")
    names = list(responses)
    y = np.array([np.asarray(responses[k], dtype=float) for k in names])
    if y.ndim != 2 or y.shape[1] < 64:
        raise RingsuiteError("responses must be 1-D records of equal length >= 64")
    if not np.all(np.isfinite(y)):
        raise RingsuiteError("responses contain NaN or inf")
    # (in units of powers of two near each record's peak, exact: any finite record fits
    # the spectra's squares; the fit's values are scaled back at the end)
    ey = np.array([binary_scale(r) for r in y])
    y = times_power_of_two(y, -ey[:, None])
    lo, hi = fit_band if fit_band is not None else (0.9 * band[0], min(1.2 * band[1], 0.45 * fs))
    lo, hi = check_band((lo, hi))
    if hi >= fs / 2:
        raise RingsuiteError(f"fitted band must end below fs/2 = {fs / 2:g} Hz")
    beta = 0.0
    if excitation is not None:
        x = np.asarray(excitation, dtype=float)
        if x.shape != y.shape[1:]:
            raise RingsuiteError("excitation and responses must have the same length")
        gain = ey - binary_scale(x)       # (the fit's values: response over excitation)
        x = times_power_of_two(x, -binary_scale(x))
        freq = rfftfreq(x.size, 1 / fs)
        sel = (freq >= lo) & (freq <= hi)
        X = rfft(x)[sel]
        Y = rfft(y, axis=1)[:, sel]
        if np.any(np.abs(X) == 0):
            raise RingsuiteError("the excitation has no content at some fitted lines")
        poles = lscf_poles(freq[sel], Y, X, max_order=max_order, transient=transient,
                           progress=progress)
        data = Y / X[None, :]
        method = "lscf-h1"
    else:
        gain = 2 * ey                     # (the fit's values: auto-spectra)
        freq, S, beta = half_spectra(y, fs)
        sel = (freq >= lo) & (freq <= hi)
        poles = [p + beta for p in lscf_poles(freq[sel], S[:, sel], max_order=max_order,
                                              progress=progress)]
        data = S[[i * len(names) + i for i in range(len(names))]][:, sel]
        method = "lscf-output-only"
    f_fit = freq[sel]
    if f_fit.size < 8:
        raise RingsuiteError(f"only {f_fit.size} spectral lines in {lo:g}–{hi:g} Hz; "
                             "the record is too short for this band")
    orders = np.arange(2, max_order - max_order % 2 + 1, 2)
    diag = stability_diagram(poles, orders, (lo, hi), tol_frequency=tol_frequency,
                             tol_damping=tol_damping, max_damping=max_damping)
    picked = [p for p in select_stable_modes(diag, min_orders) if band[0] <= p[0] <= band[1]]
    lam = np.array([IdentifiedMode(p[0], p[1], "", None, 0, 0, 0).pole for p in picked])
    if not lam.size:
        residues, model, whole = np.zeros((len(names), 0)), np.zeros_like(data), data * 0
    elif excitation is not None:
        residues, model, whole = lsfd(f_fit, Y, lam, X, transient)
    else:
        residues, model, whole = lsfd(f_fit, data, lam)
    residues, data, model, whole = (_rescaled(v, gain, names)
                                    for v in (residues, data, model, whole))
    coh = {}
    if excitation is not None:
        for i, name in enumerate(names):
            h = h1_estimate(x, y[i], fs, nperseg=nperseg)
            coh[name] = (h.frequencies_hz, h.coherence)
    modes = []
    for j, p in enumerate(picked):
        k = int(np.argmax(np.abs(residues[:, j])))
        direction = names[k]
        c = (float(np.interp(p[0], *coh[direction])) if direction in coh else None)
        modes.append(IdentifiedMode(p[0], p[1], direction, c, p[2], p[3], p[4],
                                    {n: complex(residues[i, j]) for i, n in enumerate(names)}))
    return ModalIdentification(modes, method, f_fit,
                               {n: data[i] for i, n in enumerate(names)},
                               {n: model[i] for i, n in enumerate(names)},
                               {n: whole[i] for i, n in enumerate(names)}, diag, band,
                               float(beta))


def _rescaled(rows: np.ndarray, gain: np.ndarray, names: list) -> np.ndarray:
    """Each response's row times 2^gain, back from the scaled records' units
    (:class:`~ringsuite.analysis.frf.FRFRangeError` naming the response past the float
    range)."""
    out = np.empty_like(rows)
    for i, name in enumerate(names):
        try:
            out[i] = rescale_to_range(rows[i], int(gain[i]), "the modal fit")
        except FRFRangeError as exc:
            raise FRFRangeError(f"the response {name!r}: {exc}", name) from None
    return out


def format_modes(modes: list, unit_note: str = "") -> str:
    """Text table of identified modes."""
    lines = [f"{'#':>3}  {'f [Hz]':>9}  {'ζ [%]':>7}  {'direction':<10}  {'γ²':>5}  "
             f"{'orders':>6}  {'±f [Hz]':>8}  {'±ζ [%]':>7}"]
    for i, m in enumerate(modes, 1):
        coh = "  -  " if m.coherence is None else f"{m.coherence:5.2f}"
        lines.append(f"{i:>3}  {m.frequency_hz:>9.3f}  {100 * m.damping_ratio:>7.3f}  "
                     f"{m.direction:<10}  {coh}  {m.stable_orders:>6d}  "
                     f"{m.frequency_spread_hz:>8.3f}  {100 * m.damping_spread:>7.3f}")
    if unit_note:
        lines.append(unit_note)
    return "\n".join(lines)
