"""Every option of every command is used or refused (issue 20).

The test walks the real parser (:func:`ringsuite.cli.main.build_parser`): every option
and positional of every sub-command must have a row in :data:`VARIANTS`, so a new option
cannot escape. Each row changes the option against the command's base run and says what
must follow:

- ``CHANGES``: the outcome differs from the base run's. The outcome is what the command
  computed, not what it echoes: the JSON with the echoed ``inputs``, the wall times and
  echo keys removed, the exit status, the files written and the numbers in any HDF5 store.
- ``SAME``: the outcome equals the reference run's (a unit option reading the same
  numbers in other units).
- ``QUIET``: the reference run prints progress on stderr, this one none (and computes
  the same).
- ``("refused", words)``: exit status 2 and one ``error:`` line containing ``words``.
- ``("calls", "module.function", key)``: the option reaches the library: the keyword
  ``key`` of the call differs from the base run's (for the options that steer how a run
  goes, not what it computes: workers, executor, checkpoints, progress; and the sweep's
  case parameters, :data:`SPIED`). The function is wrapped by a spy that still calls it,
  except the executor, which is not started, and the sweep, whose base result is reused.

``--plot`` and ``--animate`` rows write empty files instead of figures (the figures are
tests/cli/test_plots.py's).

Every command's base run is real (tiny models: a coarse solid, a 0.05 s sweep, a two-case
study), so each command runs end to end at least once.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib
import io
import json
import shutil

import h5py
import numpy as np
import pytest

from ringsuite.cli.main import build_parser, main
from tests.synthetic_records import sweep_record
from tests.synthetic_studies import EULER_STUDY

CHANGES = "changes"
SAME = "same"
QUIET = "quiet"

RING = ["--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm"]
RECT = ["--rect", "3mm", "1mm", "--radius", "44.5mm", "--gap", "10mm"]

BASE = {
    "section": ["section", "paper_rectangle", "--rtol", "1e-3", "--json"],
    "modes": ["modes", *RING, "--modes", "3", "--json"],
    "fea": ["fea", *RECT, "--mesh", "coarse", "--modes", "3", "--json"],
    "compare": ["compare", "--section", "paper_rectangle", *RECT[3:], "--mesh", "coarse",
                "--modes", "2", "--json"],
    "sweep": ["sweep", *RING, "--duration", "0.05", "--rate", "1kHz", "--cutoff", "300",
              "--out", "s.h5", "--json"],
    "analyse": ["analyse", "rec.csv", "--excitation", "x", "--response", "axial=y",
                "--max-order", "10", "--json"],
    "study": ["study", "s.toml", "--out", "o", "--quiet", "--jobs", "1", "--json"],
    "reproduce": ["reproduce", "--paper", "paper.toml", "--out", "o", "--quiet", "--jobs", "1",
                  "--json"],
    "report": ["report", "stores", "--json"],
    "kinds": ["kinds", "--json"],
    "materials": ["materials", "--json"],
    "free-shape": ["free-shape", "--section", "paper_table3", "--bore", "89mm", "--closed-gap",
                   "0.3mm", "--free-gap", "12mm", "--json"],
    "bore": ["bore", "--section", "internal_bevel", "--radius", "45.1mm", "--radius-is",
             "outer", "--gap", "12mm", "--bore", "89mm", "--json"],
}


def sub(argv: list[str], option: str, *values: str) -> list[str]:
    """``argv`` with ``option``'s values replaced (or the option appended)."""
    if option in argv:
        i = argv.index(option)
        n = 0
        while i + 1 + n < len(argv) and not argv[i + 1 + n].startswith("--"):
            n += 1
        return [*argv[:i], option, *values, *argv[i + 1 + n:]]
    return [*argv, option, *values]


def drop(argv: list[str], *options: str) -> list[str]:
    """``argv`` without ``options`` (and their values)."""
    for option in options:
        i = argv.index(option)
        n = 1
        while i + n < len(argv) and not argv[i + n].startswith("--"):
            n += 1
        argv = argv[:i] + argv[i + n:]
    return argv


def positional(argv: list[str], value: str) -> list[str]:
    """``argv`` with its positional (the word after the command) replaced."""
    return [argv[0], value, *argv[2:]]


def _ring_rows(cmd: str, *, section_alt: str, isotropic: bool) -> dict:
    """The rows of the geometry and material options (:func:`add_geometry_options`)."""
    b = BASE[cmd]
    rows = {
        "--section": [(sub(b, "--section", section_alt), CHANGES)],
        "--radius": [(sub(b, "--radius", "50mm"), CHANGES)],
        "--radius-is": [(sub(b, "--radius-is", "outer"), CHANGES)],
        "--gap": [(sub(b, "--gap", "20mm"), CHANGES)],
        "--material": [(sub(b, "--material", "grey_cast_iron"), CHANGES)],
        "--E": [(sub(b, "--E", "200GPa"), CHANGES)],
        "--rho": [(sub(b, "--rho", "7000kg/m3"), CHANGES)],
        "--nu": [(sub(b, "--nu", "0.25"), CHANGES)],
        "--G": [(sub(b, "--G", "20GPa"), ("refused", ["--G", "isotropic"]) if isotropic
                 else CHANGES)],
        "--units": _units_rows(b),
    }
    return rows


