"""Measure the cold in-bore case's lowest modes against where the liner's contact load acts
as the section twists (docs/bore.md, "The two lowest modes of the cold case").

    OPENBLAS_NUM_THREADS=1 python tools/bore_cold_twist_measure.py [section [rungs]]

(section default paper_table3, rungs default 2,3.) The paper's ring (45.1 mm outer, 12 mm
gap, the free shape pressing uniformly on the 89 mm bore, the cast-iron liner, pre-stress
on, no groove: the mean plane held, G = E/2(1+ν)). Prints the beam's in-bore frequencies
with the contact load's line of action

* through the shear centre (``liner="central"``, the default: no twist term),
* at the contact point, a material point (``liner="point"``: a knife edge, the twist term
  ½ F η_c φ², what the 3D solid's contact line on a section node has),
* the knife edge plus the liner patch's twist stiffness (``liner="patch"``: through the
  crown's centre of curvature on a barrel, q ρ; k h_f²/12 on a flat face),

and the solid of each rung paired with the first two by MAC (solid/beam − 1).
"""

import sys
import time

import numpy as np

from ringsuite.analysis.beam_vs_solid import pair_modes
from ringsuite.beam.modes import beam_centroid_line
from ringsuite.bore.bore import Bore
from ringsuite.bore.face import face_profile
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.bore.solid_modes import solid_in_bore_modes
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.solid.mesh import mesh_level

D = 0.089
def main(section: str, rungs: list[int]) -> None:
    m = Material()
    mat = Material(E=m.E, G=m.G_isotropic, rho=m.rho, nu=m.nu)
    ring = Ring.from_section(library_section(section), 45.1e-3, 12e-3, radius_is="outer",
                             material=mat).with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D)
    state = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))
    beams = {name: in_bore_modes(inst, state, 8, liner=name) for name in ("central", "point")}
    rolling = in_bore_modes(inst, state, 8, liner="patch")
    base = beams["central"].frequencies_hz
    print(f"## {section}: eta_c {1e3 * (inst.ref.geometry.outer - ring.section.y_alpha):.3f} mm")
    for name, b in beams.items():
        print(f"beam, liner {name}: {np.round(b.frequencies_hz, 2)} Hz")
    print(f"beam, liner patch (crown radius {face_profile(ring).crown_radius * 1e3:.3f} mm): "
          f"{np.round(rolling.frequencies_hz, 2)} Hz, "
          f"{np.round(100 * (rolling.frequencies_hz / base - 1), 2)} % of the default")
    for lvl in rungs:
        t = time.process_time()
        sol = solid_in_bore_modes(inst, state, 12, spec=mesh_level(lvl), contact="line")
        cpu = time.process_time() - t
        sl = sol.centroid_line
        for name, b in beams.items():
            on = beam_centroid_line(b.extras.model, b.shapes, sl.s, sl.weights)
            _, best, mac = pair_modes(on, sl, sol.frequencies_hz)
            diff = sol.frequencies_hz[best] / b.frequencies_hz - 1
            print(f"rung {lvl} ({sol.n_dof} DOF, {cpu:.1f} s CPU) against {name}: "
                  f"{np.round(100 * diff, 2)} %, MAC >= {mac.min():.4f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "paper_table3",
         [int(x) for x in (sys.argv[2] if len(sys.argv) > 2 else "2,3").split(",") if x])
