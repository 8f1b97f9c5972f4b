"""Frequencies of the solid on a grid of section orders, arc orders and arc elements.

The measurement behind the per-direction error estimate (docs/solid_fea.md, "Per-direction
estimates")::

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/solid_direction_grid.py rect 2,4,8 3,4,8
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/solid_direction_grid.py l_headland 4,6,4

``rect`` is the paper's 3.244 x 1.067 mm rectangle, any other name a shipped section; each
further argument ``q,p,n`` is a mesh of the presets' geometric section mesh with section
order q, arc order p and n arc elements, free-free at the paper geometry (centroid radius
42.878 mm, gap 11.92 mm). Prints one JSON line per mesh: its DOF, the CPU time of its
solve in this process and its first six elastic frequencies [Hz].
"""

from __future__ import annotations

import json
import sys
import time

from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import MeshSpec
from ringsuite.solid.modes import solid_modes

R, GAP = 42.878e-3, 11.92e-3


def main(argv: list[str]) -> None:
    name, meshes = argv[0], argv[1:]
    section = Section.rectangle(3.244e-3, 1.067e-3) if name == "rect" else library_section(name)
    ring = Ring.from_section(section, R, GAP)
    for item in meshes:
        q, p, n = map(int, item.split(","))
        c0 = time.process_time()
        r = solid_modes(ring, n_modes=6, mesh=MeshSpec(section_order=q, arc_order=p, n_arc=n))
        print(json.dumps({"q": q, "p": p, "n": n, "dof": r.n_dof,
                          "cpu_s": time.process_time() - c0, "f": r.frequencies_hz.tolist()}),
              flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
