import os
import pickle

import h5py
import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.study import store as store_mod
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.schema import validate_store
from ringsuite.study.store import StoredCase, StudyHeader, open_study, write_store

HEADER = StudyHeader(name="demo", kinds=("k1", "k2"), description="a demo",
                     outputs=("modes",), renderer="", order=7, study_file="studies/demo.toml",
                     study_text="[study]\nname = \"demo\"\n", study_sha256="ab" * 32)


def _result(scale: float = 1.0) -> CaseResult:
    rng = np.random.default_rng(0)
    table = Table.from_columns([
        ("mode", np.arange(1, 4), "1"),
        ("frequency", scale * np.array([77.2, 212.8, 417.2]), "Hz"),
        ("plane", np.array(["out", "in", "out"]), ""),
        ("coupled", np.array([True, False, True]), ""),
    ])
    return CaseResult(
        attrs={"L": (0.262 * scale, "m"), "n": (15, "1"), "ok": (True, ""),
               "label": ("équivalent", ""), "peaks": ([24.5, 42.1], "Hz"),
               "names": (["a", "bb"], ""), "nan": (float("nan"), "Hz")},
        arrays={
            "f64": (scale * rng.standard_normal((3, 4)), "m"),
            "f32": (rng.standard_normal(5).astype(np.float32), "Pa"),
            "i32": (np.arange(6, dtype=np.int32).reshape(2, 3), "1"),
            "u8": (np.arange(4, dtype=np.uint8), "1"),
            "c128": (np.array([1 + 2j, -3j]), "m"),
            "bools": (np.array([[True, False], [False, True]]), ""),
            "strings": (np.array(["x", "yy", "zzz"]), ""),
            "scalar0d": (np.array(3.5), "s"),
            "empty": (np.zeros((0, 3)), "m"),
            "big": (np.linspace(0, 1, 10000).reshape(100, 100), "m"),
        },
        tables={"modes": table},
    )


def _case(cid: str, scale: float = 1.0, kind: str = "k1") -> StoredCase:
    return StoredCase(cid, kind, f"hash-{cid}-{scale}", "code1",
                      {"E": 180e9, "n_modes": 4, "bc": "free-free", "flag": False,
                       "Ls": [0.1, 0.2], "tags": ["p", "q"]},
                      {"E": "Pa", "n_modes": "1", "bc": "", "flag": "", "Ls": "m", "tags": ""},
                      _result(scale), elapsed_s=0.25)


def test_round_trip_of_every_quantity(tmp_path):
    cases = [_case("a"), _case("b-2", 2.0, kind="k2")]
    tables = {"fit": Table.from_columns([("R", [0.0445], "m"), ("gap", [0.01], "m")])}
    p = write_store(tmp_path / "demo.h5", HEADER, cases, tables=tables)
    assert validate_store(p) == []
    s = open_study(p)
    assert s.header == HEADER
    assert list(s.cases) == ["a", "b-2"]
    for c in cases:
        back = s.cases[c.case_id]
        assert back == c                     # inputs, units, hash, all outputs
        assert back.elapsed_s == 0.25
        for name, q in c.result.arrays.items():
            got = back.result.arrays[name].value
            assert got.shape == q.value.shape and got.dtype.kind == q.value.dtype.kind
            if q.value.dtype.kind in "iufc":
                assert got.dtype == q.value.dtype
        assert type(back.inputs["n_modes"]) is int
        assert type(back.inputs["flag"]) is bool
        assert back.inputs["tags"] == ["p", "q"]
        assert back.result.attrs["label"].value == "équivalent"
        assert back.result.tables["modes"].units["frequency"] == "Hz"
    assert s.tables["fit"] == tables["fit"]
    assert s.provenance["h5py_version"] == h5py.__version__
    assert s.provenance["numpy_version"] == np.__version__
    assert s.array("b-2", "f64").shape == (3, 4)
    assert s.unit("a", "E") == "Pa" and s.unit("a", "L") == "m"
    # results are frozen
    with pytest.raises(ValueError):
        s.array("a", "f64")[0, 0] = 1.0
    with pytest.raises(TypeError):
        s.cases["a"].inputs["E"] = 1.0


def test_units_are_recorded_as_sibling_attributes(tmp_path):
    p = write_store(tmp_path / "demo.h5", HEADER, [_case("a")])
    with h5py.File(p) as f:
        g = f["cases/a"]
        assert g.attrs["E"] == 180e9 and g.attrs["E__unit"] == "Pa"
        assert g["outputs"].attrs["L__unit"] == "m"
        assert g["arrays/f64"].attrs["unit"] == "m"
        assert list(g["tables/modes"].attrs["columns"]) == ["mode", "frequency", "plane",
                                                            "coupled"]
        assert g["tables/modes/frequency"].attrs["unit"] == "Hz"
        assert f.attrs["study_text"].startswith("[study]")


