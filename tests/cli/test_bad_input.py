"""Every bad input answered: one table of (argv, exit status, words of the message).

Each case runs the CLI in-process in a scratch folder holding the inputs the table names
(`inputs` below) and must print exactly one line ``error: ...`` on stderr containing the
expected words, no traceback, and leave no file behind that was not there before. A new
command's bad inputs join ``CASES``. The closed pipe and Ctrl-C need a real process and
are tested below the table.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from ringsuite.cli.main import main
from tests.paths import STUDIES

RING = ["--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm"]
FS = ["--section", "paper_table3", "--bore", "89mm"]
BORE_RING = ["--section", "paper_table3", "--radius-is", "outer", "--gap", "12mm"]
BORE89 = ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm"]
BINARY = b"\xff\xfe\x00\x01PK\x03\x04 binary"

#: (id, argv, exit status, words the one error line must contain)
CASES = [
    ("binary-csv", ["section", "bin.csv", "--units", "mm"], 2, ["bin.csv", "not a text"]),
    ("binary-json", ["section", "bin.json"], 2, ["bin.json", "not a text", "binary"]),
    ("binary-dxf", ["section", "bin.dxf"], 2, ["bin.dxf", "not a text"]),
    ("binary-props", ["modes", "--props", "bin.json", "--radius", "44.5mm", "--gap", "12mm"],
     2, ["bin.json", "properties file"]),
    ("binary-study", ["study", "bin.toml", "--quiet"], 2, ["bin.toml", "not a text"]),
    ("binary-record", ["analyse", "bin.csv", "--response", "y"], 2, ["bin.csv", "record"]),
    ("dir-section", ["section", "adir.csv", "--units", "mm"], 2, ["adir.csv", "directory"]),
    ("dir-modes", ["modes", "--section", "adir.json", *RING[2:]], 2, ["adir.json", "directory"]),
    ("dir-record", ["analyse", "adir.csv", "--response", "y"], 2, ["adir.csv", "directory"]),
    ("dir-study", ["study", "adir.toml"], 2, ["adir.toml", "directory"]),
    ("truncated-dxf", ["section", "trunc.dxf"], 2, ["trunc.dxf", "truncated DXF"]),
    ("not-a-dxf", ["section", "text.dxf"], 2, ["text.dxf", "not a DXF"]),
    ("n-cycles-0", ["analyse", "rec.csv", "--response", "y", "--excitation", "x",
                    "--n-cycles", "0", "--no-modes"], 2, ["--n-cycles", "positive"]),
    ("corrupt-h5", ["analyse", "bad.h5", "--response", "y"], 2, ["bad.h5", "HDF5"]),
    ("constant-excitation", ["analyse", "const.csv", "--response", "y", "--excitation", "x",
                             "--no-modes"], 2, ["excitation", "no content", "constant"]),
    ("zero-excitation", ["analyse", "zero.csv", "--response", "y", "--excitation", "x",
                         "--no-modes"], 2, ["excitation", "no content", "zero"]),
    ("sweep-out-folder", ["sweep", *RING, "--out", "adir.csv", "--duration", "0.5"], 2,
     ["--out", "adir.csv", "folder"]),
    ("study-out-file", ["study", str(STUDIES / "euler_check.toml"), "--out", "bin.csv",
                        "--quiet"], 2, ["bin.csv", "existing file"]),
    ("study-section-typo", ["study", "typo.toml", "--out", "res", "--quiet", "--jobs", "1"], 2,
     ["typo.toml:", "paper_tabel3", "did you mean 'paper_table3'"]),
    ("report-file", ["report", "bin.csv"], 2, ["bin.csv", "is a file"]),
    ("modes-beyond-grid", ["modes", *RING, "--modes", "10000"], 2,
     ["--modes 10000", "resolves only the lowest"]),
    # 2 pi R = 279.6 mm; a paper_table3 section is 3.26 mm deep: L = 3.6 mm is a block
    ("gap-near-circumference", ["modes", *RING[:4], "--gap", "276mm"], 2,
     ["gap 276 mm", "circumference"]),
    ("section-wider-than-radius", ["fea", *RING[:2], "--radius", "3mm", "--gap", "1mm"], 2,
     ["wide radially", "ring radius 3 mm"]),
    ("fea-length-units", ["fea", "--rect", "3mm", "1mm", "--radius", "44.5furlong", "--gap",
                          "1mm"], 2, ["unknown length units", "furlong"]),
    ("duration-units", ["sweep", *RING, "--duration", "10 parsecs", "--out", "s.h5"], 2,
     ["--duration", "time units"]),
    ("plot-missing-folder", ["modes", *RING, "--plot", "nofolder/m"], 2,
     ["--plot", "nofolder", "does not exist"]),
    ("plot-bad-extension", ["analyse", "rec.csv", "--response", "y", "--no-modes", "--plot",
                            "fig.docx"], 2, ["--plot fig.docx", "cannot write '.docx'"]),
    ("sweep-plot-bad-extension", ["sweep", *RING, "--duration", "600", "--out", "s.h5",
                                  "--plot", "sw.xyz"], 2, ["--plot sw.xyz", "cannot write"]),
    ("fea-modes-beyond-mesh", ["fea", *RING, "--mesh", "coarse", "--modes", "100000"], 2,
     ["100000 elastic modes", "gives at most"]),
    ("fea-modes-beyond-mesh-no-estimate", ["fea", *RING, "--mesh", "coarse", "--modes",
                                           "100000", "--no-estimate"], 2,
     ["100000 elastic modes", "free DOF", "gives at most"]),
    ("fea-modes-0", ["fea", *RING, "--modes", "0"], 2, ["--modes", "positive"]),
    # a refusal names the mesh refused and the rungs tried (the estimate's coarsest rung,
    # 10,500 DOF, was named as if it were the fine mesh asked for)
    ("fea-memory-names-the-rung", ["fea", *RING, "--mesh", "fine", "--max-memory", "100MB"],
     2, ["error estimate solves the rungs coarse, medium, fine in turn; coarse: the 3D solid"
         " of 10,500 DOF", "above the memory budget of 100 MB (--max-memory)"]),
    ("fea-memory-names-the-ladder-rung", ["fea", *RING, "--mesh", "fine", "--tol", "0.01",
                                          "--ladder", "directions", "--max-memory", "100MB"],
     2, ["the ladder's first rung, section order 2, arc order 3: the 3D solid"]),
    # the one check of --clamp-arc is >= 0 (clamp_options): 0, the end face alone, reaches
    # the next check instead of "must be positive" (fea read it with its own, stricter one)
    ("fea-clamp-arc-0", ["fea", *RING, "--bc", "clamped-free", "--clamp-arc=0", "--mesh",
                         "coarse", "--modes", "100000"], 2, ["100000 elastic modes"]),
    ("fea-clamp-arc-negative", ["fea", *RING, "--bc", "clamped-free", "--clamp-arc=-5mm"], 2,
     ["--clamp-arc must be >= 0", "-5mm"]),
    # (the arc's layout itself, 16 B a station, was allocated before any check: 1e9 arc
    # elements were killed by the kernel)
    ("fea-n-arc-beyond-the-machine", ["fea", "--rect", "3.244mm", "1.067mm", "--radius",
                                      "44.5mm", "--gap", "10mm", "--n-arc", "1000000000"], 2,
     ["1,000,000,000 arc elements", "--n-arc", "available"]),
    ("fea-closed-with-gap", ["fea", *RING, "--bc", "closed"], 2,
     ["--bc closed", "--gap 0", "got --gap 12mm"]),
    ("fea-gap-0-split-bc", ["fea", *RING[:4], "--gap", "0"], 2,
     ["--gap 0", "--bc closed", "--bc free-free"]),
    ("compare-closed-with-gap", ["compare", *RING, "--bc", "closed"], 2,
     ["--bc closed", "--gap 0"]),
    ("band-units", ["analyse", "rec.csv", "--response", "y", "--band", "1Hz", "2 lightyears",
                        "--no-modes"], 2, ["--band", "frequency"]),
    ("free-shape-props", ["free-shape", "--props", "p.json", "--bore", "89mm", "--ft", "5N",
                          "--closed-gap", "0.3mm"], 2, ["--props", "--section"]),
    *[(f"free-shape-{i}", ["free-shape", *FS, *extra], 2, words) for i, (extra, words) in
      enumerate([
          (["--closed-gap", "0.3mm"], ["exactly one load level", "none"]),
          (["--closed-gap", "0.3mm", "--ft=-2N"], ["--ft", "positive"]),
          (["--closed-gap", "0.3mm", "--ft", "2 lb"], ["force units"]),
          (["--closed-gap", "0.3mm", "--p0", "0.2MPa", "--pattern", "fourier:c2=-1.5"],
           ["negative at", "cannot pull"]),
          (["--closed-gap", "0.3mm", "--free-gap", "0.1mm"], ["larger than the closed gap"]),
          (["--free-gap", "12mm"], ["--closed-gap is required"]),
          (["--closed-gap", "0.3mm", "--ft", "5N", "--pattern", "bad.csv"], ["bad.csv",
                                                                             "0..360"]),
          (["--contour", "rec.csv", "--ft", "5N"], ["--contour gives the free shape"]),
          (["--contour", "noformat.csv"], ["noformat.csv", "format"]),
      ])],
    ("free-shape-negative-bore", ["free-shape", *FS[:2], "--contour", "noformat.csv",
                                  "--bore=-89mm"], 2, ["--bore", "positive"]),
    # issue 20, third batch: an option given twice with different values (argparse kept the
    # last one silently)
    ("option-given-twice", ["free-shape", *FS, "--bore", "90mm", "--closed-gap", "0.3mm",
                            "--ft", "5N"], 2,
     ["--bore", "given twice", "--bore 89mm, then --bore 90mm"]),
    ("shear-and-no-shear", ["modes", *RING, "--shear", "--no-shear"], 2,
     ["--shear/--no-shear", "given twice"]),
    ("key-given-twice", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft", "5N", "--pattern",
                         "fourier:c2=0.1,c2=0.2"], 2, ["--pattern", "c2 is given twice"]),
    ("spring-given-twice", ["modes", *RING, "--bc", "clamped-free", "--clamp-springs",
                            "u=1,u=2"], 2, ["--clamp-springs u=1,u=2", "u is given twice"]),
    # ringsuite bore: the ring in its bore (docs/bore.md)
    ("bore-too-small", ["bore", *BORE_RING, "--radius", "50mm", "--bore", "89mm"], 2,
     ["bore 89 mm", "tips would overlap"]),
    ("bore-negative-stiffness", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm",
                                 "--contact-stiffness=-1e11"], 2,
     ["--contact-stiffness", "positive"]),
    ("bore-distortion-too-large", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm",
                                   "--distortion", "2:20000:90"], 2,
     ["distortion 2:20000:90", "closed gap"]),
    ("bore-distortion-order", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm",
                               "--distortion", "13:5:0"], 2, ["order 13", "0..12"]),
    # closed gap 2 pi (44.5 - e) - (2 pi (40 - e) - 12) = 2 pi 4.5 + 12 = 40.274 mm, any e
    ("bore-not-pressing", ["bore", *BORE_RING, "--radius", "40mm", "--bore", "89mm"], 2,
     ["does not press", "gap of 40.274 mm", "more than 0.2 of the bore"]),
    ("bore-negative-diameter", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore=-89mm"], 2,
     ["--bore", "positive"]),
    # ringsuite modes --in-bore: the installed ring's modes (docs/bore.md, "In-bore modes")
    ("in-bore-negative-groove", ["modes", *RING, "--in-bore", "89mm",
                                 "--groove-stiffness=-1e9"], 2,
     ["--groove-stiffness", "positive"]),
    ("in-bore-options-without-bore", ["modes", *RING, "--gas-pressure", "2bar"], 2,
     ["--gas-pressure", "--in-bore"]),
    ("in-bore-clamped", ["modes", *RING, "--in-bore", "89mm", "--bc", "clamped-free"], 2,
     ["--in-bore", "--bc"]),
    ("in-bore-too-small", ["modes", *RING[:2], "--radius", "50mm", "--gap", "12mm",
                           "--in-bore", "89mm"], 2, ["bore 89 mm", "tips would overlap"]),
    ("in-bore-not-pressing", ["modes", *RING[:2], "--radius", "40mm", "--gap", "12mm",
                              "--in-bore", "89mm"], 2, ["does not press"]),
    ("in-bore-foundation", ["modes", *RING, "--in-bore", "89mm", "--foundation-u", "1e9"], 2,
     ["--in-bore", "--foundation-u", "no clamp"]),
    # (the paper's circle everts on the central liner load; the default patch, its crown
    # rolling, holds it: Λ 1.56, docs/bore.md "The liner's patch in the statics")
    ("in-bore-unstable", ["modes", *RING, "--in-bore", "89mm", "--liner-load", "central"], 2,
     ["unstable in the bore", "--groove-stiffness"]),
    ("bore-unstable", ["bore", *RING, "--bore", "89mm", "--liner-load", "central"], 2,
     ["unstable in the bore", "--groove-stiffness of bore"]),
    ("bore-negative-groove", ["bore", *RING, "--bore", "89mm", "--groove-stiffness=-1e9"], 2,
     ["--groove-stiffness", "positive"]),
    ("compare-in-bore-crowned-face", ["compare", *RING, "--free-shape", "uniform",
                                      "--in-bore", "89mm", "--mesh", "coarse",
                                      "--groove-stiffness", "1e10"], 2,
     ["no cylindrical running face", "--solid-contact line"]),
    ("compare-in-bore-taper-patch", ["compare", "--section", "taper_face", "--radius",
                                     "45.1mm", "--radius-is", "outer", "--gap", "12mm",
                                     "--free-shape", "uniform", "--in-bore", "89mm",
                                     "--mesh", "coarse", "--groove-stiffness", "1e10",
                                     "--solid-contact", "patch"], 2,
     ["contact 'patch' needs a crowned", "--solid-contact line"]),
    ("compare-in-bore-negative-gas", ["compare", "--section", "paper_rectangle", "--radius",
                                      "44.5mm", "--gap", "12mm", "--free-shape", "uniform",
                                      "--in-bore", "89mm", "--mesh", "coarse",
                                      "--gas-pressure=-2bar"], 2,
     ["--gas-pressure", ">= 0", "-2bar"]),
    ("compare-in-bore-bad-contact", ["compare", *RING, "--in-bore", "89mm",
                                     "--solid-contact", "band"], 2, ["--solid-contact",
                                                                     "band"]),
    ("compare-solid-contact-without-bore", ["compare", *RING, "--solid-contact", "line"], 2,
     ["--solid-contact", "--in-bore"]),
    ("compare-in-bore-tol", ["compare", *RING, "--in-bore", "89mm", "--tol", "0.01"], 2,
     ["--in-bore", "--tol", "error ladder"]),
    ("bore-profile-missing", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm",
                              "--bore-profile", "nosuch.csv"], 2,
     ["--bore-profile", "nosuch.csv", "no such file"]),
    ("bore-profile-not-increasing", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore",
                                     "89mm", "--bore-profile", "prof_order.csv"], 2,
     ["prof_order.csv", "line 8", "does not increase"]),
    ("bore-profile-too-sparse", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm",
                                 "--bore-profile", "prof_sparse.csv"], 2,
     ["prof_sparse.csv", "lines", "15 deg"]),
    ("bore-profile-radius", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm",
                             "--bore-profile", "prof_radius.csv"], 2,
     ["prof_radius.csv", "line 5", "not positive"]),
    ("bore-profile-and-distortion", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore",
                                     "89mm", "--bore-profile", "prof_radius.csv",
                                     "--distortion", "2:5:0"], 2,
     ["--bore-profile", "--distortion", "not allowed"]),
    # issue 20: negative numbers after an option reach the real check
    ("negative-gap", ["modes", *RING[:4], "--gap", "-1mm"], 2, ["--gap must be >= 0", "-1mm"]),
    ("negative-radius", ["fea", *RING[:2], "--radius", "-44.5mm", "--gap", "1mm"], 2,
     ["radius", "positive"]),
    ("negative-rect", ["fea", "--rect", "-3mm", "1mm", "--radius", "44.5mm", "--gap", "1mm"], 2,
     ["rectangle", "positive"]),
    ("usage-error", ["modes", *RING[:4]], 2, ["--gap", "required", "--help"]),
    # issue 20: options silently ignored are refused
    ("fea-G", ["fea", *RING, "--G", "20GPa"], 2, ["--G 20GPa", "isotropic", "E/2(1+nu)"]),
    ("compare-G", ["compare", *RING, "--G", "20GPa"], 2, ["--G", "isotropic"]),
    ("shear-paper", ["modes", *RING, "--shear", "--formulation", "paper"], 2,
     ["shear", "curved formulation"]),
    ("max-dof-without-tol", ["fea", *RING, "--max-dof", "1000"], 2, ["--max-dof", "--tol"]),
    ("units-on-shipped", ["modes", *RING, "--units", "in"], 2, ["shipped section", "units"]),
    ("units-on-rect", ["fea", "--rect", "3mm", "1mm", *RING[2:], "--units", "mm"], 2,
     ["--units", "--rect"]),
    ("chord-tol-on-points", ["section", "paper_rectangle", "--chord-tol", "1e-5"], 2,
     ["--chord-tol", "DXF and SVG"]),
    ("max-order-no-modes", ["analyse", "rec.csv", "--response", "y", "--no-modes",
                            "--max-order", "10"], 2, ["--max-order", "--no-modes"]),
    ("excitation-units-alone", ["analyse", "rec.csv", "--response", "y", "--no-modes",
                                "--excitation-units", "mm"], 2, ["--excitation-units"]),
    # issue 20: nonsense refused
    ("fea-n-arc-0", ["fea", *RING, "--n-arc", "0"], 2, ["--n-arc", ">= 4", "'0'"]),
    ("fea-n-arc-1", ["fea", *RING, "--n-arc", "1"], 2, ["--n-arc", ">= 4"]),
    ("fea-tol-2", ["fea", *RING, "--tol", "2"], 2, ["--tol", "(0, 1)"]),
    ("fea-tol-nan", ["fea", *RING, "--tol", "nan"], 2, ["--tol", "finite"]),
    ("fea-ladder-unknown", ["fea", *RING, "--tol", "1e-3", "--ladder", "diagonal"], 2,
     ["--ladder", "diagonal", "rungs", "directions"]),
    ("fea-ladder-without-tol", ["fea", *RING, "--ladder", "directions"], 2,
     ["--ladder directions", "--tol"]),
    ("fea-two-level-size", ["fea", *RING, "--size", "1mm", "--eigensolver", "two-level"], 2,
     ["--eigensolver two-level", "--size"]),
    ("fea-eigensolver-unknown", ["fea", *RING, "--eigensolver", "lobpcg"], 2,
     ["--eigensolver", "lobpcg", "direct", "two-level"]),
    ("fea-max-dof-10", ["fea", *RING, "--tol", "1e-4", "--max-dof", "10"], 2,
     ["--max-dof 10", "starting mesh", "DOF"]),
    ("vtu-docx", ["fea", *RING, "--vtu", "m.docx"], 2, ["--vtu m.docx", ".vtu", "not .docx"]),
    ("sweep-out-csv", ["sweep", *RING, "--out", "s.csv"], 2, ["--out s.csv", ".h5"]),
    ("check-truncation-too-long", ["sweep", *RING, "--duration", "1s", "--check-truncation",
                                   "5s", "--out", "s.h5"], 2,
     ["--check-truncation 5s", "longer than the record"]),
    ("analyse-same-column", ["analyse", "rec.csv", "--response", "y", "--excitation", "y",
                             "--no-modes"], 2, ["--excitation y", "also the axial --response"]),
    ("analyse-unknown-direction", ["analyse", "rec.csv", "--response", "tangential=y",
                                   "--no-modes"], 2, ["unknown direction 'tangential'"]),
    ("analyse-two-directions-one-column", ["analyse", "rec.csv", "--response", "axial=y",
                                           "--response", "radial=y", "--no-modes"], 2,
     ["own column"]),
    ("checkpoint-negative", ["study", str(STUDIES / "euler_check.toml"), "--out", "res",
                             "--checkpoint-seconds=-1"], 2, ["--checkpoint-seconds", ">= 0"]),
    ("jobs-0", ["study", str(STUDIES / "euler_check.toml"), "--out", "res", "--jobs", "0"], 2,
     ["--jobs", "positive"]),
    # Python's int() reads 1_00 as 100 and full-width digits as ASCII; the units refuse both
    ("nodes-underscore", ["modes", "--section", "paper_table3", "--radius", "44.5mm", "--gap",
                          "12mm", "--nodes", "1_00"], 2, ["--nodes", "plain digits", "1_00"]),
    ("modes-fullwidth", ["modes", "--section", "paper_table3", "--radius", "44.5mm", "--gap",
                         "12mm", "--modes", "\uff14"], 2, ["--modes", "plain digits"]),
    # a worker process of ~200 MB each, counted before any starts (dask started 1000)
    ("jobs-1e6", ["study", str(STUDIES / "euler_check.toml"), "--out", "res", "--jobs",
                  "1000000", "--executor", "dask"], 2, ["1000000 worker processes",
                                                        "fewer --jobs"]),
    ("reproduce-jobs-1e6", ["reproduce", "--paper", str(STUDIES / "paper.toml"), "--out",
                            "res", "--jobs", "1000000"], 2,
     ["1000000 worker processes", "fewer --jobs"]),
    ("section-rtol-2", ["section", "paper_rectangle", "--rtol", "2"], 2, ["--rtol", "(0, 1)"]),
    ("section-nu", ["section", "paper_rectangle", "--nu", "0.7"], 2, ["--nu", "Poisson"]),
    # issue 20: messages that help
    ("radius-10m", ["modes", *RING[:2], "--radius", "10m", "--gap", "12mm"], 2,
     ["double precision", "too flexible", "refining does not help"]),
    ("huge-coordinates", ["section", "huge.csv"], 2, ["huge.csv", "coordinates up to 1e+200 m",
                                                      "units"]),
    ("nan-sample", ["analyse", "nan.csv", "--response", "y", "--no-modes"], 2,
     ["nan.csv", "column 'y'", "non-finite", "data row 7"]),
    ("header-only-record", ["analyse", "header.csv", "--response", "y", "--no-modes"], 2,
     ["header.csv", "no data rows"]),
    ("ragged-record", ["analyse", "ragged.csv", "--response", "y", "--no-modes"], 2,
     ["ragged.csv", "data row 3 has 1 value,", "header has 2"]),
    ("sweep-foundation-u-only", ["sweep", *RING, "--clamp-arc", "5mm", "--foundation-u", "1e11",
                                 "--duration", "0.05", "--out", "s.h5"], 2,
     ["axial clamp motion", "--foundation-w"]),
    ("drawing-as-props", ["modes", "--props", "drawing.json", *RING[2:]], 2,
     ["drawing.json", "section drawing", "--section"]),
    # issue 20: outputs checked before computing
    ("vtu-missing-folder", ["fea", *RING, "--vtu", "nofolder/m.vtu"], 2,
     ["--vtu nofolder/m.vtu", "does not exist"]),
    ("ccx-missing-folder", ["fea", *RING, "--ccx", "nofolder/r.inp"], 2,
     ["--ccx nofolder/r.inp", "does not exist"]),
    ("nastran-missing-folder", ["fea", *RING, "--nastran", "nofolder/r.bdf"], 2,
     ["--nastran nofolder/r.bdf", "does not exist"]),
    ("nastran-wrong-extension", ["fea", *RING, "--nastran", "r.inp"], 2,
     ["--nastran r.inp", ".bdf or .dat or .nas", "not .inp"]),
    ("animate-missing-folder", ["modes", *RING, "--animate", "nofolder/m"], 2,
     ["--animate", "nofolder", "does not exist"]),
    ("animate-fea-missing-folder", ["fea", *RING, "--animate", "nofolder/m"], 2,
     ["--animate", "nofolder", "does not exist"]),
    ("animate-not-gif", ["modes", *RING, "--animate", "m.png"], 2,
     ["--animate m.png", ".gif", "not '.png'"]),
    ("stl-into-a-file", ["fea", *RING, "--stl", "bin.csv/r.stl"], 2,
     ["--stl bin.csv/r.stl", "not a folder"]),
    ("sweep-out-missing-folder", ["sweep", *RING, "--out", "nofolder/s.h5"], 2,
     ["--out nofolder/s.h5", "does not exist"]),
    ("study-out-under-a-file", ["study", str(STUDIES / "euler_check.toml"), "--out",
                                "bin.csv/res"], 2, ["--out bin.csv/res", "is a file"]),
    # issue 20, the second batch (tools/bad_input_batch.py): every value's error names its
    # option, combinations are refused by name, nonsense is refused before the work
    ("radius-decimal-comma", ["modes", *RING[:2], "--radius", "44,5mm", "--gap", "12mm"], 2,
     ["--radius 44,5mm", "decimal comma"]),
    ("gap-nan-names-option", ["fea", *RING[:4], "--gap", "nan"], 2, ["--gap nan"]),
    ("rect-units-names-option", ["fea", "--rect", "3mm", "1mmm", *RING[2:]], 2,
     ["--rect 1mmm", "unknown length units"]),
    ("E-zero-names-option", ["modes", *RING, "--E", "0"], 2, ["material E", "(given --E 0)"]),
    ("material-typo-names-option", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89mm",
                                    "--material", "steel"], 2,
     ["--material steel", "paper_steel"]),
    ("empty-value", ["modes", *RING, "--material="], 2, ["--material", "an empty value"]),
    ("empty-positional", ["section", ""], 2, ["argument file", "an empty value"]),
    ("clamp-springs-value", ["modes", *RING, "--bc", "clamped-free", "--clamp-springs",
                             "u=-1"], 2, ["--clamp-springs u=-1", ">= 0"]),
    ("clamp-arc-on-free-free", ["modes", *RING, "--clamp-arc", "5mm"], 2,
     ["--clamp-arc", "belongs to --bc clamped-free", "not --bc free-free"]),
    ("clamp-arc-too-long", ["modes", *RING, "--bc", "clamped-free", "--clamp-arc", "300mm"], 2,
     ["--clamp-arc 300mm", "developed length"]),
    ("foundation-without-arc", ["sweep", *RING, "--foundation-w", "1e11", "--out", "s.h5"], 2,
     ["--foundation-w", "give --clamp-arc"]),
    ("fd-with-shear", ["modes", *RING, "--discretisation", "fd", "--shear"], 2,
     ["--shear", "Hermite"]),
    ("radius-overflow", ["modes", *RING[:2], "--radius", "1e308m", "--gap", "12mm"], 2,
     ["circumference", "overflows"]),
    ("free-shape-radius-is-with-bore", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft",
                                        "20N", "--radius-is", "outer"], 2,
     ["--radius-is outer", "drop --radius-is"]),
    ("free-shape-closed-gap-negative", ["free-shape", *FS, "--ft", "20N",
                                        "--closed-gap=-0.3mm"], 2, ["--closed-gap", ">= 0"]),
    ("design-level-too-large", ["free-shape", "--section", "paper_table3", "--bore", "89",
                                "--closed-gap", "0.3mm", "--ft", "20N"], 2,
     ["Ft 20 N is too large", "past a straight line", "check the bore"]),
    ("pattern-order", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft", "5N", "--pattern",
                       "fourier:c0=0.5"], 2, ["--pattern fourier:c0=0.5", "c2..c24"]),
    # pattern names read in any case: upper case reaches the coefficients' check, not the files
    ("pattern-upper-case", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft", "5N",
                            "--pattern", "FOURIER:C0=0.5"], 2, ["FOURIER:C0=0.5", "c2..c24"]),
    ("pattern-unknown-name", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft", "5N",
                              "--pattern", "fourir:c2=1"], 2,
     ["fourir:c2=1", "not a pattern name (uniform, fourier:", "no such table file"]),
    ("drawing-unknown-key", ["section", "colour.json"], 2, ["colour.json", "'colour'"]),
    ("drawing-bool-coordinate", ["section", "boolean.json"], 2, ["boolean.json", "true/false"]),
    ("drawing-holes-not-a-list", ["section", "holes5.json"], 2, ["holes5.json", "'holes'"]),
    ("props-as-drawing", ["modes", "--section", "props.json", *RING[2:]], 2,
     ["props.json", "properties file", "--props"]),
    ("props-bad-value-names-file", ["modes", "--props", "negprops.json", *RING[2:]], 2,
     ["negprops.json", "area"]),
    ("sweep-rate-below-nyquist", ["sweep", *RING, "--rate", "150Hz", "--out", "s.h5"], 2,
     ["--rate 150 Hz", "more than 200 Hz"]),
    ("sweep-damping-names-option", ["sweep", *RING, "--damping", "zeta=2", "--out", "s.h5"], 2,
     ["--damping zeta=2", "[0, 1)"]),
    ("analyse-n-cycles-low", ["analyse", "rec.csv", "--response", "y", "--n-cycles", "1",
                              "--no-modes"], 2, ["--n-cycles 1", "at least 3"]),
    ("analyse-time-as-excitation", ["analyse", "rec.csv", "--response", "y", "--excitation",
                                    "t", "--no-modes"], 2, ["--excitation t", "time column"]),
    ("analyse-ms-read-as-s", ["analyse", "rec_ms.csv", "--response", "y", "--no-modes"], 2,
     ["--band 1 100 Hz", "rec_ms.csv", "--time-units ms"]),
    ("analyse-duplicate-header", ["analyse", "dupcol.csv", "--response", "y", "--no-modes"], 2,
     ["dupcol.csv", "more than once"]),
    ("analyse-units-names-option", ["analyse", "rec.csv", "--response", "y",
                                    "--response-units", "kg", "--no-modes"], 2,
     ["--response-units kg"]),
    ("analyse-band-reversed", ["analyse", "rec.csv", "--response", "y", "--band", "100", "1",
                               "--no-modes"], 2, ["--band 100 1 Hz", "F_LO < F_HI"]),
    # issue 20, the third batch (a new user again): readers name the dataset, the row and
    # the column; a record too short or a signal without content is refused before the work
    ("record-text-dataset", ["analyse", "text.h5", "--response", "y"], 2,
     ["text.h5", "dataset 'y'", "not numbers"]),
    ("record-2d-dataset", ["analyse", "twod.h5", "--response", "y"], 2,
     ["twod.h5", "dataset 'y'", "shape (2000, 2)"]),
    ("record-time-backwards-names-row", ["analyse", "back.csv", "--response", "y",
                                         "--no-modes"], 2,
     ["back.csv", "time column 't'", "data row 6"]),
    ("analyse-constant-response", ["analyse", "const.csv", "--response", "x", "--no-modes"], 2,
     ["--response x of const.csv", "no content", "constant"]),
    ("analyse-s-read-as-ms", ["analyse", "rec.csv", "--response", "y", "--time-units", "ms",
                              "--no-modes"], 2,
     ["rec.csv", "(0.002 s) is too short for the band", "--time-units ms", "is it in s?"]),
    ("sweep-duration-too-short", ["sweep", *RING, "--duration", "10ms", "--rate", "1kHz",
                                  "--out", "s.h5"], 2,
     ["--duration 0.01 s", "10 samples", "125 Hz", "lengthen --duration"]),
    ("sweep-duration-few-samples", ["sweep", *RING, "--duration", "5ms", "--rate", "1kHz",
                                    "--out", "s.h5"], 2,
     ["--duration 0.005 s", "at least 8", "lengthen --duration"]),
    ("unknown-option-names-command", ["compare", *RING, "--nodes", "3"], 2,
     ["--nodes 3", "'ringsuite compare --help'"]),
    ("unknown-option-nearest", ["modes", *RING, "--jsn"], 2,
     ["--jsn", "did you mean --json?", "'ringsuite modes --help'"]),
    ("bore-profile-too-large-named", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore",
                                      "89mm", "--bore-profile", "prof_huge.csv"], 2,
     ["--bore-profile prof_huge.csv", "of 13 orders", "closed gap allows"]),
    ("compare-modes-beyond-beam-grid", ["compare", *RING, "--modes", "500"], 2,
     ["--modes 500", "resolves only the lowest", "ask for --modes"]),
    ("reproduce-outside-a-checkout", ["reproduce", "--out", "rp"], 2,
     ["studies/paper.toml", "checkout", "--paper FILE"]),
    ("reproduce-list-names-a-missing-study", ["reproduce", "--paper", "set.toml", "--out",
                                              "rp"], 2,
     ["set.toml", "nosuch.toml: no such file"]),
    ("grid-range-equal-ends", ["study", "equal.toml", "--out", "res", "--quiet"], 2,
     ["equal.toml:5", "from and to are the same value"]),
    # issue 20, the fourth batch (the bore, the in-bore modes, the free shape, studies of
    # their kinds): a bore widened past the free ring by its order 0 or a measured profile's
    # mean radius (exit 0 before: round-off line loads and 'no light gap'); readers take one
    # header line, not every line that is not numbers ('0 points' for a ';'-separated file)
    ("bore-order0-past-the-ring", [*BORE89, "--distortion", "0:1000:0"], 2,
     ["order 0 widens it by 1000 um to 91 mm", "does not press"]),
    ("bore-profile-wider-than-the-ring", [*BORE89, "--bore-profile", "prof_wide.csv"], 2,
     ["--bore-profile prof_wide.csv", "widens it by 1000 um", "does not press"]),
    # angles in radians read as degrees: the spacing refused, with the hint
    ("bore-profile-radians", [*BORE89, "--bore-profile", "prof_rad.csv"], 2,
     ["prof_rad.csv", "15 deg", "are the angles in radians?", "degrees from the gap's centre"]),
    ("bore-profile-semicolons", [*BORE89, "--bore-profile", "prof_semi.csv"], 2,
     ["prof_semi.csv, line 3", "'10;44.5'"]),
    ("section-tab-separated", ["section", "tabs.csv"], 2, ["tabs.csv, line 3", "'3\\t0'"]),
    ("pattern-semicolons", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft", "5N",
                            "--pattern", "pat_semi.csv"], 2, ["pat_semi.csv, line 3"]),
    ("pattern-all-zero", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft", "5N", "--pattern",
                          "pat_zero.csv"], 2, ["pat_zero.csv", "every line load is 0"]),
    # an empty file said to be empty ('no length units', 'got None', 'no points found'
    # before), a folder given as a bore profile said to be one ('no such file' before)
    *[(f"empty-{name}", argv, 2, ["empty.csv: is empty, expected a"]) for name, argv in (
        ("bore-profile", [*BORE89, "--bore-profile", "empty.csv"]),
        ("contour", ["free-shape", *FS[:2], "--bore", "89mm", "--contour", "empty.csv"]),
        ("section", ["section", "empty.csv"]), ("record", ["analyse", "empty.csv",
                                                           "--response", "y"]))],
    ("bore-profile-folder", [*BORE89, "--bore-profile", "adir.csv"], 2,
     ["adir.csv: is a directory", "bore profile"]),
    # a liner the ring sinks into (its closed gap stayed open, exit 0), a liner or groove
    # rigid to double precision ('rigid-body modes not separated', 'unstable' before)
    ("liner-too-soft", ["modes", *RING, "--free-shape", "uniform", "--in-bore", "89mm",
                        "--contact-stiffness", "1kPa"], 2,
     ["contact stiffness 1e+03 N/m^2 (--contact-stiffness", "sink 2.43 mm", "radial wall"]),
    ("liner-too-stiff", ["modes", *RING, "--free-shape", "uniform", "--in-bore", "89mm",
                         "--contact-stiffness", "1e20"], 2,
     ["(--contact-stiffness", "1e+20 N/m^2", "rigid to double precision"]),
    ("groove-too-stiff", [*BORE89, "--groove-stiffness", "1e30"], 2,
     ["(--groove-stiffness", "1e+30 N/m^2", "rigid to double precision"]),
    # a measured running face of the bore's own radius: Ft 8e-9 N (round-off) passed Ft > 0
    ("in-bore-contour-of-the-bore", ["modes", "--section", "paper_table3", "--free-shape",
                                     "circle.csv", "--in-bore", "89mm"], 2,
     ["not larger than the 89 mm bore", "does not press"]),
    ("conformability-order-in-the-bore", [*BORE89, "--distortion", "2:5:0,4:1:0",
                                          "--conformability", "3,4"], 2,
     ["--conformability 3,4", "--distortion already carries order(s) 4", "leave them out"]),
    ("sweep-cutoff-below-every-mode", ["sweep", *RING, "--duration", "1s", "--cutoff", "1",
                                       "--out", "s.h5"], 2,
     ["modal cut-off 1 Hz (--cutoff", "below the first elastic mode at"]),
    # a minus sign copied from a document, and nan, named for what they are
    ("unicode-minus", ["modes", *RING[:4], "--gap", "\u22121mm"], 2,
     ["--gap \u22121mm", "(U+2212 MINUS SIGN) is not the minus sign", "type '-'"]),
    ("en-dash-pressure", [*BORE89, "--gas-pressure", "\u20135bar"], 2,
     ["--gas-pressure", "U+2013 EN DASH"]),
    ("nan-pressure", [*BORE89, "--contact-stiffness", "nan"], 2,
     ["--contact-stiffness nan", "not a finite number"]),
    # study files: a distortion read with the file (it failed at run time, leaving a
    # folder), a conformability order list empty (the report's traceback) or repeated, a
    # key the case would silently ignore
    ("study-distortion-order", ["study", "dist13.toml", "--out", "res", "--quiet"], 2,
     ["dist13.toml:8", "distortion order 13 is not in 0..12"]),
    *[(f"study-orders-{name}", ["study", f"orders_{name}.toml", "--out", "res", "--quiet"], 2,
       [f"orders_{name}.toml:", "'orders' must list each order once"])
      for name in ("empty", "twice")],
    # every case failed (the ring unstable in its bore): the folder the run made is not
    # left behind empty
    ("study-every-case-failed", ["study", "unstable.toml", "--out", "res", "--quiet",
                                 "--jobs", "1"], 2,
     ["1 case(s) failed", "unstable in the bore"]),
    ("study-unused-with-ft", ["study", "cf_gap.toml", "--out", "res", "--quiet"], 2,
     ["cf_gap.toml:9", "'gap' is not used with 'ft'"]),
    ("study-closed-gap-without-free-shape", ["study", "cgap.toml", "--out", "res", "--quiet"],
     2, ["cgap.toml:", "'closed_gap' is used only with 'free_shape'"]),
    # a ring of 261 mm in an 89 m bore: NaN line loads with exit 0 before
    ("bore-far-too-large", ["bore", *BORE_RING, "--radius", "45.1mm", "--bore", "89"], 2,
     ["bore 89000 mm is too large", "does not press"]),
    # issue 20, the fifth batch (redteam5). Outputs into a folder no file can be made in,
    # whoever runs: /proc and /sys take none even for root, whose permission bits pass
    # everywhere (os.access said writable; the solve ran, then the write failed, exit 1)
    *[(f"output-{name}", argv, 2, [argv[argv.index(opt) + 1], "not writable"])
      for name, opt, argv in [
          ("sweep-out-proc", "--out", ["sweep", *RING, "--out", "/proc/x.h5"]),
          ("vtu-proc", "--vtu", ["fea", *RING, "--vtu", "/proc/m.vtu"]),
          ("stl-sys", "--stl", ["fea", *RING, "--stl", "/sys/m.stl"]),
          ("plot-proc", "--plot", ["modes", *RING, "--plot", "/proc/m"]),
          ("animate-sys", "--animate", ["modes", *RING, "--animate", "/sys/a"]),
          ("free-shape-plot-proc", "--plot", ["free-shape", *FS, "--contour", "circle.csv",
                                               "--plot", "/proc/fs"]),
          ("study-out-proc", "--out", ["study", str(STUDIES / "euler_check.toml"), "--out",
                                       "/proc/res", "--quiet"]),
          ("study-out-under-sys", "--out", ["study", str(STUDIES / "euler_check.toml"),
                                            "--out", "/sys/res/a", "--quiet"]),
      ]],
    # a directory without an extension given as a file: named as one, before any reader
    # looks at its extension ("unknown section file type ''", and '.' named as '')
    ("dir-no-extension-section", ["section", "adir"], 2, ["adir: is a directory",
                                                          "section file"]),
    ("dir-dot-section", ["modes", "--section", ".", *RING[2:]], 2, [".: is a directory"]),
    ("dir-no-extension-record", ["analyse", "adir", "--response", "y"], 2,
     ["adir: is a directory", "record"]),
    # a record whose size is checked before it is read: a 1.7 kB HDF5 file whose datasets
    # claim 1e9 samples each (NumPy's 7.45 GiB allocation traceback), a CSV by its size
    ("record-claims-1e9-samples", ["analyse", "claims.h5", "--response", "y", "--no-modes",
                                   "--max-memory", "8GB"], 2,
     ["reading claims.h5", "1,000,000,000 values", "would need about 32 GB",
      "a shorter record"]),
    ("record-csv-above-the-budget", ["analyse", "rec.csv", "--response", "y", "--no-modes",
                                     "--max-memory", "100kB"], 2,
     ["reading rec.csv", "bytes of text", "above the memory budget of 100 kB (--max-memory)"]),
    # an option the command does not have is said before a required one is missing: fea's
    # --rect given to modes, a typo of --section ("one of the arguments --section --props
    # is required" before)
    ("unknown-option-before-required", ["modes", "--rect", "3mm", "1mm", *RING[2:]], 2,
     ["unrecognized arguments: --rect 3mm 1mm", "'ringsuite modes --help'"]),
    ("typo-of-a-required-option", ["modes", "--sectoin", "paper_table3", *RING[2:]], 2,
     ["unrecognized arguments: --sectoin paper_table3", "did you mean --section?"]),
    # a measured contour gives the ring: --radius-is outer was silently unused (exit 0);
    # a contour's shape error names its file ("contour: the running face ...")
    ("contour-with-radius-is", ["bore", "--section", "paper_table3", "--free-shape",
                                "circle.csv", "--bore", "89mm", "--radius-is", "outer"], 2,
     ["--free-shape circle.csv is a measured contour", "--radius-is outer is for a circle"]),
    ("contour-units-named", ["free-shape", *FS, "--contour", "circle.csv", "--contour-units",
                             "um"], 2, ["contour circle.csv: the running face", "units"]),
    # a contour file where a pressure pattern is read: named as a contour ("units 'mm':
    # expected an angle unit" before), in a study when the file is read, not when it runs
    ("pattern-is-a-contour", ["free-shape", *FS, "--closed-gap", "0.3mm", "--ft", "5N",
                              "--pattern", "circle.csv"], 2,
     ["circle.csv: a measured contour", "not a pattern table"]),
    ("study-free-shape-contour", ["study", "fscont.toml", "--out", "res", "--quiet"], 2,
     ["fscont.toml:7", "circle.csv: a measured contour"]),
    # sweep --out onto an existing file that is not a ringsuite store (a measured record)
    # wrote over it without a word; a store of its own is replaced as before
    ("sweep-out-over-a-record", ["sweep", *RING, "--out", "text.h5"], 2,
     ["--out text.h5", "not a ringsuite store", "give another name"]),
    ("sweep-out-over-a-non-hdf5", ["sweep", *RING, "--out", "bad.h5"], 2,
     ["--out bad.h5", "not an HDF5 file"]),
    # a signal's units named as what a signal takes ("unknown length units 'V'; known
    # units: cm, in, ..." before, though velocities, accelerations and g are read)
    ("signal-units-volts", ["analyse", "rec.csv", "--response", "y", "--response-units", "V",
                            "--no-modes"], 2,
     ["--response-units V", "unknown signal units 'V'", "LENGTH/s^2", "or g"]),
    # a drawing's file checked by its size before it is read (a 72 MB point list peaked at
    # 940 MB before the torsion meshes' estimate refused it at --max-memory 200MB)
    ("drawing-above-the-budget", ["section", "poly.csv", "--max-memory", "100kB"], 2,
     ["reading poly.csv", "bytes", "above the memory budget of 100 kB (--max-memory)",
      "fewer points"]),
    # a new output folder named like a file: study --out res.h5 made a folder res.h5
    ("study-out-named-like-a-file", ["study", str(STUDIES / "euler_check.toml"), "--out",
                                     "res.h5", "--quiet"], 2,
     ["--out res.h5", "names the folder the stores go into", "e.g. res"]),
    # a cell that is not a number named by its row and column, as a NaN is
    ("record-text-cell", ["analyse", "textcell.csv", "--response", "y", "--no-modes"], 2,
     ["textcell.csv: data row 3, column 'y': 'n/a' is not a number"]),
    # a cut-off that keeps the grid's spectrum (684 of 686 modes, up to 2 MHz): 97 s, exit 0
    ("sweep-cutoff-above-the-grid", ["sweep", *RING, "--duration", "0.5", "--rate", "1kHz",
                                     "--cutoff", "1e9Hz", "--out", "s.h5"], 2,
     ["modal cut-off 1e+09 Hz (--cutoff", "keeps 684 of the beam model's 686 modes",
      "give a cut-off below"]),
    # more damping ratios than modes below the cut-off: the rest were dropped, exit 0
    ("damping-more-ratios-than-modes", ["sweep", *RING, "--duration", "0.3", "--rate", "1kHz",
                                        "--cutoff", "300", "--damping",
                                        "modes=" + ",".join(["0.01"] * 10), "--out", "s.h5"],
     2, ["10 modal ratios but the model has only 7 mode(s)", "the last 3 would not be used"]),
    # a free shape for a bore its circle does not close into: the 44.5 mm ring was made
    # 617.8 mm long for a 200 mm bore, its --radius and --gap silently replaced (exit 0);
    # its own bore: (2π 44.5 − 12 + 0.3 closed) / π + 2 e (1.628) = 88.53 mm
    ("free-shape-for-another-bore", ["modes", *RING, "--free-shape", "uniform", "--bore",
                                     "200mm"], 2,
     ["bore 200 mm", "617.79 mm long", "267.6 mm", "not one ring in two shapes",
      "about 88.53 mm"]),
    # a unit of another dimension named as such ("unknown length units 'Hz'" before)
    ("gap-in-hertz", ["modes", *RING[:4], "--gap", "3Hz"], 2,
     ["--gap 3Hz", "'Hz' in '3Hz' is a frequency unit; the value is a length"]),
    ("duration-in-millimetres", ["sweep", *RING, "--duration", "10mm", "--out", "s.h5"], 2,
     ["--duration 10mm", "is a length unit; the value is a time (known units: s, ms"]),
    # a milli/mega prefix in the other case, mixed case: 'mHz' was read as MHz, 'Mm' as mm
    ("millihertz-not-megahertz", ["sweep", *RING, "--rate", "10mHz", "--out", "s.h5"], 2,
     ["--rate 10mHz", "m is milli", "write MHz"]),
    ("megametre-not-millimetre", ["modes", *RING[:2], "--radius", "44.5Mm", "--gap", "12mm"],
     2, ["--radius 44.5Mm", "M is mega"]),
]


def _inputs(d):
    (d / "bin.csv").write_bytes(BINARY)
    (d / "bin.json").write_bytes(BINARY)
    (d / "bin.dxf").write_bytes(BINARY)
    (d / "bin.toml").write_bytes(BINARY)
    for name in ("adir.csv", "adir.json", "adir.toml", "adir"):
        (d / name).mkdir()
    (d / "trunc.dxf").write_text("0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n10\n0.0\n")
    (d / "text.dxf").write_text("a text file named .dxf\n")
    (d / "bad.csv").write_text("# units: deg, N/m\n0,100\n180,100\n400,100\n")
    (d / "noformat.csv").write_text("# units: mm\n" + "44.5,1\n" * 30)
    (d / "bad.h5").write_bytes(b"not an HDF5 file\n" * 8)
    rows = [f"{a},44.5\n" for a in range(0, 360, 10)]          # 36 rows from line 3
    (d / "prof_order.csv").write_text("# units: mm\nangle_deg, r_mm\n" + "".join(
        [*rows[:5], rows[3], *rows[5:]]))
    (d / "prof_huge.csv").write_text("# units: mm\n# values: deviation\n" + "".join(
        f"{a},{50 if a == 90 else 0.001}\n" for a in range(0, 360, 10)))
    (d / "empty.csv").write_text("\n")
    psi = np.linspace(0.15, 2 * np.pi - 0.15, 201)       # the 89 mm bore's circle, a gap
    np.savetxt(d / "circle.csv", np.column_stack([44.5 * np.cos(psi), 44.5 * np.sin(psi)]),
               delimiter=",", header="format: cartesian\nunits: mm")
    (d / "prof_wide.csv").write_text("# units: mm\n" + "".join(
        f"{a},45.5\n" for a in range(0, 360, 10)))
    (d / "prof_semi.csv").write_text("# units: mm\n" + "".join(
        f"{a};44.5\n" for a in range(0, 360, 10)))
    ring = np.linspace(0, 2 * np.pi, 400, endpoint=False)       # 16 kB of points
    np.savetxt(d / "poly.csv", np.column_stack([1.6 + 1.5 * np.cos(ring), 0.5 + 0.5 * np.sin(
        ring)]), delimiter=",", header="units: mm", fmt="%.15f")
    (d / "tabs.csv").write_text("# units: mm\n0\t0\n3\t0\n3\t1\n0\t1\n")
    (d / "pat_semi.csv").write_text("# units: deg, N/m\n0;100\n180;100\n360;100\n")
    (d / "pat_zero.csv").write_text("# units: deg, N/m\n0,0\n180,0\n360,0\n")
    (d / "prof_sparse.csv").write_text("# units: mm\n" + "".join(rows[:20] + rows[22:]))
    (d / "prof_rad.csv").write_text("# units: mm\n" + "".join(   # 36 angles in radians
        f"{a:.6f},44.5\n" for a in np.radians(range(0, 360, 10))))
    (d / "prof_radius.csv").write_text("# units: mm\n# values: radius\n" + "".join(
        [*rows[:2], "20,-44.5\n", *rows[3:]]))
    t = np.arange(2000) / 1000.0
    y = np.sin(2 * np.pi * 30 * t)
    for name, x in (("rec", np.sin(2 * np.pi * (1 + 10 * t) * t)), ("const", np.ones_like(t)),
                    ("zero", np.zeros_like(t))):
        np.savetxt(d / f"{name}.csv", np.column_stack([t, x, y]), delimiter=",",
                   header="t,x,y", comments="")
    import h5py

    with h5py.File(d / "text.h5", "w") as f:
        f["t"], f["y"] = t, np.array([b"a"] * t.size)
    with h5py.File(d / "claims.h5", "w") as f:      # chunks never written: 1.7 kB
        for name in ("t", "y"):
            f.create_dataset(name, shape=(1_000_000_000,), dtype="f8", chunks=(1 << 20,))
    with h5py.File(d / "twod.h5", "w") as f:
        f["t"], f["y"] = t, np.column_stack([y, y])
    back = np.column_stack([t, y])
    back[5, 0] = back[3, 0]
    np.savetxt(d / "back.csv", back, delimiter=",", header="t,y", comments="")
    (d / "huge.csv").write_text("# units: m\n0,0\n1e200,0\n1e200,1e200\n0,1e200\n")
    rows = np.column_stack([t[:20], y[:20]])
    rows[6, 1] = np.nan
    np.savetxt(d / "nan.csv", rows, delimiter=",", header="t,y", comments="")
    (d / "header.csv").write_text("t,y\n")
    (d / "textcell.csv").write_text("t,y\n0,1\n0.001,2\n0.002,n/a\n")
    (d / "ragged.csv").write_text("t,y\n0,1\n0.001,2\n0.002\n")
    (d / "drawing.json").write_text('{"units": "mm", "outer": [[0, 0], [3, 0], [3, 1], [0, 1]]}')
    (d / "colour.json").write_text('{"units": "mm", "outer": [[0, 0], [3, 0], [3, 1], [0, 1]], '
                                   '"colour": "red"}')
    (d / "boolean.json").write_text('{"units": "mm", "outer": [[0, 0], [3, 0], [3, true], '
                                    '[0, 1]]}')
    (d / "holes5.json").write_text('{"units": "mm", "outer": [[0, 0], [3, 0], [3, 1]], '
                                   '"holes": 5}')
    props = {"area": 3.2e-6, "Iyy": 3.0e-13, "Izz": 2.8e-12, "J": 1.0e-12}
    (d / "props.json").write_text(json.dumps(props))
    (d / "negprops.json").write_text(json.dumps({**props, "area": -3.2e-6}))
    np.savetxt(d / "rec_ms.csv", np.column_stack([t * 1e3, y]), delimiter=",",
               header="t,y", comments="")
    (d / "dupcol.csv").write_text("t,y,y\n" + "".join(f"{a},{b},{b}\n" for a, b in
                                                       zip(t[:40], y[:40], strict=True)))
    (d / "set.toml").write_text(f'[reproduce]\nstudies = ["{STUDIES / "euler_check.toml"}", '
                                '"nosuch.toml"]\n')
    (d / "equal.toml").write_text('[study]\nname = "eq"\nkind = "euler_beam"\n[[grid]]\n'
                                  'L = {from = 0.2, to = 0.2, steps = 3}\n')
    ib = ('[study]\nname = "ib"\nkind = "in_bore_modes"\n[[case]]\nid = "a"\n'
          'section = "paper_table3"\nbore = 0.089\ndistortion = "13:1:0"\n')
    (d / "dist13.toml").write_text(ib)
    (d / "unstable.toml").write_text(ib.replace('distortion = "13:1:0"', 'R = 0.0445\n'
                                                'gap = 0.012\nliner_load = "central"'))
    cf = ('[study]\nname = "cf"\nkind = "conformability"\n[[case]]\nid = "a"\n'
          'section = "paper_table3"\nbore = 0.089\nft = 12.0\n')
    (d / "orders_empty.toml").write_text(cf + "orders = []\n")
    (d / "orders_twice.toml").write_text(cf + "orders = [2, 2]\n")
    (d / "cf_gap.toml").write_text(cf + "gap = 0.02\n")
    (d / "fscont.toml").write_text('[study]\nname = "f"\nkind = "beam_modes"\n[[case]]\n'
                                   'id = "a"\nsection = "paper_table3"\n'
                                   'free_shape = "circle.csv"\n')
    (d / "cgap.toml").write_text('[study]\nname = "b"\nkind = "beam_modes"\n[[case]]\nid = "a"\n'
                                 'section = "paper_table3"\nclosed_gap = 1e-3\n')
    (d / "typo.toml").write_text('[study]\nname = "typo"\nkind = "beam_modes"\n\n[[case]]\n'
                                 'id = "a"\nsection = "paper_tabel3"\nR = 44.5e-3\n'
                                 'gap = 12e-3\n')


def _tree(d):
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


@pytest.mark.parametrize("argv, status, words", [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_bad_input_is_one_error_line(argv, status, words, tmp_path, monkeypatch, capsys):
    _inputs(tmp_path)
    monkeypatch.chdir(tmp_path)
    before = _tree(tmp_path)
    assert main(argv) == status
    err = capsys.readouterr().err
    errors = [ln for ln in err.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in errors[0], (w, errors[0])
    assert _tree(tmp_path) == before, "a bad input left a file behind"


def _cli(*args):
    return [sys.executable, "-m", "ringsuite", *args]


def _interruptible(*args) -> subprocess.Popen:
    """``ringsuite ARGS`` with SIGINT at its default: a test run started in the background
    (``pytest ... &`` in a script, nohup) inherits SIGINT ignored, and the child never
    sees the Ctrl-C the test sends (measured: no exit within 10 s, killed; exactly the
    "timed out after 2.0 s" of a CI run)."""
    return subprocess.Popen(_cli(*args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def test_a_write_that_fails_after_computing_prints_the_results_first(tmp_path, monkeypatch,
                                                                     capsys):
    """The folder vanished (or the disk filled) after the check: the table is printed, the
    one error line names the user's path, exit status 1."""
    import ringsuite.solid.export as export

    def fail(path, *args, **kwargs):
        raise OSError(28, "No space left on device", str(path) + ".tmp123")

    monkeypatch.setattr(export, "write_vtu", fail)
    monkeypatch.chdir(tmp_path)
    argv = ["fea", "--rect", "3mm", "1mm", "--radius", "44.5mm", "--gap", "10mm", "--mesh",
            "coarse", "--modes", "2", "--vtu", "m.vtu"]
    assert main(argv) == 1
    out, err = capsys.readouterr()
    assert "mode" in out and "f [Hz]" in out            # the table came first
    errors = [ln for ln in err.splitlines() if ln.startswith("error:")]
    assert errors == ["error: could not write --vtu m.vtu: No space left on device"]


