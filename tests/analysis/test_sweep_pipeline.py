"""The one sweep pipeline: run, analyse, classify, decimate (ringsuite.analysis.sweep_pipeline)."""

import numpy as np
import pytest

from ringsuite.analysis.sweep_pipeline import run_sweep_pipeline
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.dynamics.excitation import LinearSweep
from ringsuite.ring import BeamSection, Ring

TABLE3 = BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12)
RING = Ring(TABLE3, radius=44.5e-3, gap=10e-3)


@pytest.fixture(scope="module")
def swept():
    """A 10 -> 35 Hz sweep over 3 s: it crosses the first mode (~26 Hz) and stops below
    the second (~45 Hz)."""
    modes = solve_modes(build_model(RING, "clamped-free"), cutoff_hz=500.0)
    exc = LinearSweep(f0_hz=10.0, f1_hz=35.0, duration=3.0, envelope=(5e-4,))
    return modes, run_sweep_pipeline(modes, "both", duration=3.0, rate=1000.0,
                                     band=(5.0, 60.0), excitation=exc)


def test_the_crossed_mode_is_tagged_mode_and_the_last_response_end_of_sweep(swept):
    modes, sw = swept
    f1 = modes.frequencies_hz[0]
    assert 10.0 < f1 < 35.0 < modes.frequencies_hz[1]
    kinds = {r.kind for r in sw.response_frequencies}
    assert kinds <= {"mode", "end_of_sweep", "edge", "other"}
    found = sw.frequencies("mode")
    assert len(found) == 1
    r = next(r for r in sw.response_frequencies if r.kind == "mode")
    # within the wavelet's resolution of the eigen solve's frequency
    assert abs(found[0] - f1) <= 2 * r.frequency_resolution_hz
    # the forced response where the sweep stops is there, and tagged as such
    ends = sw.frequencies("end_of_sweep")
    assert ends and all(abs(f - 35.0) <= max(0.05 * 35.0, 4.0) for f in ends)
    assert sw.frequencies(None) == [r.frequency_hz for r in sw.response_frequencies]


def test_the_swept_band_rate_and_inputs_travel_with_the_result(swept):
    modes, sw = swept
    assert sw.swept_band_hz == pytest.approx((10.0, 35.0), abs=1e-12)
    assert sw.sweep_rate_hz_per_s == pytest.approx(25.0 / 3.0)
    assert sw.band_hz == (5.0, 60.0) and sw.rate_hz == 1000.0 and sw.duration_s == 3.0
    assert sw.sweep.modes is modes
    assert sw.sweep.result.truncation.cutoff_hz == 500.0   # the modes' cut-off, given once
    d = sw.to_dict()
    assert [r["kind"] for r in d["response_frequencies"]] == [
        r.kind for r in sw.response_frequencies]
    assert d["swept_band_hz"] == list(sw.swept_band_hz)


def test_stored_scalograms_are_decimated_in_time_only(swept):
    _, sw = swept
    full = sw.analysis.scalograms["axial"]
    kept = sw.stored_scalograms(columns=100)["axial"]
    step = full.t.size // 100
    np.testing.assert_array_equal(kept.t, full.t[::step])
    np.testing.assert_array_equal(kept.magnitude, full.magnitude[:, ::step])
    np.testing.assert_array_equal(kept.frequencies_hz, full.frequencies_hz)


def test_summary_and_repr_fit_on_a_screen(swept):
    _, sw = swept
    text = sw.summary()
    assert "natural frequencies crossed" in text and "end_of_sweep" in text
    assert len(text.splitlines()) < 25
    assert len(repr(sw)) < 400 and "array" not in repr(sw)


def test_decay_rates_after_the_passage_are_zeta_omega(swept):
    """A damped ring rings down after each passage at ζω_n (a free vibration's |W| on its
    row decays as e^{-ζω_n t}); where the sweep ends too soon after f_n, NaN."""
    modes, undamped = swept
    exc = LinearSweep(f0_hz=10.0, f1_hz=60.0, duration=5.0, envelope=(5e-4,))
    sw = run_sweep_pipeline(modes, "axial", duration=5.0, rate=1000.0, band=(5.0, 80.0),
                            excitation=exc, damping="zeta=0.01")
    f1, f2 = modes.frequencies_hz[:2]
    rates = sw.decay_rates()["axial"]
    assert rates[0] == pytest.approx(0.01 * 2 * np.pi * f1, rel=0.03)
    # f2: from 4 σ_f past it to 3 σ_t before the end is under the 0.5 s a fit needs
    window = (5.0 - 3 * 12 / (2 * np.pi * f2)) - (f2 + 4 * f2 / 12 - 10.0) / 10.0
    assert 0 < window < 0.5 and np.isnan(rates[1])
    assert np.all(np.isnan(rates[2:]))                  # never crossed
    # the undamped run's first mode rings on: no decay to speak of
    assert np.isnan(undamped.decay_rates()["axial"][0])  # 3 s: the window is too short


def test_the_plain_python_path_tags_too(swept):
    """response_frequencies(sweep_result) classifies as the pipeline does: the band comes
    from the result's own excitations, the natural frequencies from its modes."""
    from ringsuite.analysis.response_frequencies import response_frequencies

    _, sw = swept
    plain = response_frequencies(sw.sweep.result, band=sw.band_hz)
    assert [(r.frequency_hz, r.kind) for r in plain] == [
        (r.frequency_hz, r.kind) for r in sw.response_frequencies]
    assert "end_of_sweep" in {r.kind for r in plain}


def test_bad_inputs_are_named(swept):
    from types import SimpleNamespace

    from ringsuite.errors import RingsuiteError

    modes, _ = swept
    with pytest.raises(RingsuiteError, match="needs instantaneous_frequency"):
        run_sweep_pipeline(modes, excitation=SimpleNamespace(displacement=np.sin))
    free = solve_modes(build_model(RING, "free-free"), 4)
    with pytest.raises(RingsuiteError, match="bc='clamped-free'"):
        run_sweep_pipeline(free, duration=0.1)
    with pytest.raises(RingsuiteError, match="unknown excitation direction 'up'"):
        run_sweep_pipeline(modes, "up", duration=0.1)


def test_response_table_prints_the_magnitude_in_mm():
    """The one Table-5 text table (the API's summary and `ringsuite sweep` print it): a
    2 µm response reads 2.000e-03 mm, under a header in mm."""
    from ringsuite.analysis.sweep_pipeline import response_table

    text = response_table([(27.78, "axial", 2e-6, 1.5, "mode")])
    header, row = text.splitlines()
    assert "|W| [mm]" in header and "[m]" not in header.replace("[mm]", "")
    assert row.split() == ["1", "27.78", "axial", "2.000e-03", "1.50", "mode"]