def _in_bore_rows(m: list[str], mc: list[str]) -> dict:
    """``modes --in-bore D`` and the installed ring's options (refused without it); the ring
    with the free shape that presses uniformly (the circle of ``m`` buckles out of plane in
    the bore without the groove: tests/cli/test_bad_input.py)."""
    ib = sub(sub(m, "--free-shape", "uniform"), "--in-bore", "89mm")
    without = ["belongs to the installed ring", "--in-bore"]
    rows = {"--in-bore": [(ib, CHANGES),
                          (sub(mc, "--in-bore", "89mm"), ("refused", ["--in-bore", "--bc"]))]}
    for option, value in (("--distortion", "2:5:0"), ("--bore-profile", "bore_profile.csv"),
                          ("--contact-stiffness", "1e10"),
                          ("--gas-pressure", "2bar"), ("--groove-stiffness", "1e9")):
        rows[option] = [(sub(ib, option, value), CHANGES, ib),
                        (sub(m, option, value), ("refused", [option, *without]))]
    rows["--no-prestress"] = [(sub(ib, "--no-prestress"), CHANGES, ib),
                              (sub(m, "--no-prestress"), ("refused", ["--no-prestress",
                                                                      *without]))]
    rows["--liner-load"] = [(sub(ib, "--liner-load", "central"), CHANGES, ib),
                            (sub(m, "--liner-load", "patch"), ("refused", ["--liner-load",
                                                                           *without])),
                            (sub(sub(ib, "--no-prestress"), "--liner-load", "point"),
                             ("refused", ["--liner-load", "--no-prestress"]))]
    return rows


def _compare_in_bore_rows(c: list[str]) -> dict:
    """``compare --in-bore D``: the installed beam and solid paired (the ring with the free
    shape that presses uniformly; the options are ``modes --in-bore``'s). The runs carry the
    groove's stiffness: without it the beam holds its mean plane, 5x the CPU time."""
    ib = sub(sub(sub(c, "--free-shape", "uniform"), "--in-bore", "89mm"),
             "--groove-stiffness", "1e10")
    without = ["belong", "--in-bore"]
    rows = {"--in-bore": [(ib, CHANGES),
                          (sub(ib, "--estimate"), ("refused", ["--in-bore", "--estimate"]))]}
    for option, value in (("--distortion", "2:5:0"), ("--contact-stiffness", "1e10"),
                          ("--groove-stiffness", "1e9"), ("--solid-contact", "line"),
                          ("--gas-pressure", "2bar")):
        rows[option] = [(sub(ib, option, value), CHANGES, ib),
                        (sub(c, option, value), ("refused", [option, *without]))]
    rows["--bore-profile"] = [(sub(ib, "--bore-profile", "bore_profile.csv"), CHANGES, ib)]
    rows["--no-prestress"] = [(sub(ib, "--no-prestress"), CHANGES, ib),
                              (sub(c, "--no-prestress"), ("refused", ["--no-prestress",
                                                                      *without]))]
    rows["--liner-load"] = [(sub(ib, "--liner-load", "point"), CHANGES, ib),
                            (sub(c, "--liner-load", "point"), ("refused", ["--liner-load",
                                                                           *without]))]
    return rows


def _free_shape_option_rows(b: list[str]) -> dict:
    """``--free-shape`` and the options of a free-shape ring (modes, fea, compare)."""
    fs = sub(b, "--free-shape", "uniform")
    belongs = ["belongs to a --free-shape ring"]
    return {
        "--free-shape": [(fs, CHANGES)],
        "--closed-gap": [(sub(fs, "--closed-gap", "0.5mm"), CHANGES, fs),
                         (sub(b, "--closed-gap", "0.5mm"),
                          ("refused", ["--closed-gap", *belongs]))],
        "--bore": [(sub(fs, "--bore", "90mm"), CHANGES, fs),
                   (sub(b, "--bore", "90mm"), ("refused", ["--bore", *belongs]))],
        "--contour-units": [(sub(b, "--contour-units", "mm"),
                             ("refused", ["--contour-units", *belongs]))],
    }


def _units_rows(b: list[str]) -> list:
    """``--units``: refused on a shipped section; on a drawing (0.32 x 0.11 cm), mm instead
    of its declared cm changes the outcome against the same drawing read as declared."""
    shipped = b if "--section" in b else [b[0], "--section", "paper_rectangle",
                                         *drop(b, "--rect")[1:]]
    drawing = sub(shipped, "--section", "rect_cm.csv")
    return [(sub(shipped, "--units", "in"), ("refused", ["shipped section", "units"])),
            (sub(drawing, "--units", "mm"), CHANGES, drawing)]


def _props_file() -> str:
    return "rect_props.json"


