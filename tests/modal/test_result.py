"""The one modal result: its checks, its fraction lookup, its dictionary schema."""

import json
from dataclasses import dataclass

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.modal.fractions import FRACTION_KEYS, CentroidLine, kinetic_shares
from ringsuite.modal.result import ModalResult


@dataclass(frozen=True)
class Extras:
    tag: str

    def to_dict(self):
        return {"tag": self.tag}

    def mode_dict(self, i):
        return {"index": i}


def result(k=3, **change):
    s = np.linspace(0.0, 1.0, 5)
    rng = np.random.default_rng(4)
    u, v, w, phi = (rng.normal(size=(k, 5)) for _ in range(4))
    line = CentroidLine(s=s, u=u, v=v, w=w, phi=phi, weights=np.full(5, 0.25), area=1.0,
                        polar_moment=1.0)
    args = {"model": "beam", "bc": "free-free", "frequencies_hz": np.arange(1.0, k + 1),
            "shapes": rng.normal(size=(k, 7)), "kinds": ("in-plane",) * k,
            "kind_rule": "strain energy", "fractions": line.fractions(), "centroid_line": line,
            "rigid_frequencies_hz": np.zeros(6), "n_dof": 7, "cutoff_hz": float(k),
            "extras": Extras("x")}
    args.update(change)
    return ModalResult(**args)


def test_dict_schema_and_json():
    r = result()
    d = json.loads(json.dumps(r.to_dict()))
    assert set(d) == {"model", "bc", "n_dof", "kind_rule", "rigid_body_modes",
                      "rigid_frequencies_hz", "cutoff_hz", "modes", "extras"}
    assert d["rigid_body_modes"] == 6 and d["extras"] == {"tag": "x"}
    assert [m["extras"]["index"] for m in d["modes"]] == [0, 1, 2]
    assert list(d["modes"][0]["fractions"]) == list(FRACTION_KEYS)
    assert d["modes"][1]["frequency_hz"] == 2.0
    # every mode solved: no finite cut-off, and the dictionary stays strict JSON
    every = result(cutoff_hz=np.inf).to_dict()
    assert every["cutoff_hz"] is None
    json.dumps(every, allow_nan=False)


def test_fraction_lookup():
    r = result()
    parts = r.centroid_line.kinetic_parts()
    np.testing.assert_allclose(r.fraction("twist"), kinetic_shares(parts)[:, 3], rtol=1e-15)
    np.testing.assert_allclose(r.fraction("in_plane") + r.fraction("out_of_plane"), 1.0,
                               rtol=0, atol=1e-15)
    assert r.n_modes == 3 and np.allclose(r.omega, 2 * np.pi * r.frequencies_hz)
    with pytest.raises(RingsuiteError, match="unknown fraction"):
        r.fraction("extension")


def test_inconsistent_results_are_refused():
    with pytest.raises(RingsuiteError, match="one shape, kind"):
        result(kinds=("in-plane",) * 2)
    with pytest.raises(RingsuiteError, match="one shape, kind"):
        result(shapes=np.zeros((2, 7)))
    with pytest.raises(RingsuiteError, match="mode kinds"):
        result(kinds=("in-plane", "radial", "in-plane"))