def test_a_tolerance_not_met_is_not_a_success(capsys):
    """``--tol`` that the ladder cannot reach under ``--max-dof``: the numbers are printed,
    then one error line saying so, exit status 1 (never 0 and "tolerance met")."""
    argv = ["fea", "--rect", "3mm", "1mm", "--radius", "44.5mm", "--gap", "10mm", "--mesh",
            "coarse", "--modes", "2", "--tol", "1e-9", "--max-dof", "700"]
    assert main(argv) == 1
    out, err = capsys.readouterr()
    assert "f [Hz]" in out and "max_dof" in out
    errors = [ln for ln in err.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "--tol 1e-09 not met (max_dof)" in errors[0]


def test_analyse_reads_ringsuite_s_own_sweep_store(tmp_path, monkeypatch, capsys):
    """``analyse`` on the store ``sweep --out`` wrote finds its datasets by their names."""
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", *RING, "--duration", "0.5", "--rate", "1kHz", "--cutoff", "300",
                 "--out", "s.h5"]) == 0
    capsys.readouterr()
    from ringsuite.study.store import not_a_store

    assert not_a_store(tmp_path / "s.h5") is None     # a store of its own may be replaced
    assert main(["analyse", "s.h5", "--excitation", "excitation", "--response", "axial=axial",
                 "--response", "radial=radial", "--no-modes", "--json"]) == 0
    import json

    out = json.loads(capsys.readouterr().out)
    assert out["n_samples"] == 500 and out["sample_rate_hz"] == pytest.approx(1000.0)


