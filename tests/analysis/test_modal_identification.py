"""Modal identification: LSCF + stability on synthetic sweep records with known modes.

Records: the paper's sweep (1–100 Hz in 10 s) driving modes through the clamp, built by
exact-flow superposition (tests/synthetic_records.py, not the RKN12 code), 40 dB SNR.
Tolerances are the issue's (frequency 0.1 %, damping ratio 10 %): over 8 noise seeds and
ζ = 0.2–2 % the input/output estimator stays within 0.07 % and 4.2 %, so they leave a
margin of about 2× for other noise draws, and would catch a lost factor (e.g. the window
damping of a Welch H1, +15…+170 %, or the missing transient term, +70 % for the mode the
sweep crosses last).
"""

import json

import numpy as np
import pytest

from ringsuite.analysis.modal_identification import (
    STABLE,
    identify_modes,
    lscf_poles,
    stability_diagram,
)
from ringsuite.cli.main import main
from tests.synthetic_records import sweep_record

F = np.array([24.5, 42.1, 57.3, 76.2, 96.4])
Z = np.array([0.004, 0.008, 0.006, 0.015, 0.005])
#: rows: axial, radial participation of each mode (modes 3 and 5 radial)
C = np.array([[1.0, 0.6, 0.05, 0.3, 0.1], [0.05, 0.1, 0.8, 0.02, 0.5]])
DIRECTION = ["axial", "axial", "radial", "axial", "radial"]
RATE = 1000.0


@pytest.fixture(scope="module")
def record():
    return sweep_record(F, Z, C, rate=RATE, snr_db=40.0, seed=0)


def match(modes, f_true):
    """Identified mode nearest each true frequency (None if none within 1 %)."""
    got = np.array([m.frequency_hz for m in modes])
    out = []
    for f in f_true:
        j = int(np.argmin(np.abs(got - f))) if got.size else -1
        out.append(modes[j] if j >= 0 and abs(got[j] / f - 1) < 0.01 else None)
    return out


def test_input_output_identification_recovers_every_mode(record):
    _, x, y = record
    res = identify_modes({"axial": y[0], "radial": y[1]}, RATE, excitation=x)
    assert res.method == "lscf-h1"
    assert len(res.modes) == F.size  # no spurious mode in the band
    for m, f, z, d in zip(match(res.modes, F), F, Z, DIRECTION, strict=True):
        assert m is not None
        assert m.frequency_hz == pytest.approx(f, rel=1e-3)
        assert m.damping_ratio == pytest.approx(z, rel=0.10)
        assert m.direction == d
        assert 0.0 <= m.coherence <= 1.0
        assert m.stable_orders >= 6


def test_transient_term_is_what_recovers_the_mode_crossed_last(record):
    """Without the transient term the 96.4 Hz mode (crossed 0.3 s before the record ends)
    comes out far too damped: the record's truncation leaks into H1."""
    _, x, y = record
    plain = identify_modes({"axial": y[0], "radial": y[1]}, RATE, excitation=x,
                           transient=False)
    last = match(plain.modes, F[-1:])[0]
    assert last is None or last.damping_ratio > 1.3 * Z[-1]


@pytest.mark.parametrize("zeta", [0.002, 0.02])
def test_identification_across_damping(zeta):
    z = np.full(F.size, zeta)
    _, x, y = sweep_record(F, z, C, rate=RATE, snr_db=40.0, seed=3)
    res = identify_modes({"axial": y[0], "radial": y[1]}, RATE, excitation=x)
    for m, f in zip(match(res.modes, F), F, strict=True):
        assert m is not None
        assert m.frequency_hz == pytest.approx(f, rel=1e-3)
        assert m.damping_ratio == pytest.approx(zeta, rel=0.10)


def test_output_only_identifies_modes_that_decay_within_the_record(record):
    """Half-spectrum LSCF: modes crossed early enough to ring down are found; it has no
    coherence and no input scaling."""
    _, _, y = record
    res = identify_modes({"axial": y[0], "radial": y[1]}, RATE)
    assert res.method == "lscf-output-only" and res.damping_shift_per_s > 0
    for m, f, z in zip(match(res.modes, F[:4]), F[:4], Z[:4], strict=True):
        assert m is not None
        assert m.frequency_hz == pytest.approx(f, rel=1e-3)
        assert m.damping_ratio == pytest.approx(z, rel=0.10)
        assert m.coherence is None