def _variants() -> dict:
    """{command: {option: [(argv, expectation), ...]}}."""
    m, f, c, s, a = (BASE[k] for k in ("modes", "fea", "compare", "sweep", "analyse"))
    mc = sub(m, "--bc", "clamped-free")
    fc = sub(f, "--bc", "clamped-free")
    cc = sub(c, "--bc", "clamped-free")
    props = drop(m, "--section")
    # a sweep drives the clamp: its foundation must hold every direction
    held = [*sub(s, "--clamp-arc", "5mm"), "--foundation-u", "1e11", "--foundation-v", "1e11",
            "--foundation-w", "1e11", "--foundation-phi", "1e5"]
    v = {
        "section": {
            "file": [(positional(BASE["section"], "paper_table3"), CHANGES)],
            "--units": [(sub(positional(BASE["section"], "rect_cm.csv"), "--units", "mm"),
                         CHANGES, positional(BASE["section"], "rect_cm.csv")),
                        (sub(BASE["section"], "--units", "mm"), ("refused", ["shipped"]))],
            "--chord-tol": [(sub(BASE["section"], "--chord-tol", "1e-5"),
                             ("refused", ["--chord-tol", "DXF"])),
                            (sub(positional(BASE["section"], "keystone"), "--chord-tol",
                                 "1e-4"), CHANGES)],
            "--rtol": [(sub(BASE["section"], "--rtol", "1e-2"), CHANGES),
                       (sub(BASE["section"], "--rtol", "2"), ("refused", ["--rtol", "(0, 1)"]))],
            "--nu": [(sub(BASE["section"], "--nu", "0.1"), CHANGES)],
            "--json": [(drop(BASE["section"], "--json"), CHANGES)],
            "--plot": [(sub(BASE["section"], "--plot", "p"), CHANGES)],
        },
        "modes": {
            **_ring_rows("modes", section_alt="paper_rectangle", isotropic=False),
            **_free_shape_option_rows(m),
            "--props": [([*props[:1], "--props", _props_file(), *props[1:]], CHANGES)],
            "--bc": [(mc, CHANGES)],
            "--formulation": [(sub(m, "--formulation", "paper"), CHANGES)],
            "--discretisation": [(sub(m, "--discretisation", "hermite3"), CHANGES)],
            "--nodes": [(sub(m, "--nodes", "16"), CHANGES)],
            "--no-shear": [(sub(m, "--no-shear"), CHANGES),
                           (sub(sub(m, "--shear"), "--formulation", "paper"),
                            ("refused", ["shear", "curved formulation"]))],
            "--clamp-springs": [(sub(m, "--clamp-springs", "u=1e6"), ("refused", ["clamp"])),
                                (sub(mc, "--clamp-springs", "rot_r=5"), CHANGES)],
            "--clamp-arc": [(sub(m, "--clamp-arc", "5mm"), ("refused", ["clamp"])),
                            (sub(mc, "--clamp-arc", "5mm"), CHANGES)],
            **{f"--foundation-{q}": [
                (sub(m, f"--foundation-{q}", "1e9"), ("refused", ["clamp"])),
                (sub(sub(mc, "--clamp-arc", "5mm"), f"--foundation-{q}", "1e9"), CHANGES)]
               for q in ("u", "v", "w", "phi")},
            "--modes": [(sub(m, "--modes", "4"), CHANGES)],
            "--json": [(drop(m, "--json"), CHANGES)],
            "--plot": [(sub(m, "--plot", "p"), CHANGES)],
            "--animate": [(sub(m, "--animate", "a"), CHANGES),
                          (sub(m, "--animate", "a.mp4"), ("refused", ["--animate", ".gif"]))],
            **_in_bore_rows(m, mc),
        },
        "fea": {
            **_ring_rows("fea", section_alt="paper_rectangle", isotropic=True),
            **_free_shape_option_rows(f),
            "--section": [([f[0], "--section", "paper_rectangle", *drop(f, "--rect")[1:]],
                           CHANGES)],
            "--rect": [(sub(f, "--rect", "3mm", "1.5mm"), CHANGES)],
            "--units": [(sub(f, "--units", "mm"), ("refused", ["--units", "--rect"])),
                        *_units_rows(f)],
            "--bc": [(fc, CHANGES)],
            "--clamp-arc": [(sub(f, "--clamp-arc", "5mm"), ("refused", ["clamp"])),
                            (sub(fc, "--clamp-arc", "5mm"), CHANGES)],
            "--modes": [(sub(f, "--modes", "4"), CHANGES)],
            "--mesh": [(sub(f, "--mesh", "medium"), CHANGES)],
            "--size": [(sub(drop(f, "--mesh"), "--size", "1mm"), CHANGES)],
            "--n-arc": [(sub(f, "--n-arc", "6"), CHANGES),
                        (sub(f, "--n-arc", "1"), ("refused", ["--n-arc", ">= 4"])),
                        (sub(f, "--n-arc", "0"), ("refused", ["--n-arc", ">= 4"]))],
            "--tol": [(sub(f, "--tol", "0.5"), CHANGES),
                      (sub(f, "--tol", "2"), ("refused", ["--tol", "(0, 1)"]))],
            "--max-dof": [(sub(f, "--max-dof", "100000"), ("refused", ["--max-dof", "--tol"])),
                          (sub(sub(f, "--tol", "1e-9"), "--max-dof", "10"),
                           ("refused", ["--max-dof 10", "starting mesh"])),
                          (sub(sub(f, "--tol", "1e-9"), "--max-dof", "700"), CHANGES)],
            "--ladder": [(sub(sub(f, "--tol", "0.5"), "--ladder", "directions"), CHANGES),
                         (sub(f, "--ladder", "directions"), ("refused", ["--ladder", "--tol"]))],
            "--no-estimate": [(sub(f, "--no-estimate"), CHANGES)],
            # (medium: its rung 2 has section order 3, the coarse preset's rungs order 2,
            # which the two-level solve leaves to the direct one)
            "--eigensolver": [(sub(sub(f, "--mesh", "medium"), "--eigensolver", "two-level"),
                               CHANGES, sub(f, "--mesh", "medium")),
                              (sub(sub(drop(f, "--mesh"), "--size", "1mm"), "--eigensolver",
                                   "two-level"), ("refused", ["--eigensolver", "--size"]))],
            "--json": [(drop(f, "--json"), CHANGES)],
            "--vtu": [(sub(f, "--vtu", "m.vtu"), CHANGES),
                      (sub(f, "--vtu", "m.docx"), ("refused", ["--vtu m.docx", ".vtu"])),
                      (sub(f, "--vtu", "nofolder/m.vtu"), ("refused", ["nofolder", "exist"]))],
            "--stl": [(sub(f, "--stl", "r.stl"), CHANGES)],
            "--ccx": [(sub(f, "--ccx", "r.inp"), CHANGES),
                      (sub(f, "--ccx", "nofolder/r.inp"), ("refused", ["--ccx", "nofolder"]))],
            "--nastran": [(sub(f, "--nastran", "r.bdf"), CHANGES),
                          (sub(f, "--nastran", "r.inp"), ("refused", ["--nastran", ".bdf"])),
                          (sub(f, "--nastran", "nofolder/r.nas"),
                           ("refused", ["--nastran", "nofolder"]))],
            "--animate": [(sub(f, "--animate", "a"), CHANGES),
                          (sub(f, "--animate", "nofolder/a"), ("refused", ["--animate",
                                                                           "nofolder"]))],
        },
        "compare": {
            **_ring_rows("compare", section_alt="paper_table3", isotropic=True),
            **_free_shape_option_rows(c),
            "--bc": [(cc, CHANGES)],
            "--modes": [(sub(c, "--modes", "3"), CHANGES)],
            "--mesh": [(sub(c, "--mesh", "medium"), CHANGES)],
            "--estimate": [(sub(c, "--estimate"), CHANGES)],
            "--tol": [(sub(c, "--tol", "0.5"), CHANGES),
                      (sub(c, "--tol", "0"), ("refused", ["--tol", "(0, 1)"]))],
            "--max-dof": [(sub(c, "--max-dof", "100000"), ("refused", ["--max-dof", "--tol"])),
                          (sub(sub(c, "--tol", "1e-9"), "--max-dof", "1200"), CHANGES)],
            "--no-shear": [(sub(c, "--no-shear"), CHANGES)],
            "--clamp-arc": [(sub(c, "--clamp-arc", "5mm"), ("refused", ["--clamp-arc"])),
                            (sub(cc, "--clamp-arc", "5mm"), CHANGES)],
            "--json": [(drop(c, "--json"), CHANGES)],
            **_compare_in_bore_rows(c),
        },
        "sweep": {
            **_ring_rows("sweep", section_alt="paper_rectangle", isotropic=False),
            **_free_shape_option_rows(s),
            "--props": [([*drop(s, "--section")[:1], "--props", _props_file(),
                          *drop(s, "--section")[1:]], CHANGES)],
            "--clamp-arc": [(sub(s, "--clamp-arc", "5mm"), CHANGES)],
            **{f"--foundation-{q}": [(sub(held, f"--foundation-{q}", "1e12"), CHANGES, held),
                                     (sub(s, f"--foundation-{q}", "1e9"),
                                      ("refused", [f"--foundation-{q}", "--clamp-arc"]))]
               for q in ("u", "v", "w", "phi")},
            "--excite": [(sub(s, "--excite", "axial"), CHANGES)],
            "--duration": [(sub(s, "--duration", "0.06"), CHANGES)],
            "--rate": [(sub(s, "--rate", "2kHz"), CHANGES)],
            "--cutoff": [(sub(s, "--cutoff", "600"), CHANGES)],
            "--damping": [(sub(s, "--damping", "zeta=0.05"), CHANGES)],
            "--check-truncation": [(sub(s, "--check-truncation", "0.005"), CHANGES),
                                   (sub(s, "--check-truncation", "1s"),
                                    ("refused", ["--check-truncation", "longer"]))],
            "--out": [(sub(s, "--out", "t.h5"), CHANGES),
                      (sub(s, "--out", "s.csv"), ("refused", ["--out s.csv", ".h5"]))],
            "--plot": [(sub(s, "--plot", "p"), CHANGES)],
            "--json": [(drop(s, "--json"), CHANGES)],
        },
        "analyse": {
            "file": [(positional(a, "rec2.csv"), CHANGES)],
            "--time": [(sub(a, "--time", "t2"), CHANGES)],
            "--time-units": [(sub(sub(a, "--time", "t_ms"), "--time-units", "ms"), SAME)],
            "--excitation": [(sub(a, "--excitation", "x2"), CHANGES),
                             (sub(a, "--excitation", "y"), ("refused", ["--excitation y"]))],
            "--excitation-units": [(sub(a, "--excitation-units", "mm"), CHANGES),
                                   (sub(drop(a, "--excitation"), "--excitation-units", "mm"),
                                    ("refused", ["--excitation-units"]))],
            "--response": [(sub(a, "--response", "radial=y"), CHANGES),
                           (sub(a, "--response", "sideways=y"), ("refused", ["sideways"]))],
            "--response-units": [(sub(a, "--response-units", "mm"), CHANGES)],
            "--band": [(sub(a, "--band", "5Hz", "60Hz"), CHANGES)],
            "--n-cycles": [(sub(a, "--n-cycles", "6"), CHANGES)],
            "--nperseg": [(sub(a, "--nperseg", "256"), CHANGES)],
            "--max-order": [(sub(a, "--max-order", "2"), CHANGES)],
            "--no-modes": [(sub(drop(a, "--max-order"), "--no-modes"), CHANGES),
                           (sub(a, "--no-modes"), ("refused", ["--max-order", "--no-modes"]))],
            "--plot": [(sub(drop(a, "--max-order"), "--plot", "p"), CHANGES)],
            "--json": [(drop(a, "--json"), CHANGES)],
        },
        "report": {
            "dir": [(positional(BASE["report"], "stores2"), CHANGES)],
            "--json": [(drop(BASE["report"], "--json"), CHANGES)],
        },
        "kinds": {"--json": [(drop(BASE["kinds"], "--json"), CHANGES)]},
        "materials": {"--json": [(drop(BASE["materials"], "--json"), CHANGES)]},
        "free-shape": _free_shape_rows(),
        "bore": _bore_rows(),
    }
    for cmd in ("section", "modes", "fea", "compare", "sweep", "analyse"):
        v[cmd]["--quiet"] = [(sub(BASE[cmd], "--quiet"), QUIET)]
    for cmd in ("section", "modes", "fea", "compare", "sweep", "analyse"):
        v[cmd]["--max-memory"] = [(sub(BASE[cmd], "--max-memory", "1MB"),
                                   ("refused", ["memory budget of 1 MB", "--max-memory"]))]
    for cmd in ("study", "reproduce"):
        b = BASE[cmd]
        run = f"ringsuite.cli.{cmd}.run_study"
        executor = f"ringsuite.cli.{cmd}.open_executor"
        v[cmd] = {
            "--out": [(sub(b, "--out", "o2"), CHANGES),
                      (sub(b, "--out", "afile"), ("refused", ["--out afile", "existing file"]))],
            "--jobs": [(sub(b, "--jobs", "2"), ("calls", executor, "jobs")),
                       (sub(b, "--jobs", "0"), ("refused", ["--jobs", "positive"]))],
            "--force": [(sub(b, "--force"), ("calls", run, "force"))],
            "--quiet": [(drop(b, "--quiet"), ("calls", run, "progress"))],
            "--json": [(drop(b, "--json"), CHANGES)],
            "--checkpoint-seconds": [
                (sub(b, "--checkpoint-seconds", "1"), ("calls", run, "checkpoint_seconds")),
                (sub(b, "--checkpoint-seconds=-1"), ("refused", ["--checkpoint-seconds"]))],
            "--executor": [(sub(b, "--executor", "dask"), ("calls", executor, 0))],
            "--scheduler": [(sub(b, "--scheduler", "tcp://localhost:1"),
                             ("refused", ["--scheduler", "dask"]))],
        }
    v["study"]["file"] = [(positional(BASE["study"], "s2.toml"), CHANGES)]
    v["reproduce"]["--paper"] = [(sub(BASE["reproduce"], "--paper", "paper2.toml"), CHANGES)]
    return v


