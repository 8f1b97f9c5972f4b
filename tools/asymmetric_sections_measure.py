"""Beam versus converged solid on ring sections that are not in the shipped library.

    python tools/asymmetric_sections_measure.py                      # chamfer, trapezoid
    python tools/asymmetric_sections_measure.py rot15 rot30 rect25   # any of OUTLINES

The shipped sections are measured by the study ``studies/beam_vs_solid.toml`` (the
same call); this script adds the issue-13 sections that are not shipped (the rectangle
with a 45° inner chamfer, the keystone-like trapezoid) and the rotated rectangles.
Each case is :func:`ringsuite.analysis.beam_vs_solid.compare_beam_solid` with the solid
refined up the preset ladder to ``TOL`` (``ringsuite compare --tol``): the shipped
meshes, the one eigensolver, the error estimate of :mod:`ringsuite.solid.refine`. Both
models use G = E/2(1+ν); the default beam is shear-deformable, and the classical one
(``--no-shear``) is paired with the same solid too. Results are cached as JSON in
``$RINGSUITE_MEASURE_CACHE`` (default /tmp/ringsuite_measure_compare), keyed by the code
version of the comparison (a changed beam or solid recomputes).
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from ringsuite.analysis.beam_vs_solid import compare_beam_solid, pair_with_solid
from ringsuite.section import Section
from ringsuite.study.code_version import code_version

CACHE = Path(os.environ.get("RINGSUITE_MEASURE_CACHE", "/tmp/ringsuite_measure_compare"))
R_C, GAP = 42.878e-3, 11.92e-3
A_RAD, H_AX = 3.244, 1.067  # mm
TOL, MAX_DOF = 5e-4, 200_000


def rotated_rectangle(deg: float) -> list:
    t = math.radians(deg)
    c = np.array([A_RAD / 2, H_AX / 2])
    q = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    return [tuple(c + q @ (np.array(p) - c))
            for p in [(0, 0), (A_RAD, 0), (A_RAD, H_AX), (0, H_AX)]]


_A, _H, _DROP = A_RAD, H_AX, A_RAD * math.tan(math.radians(3.0))
#: name: (outline (y, z) in mm, centroid radius [m])
OUTLINES = {
    "chamfer": ([(0, 0), (_A, 0), (_A, _H), (0.5, _H), (0, _H - 0.5)], R_C),
    "trapezoid": ([(0, _DROP), (_A, 0), (_A, 1.5), (0, 1.5 - _DROP)], R_C),
    "rot15": (rotated_rectangle(15.0), R_C),
    "rot30": (rotated_rectangle(30.0), R_C),
    "rect25": ([(0, 0), (_A, 0), (_A, _H), (0, _H)], 25e-3),
}


def measure(name: str, bc: str) -> dict:
    """One case, cached: the pairs with the solid's error estimate."""
    CACHE.mkdir(parents=True, exist_ok=True)
    version = code_version("ringsuite.analysis.beam_vs_solid")[:12]
    f = CACHE / f"{name}_{bc}_{TOL:g}_{version}.json"
    if f.exists():
        return json.loads(f.read_text())
    pts, radius = OUTLINES[name]
    p = compare_beam_solid(Section.from_points(pts, units="mm", name=name), radius, GAP, bc,
                           n_beam=6, mesh="medium", tol=TOL, max_dof=MAX_DOF)
    classical = pair_with_solid(p.beam.extras.model.ring, bc, p.solid, 6, shear=False)
    out = {"rows": p.rows(), "rows_classical": classical.rows(),
           "solid_rel_err": p.solid_relative_error.tolist(),
           "stop": p.solid_estimate["stop_reason"], "n_dof": int(p.solid.n_dof)}
    f.write_text(json.dumps(out))
    return out


def main(argv: list[str]) -> int:
    names = argv or ["chamfer", "trapezoid"]
    print("| section | bc | worst beam/solid − 1 (mode, plane) | classical | min MAC "
          "| largest solid ± | solid DOF | ladder stop |")
    print("|---|---|---|---|---|---|---|---|")
    for name in names:
        for bc in ("free-free", "clamped-free"):
            d = measure(name, bc)
            diff = np.array([r[5] for r in d["rows"]])
            ds = np.array([r[5] for r in d["rows_classical"]])
            i, j = int(np.argmax(np.abs(diff))), int(np.argmax(np.abs(ds)))
            print(f"| {name} | {bc} | {100 * diff[i]:+.3f} % ({i + 1}, {d['rows'][i][1]}) | "
                  f"{100 * ds[j]:+.3f} % ({j + 1}) | "
                  f"{min(r[6] for r in d['rows']):.4f} | {100 * max(d['solid_rel_err']):.3f} % "
                  f"| {d['n_dof']} | {d['stop']} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
