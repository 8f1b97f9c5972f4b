"""Measure the 3D solid's in-bore modes against the beam's (docs/bore.md, "The 3D solid in
the bore"): the paper's ring (45.1 mm outer, 12 mm gap, the free shape that presses
uniformly on the 89 mm bore, closed gap 0.3 mm), the cast-iron liner estimate, pre-stress on.

    OPENBLAS_NUM_THREADS=1 python tools/bore_solid_modes_measure.py [rungs [cases]]

(rungs default 1,2,3; cases: indices into CASES, default all)

(the beam with the solid's G = E/2(1+ν), as compare takes it).

Prints, per case (section, contact, groove), the beam's in-bore frequencies and each solid
rung's modes paired with them by MAC, and the CPU time of each solid.
"""

import sys
import time

import numpy as np

from ringsuite.analysis.beam_vs_solid import pair_modes
from ringsuite.beam.modes import beam_centroid_line
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.bore.solid_modes import solid_in_bore_modes
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.solid.mesh import mesh_level

D = 0.089
CASES = (("paper_rectangle", "line", 1e10), ("paper_rectangle", "face", 1e10),
         ("paper_rectangle", "face", 0.0), ("paper_table3", "line", 1e10),
         ("paper_table3", "line", 0.0))


def paper_ring(section: str) -> Ring:
    """The paper's ring of ``section`` with G = E/2(1+ν) (the solid's, as compare takes)."""
    m = Material()
    mat = Material(E=m.E, G=m.G_isotropic, rho=m.rho, nu=m.nu)
    return Ring.from_section(library_section(section), 45.1e-3, 12e-3, radius_is="outer",
                             material=mat).with_free_shape("uniform", 0.3e-3, D)


def case(section, contact, groove, rungs, n=8):
    ring = paper_ring(section)
    inst = Installation(ring, D)
    state = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))
    beam = in_bore_modes(inst, state, n, groove_stiffness=groove)
    print(f"\n## {section}, contact {contact}, groove {groove:g} N/m^2; tips "
          f"{np.round(state.tip_forces, 3)} N")
    print("beam:", _listed(beam.frequencies_hz, beam.kinds))
    for lvl in rungs:
        t = time.process_time()
        sol = solid_in_bore_modes(inst, state, n + 4, spec=mesh_level(lvl),
                                  groove_stiffness=groove, contact=contact)
        cpu = time.process_time() - t
        sl = sol.centroid_line
        on = beam_centroid_line(beam.extras.model, beam.shapes, sl.s, sl.weights)
        _, best, mac = pair_modes(on, sl, sol.frequencies_hz)
        print(f"rung {lvl}: {sol.n_dof} DOF, {cpu:.1f} s CPU, rigid "
              f"{np.round(sol.rigid_frequencies_hz, 2)} Hz")
        print("  solid:", _listed(sol.frequencies_hz, sol.kinds))
        fs = sol.frequencies_hz[best]
        print("  paired:", " ".join(f"{f:.1f} ({f / fb - 1:+.2%}, MAC {m:.3f})"
                                    for f, fb, m in zip(fs, beam.frequencies_hz, mac,
                                                        strict=True)))


def _listed(freqs, kinds) -> str:
    return " ".join(f"{f:.1f}{k[0]}" for f, k in zip(freqs, kinds, strict=True))

if __name__ == "__main__":
    rungs = [int(x) for x in (sys.argv[1] if len(sys.argv) > 1 else "1,2,3").split(",")]
    pick = [int(x) for x in sys.argv[2].split(",")] if len(sys.argv) > 2 else range(len(CASES))
    for i in pick:
        case(*CASES[i], rungs)