def _free_shape_rows() -> dict:
    b = BASE["free-shape"]
    level = drop(b, "--free-gap")
    by_radius = sub(drop(b, "--bore"), "--radius", "44.5mm")
    contour = [*drop(b, "--closed-gap", "--free-gap"), "--contour", "face.csv"]
    no_units = sub(contour, "--contour", "face_nounits.csv")
    unused = "thin-ring statics read Young's modulus alone"
    return {
        "--section": [(sub(b, "--section", "paper_rectangle"), CHANGES)],
        "--props": [([b[0], "--props", _props_file(), *drop(b, "--section")[1:]],
                     ("refused", ["--props", "--section"]))],
        "--units": _units_rows(b),
        "--bore": [(sub(b, "--bore", "90mm"), CHANGES)],
        "--radius": [(by_radius, CHANGES)],
        "--radius-is": [(sub(by_radius, "--radius-is", "outer"), CHANGES, by_radius)],
        "--closed-gap": [(sub(b, "--closed-gap", "0.4mm"), CHANGES)],
        "--free-gap": [(sub(b, "--free-gap", "13mm"), CHANGES)],
        "--ft": [(sub(level, "--ft", "8N"), CHANGES)],
        "--p0": [(sub(level, "--p0", "0.2MPa"), CHANGES)],
        "--pattern": [(sub(b, "--pattern", "fourier:c2=-0.336"), CHANGES)],
        "--contour": [(contour, CHANGES),
                      (sub(b, "--contour", "face.csv"), ("refused", ["--contour gives"]))],
        "--contour-units": [(sub(no_units, "--contour-units", "mm"), CHANGES, contour),
                            (sub(b, "--contour-units", "mm"), ("refused", ["--contour-units"]))],
        "--material": [(sub(b, "--material", "grey_cast_iron"), CHANGES)],
        "--E": [(sub(b, "--E", "200GPa"), CHANGES)],
        **{f"--{k}": [(sub(b, f"--{k}", v), ("refused", [f"--{k}", unused]))]
           for k, v in (("G", "20GPa"), ("rho", "7000kg/m3"), ("nu", "0.25"))},
        "--json": [(drop(b, "--json"), CHANGES)],
        "--plot": [(sub(b, "--plot", "p"), CHANGES)],
    }