def test_closed_pipe_exits_quietly():
    """``ringsuite modes ... | head -1``: no traceback, no 'Exception ignored' at exit.

    The reader goes away before the command writes (``head`` after its line, here at
    once, so that the write surely meets the closed pipe)."""
    p = subprocess.Popen(_cli("modes", *RING, "--quiet"), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(timeout=120) == 141
    assert err == ""


def test_ctrl_c_prints_one_line_and_exits_130(tmp_path):
    out = tmp_path / "long.h5"
    # a sweep of about 40 s and 2 GB with a budget of its own (a 600 s sweep of 9 GB
    # exited 2 on a fresh-clone CI whose other processes held the memory; its message was
    # not shown: the asserts below print stderr now)
    p = _interruptible("sweep", *RING, "--duration", "120", "--out", str(out),
                       "--max-memory", "8GB")
    assert "sweep:" in p.stderr.readline()          # computing has started
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "Traceback" not in err
    assert [ln for ln in err.splitlines() if ln.startswith("error:")] == \
        ["error: interrupted (Ctrl-C)"]
    assert os.listdir(tmp_path) == []               # no partial store


def test_ctrl_c_inside_a_long_solid_solve_acts_within_two_seconds():
    """The factorisation of a 93,051-DOF solid sits in one C call for many seconds; Ctrl-C
    must not wait for it (ringsuite/cli/interrupt.py)."""
    p = _interruptible("fea", *RING, "--mesh", "finer", "--no-estimate")
    while "solving" not in (line := p.stderr.readline()):
        assert line, "fea ended before its solve"
    time.sleep(1.0)                                  # inside the factorisation
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=2.0)
    finally:
        p.kill()
    assert time.perf_counter() - t0 < 2.0
    assert p.returncode == 130, err
    assert "Traceback" not in err
    assert [ln for ln in err.splitlines() if ln.startswith("error:")] == \
        ["error: interrupted (Ctrl-C)"]


