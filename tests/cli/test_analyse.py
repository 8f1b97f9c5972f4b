"""`ringsuite analyse`: CSV/HDF5 records end to end, units, plots, errors."""

import json

import h5py
import numpy as np
import pytest

from ringsuite.analysis.records import read_record, signal_scale
from ringsuite.cli.main import main
from ringsuite.errors import RingsuiteError

FS = 1000.0


@pytest.fixture(scope="module")
def record(tmp_path_factory):
    """Synthetic ring-like response: tones that ring after a sweep passes them (mm)."""
    t = np.arange(int(10 * FS)) / FS
    f_exc = 9.9 * t + 0.5
    exc = 0.5 * np.sin(9.9 * np.pi * t**2 + np.pi * t)
    ax = np.zeros_like(t)
    rad = np.zeros_like(t)
    for f, a_ax, a_rad in ((24.5, 1.0, 0.1), (42.1, 0.4, 0.02), (76.2, 0.03, 0.6)):
        on = np.clip((f_exc - f) / 2.0, 0, 1)  # switched on as the sweep passes
        ax += a_ax * on * np.sin(2 * np.pi * f * t)
        rad += a_rad * on * np.sin(2 * np.pi * f * t)
    d = tmp_path_factory.mktemp("rec")
    csv_path = d / "rec.csv"
    np.savetxt(csv_path, np.column_stack([t, exc, ax, rad]), delimiter=",",
               header="time,exc,ldv_ax,ldv_rad", comments="")
    h5_path = d / "rec.h5"
    with h5py.File(h5_path, "w") as f:
        f["time"] = t * 1e3  # ms
        f["ldv/ax"] = ax
        f["ldv/rad"] = rad
        f["exc"] = exc
    return csv_path, h5_path


