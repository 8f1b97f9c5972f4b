"""Measure the beam's ``liner="patch"`` against the 3D solid on the crown's pressed patch
(``contact="patch"``, bore/solid_modes.py; docs/bore.md, "The crowned face rolls: the
liner's patch").

    OPENBLAS_NUM_THREADS=1 python tools/bore_patch_solid_measure.py [rungs [groove [section
        [contact]]]]

(rungs default 1,2,3; groove [N/m²] default 1e10, 0: none, both models' mean plane held;
section default paper_table3; contact default patch: ``face`` on a flat face.)
paper_table3 (45.1 mm outer, 12 mm gap, the free shape pressing uniformly on the 89 mm bore,
the cast-iron liner 8.42e9 N/m², pre-stress on, G = E/2(1+ν)). The solid's springs k/(2b)
per unit height on the patch |z − z_c| < b(θ) = √(3 q(θ) ρ / k), the installed load spread
over it: the radial line stiffness k and the twist stiffness q ρ, the beam's. Each solid
mode paired by MAC with the beam's ``patch`` modes; the beam's ``central`` and ``point``
beside them.
"""

import sys
import time

import numpy as np

from ringsuite.analysis.beam_vs_solid import compare_in_bore
from ringsuite.bore.bore import Bore
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.materials import Material
from ringsuite.resources.memory import resident_bytes
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.solid.mesh import mesh_level

D = 0.089


def main(rungs: list[int], groove: float, section: str, contact: str) -> None:
    m = Material()
    mat = Material(E=m.E, G=m.G_isotropic, rho=m.rho, nu=m.nu)
    ring = Ring.from_section(library_section(section), 45.1e-3, 12e-3,
                             radius_is="outer", material=mat).with_free_shape("uniform",
                                                                              0.3e-3, D)
    bore = Bore(D, contact_stiffness=liner_stiffness(D))
    print(f"{section}, contact {contact}: liner {bore.contact_stiffness:.3g} N/m^2, "
          f"groove {groove:g} N/m^2")
    for lvl in rungs:
        t = time.process_time()
        cmp = compare_in_bore(ring, bore, 8, spec=mesh_level(lvl), groove_stiffness=groove,
                              contact=contact)
        cpu = time.process_time() - t
        inst, state, pairs = cmp.installation, cmp.installed, cmp.pairs
        print(f"rung {lvl}: {pairs.solid.n_dof} DOF, {cpu:.1f} s CPU, resident "
              f"{resident_bytes() / 1e9:.2f} GB; solid {np.round(pairs.solid_hz, 2)} Hz, "
              f"MAC >= {pairs.mac.min():.4f}")
        for liner in ("patch", "central", "point"):
            beam = in_bore_modes(inst, state, 8, groove_stiffness=groove, liner=liner)
            f = beam.frequencies_hz
            print(f"  beam {liner:>7}: {np.round(f, 2)} Hz; solid/beam - 1 "
                  f"{np.round(100 * (pairs.solid_hz / f - 1), 2)} % "
                  f"(kinds {''.join(k[0] for k in beam.kinds)})")


if __name__ == "__main__":
    main([int(x) for x in (sys.argv[1] if len(sys.argv) > 1 else "1,2,3").split(",")],
         float(sys.argv[2]) if len(sys.argv) > 2 else 1e10,
         sys.argv[3] if len(sys.argv) > 3 else "paper_table3",
         sys.argv[4] if len(sys.argv) > 4 else "patch")