def test_a_bare_number_no_ring_has_is_used_as_si_and_said(capsys):
    """``--rho 7.85`` (g/cm³ meant?) is read as 7.85 kg/m³, as documented, with one
    ``warning:`` line saying so; the value used is the one said: f ∝ ρ^-1/2, so the
    frequencies are √1000 times those of 7850 kg/m³. A plausible bare number says nothing."""
    base = ["modes", *RING, "--modes", "3", "--json"]

    def run(*extra):
        assert main([*base, *extra]) == 0
        out, err = capsys.readouterr()
        return np.array([m["frequency_hz"] for m in json.loads(out)["results"]["modes"]]), err

    f_steel, err = run("--rho", "7850")
    assert "warning" not in err
    f_light, err = run("--rho", "7.85")
    assert [ln for ln in err.splitlines() if ln.startswith("warning:")] == [
        "warning: --rho 7.85 has no units: read as 7.85 kg/m^3 (bare numbers are SI); if other "
        "units were meant, write them (e.g. 7.85g/cm3)"]
    np.testing.assert_allclose(f_light / f_steel, np.sqrt(1000.0), rtol=1e-7)  # the solver


def test_the_write_check_really_writes_and_leaves_nothing(tmp_path):
    """The folder check is a probe that creates and removes a file (right for root, whose
    permission bits pass everywhere): /proc takes no file whoever asks; a writable folder
    is left as it was."""
    from ringsuite.cli.outputs import write_refusal

    assert write_refusal(tmp_path) is None
    assert list(tmp_path.iterdir()) == []
    assert write_refusal(Path("/proc")) is not None