def test_csv_json_end_to_end(record, capsys, tmp_path):
    csv_path, _ = record
    prefix = tmp_path / "fig"
    rc = main(["analyse", str(csv_path), "--time", "time", "--excitation", "exc",
               "--excitation-units", "mm", "--response", "axial=ldv_ax",
               "--response", "radial=ldv_rad", "--response-units", "mm",
               "--plot", str(prefix), "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    rf = out["response_frequencies"]
    assert [round(r["frequency_hz"]) for r in rf] == [24, 42, 76]
    assert [r["direction"] for r in rf] == ["axial", "axial", "radial"]
    assert rf[0]["magnitude"] == pytest.approx(1e-3, rel=0.05)  # 1 mm -> SI
    for r in rf:   # the wavelet's resolution at each ridge peak (n_cycles = 12, the default)
        assert r["frequency_resolution_hz"] == pytest.approx(r["frequency_hz"] / 12, rel=1e-9)
        assert r["time_resolution_s"] * r["frequency_resolution_hz"] == pytest.approx(
            1 / (2 * np.pi), rel=1e-12)
    assert out["sample_rate_hz"] == pytest.approx(FS)
    assert set(out["h1_peaks"]) == {"axial", "radial"}
    for name in ("scalogram-axial", "scalogram-radial", "h1"):
        png = tmp_path / f"fig-{name}.png"
        assert png.exists() and png.read_bytes()[:4] == b"\x89PNG"
        assert str(png) in out["plots"]


def test_hdf5_text_output(record, capsys):
    _, h5_path = record
    rc = main(["analyse", str(h5_path), "--time", "time", "--time-units", "ms",
               "--response", "axial=ldv/ax", "--response", "radial=ldv/rad"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "Response frequencies" in text and "24." in text and "radial" in text


def test_cli_errors_exit_2(record, capsys, tmp_path):
    csv_path, _ = record
    assert main(["analyse", str(csv_path), "--time", "time", "--response", "nope"]) == 2
    assert "no column" in capsys.readouterr().err
    assert main(["analyse", str(tmp_path / "missing.csv"), "--response", "x"]) == 2
    assert "not found" in capsys.readouterr().err
    assert main(["analyse", str(csv_path), "--time", "time", "--response", "ldv_ax",
                 "--response-units", "furlong"]) == 2
    assert "unknown signal units 'furlong': a displacement LENGTH" in capsys.readouterr().err
    assert main(["analyse", str(csv_path), "--time", "time", "--response", "ldv_ax",
                 "--response", "ldv_rad"]) == 2
    assert "distinct" in capsys.readouterr().err


def test_signal_units():
    assert signal_scale("mm") == (1e-3, "displacement")
    assert signal_scale("mm/s") == (1e-3, "velocity")
    assert signal_scale("m/s^2") == (1.0, "acceleration")
    assert signal_scale("g")[0] == pytest.approx(9.80665)


def test_record_errors(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("t,x\n0,1\n1,2\n3,4\n" + "".join(f"{4 + i},{i}\n" for i in range(20)))
    with pytest.raises(RingsuiteError, match="uniformly"):
        read_record(p, "t", {"axial": ("x", "m")})
    q = tmp_path / "rec.xlsx"
    q.write_text("x")
    with pytest.raises(RingsuiteError, match="format"):
        read_record(q, "t", {"axial": ("x", "m")})
    r = tmp_path / "short.csv"
    r.write_text("t,x\n0,1\n1,2\n")
    with pytest.raises(RingsuiteError, match="16 samples"):
        read_record(r, "t", {"axial": ("x", "m")})
    s = tmp_path / "noheader.csv"
    s.write_text("".join(f"{i * 0.01},{i}\n" for i in range(20)))
    rec = read_record(s, "0", {"axial": ("1", "mm")})
    assert rec.sample_rate == pytest.approx(100.0)
    np.testing.assert_allclose(rec.columns["axial"], np.arange(20) * 1e-3)


def test_records_near_the_float_limits_give_the_same_answer(record, capsys, tmp_path):
    """A record in any finite unit is analysed the same: every column times 1e300 (the
    Welch squares overflowed: H1 peaks lost, γ² nan) or 1e-300 (its power underflowed:
    'no content in the band') gives the same response frequencies, and H1 peaks at the
    same frequencies (issue 20, records with huge values)."""
    csv_path, _ = record
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1)

    def run(scale, name):
        path = tmp_path / name
        np.savetxt(path, np.column_stack([data[:, 0], scale * data[:, 1:]]), delimiter=",",
                   header="time,exc,ldv_ax,ldv_rad", comments="")
        assert main(["analyse", str(path), "--time", "time", "--excitation", "exc",
                     "--response", "axial=ldv_ax", "--no-modes", "--json", "--quiet"]) == 0
        return json.loads(capsys.readouterr().out)

    ref = run(1.0, "one.csv")
    for scale in (1e300, 1e-300):
        got = run(scale, f"s{scale:g}.csv")
        assert ([r["frequency_hz"] for r in got["response_frequencies"]]
                == pytest.approx([r["frequency_hz"] for r in ref["response_frequencies"]],
                                 rel=1e-9))
        peaks, ref_peaks = got["h1_peaks"]["axial"], ref["h1_peaks"]["axial"]
        assert ref_peaks and len(peaks) == len(ref_peaks)
        for p, q in zip(peaks, ref_peaks, strict=True):
            assert p["frequency_hz"] == pytest.approx(q["frequency_hz"], rel=1e-9)
            assert p["magnitude"] == pytest.approx(q["magnitude"], rel=1e-9)
            assert p["coherence"] == pytest.approx(q["coherence"], rel=1e-6, abs=1e-12)


def test_an_h1_beyond_the_float_range_names_the_columns(record, capsys, tmp_path):
    csv_path, _ = record
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    path = tmp_path / "far.csv"
    np.savetxt(path, np.column_stack([data[:, 0], 1e-300 * data[:, 1], 1e300 * data[:, 2]]),
               delimiter=",", header="time,exc,ldv_ax", comments="")
    assert main(["analyse", str(path), "--time", "time", "--excitation", "exc",
                 "--response", "axial=ldv_ax", "--no-modes", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: --response axial=ldv_ax against "
                                               "--excitation exc of ")
    assert "float range" in err[0] and "units" in err[0]
