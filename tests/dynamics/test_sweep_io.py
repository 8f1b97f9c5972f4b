"""HDF5 round trip of a SweepResult, and `ringsuite analyse` on the stored file."""

import json

import h5py
import numpy as np
import pytest

from ringsuite.cli.main import main
from ringsuite.dynamics.base_excitation import run_base_excitation
from ringsuite.dynamics.excitation import paper_sweep
from ringsuite.dynamics.sweep_io import load_sweep, save_sweep
from ringsuite.errors import RingsuiteError


def test_round_trip_and_analyse(tmp_path, capsys):
    f = np.array([24.5, 42.1, 300.0])
    M, K = np.eye(3), np.diag((2 * np.pi * f) ** 2)
    res = run_base_excitation(M, K, {"axial": np.ones(3)}, {"axial": np.array([1.0, 0.5, 0.1]),
                                                             "pair": np.eye(3)[:2]},
                              paper_sweep(), duration=10.0, rate=1000.0,
                              truncation_window=0.1)
    path = save_sweep(res, tmp_path / "s" / "sweep.h5", inputs={"radius_m": 0.0445})
    back, inputs = load_sweep(path)
    assert inputs == {"radius_m": 0.0445}
    np.testing.assert_array_equal(back.t, res.t)
    for q in ("displacement", "velocity", "displacement_relative", "velocity_relative"):
        for name in ("axial", "pair"):
            np.testing.assert_array_equal(getattr(back, q)[name], getattr(res, q)[name])
    assert back.nfev == res.nfev and back.truncation.relative_error == res.truncation.relative_error
    assert "LinearSweep" in back.excitations["axial"]
    with h5py.File(path) as h:
        assert h["outputs/axial/velocity"].attrs["units"] == "m/s"
    rc = main(["analyse", str(path), "--time", "t",
               "--response", "axial=outputs/axial/displacement_relative", "--json"])
    assert rc == 0
    found = json.loads(capsys.readouterr().out)["response_frequencies"]
    assert [round(r["frequency_hz"]) for r in found] == [24, 42]


def test_not_a_sweep_file(tmp_path):
    p = tmp_path / "x.h5"
    with h5py.File(p, "w") as h:
        h["a"] = [1.0]
    with pytest.raises(RingsuiteError, match="not a ringsuite sweep"):
        load_sweep(p)