def test_report_refuses_a_folder_it_cannot_write_before_drawing(tmp_path, monkeypatch, capsys):
    """``report DIR`` writes REPORT.md and figures into DIR: a folder that takes no file (a
    read-only mount, stood in for by the probe's answer) is refused before any figure."""
    import ringsuite.cli.outputs as outputs
    import ringsuite.report.writer as writer

    (tmp_path / "s.h5").write_bytes(b"not looked at")
    monkeypatch.setattr(outputs, "write_refusal", lambda folder: "Read-only file system")
    monkeypatch.setattr(writer, "write_report", lambda d: pytest.fail("rendered"))
    assert main(["report", str(tmp_path)]) == 2
    errors = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
    assert errors == [f"error: report {tmp_path}: folder {tmp_path} is not writable "
                      "(Read-only file system); give a path in a folder you can write"]


def test_analyse_on_a_store_without_records_says_what_it_holds(tmp_path, monkeypatch, capsys):
    """A study store of another kind (euler_beam: frequencies, no time record) given to
    ``analyse``: the one error line names the study, its kind and its arrays (before: "name
    the dataset as cases/<case>/arrays/t", which none of its cases has)."""
    from tests.synthetic_studies import EULER_STUDY

    monkeypatch.chdir(tmp_path)
    (tmp_path / "e.toml").write_text(EULER_STUDY.format(name="e", length=0.26))
    assert main(["study", "e.toml", "--out", "res", "--quiet", "--jobs", "1"]) == 0
    capsys.readouterr()
    assert main(["analyse", "res/e.h5", "--response", "y", "--no-modes"]) == 2
    errors = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1
    for words in ("no dataset 't'", "study e (euler_beam)", "its arrays: beta_L, frequencies",
                  "holds no time record"):
        assert words in errors[0], (words, errors[0])
    assert "cases/<case>/arrays/t" not in errors[0]


def test_report_on_a_store_whose_array_claims_too_much(tmp_path, monkeypatch, capsys):
    """A store whose array claims 1e12 values (chunks never written: a few kB on disk)
    ended ``report`` in NumPy's allocation traceback; its size is checked before it is
    read, and the store is skipped with that said."""
    import h5py

    from tests.synthetic_studies import EULER_STUDY

    monkeypatch.chdir(tmp_path)
    (tmp_path / "e.toml").write_text(EULER_STUDY.format(name="e", length=0.26))
    assert main(["study", "e.toml", "--out", "res", "--quiet", "--jobs", "1"]) == 0
    with h5py.File(tmp_path / "res" / "e.h5", "a") as f:
        g = f["cases/a/arrays"]
        attrs = dict(g["frequencies"].attrs)
        del g["frequencies"]
        d = g.create_dataset("frequencies", shape=(10**12,), dtype="f8", chunks=(1 << 20,))
        d.attrs.update(attrs)
    capsys.readouterr()
    assert main(["report", "res"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "its array /cases/a/arrays/frequencies of 1,000,000,000,000 values" in err
    assert len([ln for ln in err.splitlines() if ln.startswith("error:")]) == 1