def test_lscf_is_exact_on_a_rational_frf_and_the_diagram_marks_it_stable():
    """Noise-free FRF that *is* a real-coefficient rational function of Ω = e^{iωT_s}
    (two modes, poles z = e^{λT_s}): every order from 4 up returns λ exactly (to 1e-6)
    and, from the second such order on, classifies it stable."""
    f = np.linspace(5, 60, 800)
    ts = 1 / (2 * f.max())
    Om = np.exp(1j * 2 * np.pi * f * ts)
    lam = []
    for fn, z in ((20.0, 0.01), (35.0, 0.02)):
        wn = 2 * np.pi * fn
        lam.append(complex(-z * wn, wn * np.sqrt(1 - z * z)))
    zr = np.exp(np.array(lam) * ts)
    H = sum((1 + 0.3j) / (Om - p) + (1 - 0.3j) / (Om - np.conj(p)) for p in zr)
    by_order = lscf_poles(f, H[None], max_order=12, ts=ts)
    diag = stability_diagram(by_order, np.arange(2, 13, 2), (5, 60))
    for k in range(1, 6):  # orders 4..12
        fk, zk, sk = diag.frequencies_hz[k], diag.damping_ratios[k], diag.status[k]
        for fn, z in ((20.0, 0.01), (35.0, 0.02)):
            j = int(np.argmin(np.abs(fk - fn)))
            assert fk[j] == pytest.approx(fn, rel=1e-6)
            assert zk[j] == pytest.approx(z, rel=1e-6)
            if k > 1:
                assert sk[j] == STABLE


def test_lscf_progress_is_the_share_of_cubed_orders_and_changes_nothing():
    """Order n solves least squares on an O(n)-square system, O(n³): after orders 2, 4, 6
    of 2..6 the shares are 8/288, 72/288 and 1; the poles are those found without a hook."""
    f = np.linspace(5, 60, 200)
    H = 1.0 / (1.0 - (f / 20.0) ** 2 + 0.02j * f / 20.0)
    seen = []
    by_order = lscf_poles(f, H[None], max_order=6, progress=seen.append)
    assert seen == pytest.approx([8 / 288, 72 / 288, 1.0], rel=1e-15)
    for a, b in zip(by_order, lscf_poles(f, H[None], max_order=6), strict=True):
        assert np.array_equal(a, b, equal_nan=True)