def _bore_rows() -> dict:
    b = BASE["bore"]
    rows = _ring_rows("bore", section_alt="internal_step", isotropic=False)
    rows["--rho"] = [(sub(b, "--rho", "7000kg/m3"), ("refused", ["--rho", "density"]))]
    rows["--radius"] = [(sub(b, "--radius", "45.0mm"), CHANGES)]
    centroid = sub(b, "--radius", "43.4mm")   # the same ring read as a centroid radius
    rows["--radius-is"] = [(sub(centroid, "--radius-is", "centroid"), CHANGES)]
    props = [b[0], "--props", _props_file(), *drop(centroid, "--section", "--radius-is")[1:]]
    return {
        **rows,
        "--props": [(props, CHANGES)],
        # (a pattern is designed for the command's own --bore: no --bore of its own)
        "--free-shape": [(sub(b, "--free-shape", "uniform"), CHANGES)],
        "--closed-gap": [(sub(sub(b, "--free-shape", "uniform"), "--closed-gap", "0.5mm"),
                          CHANGES, sub(b, "--free-shape", "uniform")),
                         (sub(b, "--closed-gap", "0.5mm"),
                          ("refused", ["--closed-gap", "belongs to a --free-shape ring"]))],
        "--contour-units": [(sub(b, "--contour-units", "mm"),
                             ("refused", ["--contour-units", "belongs to a --free-shape ring"]))],
        "--bore": [(sub(b, "--bore", "89.2mm"), CHANGES)],
        "--distortion": [(sub(b, "--distortion", "2:5:0"), CHANGES)],
        "--bore-profile": [(sub(b, "--bore-profile", "bore_profile.csv"), CHANGES),
                           (sub(sub(b, "--bore-profile", "bore_profile.csv"), "--distortion",
                                "2:5:0"), ("refused", ["--distortion", "--bore-profile"]))],
        "--contact-stiffness": [(sub(b, "--contact-stiffness", "1e11"), CHANGES)],
        "--gas-pressure": [(sub(b, "--gas-pressure", "2bar"), CHANGES)],
        "--groove-stiffness": [(sub(b, "--groove-stiffness", "1e9"), CHANGES)],
        "--liner-load": [(sub(b, "--liner-load", "central"), CHANGES),
                         (sub(b, "--liner-load", "rolling"), ("refused", ["--liner-load"]))],
        "--conformability": [(sub(b, "--conformability", "2,3"), CHANGES)],
        "--quiet": [(sub(sub(b, "--conformability", "2"), "--quiet"), QUIET,
                     sub(b, "--conformability", "2"))],
        "--no-shear": [(sub(b, "--no-shear"), CHANGES)],
        "--json": [(drop(b, "--json"), CHANGES)],
        "--plot": [(sub(b, "--plot", "p"), CHANGES)],
    }


