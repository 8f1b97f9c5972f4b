"""Replay a batch of bad and edge inputs against the ``ringsuite`` command line, as a new
user would type them, and classify every answer (issue 20).

Each case runs ``python -m ringsuite ...`` in a fresh scratch folder holding the inputs
below, under a memory limit (``prlimit --as``) and a wall-time limit, and is answered
well when:

- ``error`` cases: exit status 2 (1 for a failed output after printing), exactly one
  ``error:`` line on stderr containing the case's words, no traceback, no file left
  behind, answered within :data:`QUICK` seconds of CPU (a refusal must come before the
  work);
- ``ok`` cases: exit status 0, no ``error:`` line, no traceback;
- ``any`` cases: either of the above;
- ``help``: the usage printed, exit status 1 (``ringsuite`` alone).

Cases marked ``nobody`` run without the capabilities that let root read and write
everything (``setpriv --bounding-set=-dac_override,-dac_read_search``), so that unreadable
files and unwritable folders are what they are for a user.

Usage::

    python tools/bad_input_batch.py [--only ID_PREFIX] [--jobs N] [--timeout S] [--json OUT]

It prints one line per case (``ok``/``BAD`` and why) and the counts; exit status 1 when a
case was answered badly. Not part of the test run (it starts ~280 processes); the
representative cases live in ``tests/cli/test_bad_input.py``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

#: Memory limit of one case [B] (address space, ``prlimit --as``).
MEMORY_LIMIT = 4_000_000_000
#: CPU seconds within which a refusal must come (the work must not run first).
QUICK = 15.0

R = ["--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm"]
RECT = ["--rect", "3.244mm", "1.067mm", "--radius", "44.5mm", "--gap", "12mm"]
FS = ["--section", "paper_table3", "--bore", "89mm"]
BR = ["--section", "paper_table3", "--radius-is", "outer", "--radius", "45.1mm", "--gap",
      "12mm", "--bore", "89mm"]
REC = ["rec.csv", "--response", "y", "--excitation", "x"]
QF = ["--mesh", "coarse", "--modes", "2", "--no-estimate"]       # a quick fea
SW = ["--duration", "0.5", "--rate", "1kHz", "--cutoff", "300"]   # a quick sweep
ST = ["--out", "res", "--quiet", "--jobs", "1"]


def _study(name: str, body: str, kind: str = "euler_beam") -> str:
    head = f'[study]\nname = "{name}"\n' + (f'kind = "{kind}"\n' if kind else "")
    return head + body


#: Study files of the batch: file name -> text.
STUDY_FILES = {
    "unknown_study_key.toml": _study("u1", 'colour = "red"\n[[case]]\nL = 0.26\n'),
    "unknown_param.toml": _study("u2", "[[case]]\nL = 0.26\nLength = 0.3\n"),
    "wrong_type.toml": _study("u3", '[[case]]\nL = 0.26\nn_modes = "eight"\n'),
    "float_int.toml": _study("u4", "[[case]]\nL = 0.26\nn_modes = 2.5\n"),
    "unit_typo.toml": _study("u5", '[[case]]\nL = "26cmm"\n'),
    "unit_dim.toml": _study("u6", '[[case]]\nL = "26Hz"\n'),
    "empty_sweep.toml": _study("u7", "[sweep]\nL = []\n"),
    "huge_grid.toml": _study("u8", "[[grid]]\n" + "".join(
        f"{k} = [{', '.join(str(v) for v in np.linspace(a, b, 100))}]\n"
        for k, a, b in (("L", 0.2, 0.3), ("E", 1e11, 2e11), ("rho", 7e3, 8e3),
                        ("A", 3e-6, 4e-6)))),
    "dup_key.toml": _study("u9", "[[case]]\nL = 0.26\nL = 0.27\n"),
    "dup_id.toml": _study("u10", '[[case]]\nid = "a"\nL = 0.26\n[[case]]\nid = "a"\nL = 0.3\n'),
    "no_kind.toml": _study("u11", "[[case]]\nL = 0.26\n", kind=""),
    "bad_kind.toml": _study("u12", "[[case]]\nL = 0.26\n", kind="euler_bean"),
    "no_study.toml": "[[case]]\nL = 0.26\n",
    "name_slash.toml": _study("../evil", "[[case]]\nL = 0.26\n"),
    "name_empty.toml": _study("", "[[case]]\nL = 0.26\n"),
    "n_modes_0.toml": _study("u13", "[[case]]\nL = 0.26\nn_modes = 0\n"),
    "n_modes_neg.toml": _study("u14", "[[case]]\nL = 0.26\nn_modes = -3\n"),
    "L_nan.toml": _study("u15", "[[case]]\nL = nan\n"),
    "L_inf.toml": _study("u16", "[[case]]\nL = inf\n"),
    "L_neg.toml": _study("u17", "[[case]]\nL = -0.26\n"),
    "L_bool.toml": _study("u18", "[[case]]\nL = true\n"),
    "L_list.toml": _study("u19", "[[case]]\nL = [0.2, 0.3]\n"),
    "both_L_f1.toml": _study("u20", "[[case]]\nL = 0.26\nf1_target = 77.2\n"),
    "neither.toml": _study("u21", "[[case]]\nbc = \"free-free\"\n"),
    "syntax.toml": _study("u22", "[[case]\nL = 0.26\n"),
    "no_cases.toml": _study("u23", ""),
    "bad_output.toml": _study("u24", 'outputs = ["nonsense"]\n[[case]]\nL = 0.26\n'),
    "order_str.toml": _study("u25", 'order = "first"\n[[case]]\nL = 0.26\n'),
    "from_missing.toml": _study("u26", '[[case]]\nL = {from = "nostudy", case = "a", '
                                       'output = "L"}\n'),
    "grid_empty_axis.toml": _study("u27", "[[grid]]\nL = []\nE = [1e11]\n"),
    "bc_bad.toml": _study("u28", '[[case]]\nL = 0.26\nbc = "clamped"\n'),
    "beam_nodes_huge.toml": _study("u29", "[[case]]\nsection = \"paper_table3\"\n"
                                          "n = 100000000\n", kind="beam_modes"),
    "beam_section_props.toml": _study("u30", '[[case]]\nsection = "paper_table3"\n'
                                             "area = 3e-6\n", kind="beam_modes"),
    "beam_R_zero.toml": _study("u31", '[[case]]\nsection = "paper_table3"\nR = 0\n',
                               kind="beam_modes"),
    "beam_gap_huge.toml": _study("u32", '[[case]]\nsection = "paper_table3"\n'
                                        'gap = "1m"\n', kind="beam_modes"),
    "material_typo.toml": _study("u33", '[[case]]\nsection = "paper_table3"\n'
                                        'material = "steel"\n', kind="beam_modes"),
    "defaults_unknown.toml": _study("u34", "[defaults]\nfoo = 1\n[[case]]\nL = 0.26\n"),
    "case_kind_conflict.toml": _study("u35", '[[case]]\nkind = "beam_modes"\nL = 0.26\n'),
    "sweep_not_list.toml": _study("u36", "[sweep]\nL = 0.26\n"),
    "unknown_table.toml": _study("u37", "[[cases]]\nL = 0.26\n"),
    "nu_bad.toml": _study("u38", '[[case]]\nsection = "paper_table3"\nnu = 0.7\n',
                          kind="beam_modes"),
}

#: Paper lists for ``reproduce --paper``.
PAPER_FILES = {
    "paper_unknown.toml": 'studies = ["nosuch"]\n',
    "paper_empty_list.toml": "studies = []\n",
    "paper_wrong_key.toml": 'stuides = ["euler_check"]\n',
}


def _record(path: Path, t: np.ndarray, cols: dict[str, np.ndarray]) -> None:
    np.savetxt(path, np.column_stack([t, *cols.values()]), delimiter=",",
               header=",".join(["t", *cols]), comments="")


def make_inputs(d: Path, python: str) -> None:
    """The files and stores the cases name, written into ``d``."""
    binary = b"\xff\xfe\x00\x01PK\x03\x04 binary\x00\x00"
    for ext in ("csv", "json", "dxf", "svg", "toml", "h5", "txt"):
        (d / f"bin.{ext}").write_bytes(binary)
        (d / f"empty.{ext}").write_bytes(b"")
    for name in ("adir", "adir.csv", "adir.json", "adir.toml", "adir.h5", "adir.dxf"):
        (d / name).mkdir()
    (d / "ro").mkdir()
    (d / "secret.json").write_text('{"units": "mm", "outer": [[0,0],[3,0],[3,1],[0,1]]}')
    (d / "secret.csv").write_text("t,y\n" + "".join(f"{i / 100},{i}\n" for i in range(40)))
    sq = [[0, 0], [3, 0], [3, 1], [0, 1]]
    js = {
        "drawing.json": {"units": "mm", "outer": sq},
        "bowtie.json": {"units": "mm", "outer": [[0, 0], [3, 1], [3, 0], [0, 1]]},
        "collinear.json": {"units": "mm", "outer": [[0, 0], [1, 0], [2, 0], [3, 0]]},
        "two_points.json": {"units": "mm", "outer": [[0, 0], [3, 0]]},
        "dup_points.json": {"units": "mm", "outer": [[0, 0], [3, 0], [3, 0], [3, 1], [0, 1]]},
        "tiny.json": {"units": "m", "outer": [[0, 0], [1e-9, 0], [1e-9, 1e-9], [0, 1e-9]]},
        "hole_outside.json": {"units": "mm", "outer": sq,
                              "holes": [[[5, 0.2], [5, 0.8], [6, 0.8], [6, 0.2]]]},
        "hole_overlap.json": {"units": "mm", "outer": sq,
                              "holes": [[[2, 0.2], [2, 0.8], [4, 0.8], [4, 0.2]]]},
        "unknown_key.json": {"units": "mm", "outter": sq},
        "extra_key.json": {"units": "mm", "outer": sq, "colour": "red"},
        "bad_units.json": {"units": "furlong", "outer": sq},
        "outer_str.json": {"units": "mm", "outer": "square"},
        "list.json": sq,
        "outer_3d.json": {"units": "mm", "outer": [[0, 0, 0], [3, 0, 0], [3, 1, 0]]},
        "null_coord.json": {"units": "mm", "outer": [[0, 0], [3, None], [3, 1], [0, 1]]},
        "str_coord.json": {"units": "mm", "outer": [[0, 0], [3, "a"], [3, 1], [0, 1]]},
        "bool_coord.json": {"units": "mm", "outer": [[0, 0], [3, True], [3, 1], [0, 1]]},
        "huge_json.json": {"units": "mm", "outer": [[0, 0], [1e300, 0], [1e300, 1e300],
                                                    [0, 1e300]]},
        "needle.json": {"units": "mm", "outer": [[0, 0], [3, 0], [3, 1e-9], [0, 1e-9]]},
    }
    for name, obj in js.items():
        (d / name).write_text(json.dumps(obj))
    (d / "nan_coord.json").write_text('{"units": "mm", "outer": [[0,0],[3,NaN],[3,1],[0,1]]}')
    (d / "inf_coord.json").write_text('{"units": "mm", "outer": [[0,0],[3,Infinity],[3,1],'
                                      '[0,1]]}')
    (d / "trailing.json").write_text('{"units": "mm", "outer": [[0,0],[3,0],[3,1],[0,1]],}')
    (d / "drawing.txt").write_text(json.dumps(js["drawing.json"]))
    (d / "drawing").write_text(json.dumps(js["drawing.json"]))
    (d / "text_coord.csv").write_text("# units: mm\ny,z\n0,0\n3,zero\n3,1\n0,1\n")
    (d / "one_col.csv").write_text("# units: mm\ny\n0\n3\n3\n0\n")
    (d / "header_only.csv").write_text("# units: mm\ny,z\n")
    (d / "semicolon.csv").write_text("# units: mm\ny;z\n0;0\n3;0\n3;1\n0;1\n")
    (d / "comma_decimal.csv").write_text('# units: mm\ny,z\n"0,0","0,0"\n"3,5","0,0"\n'
                                         '"3,5","1,0"\n"0,0","1,0"\n')
    (d / "nopath.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg"></svg>')
    (d / "badxml.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L')
    (d / "nopoly.dxf").write_text("0\nSECTION\n2\nENTITIES\n0\nENDSEC\n0\nEOF\n")
    # properties files
    props = subprocess.run([python, "-m", "ringsuite", "section", "paper_table3", "--json"],
                           capture_output=True, text=True, check=True).stdout
    (d / "props.json").write_text(props)
    p = json.loads(props)
    bad = dict(p)
    bad.pop("area", None)
    (d / "props_missing.json").write_text(json.dumps(bad))
    neg = dict(p, area=-abs(p.get("area", 1e-6)))
    (d / "props_negative.json").write_text(json.dumps(neg))
    (d / "props_nan.json").write_text(json.dumps(p).replace(str(p["area"]), "NaN", 1))
    (d / "props_str.json").write_text(json.dumps(dict(p, area="big")))
    # records
    t = np.arange(2000) / 1000.0
    x = np.sin(2 * np.pi * (1 + 10 * t) * t)
    y = np.sin(2 * np.pi * 30 * t) + 0.1 * x
    _record(d / "rec.csv", t, {"x": x, "y": y})
    shutil.copy(d / "rec.csv", d / "rec.txt")
    _record(d / "rec_ms.csv", t * 1e3, {"x": x, "y": y})
    _record(d / "one_row.csv", t[:1], {"x": x[:1], "y": y[:1]})
    _record(d / "two_rows.csv", t[:2], {"x": x[:2], "y": y[:2]})
    _record(d / "nonmono.csv", np.r_[t[:500], t[400:900]], {"x": x[:1000], "y": y[:1000]})
    _record(d / "dup_time.csv", np.r_[t[:500], t[499:999]], {"x": x[:1000], "y": y[:1000]})
    tj = t + 1e-4 * np.sin(np.arange(t.size))
    _record(d / "irregular.csv", tj, {"x": x, "y": y})
    _record(d / "const_time.csv", np.zeros(100), {"x": x[:100], "y": y[:100]})
    _record(d / "time_only.csv", t, {})
    yi = y.copy()
    yi[50] = np.inf
    _record(d / "inf.csv", t, {"x": x, "y": yi})
    txy = list(zip(t, x, y, strict=True))
    (d / "text_cell.csv").write_text("t,x,y\n" + "".join(
        f"{a},{b},{'oops' if i == 10 else c}\n" for i, (a, b, c) in enumerate(txy)))
    (d / "semicolon_rec.csv").write_text("t;x;y\n" + "".join(
        f"{a};{b};{c}\n" for a, b, c in txy))
    (d / "no_header.csv").write_text("".join(f"{a},{b},{c}\n" for a, b, c in txy))
    (d / "dup_col.csv").write_text("t,y,y\n" + "".join(
        f"{a},{b},{c}\n" for a, b, c in txy))
    (d / "empty_name.csv").write_text("t,,y\n" + "".join(
        f"{a},{b},{c}\n" for a, b, c in txy))
    (d / "utf16.csv").write_bytes(("t,x,y\n" + "".join(
        f"{a},{b},{c}\n" for a, b, c in txy)).encode("utf-16"))
    _record(d / "short.csv", t[:10], {"x": x[:10], "y": y[:10]})
    # free-shape and bore files
    (d / "pattern_ok.csv").write_text("# units: deg, N/m\n" + "".join(
        f"{a},100\n" for a in range(0, 361, 10)))
    (d / "pattern_neg.csv").write_text("# units: deg, N/m\n" + "".join(
        f"{a},{-100 if a == 180 else 100}\n" for a in range(0, 361, 10)))
    (d / "pattern_nan.csv").write_text("# units: deg, N/m\n" + "".join(
        f"{a},{'nan' if a == 90 else 100}\n" for a in range(0, 361, 10)))
    (d / "pattern_nounits.csv").write_text("".join(f"{a},100\n" for a in range(0, 361, 10)))
    (d / "contour_header.csv").write_text("# format: polar\n# units: mm\n")
    (d / "contour_nan.csv").write_text("# format: polar\n# units: mm\n" + "".join(
        f"{a},{'nan' if a == 90 else 46}\n" for a in range(10, 351, 5)))
    (d / "contour_fmt.csv").write_text("# format: spiral\n# units: mm\n" + "".join(
        f"{a},46\n" for a in range(10, 351, 5)))
    (d / "prof_header.csv").write_text("# units: mm\nangle_deg, r_mm\n")
    (d / "prof_nan.csv").write_text("# units: mm\n" + "".join(
        f"{a},{'nan' if a == 90 else 44.5}\n" for a in range(0, 360, 10)))
    (d / "prof_nounits.csv").write_text("".join(f"{a},44.5\n" for a in range(0, 360, 10)))
    # stores: a sweep store and a study store
    run = dict(cwd=d, capture_output=True, text=True, check=True)
    subprocess.run([python, "-m", "ringsuite", "sweep", *R, *SW, "--out", "s.h5", "--quiet"],
                   **run)
    subprocess.run([python, "-m", "ringsuite", "study",
                    str(Path(__file__).resolve().parents[1] / "studies" / "euler_check.toml"),
                    "--out", "res", "--quiet", "--jobs", "1"], **run)
    (d / "sweeps").mkdir()
    shutil.copy(d / "s.h5", d / "sweeps" / "s.h5")
    (d / "badstores").mkdir()
    (d / "badstores" / "bad.h5").write_bytes(b"not an HDF5 file\n" * 8)
    (d / "emptydir").mkdir()
    for name, text in {**STUDY_FILES, **PAPER_FILES}.items():
        (d / name).write_text(text)
    shutil.copy(d / "unknown_param.toml", d / "study.txt")
    shutil.copy(d / "unknown_param.toml", d / "study.json")


EULER = str(Path(__file__).resolve().parents[1] / "studies" / "euler_check.toml")

# (id, class, argv, expect, words) ; expect: error | ok | any ; words: in the error line
CASES: list[tuple] = []


def case(cid, cls, argv, expect="error", words=(), nobody=False):
    CASES.append((cid, cls, list(argv), expect, tuple(words), nobody))


def _section_cases():
    c = "files"
    for f in ("missing.json", "empty.json", "empty.csv", "empty.dxf", "empty.svg", "bin.svg",
              "bin.txt", "drawing.txt", "drawing", "adir", "adir.dxf", "s.h5", "rec.csv",
              "badxml.svg", "nopath.svg", "nopoly.dxf", "text_coord.csv", "one_col.csv",
              "header_only.csv", "semicolon.csv", "comma_decimal.csv", "unknown_key.json",
              "bad_units.json", "outer_str.json", "list.json", "outer_3d.json",
              "null_coord.json", "str_coord.json", "bool_coord.json", "nan_coord.json",
              "inf_coord.json", "trailing.json", "bowtie.json", "collinear.json",
              "two_points.json", "hole_outside.json", "hole_overlap.json", "huge_json.json",
              "needle.json", "props.json"):
        case(f"section-{f}", c, ["section", f], words=[f.split(".")[0]])
    case("section-tiny.json", "edge", ["section", "tiny.json"], "any")
    case("section-unreadable", c, ["section", "secret.json"], words=["secret.json"],
         nobody=True)
    case("section-extra-key", "ignored", ["section", "extra_key.json"], words=["colour"])
    case("section-dup-points", "edge", ["section", "dup_points.json"], "any")
    # a 1 nm square: its J = 0.1406 a^4 and A = a^2 come out right (scaling), not nonsense
    case("section-shipped-typo", "messages", ["section", "paper_tabel3"],
         words=["paper_tabel3", "paper_table3"])
    c = "numbers"
    for opt, vals in (("--rtol", ["0", "-1e-6", "nan", "inf", "1e-300", "abc", "1"]),
                      ("--nu", ["0.5", "-1", "abc", "nan", "inf"]),
                      ("--units", ["furlong", "", "-mm", "MM2"]),
                      ("--max-memory", ["0", "-1GB", "1XB", "1", "nan", "inf"])):
        for v in vals:
            case(f"section{opt}={v}", c, ["section", "paper_rectangle", f"{opt}={v}"],
                 words=[opt])
    for v in ("0", "-1", "1m", "1e-15", "nan"):
        case(f"section-chord-tol={v}", c, ["section", str(_SECTIONS / "keystone.dxf"),
                                            f"--chord-tol={v}"], words=["--chord-tol"])
    case("section-mm-on-shipped", "ignored", ["section", "paper_table3", "--units", "mm"],
         words=["--units"])
    c = "outputs"
    case("section-plot-nofolder", c, ["section", "paper_rectangle", "--plot", "nof/x"],
         words=["--plot", "nof"])
    case("section-plot-docx", c, ["section", "paper_rectangle", "--plot", "x.docx"],
         words=["--plot", "docx"])
    case("section-plot-into-file", c, ["section", "paper_rectangle", "--plot",
                                       "rec.csv/x"], words=["--plot", "rec.csv"])
    case("section-plot-ro", c, ["section", "paper_rectangle", "--plot", "ro/x"],
         words=["--plot", "ro"], nobody=True)
    case("section-plot-empty", c, ["section", "paper_rectangle", "--plot", ""],
         words=["--plot"])


_SECTIONS = Path(__file__).resolve().parents[1] / "sections"


def _free_shape_cases():
    c = "numbers"
    base = [*FS, "--closed-gap", "0.3mm"]
    for opt, v in (("--bore", "0"), ("--bore", "nan"), ("--bore", "inf"), ("--bore", "89"),
                   ("--closed-gap", "-0.3mm"), ("--closed-gap", "nan"), ("--ft", "0N"),
                   ("--ft", "nan"), ("--ft", "20"), ("--p0", "1e30Pa"), ("--p0", "0.2"),
                   ("--free-gap", "0"), ("--free-gap", "-1mm"), ("--free-gap", "10m"),
                   ("--p0", "-0.2MPa"), ("--ft", "20kg")):
        args = ["free-shape", *base]
        if opt == "--bore":
            args = ["free-shape", "--section", "paper_table3", "--closed-gap", "0.3mm",
                    "--ft", "20N"]
        elif opt == "--closed-gap":
            args = ["free-shape", *FS, "--ft", "20N"]
        expect = "any" if (opt, v) in (("--ft", "20"), ("--p0", "0.2")) else "error"
        words = {"--bore=89": ["too large", "bore"], "--p0=1e30Pa": ["p0", "too large"],
                 "--free-gap=10m": ["free gap", "too large"]}.get(f"{opt}={v}", [opt])
        case(f"free-shape{opt}={v}", c, [*args, f"{opt}={v}"], expect,
             words if expect == "error" else [])
    c = "messages"
    for pat in ("fourier:c2=abc", "fourier:c2", "fourier:", "fourier:c0=0.5", "fourier:c99=0.1",
                "uniformm", "missing.csv", "empty.csv", "adir", "bin.csv", "pattern_neg.csv",
                "pattern_nan.csv", "pattern_nounits.csv", "fourier:c2=nan"):
        case(f"free-shape-pattern-{pat}", c, ["free-shape", *base, "--ft", "20N",
                                              "--pattern", pat], words=[pat])
    for cf in ("empty.csv", "bin.csv", "contour_header.csv", "contour_nan.csv",
               "contour_fmt.csv", "missing.csv", "adir"):
        case(f"free-shape-contour-{cf}", "files", ["free-shape", *FS, "--contour", cf],
             words=[cf])
    c = "ignored"
    case("free-shape-contour-closed-gap", c, ["free-shape", *FS, "--contour",
                                              "contour_nan.csv", "--closed-gap", "0.3mm"],
         words=["--closed-gap"])
    case("free-shape-G", c, ["free-shape", *base, "--ft", "20N", "--G", "20GPa"], "any")
    case("free-shape-rho", c, ["free-shape", *base, "--ft", "20N", "--rho", "1kg/m3"],
         words=["--rho"])
    case("free-shape-nu", c, ["free-shape", *base, "--ft", "20N", "--nu", "0.1"], "any")
    case("free-shape-radius-is-with-bore", c, ["free-shape", *base, "--ft", "20N",
                                               "--radius-is", "outer"], words=["--radius-is"])
    case("free-shape-contour-units-design", c, ["free-shape", *base, "--ft", "20N",
                                                "--contour-units", "mm"],
         words=["--contour-units"])
    case("free-shape-bore-and-radius", "conflicts", ["free-shape", *base, "--ft", "20N",
                                                     "--radius", "44.5mm"],
         words=["--radius", "--bore"])
    case("free-shape-ft-and-p0", "conflicts", ["free-shape", *base, "--ft", "20N",
                                               "--p0", "0.2MPa"], words=["--p0"])
    case("free-shape-plot-nofolder", "outputs", ["free-shape", *base, "--ft", "20N",
                                                 "--plot", "nof/fs"], words=["--plot"])
    case("free-shape-units-shipped", "ignored", ["free-shape", *base, "--ft", "20N",
                                                 "--units", "mm"], words=["--units"])


def _modes_cases():
    c = "numbers"
    sec = ["modes", "--section", "paper_table3"]
    for v in ("44.5", "44.5mmm", "44,5mm", "0", "nan", "inf", "1e-300", "-0", "44.5 mm",
              "1e308m", "44.5MM"):
        expect = "any" if v in ("44.5 mm", "44.5MM") else "error"
        words = {"44.5": ["too flexible"], "1e-300": ["circumference"]}.get(v, ["radius"])
        case(f"modes-radius={v}", c, [*sec, "--radius", v, "--gap", "12mm"], expect,
             words if expect == "error" else [])
    for v in ("nan", "inf", "1e-12mm", "300mm", "-0mm", "12"):
        case(f"modes-gap={v}", c, [*sec, "--radius", "44.5mm", "--gap", v],
             "any" if v == "1e-12mm" else "error", ["gap"] if v != "1e-12mm" else [])
    for opt, vals in (("--modes", ["0", "-1", "1.5", "1e3", "abc"]),
                      ("--nodes", ["0", "1", "2", "-5", "1000000000", "2.5"]),
                      ("--E", ["0", "-180GPa", "180GN", "180mm", "nan", "1e300GPa"]),
                      ("--rho", ["0", "-7850", "7850kg/m2", "inf"]),
                      ("--nu", ["0.5", "0.7", "-2", "50%"]),
                      ("--G", ["0", "-1GPa", "abc"]),
                      ("--material", ["steel", ""]),
                      ("--clamp-springs", ["u=abc", "foo=1", "u=-1", "u=nan", "u", "=1"]),
                      ("--clamp-arc", ["-5mm", "300mm", "nan"]),
                      ("--foundation-phi", ["-1", "nan"]),
                      ("--in-bore", ["0", "nan", "-89mm"]),
                      ("--max-memory", ["1MB"])):
        for v in vals:
            extra = []
            if opt in ("--clamp-springs", "--clamp-arc", "--foundation-phi"):
                extra = ["--bc", "clamped-free"]
            if opt == "--foundation-phi":
                extra += ["--clamp-arc", "5mm"]
            case(f"modes{opt}={v}", c, ["modes", *R, *extra, f"{opt}={v}"],
                 words=[opt] if opt not in ("--nodes",) or v not in ("1000000000",)
                 else ["--nodes"])
    # a clamp arc of length 0 is the point clamp, the same ring as no --clamp-arc
    case("modes-clamp-arc=0", "edge", ["modes", *R, "--bc", "clamped-free", "--clamp-arc=0"],
         "any")
    case("modes-nodes-fd-3", c, ["modes", *R, "--discretisation", "fd", "--nodes", "3"],
         "error", ["--nodes"])
    c = "ignored"
    case("modes-clamp-springs-free-free", c, ["modes", *R, "--clamp-springs", "u=1e6"],
         words=["--clamp-springs", "--bc"])
    case("modes-clamp-arc-free-free", c, ["modes", *R, "--clamp-arc", "5mm"],
         words=["--clamp-arc", "--bc"])
    case("modes-foundation-no-arc", c, ["modes", *R, "--bc", "clamped-free",
                                        "--foundation-u", "1e11"], words=["--foundation-u"])
    case("modes-foundation-free-free", c, ["modes", *R, "--foundation-w", "1e11"],
         words=["--foundation-w"])
    case("modes-fd-shear", c, ["modes", *R, "--discretisation", "fd", "--shear"],
         words=["--shear"])
    case("modes-closed-gap-alone", c, ["modes", *R, "--closed-gap", "0.3mm"],
         words=["--closed-gap", "--free-shape"])
    case("modes-bore-alone", c, ["modes", *R, "--bore", "89mm"], words=["--bore"])
    case("modes-contour-units-alone", c, ["modes", *R, "--contour-units", "mm"],
         words=["--contour-units"])
    case("modes-distortion-alone", c, ["modes", *R, "--distortion", "2:5:0"],
         words=["--distortion", "--in-bore"])
    case("modes-contact-alone", c, ["modes", *R, "--contact-stiffness", "1e11"],
         words=["--contact-stiffness", "--in-bore"])
    case("modes-no-prestress-alone", c, ["modes", *R, "--no-prestress"],
         words=["--no-prestress", "--in-bore"])
    case("modes-bore-profile-alone", c, ["modes", *R, "--bore-profile", "prof_nan.csv"],
         words=["--bore-profile"])
    case("modes-props-units", c, ["modes", "--props", "props.json", *R[2:], "--units", "mm"],
         words=["--units"])
    case("modes-radius-is-props", c, ["modes", "--props", "props.json", *R[2:],
                                      "--radius-is", "outer"], words=["--radius-is"])
    case("modes-closed-clamp-springs", c, ["modes", *R[:4], "--gap", "0", "--bc", "closed",
                                           "--clamp-springs", "u=1e6"],
         words=["--clamp-springs"])
    case("modes-free-shape-closed", "conflicts", ["modes", *R, "--free-shape", "uniform",
                                                  "--bc", "closed"], words=["--bc closed"])
    case("modes-free-shape-bad", "messages", ["modes", *R, "--free-shape", "fourier:c2=zz"],
         words=["fourier"])
    case("modes-free-shape-missing-file", "files", ["modes", *R, "--free-shape",
                                                    "nosuch.csv"], words=["nosuch.csv"])
    case("modes-free-shape-props", "conflicts", ["modes", "--props", "props.json", *R[2:],
                                                 "--free-shape", "uniform"], words=["--props"])
    c = "files"
    for f in ("empty.json", "props_missing.json", "props_negative.json", "props_nan.json",
              "props_str.json", "s.h5", "bin.json", "missing.json", "adir.json",
              "drawing.json"):
        case(f"modes-props-{f}", c, ["modes", "--props", f, *R[2:]], words=[f])
    for f in ("s.h5", "rec.csv", "props.json", "nosuchname", "adir", "empty.json"):
        case(f"modes-section-{f}", c, ["modes", "--section", f, *R[2:]], words=[f])
    case("modes-props-unreadable", c, ["modes", "--props", "secret.json", *R[2:]],
         words=["secret.json"], nobody=True)
    c = "outputs"
    case("modes-plot-docx", c, ["modes", *R, "--plot", "m.docx"], words=["--plot"])
    case("modes-plot-ro", c, ["modes", *R, "--plot", "ro/m"], words=["--plot", "ro"],
         nobody=True)
    case("modes-animate-ro", c, ["modes", *R, "--animate", "ro/m"], words=["--animate"],
         nobody=True)
    c = "in-bore"
    ib = ["modes", *R, "--in-bore", "89mm"]
    for opt, v in (("--distortion", "2:abc:0"), ("--distortion", "2:5"),
                   ("--distortion", "2:5:0,2:3:0"), ("--distortion", ""),
                   ("--groove-stiffness", "0"), ("--groove-stiffness", "nan"),
                   ("--gas-pressure", "-5bar"), ("--gas-pressure", "5 parsec"),
                   ("--contact-stiffness", "0"), ("--bore-profile", "prof_header.csv"),
                   ("--bore-profile", "prof_nan.csv"), ("--bore-profile", "bin.csv"),
                   ("--bore-profile", "adir")):
        # '2:5' is valid (the phase defaults to 0): the paper's ring in that bore is then
        # answered by its stability check, one error line as well
        case(f"modes-in-bore{opt}={v}", c, [*ib, f"{opt}={v}"],
             "any" if v == "2:5" else "error",
             [opt] if not opt.startswith("--bore-profile") else [v])


def _fea_cases():
    c = "numbers"
    for opt, v in (("--size", "0"), ("--size", "-1mm"), ("--size", "nan"), ("--size", "1m"),
                   ("--size", "1e-6mm"), ("--n-arc", "4.5"), ("--n-arc", "1000000000"),
                   ("--n-arc", "-4"), ("--modes", "1000000"), ("--max-dof", "0"),
                   ("--tol", "0"), ("--tol", "1"), ("--tol", "-1e-3"), ("--tol", "1e-300"),
                   ("--clamp-arc", "0"), ("--clamp-arc", "-1mm"), ("--clamp-arc", "1m"),
                   ("--nu", "0.5"), ("--E", "0"), ("--rho", "0")):
        extra = ["--bc", "clamped-free"] if opt == "--clamp-arc" else []
        # left (docs/resources.md): a size above the section is its coarsest mesh; a tol
        # below reach climbs to --max-dof and says so; a clamp arc of 0 is the point clamp
        expect = "any" if f"{opt}={v}" in ("--size=1m", "--tol=1e-300", "--clamp-arc=0") \
            else "error"
        words = {"--modes": ["1000000 elastic modes asked"]}.get(opt, [opt])
        case(f"fea{opt}={v}", c, ["fea", *R, *extra, f"{opt}={v}"], expect,
             words if expect == "error" else [])
    for v in (["3mm"], ["3mm", "0"], ["3mm", "nan"], ["3mm", "1e300mm"], ["3", "1"],
              ["3mm", "1mmm"]):
        case(f"fea-rect={'x'.join(v)}", c, ["fea", "--rect", *v, *R[2:]],
             words=["rect"] if v != ["3", "1"] else ["cross its axis"])
    c = "ignored"
    case("fea-size-with-tol", c, ["fea", *R, "--size", "0.5mm", "--tol", "1e-3"],
         words=["--size", "--tol"])
    case("fea-no-estimate-with-tol", c, ["fea", *R, "--no-estimate", "--tol", "1e-3"],
         words=["--no-estimate", "--tol"])
    case("fea-clamp-arc-free-free", c, ["fea", *R, "--clamp-arc", "5mm"],
         words=["--clamp-arc", "--bc"])
    case("fea-closed-gap-alone", c, ["fea", *R, "--closed-gap", "0.3mm"],
         words=["--closed-gap"])
    case("fea-mesh-and-size", "conflicts", ["fea", *R, "--mesh", "fine", "--size", "1mm"],
         words=["--size", "--mesh"])
    case("fea-n-arc-with-tol", c, ["fea", *R, "--n-arc", "8", "--tol", "1e-3"], "any")
    c = "outputs"
    for opt, v, w in (("--vtu", "adir", "folder"), ("--vtu", "m.vtu.txt", "vtu"),
                      ("--stl", "m.stl.txt", "stl"), ("--stl", "nof/m.stl", "nof"),
                      ("--ccx", "adir/", "folder"), ("--ccx", "r.bdf", "inp"),
                      ("--nastran", "r", "bdf"), ("--vtu", "", "--vtu"),
                      ("--animate", "m.docx", "gif")):
        case(f"fea{opt}={v}", c, ["fea", *R, *QF, f"{opt}={v}"], words=[opt, w])
    case("fea-vtu-ro", c, ["fea", *R, *QF, "--vtu", "ro/m.vtu"], words=["--vtu", "ro"],
         nobody=True)
    case("fea-stl-ro", c, ["fea", *R, *QF, "--stl", "ro/m.stl"], words=["--stl", "ro"],
         nobody=True)
    case("fea-vtu-and-stl-same", c, ["fea", *R, *QF, "--vtu", "m.vtu", "--ccx", "m.vtu"],
         words=["--ccx"])
    case("fea-section-bowtie", "files", ["fea", "--section", "bowtie.json", *R[2:], *QF],
         words=["bowtie.json"])
    # argparse: the required --section (or --rect) is named; fea has no --props
    case("fea-props", "conflicts", ["fea", "--props", "props.json", *R[2:]],
         words=["--section"])


def _compare_cases():
    c = "numbers"
    for opt, v in (("--modes", "0"), ("--modes", "-2"), ("--tol", "2"), ("--max-dof", "5"),
                   ("--radius", "0"), ("--gap", "nan"), ("--clamp-arc", "-2mm")):
        extra = ["--bc", "clamped-free"] if opt == "--clamp-arc" else []
        if opt == "--max-dof":
            extra = ["--tol", "1e-3"]
        case(f"compare{opt}={v}", c, ["compare", *R, *extra, f"{opt}={v}"], words=[opt])
    c = "ignored"
    case("compare-max-dof-no-tol", c, ["compare", *R, "--max-dof", "1000"],
         words=["--max-dof", "--tol"])
    case("compare-clamp-arc-free-free", c, ["compare", *R, "--clamp-arc", "5mm"],
         words=["--clamp-arc", "--bc"])
    case("compare-props", "conflicts", ["compare", "--props", "props.json", *R[2:]],
         words=["--section"])
    case("compare-rect", "conflicts", ["compare", *RECT], words=["--section"])
    case("compare-section-missing", "files", ["compare", "--section", "missing.json",
                                              *R[2:]], words=["missing.json"])
    case("compare-mesh-budget", "resources", ["compare", *R, "--mesh", "finer",
                                              "--max-memory", "500MB"],
         words=["--max-memory"])
    case("compare-closed-gap-alone", c, ["compare", *R, "--closed-gap", "0.3mm"],
         words=["--closed-gap"])


def _sweep_cases():
    c = "numbers"
    for opt, vals in (("--duration", ["0", "-1s", "nan", "1e-9s", "10 sec", "1h"]),
                      ("--rate", ["0", "1Hz", "-8kHz", "8 kilohertz", "nan"]),
                      ("--cutoff", ["0", "1Hz", "-2kHz", "1e9Hz"]),
                      ("--damping", ["zeta=2", "zeta=-0.1", "zeta=abc", "foo=1",
                                     "rayleigh=1", "modes=", "zeta=0.01,rest=0.02", "zeta",
                                     "rayleigh=1,2,3", "zeta=nan"]),
                      ("--check-truncation", ["0", "-1s", "nan"]),
                      ("--max-memory", ["1kB"])):
        for v in vals:
            quick = dict(zip(SW[::2], SW[1::2], strict=True))
            quick.pop(opt, None)
            case(f"sweep{opt}={v}", c, ["sweep", *R, *(w for kv in quick.items() for w in kv),
                                        f"{opt}={v}", "--out", "s_new.h5"],
                 words={"--cutoff=1Hz": ["cut-off"]}.get(f"{opt}={v}", [opt]))
    case("sweep-rate-below-nyquist", c, ["sweep", *R, "--duration", "1", "--rate", "150Hz",
                                         "--cutoff", "300", "--out", "s_new.h5"],
         words=["--rate"])
    case("sweep-cutoff-above-nyquist", c, ["sweep", *R, "--duration", "0.5", "--rate", "1kHz",
                                           "--cutoff", "5kHz", "--out", "s_new.h5"],
         "any")
    c = "outputs"
    for v, w in (("s", ".h5"), ("s.hdf", ".h5"), ("nof/s.h5", "nof"), ("adir.h5", "folder"),
                 ("", "--out"), ("rec.csv/s.h5", "rec.csv")):
        case(f"sweep-out={v}", c, ["sweep", *R, *SW, f"--out={v}"], words=["--out", w])
    case("sweep-out-ro", c, ["sweep", *R, *SW, "--out", "ro/s.h5"], words=["--out", "ro"],
         nobody=True)
    case("sweep-plot-nofolder", c, ["sweep", *R, *SW, "--out", "s_new.h5", "--plot", "nof/p"],
         words=["--plot"])
    c = "ignored"
    case("sweep-closed-gap-alone", c, ["sweep", *R, *SW, "--out", "s_new.h5",
                                       "--closed-gap", "0.3mm"], words=["--closed-gap"])
    case("sweep-foundation-no-arc", c, ["sweep", *R, *SW, "--out", "s_new.h5",
                                        "--foundation-w", "1e11"], words=["--foundation-w"])
    case("sweep-excite-typo", "messages", ["sweep", *R, *SW, "--excite", "axil"],
         words=["--excite"])
    case("sweep-props-missing", "files", ["sweep", "--props", "missing.json", *R[2:], *SW],
         words=["missing.json"])
    case("sweep-gap0", c, ["sweep", *R[:4], "--gap", "0", *SW, "--out", "s_new.h5"],
         words=["gap"])


def _bore_cases():
    c = "numbers"
    for opt, v in (("--conformability", "0"), ("--conformability", "13"),
                   ("--conformability", "abc"), ("--conformability", "-2"),
                   ("--conformability", "2,2"), ("--conformability", ""),
                   ("--contact-stiffness", "0"), ("--contact-stiffness", "nan"),
                   ("--gas-pressure", "-5bar"), ("--gas-pressure", "1e12bar"),
                   ("--gas-pressure", "5 psi"), ("--distortion", "2:5:0,2:3:0"),
                   ("--distortion", ""), ("--distortion", "2:nan:0"),
                   ("--distortion", "-2:5:0"), ("--distortion", "2:5:0:1"),
                   ("--bore", "89"), ("--bore", "89mm89")):
        args = [a for a in BR] if opt != "--bore" else BR[:-2]
        # 1e12 bar is linear statics' answer, not an input error (docs/resources.md)
        case(f"bore{opt}={v}", c, ["bore", *args, f"{opt}={v}"],
             "any" if v == "1e12bar" else "error",
             [opt] if opt != "--bore" or v != "89" else ["bore"])
    for f in ("prof_header.csv", "prof_nan.csv", "prof_nounits.csv", "empty.csv", "bin.csv",
              "adir", "missing.csv", "rec.csv"):
        case(f"bore-profile-{f}", "files", ["bore", *BR, "--bore-profile", f], words=[f])
    c = "ignored"
    case("bore-rho", c, ["bore", *BR, "--rho", "1kg/m3"], words=["--rho"])
    case("bore-props-radius-outer", c, ["bore", "--props", "props.json", *BR[2:]],
         words=["--radius-is"])
    case("bore-plot-nofolder", "outputs", ["bore", *BR, "--plot", "nof/b"], words=["--plot"])
    case("bore-units-shipped", c, ["bore", *BR, "--units", "mm"], words=["--units"])


def _analyse_cases():
    c = "records"
    for f in ("missing.csv", "empty.csv", "one_row.csv", "two_rows.csv", "nonmono.csv",
              "dup_time.csv", "irregular.csv", "const_time.csv", "inf.csv", "text_cell.csv",
              "no_header.csv", "utf16.csv", "short.csv", "empty.h5",
              "adir.h5", "drawing.json", "bin.h5", "dup_col.csv"):
        case(f"analyse-{f}", c, ["analyse", f, "--response", "y", "--no-modes"],
             words=[f])
    # read as they are meant: the delimiter sniffed, an unnamed column unused
    for f in ("semicolon_rec.csv", "empty_name.csv"):
        case(f"analyse-{f}", "edge", ["analyse", f, "--response", "y", "--no-modes"], "ok")
    case("analyse-time-only", c, ["analyse", "time_only.csv", "--response", "t",
                                  "--no-modes"], words=["--response"])
    case("analyse-rec-txt", c, ["analyse", "rec.txt", "--response", "y", "--no-modes"], "any")
    case("analyse-unreadable", c, ["analyse", "secret.csv", "--response", "y", "--no-modes"],
         words=["secret.csv"], nobody=True)
    case("analyse-study-store", "stores", ["analyse", "res/euler_check.h5", "--response", "y",
                                           "--no-modes"], words=["euler_check.h5"])
    case("analyse-own-store-defaults", "stores", ["analyse", "s.h5", "--response", "axial",
                                                  "--no-modes"], "ok")
    case("analyse-own-store-bad-col", "stores", ["analyse", "s.h5", "--response", "y",
                                                 "--no-modes"], words=["s.h5", "'y'"])
    c = "numbers"
    for opt, vals in (("--band", [["100", "1"], ["0", "100"], ["-1", "100"], ["1", "1e9"],
                                  ["nan", "100"], ["5", "5"], ["1", "100kg"]]),
                      ("--n-cycles", [["nan"], ["1e9"], ["0.001"]]),
                      ("--nperseg", [["0"], ["1"], ["100000"], ["3.5"]]),
                      ("--max-order", [["0"], ["1"], ["-3"]]),
                      ("--excitation-units", [["furlong"], ["kg"]]),
                      ("--response-units", [["kg"], ["furlong"], [""]]),
                      ("--time-units", [["h"], ["Hz"], [""]])):
        for v in vals:
            argv = ["analyse", *REC, opt, *v]
            if opt in ("--band", "--n-cycles", "--excitation-units", "--response-units",
                       "--time-units"):
                argv.append("--no-modes")
            expect = "any" if (opt, v) in (("--n-cycles", ["0.001"]),) else "error"
            case(f"analyse{opt}={'_'.join(v)}", c, argv, expect, [opt])
    c = "messages"
    case("analyse-time-missing", c, ["analyse", "rec.csv", "--time", "time", "--response",
                                     "y", "--no-modes"], words=["time"])
    case("analyse-response-missing", c, ["analyse", "rec.csv", "--response", "z",
                                         "--no-modes"], words=["'z'"])
    case("analyse-response-empty", c, ["analyse", "rec.csv", "--response", "", "--no-modes"],
         words=["--response"])
    case("analyse-response-name-empty", c, ["analyse", "rec.csv", "--response", "axial=",
                                            "--no-modes"], words=["--response"])
    case("analyse-excitation-is-time", c, ["analyse", "rec.csv", "--response", "y",
                                           "--excitation", "t", "--no-modes"],
         words=["--excitation"])
    case("analyse-response-is-time", c, ["analyse", "rec.csv", "--response", "t",
                                         "--no-modes"], words=["--response"])
    case("analyse-twice-same", c, ["analyse", "rec.csv", "--response", "y", "--response", "y",
                                   "--no-modes"], words=["y"])
    case("analyse-ms-as-s", "edge", ["analyse", "rec_ms.csv", "--response", "y",
                                     "--no-modes"], words=["--time-units"])
    case("analyse-plot-nofolder", "outputs", ["analyse", *REC, "--no-modes", "--plot",
                                              "nof/a"], words=["--plot"])
    case("analyse-plot-ro", "outputs", ["analyse", *REC, "--no-modes", "--plot", "ro/a"],
         words=["--plot"], nobody=True)
    case("analyse-nperseg-no-modes-excitation", "ok", ["analyse", *REC, "--no-modes",
                                                       "--nperseg", "256"], "ok")


def _study_cases():
    # a scalar in [sweep] is held fixed (docs/studies.md); u32 fails in its case, named
    fine = {"sweep_not_list.toml": ("any", []),
            "beam_gap_huge.toml": ("error", ["u32", "case-001", "circumference"]),
            "beam_nodes_huge.toml": ("error", ["u29", "case-001", "out of memory"])}
    for name in STUDY_FILES:
        expect, words = fine.get(name, ("error", [name]))
        case(f"study-{name}", "study", ["study", name, *ST], expect, words)
    for f in ("missing.toml", "empty.toml", "bin.toml", "adir.toml", "study.txt",
              "study.json", "rec.csv"):
        case(f"study-file-{f}", "files", ["study", f, *ST], words=[f])
    case("study-unreadable", "files", ["study", "unknown_param.toml", "--out", "res3",
                                       "--quiet"], "error", ["unknown_param.toml"],
         nobody=True)
    c = "numbers"
    # the pool is never larger than the cases to run
    case("study-jobs-huge", c, ["study", EULER, "--out", "res2", "--quiet", "--jobs",
                                "100000"], "any")
    case("study-jobs-text", c, ["study", EULER, "--out", "res2", "--jobs", "two"],
         words=["--jobs"])
    case("study-checkpoint-nan", c, ["study", EULER, "--out", "res2",
                                     "--checkpoint-seconds", "nan"],
         words=["--checkpoint-seconds"])
    case("study-checkpoint-units", c, ["study", EULER, "--out", "res2",
                                       "--checkpoint-seconds", "5s"], "any")
    case("study-scheduler-alone", "ignored", ["study", EULER, "--out", "res2", "--scheduler",
                                              "tcp://1.2.3.4:8786"], words=["--scheduler"])
    case("study-out-ro", "outputs", ["study", EULER, "--out", "ro/res", "--quiet"],
         words=["--out", "ro"], nobody=True)
    case("study-out-empty", "outputs", ["study", EULER, "--out", "", "--quiet"],
         words=["--out"])
    case("study-out-h5", "outputs", ["study", EULER, "--out", "res.h5", "--quiet"],
         "any")


def _report_cases():
    c = "stores"
    for d, exp, w in (("missing_dir", "error", ["missing_dir"]),
                      ("emptydir", "error", ["emptydir"]),
                      ("badstores", "error", ["bad.h5"]),
                      ("sweeps", "any", []), ("adir.h5", "error", ["adir.h5"]),
                      ("s.h5", "error", ["s.h5"])):
        case(f"report-{d}", c, ["report", d], exp, w)
    case("report-ro", "outputs", ["report", "res"], words=["res"], nobody=True)
    for f in ("missing.toml", "empty.toml", "bin.toml", "paper_unknown.toml",
              "paper_empty_list.toml", "paper_wrong_key.toml", "adir.toml"):
        case(f"reproduce-paper-{f}", "files", ["reproduce", "--paper", f, "--out", "rp",
                                               "--quiet"], words=[f])
    c = "cli"
    case("no-command", c, [], "help")       # the command list, exit status 1
    case("unknown-command", c, ["modez"], words=["modez"])
    case("option-typo", c, ["modes", *R, "--mode", "3"], "any")
    case("option-typo-2", c, ["modes", *R, "--nodse", "30"], words=["--nodse"])
    case("kinds-extra", c, ["kinds", "euler_beam"], words=["euler_beam"])
    case("materials-extra", c, ["materials", "steel"], words=["steel"])
    case("version", c, ["--version"], "ok")
    case("equals-empty", c, ["modes", "--section=", *R[2:]], words=["--section"])
    case("repeated-option", "ignored", ["modes", *R, "--radius", "40mm"], words=["--radius"])


for _f in (_section_cases, _free_shape_cases, _modes_cases, _fea_cases, _compare_cases,
           _sweep_cases, _bore_cases, _analyse_cases, _study_cases, _report_cases):
    _f()


def _tree(d: Path) -> set[str]:
    return {str(p.relative_to(d)) for p in d.rglob("*")}


def _command(python: str, argv: list[str], nobody: bool) -> list[str]:
    cmd = ["prlimit", f"--as={MEMORY_LIMIT}", python, "-m", "ringsuite", *argv]
    if nobody:
        cmd = ["setpriv", "--bounding-set=-dac_override,-dac_read_search", *cmd]
    return cmd


def _run(cmd: list[str], cwd: Path, env: dict, timeout: float):
    """``(status or None on timeout, stdout, stderr, CPU seconds of the child)``."""
    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe:
        p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=fo, stderr=fe,
                             start_new_session=True)
        deadline = time.monotonic() + timeout
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() > deadline:
                os.killpg(p.pid, 9)
                pid, status, usage = os.wait4(p.pid, 0)
                status = None
                break
            time.sleep(0.05)
        p.returncode = 0      # reaped here; keep Popen from waiting again
        rc = None if status is None else os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        out = fo.read().decode(errors="replace")
        err = fe.read().decode(errors="replace")
    return rc, out, err, usage.ru_utime + usage.ru_stime


def run_case(c: tuple, template: Path, python: str, timeout: float) -> dict:
    cid, argv, nobody = c[0], c[2], c[5]
    scratch = Path(tempfile.mkdtemp(prefix="rsbatch-"))
    d = scratch / "w"
    shutil.copytree(template, d, symlinks=True)
    if nobody:
        os.chmod(d / "ro", 0o555)
        for name in ("secret.json", "secret.csv", "unknown_param.toml"):
            os.chmod(d / name, 0o000)
        os.chmod(d / "res", 0o555)
    before = _tree(d)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
           "PYTHONUNBUFFERED": "1", "HOME": str(scratch), "MPLCONFIGDIR": str(scratch)}
    t0 = time.perf_counter()
    rc, out, err, cpu = _run(_command(python, argv, nobody), d, env, timeout)
    wall = time.perf_counter() - t0
    new = sorted(_tree(d) - before)
    shutil.rmtree(scratch, ignore_errors=True)
    raw = {"id": cid, "argv": argv, "status": rc, "cpu_s": round(cpu, 2),
           "wall_s": round(wall, 2), "new_files": new, "stderr": err[-4000:],
           "stdout_head": out[:300]}
    return classify(raw, c)


def classify(raw: dict, c: tuple) -> dict:
    """The answer ``raw`` (status, stderr, new files, CPU) judged against case ``c``."""
    cls, expect, words = c[1], c[3], c[4]
    rc, err, new, cpu = raw["status"], raw["stderr"], raw["new_files"], raw["cpu_s"]
    errors = [ln for ln in err.splitlines() if ln.startswith("error:")]
    why = []
    if rc is None:
        why.append("timeout")
    elif rc < 0 or (rc > 128 and rc != 130):
        why.append(f"killed (status {rc})")
    if "Traceback" in err or "MemoryError" in err:
        why.append("traceback")
    as_error = rc in (1, 2) and len(errors) == 1 and all(
        w.lower() in errors[0].lower() for w in words)
    as_ok = rc == 0 and not errors
    if expect == "error" and not why:
        if rc == 0:
            why.append("accepted with exit 0")
        elif len(errors) != 1:
            why.append(f"{len(errors)} error lines")
        elif not as_error:
            miss = [w for w in words if w.lower() not in errors[0].lower()]
            why.append(f"message lacks {miss}" if miss else f"status {rc}")
        if cpu > QUICK and rc != 0:
            why.append(f"refused after {cpu:.0f} s CPU")
    elif expect == "ok" and not why and not as_ok:
        why.append(f"status {rc}, {len(errors)} error lines")
    elif expect == "help" and not why and not (rc == 1 and "usage:" in raw["stdout_head"]):
        why.append(f"status {rc}, no usage printed")
    elif expect == "any" and not why and not (as_ok or (rc in (1, 2) and len(errors) == 1)):
        why.append(f"status {rc}, {len(errors)} error lines")
    if expect != "ok" and rc in (1, 2) and new:
        why.append(f"left {new[:3]}")
    return {**raw, "class": cls, "expect": expect, "good": not why, "why": why,
            "error": errors[0] if errors else None}


def _line(r: dict) -> str:
    tag = "ok " if r["good"] else "BAD"
    return (f"{tag} {r['id']:<45} {r['status']!s:>4} {r['cpu_s']:6.1f}s  "
            + ("; ".join(r["why"]) + " | " if r["why"] else "") + (r["error"] or "")[:160])


def _summary(results: list[dict]) -> list[dict]:
    bad = [r for r in results if not r["good"]]
    print(f"{len(results)} cases, {len(results) - len(bad)} answered well, {len(bad)} badly")
    return bad


def _rescore(path: str, cases: list[tuple], only: tuple[str, ...] | None = None) -> int:
    """Judge the answers stored in ``path`` against today's case table (the same rules
    for a baseline run and a run after the fixes)."""
    by_id = {c[0]: c for c in cases}
    answers: dict[str, dict] = {}
    for one in path.split(","):        # later files replace earlier answers of a case
        answers.update({raw["id"]: raw for raw in json.loads(Path(one).read_text())})
    results = [classify(raw, by_id[cid]) for cid, raw in answers.items()
               if cid in by_id and (only is None or cid.startswith(only))]
    for r in results:
        print(_line(r))
    return 1 if _summary(results) else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", default=None,
                    help="run the cases whose id starts with one of these (comma-separated)")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--json", default=None, help="write every answer to this JSON file")
    ap.add_argument("--list", action="store_true", help="list the cases and stop")
    ap.add_argument("--rescore", default=None, metavar="JSON",
                    help="judge the answers --json runs stored (A.json,B.json: B's answers "
                         "replace A's) against today's table")
    ap.add_argument("--code", default=None,
                    help="a checkout whose ringsuite/ the cases import (PYTHONPATH), e.g. "
                         "the main branch's, to replay the batch against it")
    args = ap.parse_args()
    only = None if args.only is None else tuple(args.only.split(","))
    cases = [c for c in CASES if only is None or c[0].startswith(only)]
    if args.rescore:
        return _rescore(args.rescore, CASES, only)
    if args.list:
        for c in cases:
            print(c[0], c[1], " ".join(c[2]))
        print(len(cases), "cases")
        return 0
    python = sys.executable
    if args.code:
        os.environ["PYTHONPATH"] = str(Path(args.code).resolve())
    template = Path(tempfile.mkdtemp(prefix="rsbatch-inputs-"))
    make_inputs(template, python)
    with ThreadPoolExecutor(args.jobs) as pool:
        results = []
        for r in pool.map(lambda c: run_case(c, template, python, args.timeout), cases):
            results.append(r)
            print(_line(r), flush=True)
            if args.json:       # as it goes: a long replay stopped early keeps its answers
                Path(args.json).write_text(json.dumps(results, indent=1))
    shutil.rmtree(template, ignore_errors=True)
    bad = _summary(results)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
