"""What each first-order curvature term of the beam does against stored converged solids.

    python tools/curvature_terms_measure.py results/beam_vs_solid.h5 [more stores ...]

Reads the solid frequencies of every case of ``beam_vs_solid`` stores (``ringsuite study
studies/beam_vs_solid.toml``) and re-solves the beam of the same ring with the terms of
``docs/beam_models.md`` ("First order in the section over R") switched on one by one:

* ``before``: neither the curved bar's torsion (dJ_dk = 0) nor the Poisson hoop term
  (ν = 0 in the beam, its G kept), on the grid of 12 quintic elements;
* ``+J(R)``: the curved bar's torsion constant J + dJ_dk/R;
* ``+Poisson``: the hoop strain of the section's Poisson contraction;
* ``both, 12 el.``: the two, on 12 elements (the clamped-free default before);
* ``classical``: the two, on the default grid (32 elements clamped-free), without shear
  deformation (``--no-shear``);
* ``shear (default)``: and the shear-deformable beam, the default since issue 23.

Prints one Markdown row per (section, bc): the signed worst beam/solid − 1 over the
stored pairs (mode in brackets), and the worst |·| of each column over all rows. Later
stores override earlier ones case by case (re-runs at a larger ``max_dof``).
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np

from ringsuite.analysis.beam_vs_solid import beam_ring
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.materials import Material
from ringsuite.section import library_section
from ringsuite.study.store import open_study

COLUMNS = ("before", "+J(R)", "+Poisson", "both, 12 el.", "classical", "shear (default)")


def _rings(case):
    """The case's beam ring and its variants (section without dJ_dk, beam without ν)."""
    p, a = case.inputs, case.result.attrs
    mat = Material(E=float(a["material_E"].value), rho=float(a["material_rho"].value),
                   nu=float(a["material_nu"].value))
    ring = beam_ring(library_section(p["section"]), p["R"], p["gap"], mat)
    no_dj = dataclasses.replace(ring, section=dataclasses.replace(ring.section, dJ_dk=0.0))
    no_nu = lambda r: dataclasses.replace(  # noqa: E731
        r, material=Material(E=r.material.E, G=r.material.G, rho=r.material.rho, nu=0.0))
    return {"before": (no_nu(no_dj), 12, False), "+J(R)": (no_nu(ring), 12, False),
            "+Poisson": (no_dj, 12, False), "both, 12 el.": (ring, 12, False),
            "classical": (ring, None, False), "shear (default)": (ring, None, True)}


def main(paths: list[str]) -> None:
    cases = {}
    for path in paths:
        store = open_study(path)
        for c in store.cases_of_kind("beam_vs_solid"):
            cases[(c.inputs["section"], c.inputs["bc"])] = c
    worst = dict.fromkeys(COLUMNS, 0.0)
    print("| section | bc | " + " | ".join(COLUMNS) + " |")
    print("|---|---|" + "---|" * len(COLUMNS))
    for (sec, bc), c in sorted(cases.items()):
        solid = np.asarray(c.result.tables["pairs"]["solid"], float)
        cells = []
        for col, (ring, n, shear) in _rings(c).items():
            f = solve_modes(build_model(ring, bc, n=n, shear=shear), solid.size).frequencies_hz
            d = f / solid - 1
            i = int(np.argmax(np.abs(d)))
            worst[col] = max(worst[col], abs(d[i]))
            cells.append(f"{100 * d[i]:+.2f} ({i + 1})")
        print(f"| `{sec}` | {bc} | " + " | ".join(cells) + " |", flush=True)
    print("| worst | | " + " | ".join(f"{100 * w:.2f}" for w in worst.values()) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    main(sys.argv[1:])