VARIANTS = _variants()


def _parser_options() -> dict[str, set[str]]:
    """{command: its option strings (the long one) and positional dests}, from the parser."""
    parser = build_parser(None)
    subs = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    out = {}
    for name, p in subs.choices.items():
        out[name] = {(a.option_strings[-1] if a.option_strings else a.dest)
                     for a in p._actions if a.dest != "help"}
    return out


def test_every_option_of_every_command_has_a_row():
    """A new option (or command) fails here until its row says how it is used or refused."""
    options = _parser_options()
    assert set(options) == set(VARIANTS) == set(BASE)
    for cmd, opts in options.items():
        assert opts == set(VARIANTS[cmd]), (cmd, opts ^ set(VARIANTS[cmd]))


def test_every_help_renders():
    """argparse formats every help text (a stray % in one breaks ``--help``)."""
    parser = build_parser(None)
    subs = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, p in subs.choices.items():
        assert "--json" in p.format_help() or name in ("report",), name


# ---------------------------------------------------------------- the runs

STUDY = EULER_STUDY


def _contour_text() -> str:
    """The running face of the paper ring's uniform design, every 2° (angle deg, radius mm)."""
    from ringsuite.free_shape.design import DesignSection, design_free_shape
    from ringsuite.free_shape.pattern import parse_pattern
    from ringsuite.section import library_section

    ds = DesignSection.from_section(library_section("paper_table3"))
    fs = design_free_shape(89e-3, 0.3e-3, parse_pattern("uniform"), ds, 180e9,
                           free_gap=12e-3).free_shape
    face = fs.offset_points(np.linspace(0.0, fs.length, 181), ds.outer)
    ang = np.degrees(np.unwrap(np.arctan2(face[:, 1], face[:, 0])))
    return "".join(f"{a:.6f},{1e3 * r:.6f}\n" for a, r in
                   zip(ang, np.hypot(face[:, 0], face[:, 1]), strict=True))