def test_stacked_table_and_summary(tmp_path):
    s = open_study(write_store(tmp_path / "demo.h5", HEADER, [_case("a"), _case("b", 2.0)]))
    t = s.table("modes")
    assert t.columns[0] == "case" and len(t) == 6
    np.testing.assert_allclose(t["frequency"][3:], 2 * t["frequency"][:3])
    summary = s.table("cases")
    assert list(summary["case"]) == ["a", "b"]
    assert summary.units["E"] == "Pa"
    np.testing.assert_allclose(summary["L"], [0.262, 0.524])
    with pytest.raises(RingsuiteError, match="no table 'nope'"):
        s.table("nope")
    with pytest.raises(RingsuiteError, match="no case"):
        s.case("zz")
    with pytest.raises(RingsuiteError, match="no array"):
        s.array("a", "zz")


def test_validate_store_names_missing_pieces(tmp_path):
    p = write_store(tmp_path / "demo.h5", HEADER, [_case("a")])
    with h5py.File(p, "a") as f:
        del f.attrs["study_sha256"]
        del f["cases/a"].attrs["_input_hash"]
        del f["cases/a"].attrs["E__unit"]
        del f["cases/a/arrays/f64"].attrs["unit"]
        del f["cases/a/tables/modes/plane"]
        f["cases/a"].attrs["_complete"] = False
    problems = "\n".join(validate_store(p))
    for piece in ("study_sha256", "_input_hash", "E__unit", "arrays/f64: missing attribute "
                  "'unit'", "missing column dataset 'plane'", "not complete"):
        assert piece in problems
    with pytest.raises(RingsuiteError, match="not a valid ringsuite store"):
        open_study(p)


def test_validate_non_hdf5_file(tmp_path):
    bad = tmp_path / "x.h5"
    bad.write_text("not hdf5")
    assert "cannot open" in validate_store(bad)[0]
    with pytest.raises(FileNotFoundError):
        open_study(tmp_path / "missing.h5")


def test_interrupted_write_leaves_old_file_and_no_temp(tmp_path, monkeypatch):
    p = write_store(tmp_path / "demo.h5", HEADER, [_case("a")])
    umask = os.umask(0)
    os.umask(umask)
    assert p.stat().st_mode & 0o777 == 0o666 & ~umask     # not mkstemp's 0600
    os.chmod(p, 0o640)
    mode = 0o640
    before = open_study(p)
    real = store_mod._write_case
    calls = []

    def boom(group, case):
        calls.append(case.case_id)
        if len(calls) == 2:
            raise KeyboardInterrupt("simulated interruption mid-write")
        real(group, case)

    monkeypatch.setattr(store_mod, "_write_case", boom)
    with pytest.raises(KeyboardInterrupt):
        write_store(p, HEADER, [_case("x", 3.0), _case("y", 4.0)])
    assert calls == ["x", "y"]
    assert sorted(os.listdir(tmp_path)) == ["demo.h5"]
    assert p.stat().st_mode & 0o777 == mode                # permissions kept
    assert validate_store(p) == []
    after = open_study(p)
    assert list(after.cases) == ["a"] and after.cases["a"] == before.cases["a"]


def test_results_pickle_for_process_pools():
    r = _result()
    assert pickle.loads(pickle.dumps(r)) == r
    c = _case("a")
    assert pickle.loads(pickle.dumps(c.result.tables["modes"])) == c.result.tables["modes"]


def test_bad_results_are_rejected():
    with pytest.raises(RingsuiteError, match="unit"):
        CaseResult(attrs={"x": 1.0})
    with pytest.raises(RingsuiteError, match="invalid"):
        CaseResult(arrays={"_x": ([1.0], "m")})
    with pytest.raises(RingsuiteError, match="different lengths"):
        Table.from_columns([("a", [1, 2], "m"), ("b", [1], "m")])
    with pytest.raises(RingsuiteError, match="1-D"):
        Table.from_columns([("a", [[1, 2]], "m")])
    with pytest.raises(RingsuiteError, match="object arrays"):
        CaseResult(arrays={"x": (np.array([None, 1]), "m")})
    with pytest.raises(RingsuiteError, match="needs a unit"):
        StoredCase("a", "k", "h", "c", {"E": 1.0}, {}, CaseResult())
    with pytest.raises(RingsuiteError, match="duplicate case ids"):
        write_store("/tmp/never.h5", HEADER, [_case("a"), _case("a")])