def test_cli_json_text_and_plots(record, tmp_path, capsys):
    t, x, y = record
    path = tmp_path / "rec.csv"
    np.savetxt(path, np.column_stack([t, x * 1e3, y[0] * 1e3, y[1] * 1e3]), delimiter=",",
               header="t,exc,ldv_ax,ldv_rad", comments="")
    prefix = tmp_path / "fig"
    rc = main(["analyse", str(path), "--excitation", "exc", "--excitation-units", "mm",
               "--response", "axial=ldv_ax", "--response", "radial=ldv_rad",
               "--response-units", "mm", "--json", "--plot", str(prefix)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    modes = out["modes"]
    assert [m["direction"] for m in modes] == DIRECTION
    for m, f, z in zip(modes, F, Z, strict=True):
        assert m["frequency_hz"] == pytest.approx(f, rel=1e-3)
        assert m["damping_ratio"] == pytest.approx(z, rel=0.10)
        assert 0 <= m["coherence"] <= 1
    assert out["modal_identification"]["method"] == "lscf-h1"
    for name in ("-stability.png", "-h1-fit.png"):
        png = tmp_path / f"fig{name}"
        assert str(png) in out["plots"] and png.read_bytes()[:4] == b"\x89PNG"
    rc = main(["analyse", str(path), "--response", "axial=ldv_ax", "--response-units", "mm"])
    text = capsys.readouterr().out
    assert rc == 0 and "output-only LSCF" in text and "ζ [%]" in text and "24.50" in text


def test_project_damped_sweep_gives_back_its_damping():
    """The paper ring (clamped-free beam model), its modes below 100 Hz damped by a
    Rayleigh law, driven by eq. 5 through the standalone damped propagator: the
    identified ζ is the one put in."""
    from ringsuite.beam.model import build_model
    from ringsuite.dynamics.damping import ModalDamping
    from ringsuite.dynamics.excitation import paper_sweep
    from ringsuite.dynamics.ring_sweep import run_ring_sweep
    from ringsuite.ring import BeamSection, Ring

    ring = Ring(BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12),
                radius=44.5e-3, gap=10e-3)
    model = build_model(ring, "clamped-free")
    damping = ModalDamping.rayleigh_through(25.0, 0.005, 100.0, 0.01)
    sweep, rate = paper_sweep(), 2000.0
    sw = run_ring_sweep(model, "both", duration=10.0, rate=rate, cutoff_hz=400.0,
                        damping=damping)
    freqs, zeta = sw.natural_frequencies_hz, sw.result.damping_ratios
    np.testing.assert_allclose(zeta, damping.ratios_for(freqs), rtol=1e-15)
    rel = sw.result.displacement_relative
    d = np.stack([rel["axial"], rel["radial"]])
    x = sweep.displacement(np.arange(d.shape[1]) / rate)
    res = identify_modes({"axial": d[0], "radial": d[1]}, rate, excitation=x, band=(5, 95))
    inband = (freqs > 5) & (freqs < 95)
    assert inband.sum() >= 3
    for m, f, z in zip(match(res.modes, freqs[inband]), freqs[inband], zeta[inband],
                       strict=True):
        assert m is not None
        assert m.frequency_hz == pytest.approx(f, rel=1e-4)
        assert m.damping_ratio == pytest.approx(z, rel=0.02)


@pytest.fixture(scope="module")
def sdypy_ema():
    return pytest.importorskip("sdypy.EMA")


def test_agrees_with_sdypy_ema_on_the_same_h1(sdypy_ema):
    """Cross-check (opt-in: pip install ringsuite[crosscheck]): sdypy-EMA's LSCF and
    stable-pole selection on the same whole-record H1 of four modes that ring down inside
    the record (its LSCF has no transient term, so the mode crossed last is left out)."""
    f, z, c = F[:4], Z[:4], C[:, :4]
    _, x, y = sweep_record(f, z, c, rate=RATE, snr_db=40.0, seed=1)
    mine = identify_modes({"axial": y[0], "radial": y[1]}, RATE, excitation=x,
                          fit_band=(5.0, 110.0))
    got = match(mine.modes, f)
    assert all(m is not None for m in got)
    X, Y = np.fft.rfft(x), np.fft.rfft(y, axis=1)
    freq = np.fft.rfftfreq(x.size, 1 / RATE)
    sel = freq <= 120.0
    ema = sdypy_ema.Model(frf=(Y / X)[:, sel], freq=freq[sel], lower=5, upper=110,
                          pol_order_high=40, frf_form="receptance")
    ema.get_poles("lscf", show_progress=False)
    ema.select_closest_poles([m.frequency_hz for m in got], f_window=2)
    for m, fe, ze, ft, zt in zip(got, ema.nat_freq, ema.nat_xi, f, z, strict=True):
        assert m.frequency_hz == pytest.approx(fe, rel=5e-4)
        assert m.damping_ratio == pytest.approx(ze, rel=0.05)
        assert fe == pytest.approx(ft, rel=1e-3) and ze == pytest.approx(zt, rel=0.10)


@pytest.mark.parametrize("ex, ey", [(1000, 1000), (-1000, 0), (0, 1000)])
def test_identification_is_scale_invariant(record, ex, ey):
    """Poles do not depend on the records' units, residues scale as response over
    excitation: records at 2^±1000 (about 1e±301) identify the same modes with residues
    2^(ey - ex) times (the LSCF's RMS normalisation overflowed near 1e300)."""
    _, x, y = record
    kw = {"band": (15.0, 50.0), "max_order": 16}
    ref = identify_modes({"axial": y[0]}, RATE, excitation=x, **kw)
    got = identify_modes({"axial": np.ldexp(y[0], ey)}, RATE, excitation=np.ldexp(x, ex),
                         **kw)
    assert ref.modes and len(got.modes) == len(ref.modes)
    for a, b in zip(got.modes, ref.modes, strict=True):
        assert a.frequency_hz == pytest.approx(b.frequency_hz, rel=1e-12)
        assert a.damping_ratio == pytest.approx(b.damping_ratio, rel=1e-9)
        assert a.residues["axial"] == pytest.approx(b.residues["axial"] * 2.0 ** (ey - ex),
                                                    rel=1e-9)
        assert a.coherence == pytest.approx(b.coherence, rel=1e-12)