@functools.lru_cache(maxsize=1)
def _input_texts() -> dict[str, str]:
    """{file name: text} of the inputs the rows name (made once)."""
    from ringsuite.section import Section, section_properties

    props = section_properties(Section.rectangle(3.244e-3, 1.067e-3), rtol=1e-3)
    texts = {"rect_props.json": json.dumps(props.to_dict()),
             "rect_cm.csv": "# units: cm\n0,0\n0.32,0\n0.32,0.11\n0,0.11\n",
             "s.toml": STUDY.format(name="s", length=0.26),
             "s2.toml": STUDY.format(name="s", length=0.30),
             "paper.toml": '[reproduce]\nstudies = ["s.toml"]\n',
             "paper2.toml": '[reproduce]\nstudies = ["s2.toml"]\n',
             "afile": "a file\n",
             # 2 um of order 2 and 1 um of order 3 about the 89 mm bore, every 5 deg
             "bore_profile.csv": "# units: um\n# values: deviation\nangle_deg, dev_um\n" + "".join(
                 f"{d},{2 * np.cos(2 * np.radians(d)) + np.cos(3 * np.radians(d)):.9f}\n"
                 for d in range(0, 360, 5))}
    face = _contour_text()
    texts["face.csv"] = "# format: polar\n# units: mm\n" + face
    texts["face_nounits.csv"] = "# format: polar\n" + face
    t, x, resp = sweep_record([30.0, 70.0], [0.02, 0.02], [[1.0, 0.5]], duration=4.0)
    y = resp[0]
    for name, yy in (("rec", y), ("rec2", y + np.sin(2 * np.pi * 55 * t))):
        buf = io.StringIO()
        np.savetxt(buf, np.column_stack([t, 2 * t, 1e3 * t, x, 0.5 * x + 0.1 * y, yy]),
                   delimiter=",", header="t,t2,t_ms,x,x2,y", comments="")
        texts[f"{name}.csv"] = buf.getvalue()
    return texts


def _write_inputs(d, stores) -> None:
    """The files the rows name, in a fresh folder ``d``."""
    for name, text in _input_texts().items():
        (d / name).write_text(text)
    for name, store in stores.items():
        shutil.copytree(store, d / name)


def _strip(doc):
    """The JSON without what a command echoes or times (the solid's ``extras.solver`` has
    wall times ``factor_s``, ``lanczos_s``, the two-level solve's ``block_s``,
    ``exact_s`` of its own, and memory estimates from the process's resident size,
    ``memory_plan_bytes``, ``memory_estimate_bytes``), and without the rigid-body
    frequencies (round-off, different on every run: they are zero); numbers to 8 digits
    (the sparse eigensolver's random start vector moves the last ones)."""
    echo = {"inputs", "timings_s", "elapsed_s", "wall_time", "seconds", "file", "n_cycles",
            "max_order", "band_hz", "tol", "formulation", "discretisation", "shear", "bc",
            "store", "report", "rigid_frequencies_hz", "factor_s", "lanczos_s", "block_s",
            "exact_s", "memory_plan_bytes", "memory_estimate_bytes"}
    if isinstance(doc, dict):
        return {k: _strip(v) for k, v in doc.items() if k not in echo}
    if isinstance(doc, list):
        return [_strip(v) for v in doc]
    if isinstance(doc, float):   # iterative solvers differ between runs at round-off
        return 0.0 if abs(doc) < 1e-12 else float(f"{doc:.8g}")
    return doc


def _h5_digest(path) -> str:
    """A hash of every numeric dataset of an HDF5 file (its computed numbers)."""
    h = hashlib.sha256()
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiuc":
                h.update(name.encode())
                h.update(np.ascontiguousarray(obj[()]).tobytes())
        f.visititems(visit)
    return h.hexdigest()


#: Commands whose rows compare what reaches the library instead of re-running it: the
#: sweep's one call (its case parameters, all of which the ``ring_sweep`` kind uses; its
#: base run is real and its result is handed to the variants), except for the options
#: that name outputs.
SPIED = {"sweep": "ringsuite.study.kinds.sweep.sweep_ring_case"}
OUTPUT_OPTIONS = ("--out", "--plot", "--json", "--vtu", "--stl", "--ccx", "--nastran",
                  "--animate")
_CACHED: dict = {}


class Spy:
    """Records the keywords of the calls of one library function."""

    def __init__(self, target: str, real) -> None:
        self.target, self.real, self.calls = target, real, []

    def __call__(self, *args, **kwargs):
        self.calls.append({**dict(enumerate(args)), **kwargs})
        if self.target.endswith("open_executor"):
            return contextlib.nullcontext(None)   # the executor: not started
        if self.target in SPIED.values():          # the first real result, handed on
            if self.target not in _CACHED:
                _CACHED[self.target] = self.real(*args, **kwargs)
            return _CACHED[self.target]
        return self.real(*args, **kwargs)


def _fake_draw(self, what, render):
    """``Plots.draw`` without matplotlib (the figures are tests/cli/test_plots.py's): the
    file is written empty, so the row sees that ``--plot`` writes."""
    if self.enabled:
        self.path(what).touch()
        self.written.append(str(self.path(what)))


def _outcome(argv, d, capsys, monkeypatch, spy_target=None):
    """(status, stripped stdout, error lines, new files with store digests, spy calls)."""
    spy = None
    if spy_target is not None:
        module, name = spy_target.rsplit(".", 1)
        mod = importlib.import_module(module)
        spy = Spy(spy_target, getattr(mod, name))
        monkeypatch.setattr(mod, name, spy)
    before = {p for p in d.rglob("*")}
    capsys.readouterr()
    status = main(list(argv))
    out, err = capsys.readouterr()
    try:
        shown = _strip(json.loads(out))
    except json.JSONDecodeError:
        shown = out
    files = {}
    for p in sorted(set(d.rglob("*")) - before):
        if p.is_file():
            files[str(p.relative_to(d))] = _h5_digest(p) if p.suffix == ".h5" else "file"
    if spy is not None:
        monkeypatch.setattr(mod, name, spy.real)
    errors = [ln for ln in err.splitlines() if ln.startswith("error:")]
    chatter = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("error:")
               and "warning" not in ln]
    return status, shown, errors, files, spy.calls if spy else None, chatter


@pytest.fixture(scope="module")
def stores(tmp_path_factory):
    """Two study folders for ``report`` (the tiny study at two lengths)."""
    d = tmp_path_factory.mktemp("stores")
    _write_inputs(d, {})
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(d)
        for name, toml in (("stores", "s.toml"), ("stores2", "s2.toml")):
            assert main(["study", toml, "--out", name, "--quiet", "--jobs", "1"]) == 0
    return {"stores": d / "stores", "stores2": d / "stores2"}


ROWS = [(cmd, opt, i, row[0], row[1], row[2] if len(row) > 2 else BASE[cmd])
        for cmd, opts in VARIANTS.items() for opt, rows in opts.items()
        for i, row in enumerate(rows)]


@pytest.fixture(scope="module")
def base_outcomes():
    return {}


def _run(argv, tmp_path, name, stores, capsys, monkeypatch, spy_target=None):
    d = tmp_path / name
    d.mkdir()
    _write_inputs(d, stores)
    monkeypatch.chdir(d)
    return _outcome(argv, d, capsys, monkeypatch, spy_target)


@pytest.mark.parametrize("cmd", sorted(set(BASE) - set(SPIED)))
def test_a_base_run_is_reproducible(cmd, tmp_path, stores, capsys, monkeypatch):
    """Two runs of the same command line have the same outcome: a row's change is the
    option's, not noise."""
    a = _run(BASE[cmd], tmp_path, "a", stores, capsys, monkeypatch)
    b = _run(BASE[cmd], tmp_path, "b", stores, capsys, monkeypatch)
    assert a[0] == 0 and a[:4] == b[:4]


@pytest.mark.parametrize("cmd, option, i, argv, expect, ref", ROWS,
                         ids=[f"{r[0]}{r[1] if r[1].startswith('-') else ' ' + r[1]}-{r[2]}"
                              for r in ROWS])
def test_option_is_used_or_refused(cmd, option, i, argv, expect, ref, tmp_path, stores, capsys,
                                   monkeypatch, base_outcomes):
    """The row's run against its reference run (the command's base unless the row says)."""
    if isinstance(expect, tuple) and expect[0] == "refused":
        status, _, errors, files, *_ = _run(argv, tmp_path, "v", stores, capsys, monkeypatch)
        assert status == 2 and len(errors) == 1, (status, errors)
        for w in expect[1]:
            assert w in errors[0], (w, errors[0])
        assert not files, f"a refused run wrote {sorted(files)}"
        return
    spy_target = expect[1] if isinstance(expect, tuple) else None
    if cmd in SPIED and expect in (CHANGES, QUIET) and option not in OUTPUT_OPTIONS \
            and option != "--quiet":
        expect, spy_target = ("calls", SPIED[cmd], 1), SPIED[cmd]   # its case parameters
    if option in ("--plot", "--animate"):
        from ringsuite.cli.plots import Plots

        monkeypatch.setattr(Plots, "draw", _fake_draw)
    key = (tuple(ref), spy_target)
    if key not in base_outcomes:
        base_outcomes[key] = _run(ref, tmp_path, "base", stores, capsys, monkeypatch,
                                  spy_target)
    base = base_outcomes[key]
    assert base[0] == 0, base
    got = _run(argv, tmp_path, "v", stores, capsys, monkeypatch, spy_target)
    assert got[0] in (0, 1), got[:3]
    if expect == CHANGES:
        assert got[:4] != base[:4], f"{option}: the outcome did not change"
    elif expect == QUIET:
        assert base[5] and not [ln for ln in got[5] if not ln.startswith("wrote ")], \
            (base[5], got[5])
        assert got[:4] == base[:4], "--quiet changed what was computed"
    elif expect == SAME:
        assert got[:4] == base[:4], f"{option}: the same record in other units reads otherwise"
    else:
        param = expect[2]
        assert got[4] and base[4], "the library function was not called"
        assert [c.get(param) for c in got[4]] != [c.get(param) for c in base[4]], \
            f"{option} did not reach {expect[1]}({param}=...)"
