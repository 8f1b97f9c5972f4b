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
* through the crown's centre of curvature (a barrel of ``BARREL[section]`` over the
  section's height: ρ = (h/2)² / (2 δ), η_C = η_c − ρ; the rolling contact of a barrel
  face; not in the package, added here to the load-height terms for the estimate; only for
  the sections with a barrel),

and the solid of each rung paired with the first two by MAC (solid/beam − 1).
"""

import sys
import time

import numpy as np

from ringsuite.analysis.beam_vs_solid import pair_modes
from ringsuite.beam.modes import beam_centroid_line
from ringsuite.bore import modes as bore_modes
from ringsuite.bore import prestress
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.bore.solid_modes import solid_in_bore_modes
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.solid.mesh import mesh_level

D = 0.089
#: The barrel of each section [m]: paper_table3's running face bulges 5 µm
#: (sections/paper_table3.json).
BARREL = {"paper_table3": 5e-6}


def crown_centre_modes(inst, state, n: int, barrel: float):
    """The beam's in-bore modes with the contact load's twist term at the crown's centre of
    curvature (η_c − ρ from the shear centre) instead of none."""
    geo, sec = inst.ref.geometry, inst.ref.model.ring.section
    rho = (geo.height / 2) ** 2 / (2 * barrel)
    eta_c = geo.outer - sec.y_alpha
    original = bore_modes.load_height_terms

    def terms(ref, s, w, f_out, eta, zeta, twist=True):
        out = original(ref, s, w, f_out, eta, zeta, twist=False)
        if abs(eta - eta_c) < 1e-12:            # the liner's load (not the gas)
            p = prestress.point_motion(ref, s, eta - rho, zeta, 0)
            out.append((p.phi, w * np.asarray(f_out, dtype=float) * (eta - rho), p.phi))
        return out

    bore_modes.load_height_terms = terms
    try:
        return in_bore_modes(inst, state, n), rho, eta_c - rho
    finally:
        bore_modes.load_height_terms = original


def main(section: str, rungs: list[int]) -> None:
    m = Material()
    mat = Material(E=m.E, G=m.G_isotropic, rho=m.rho, nu=m.nu)
    ring = Ring.from_section(library_section(section), 45.1e-3, 12e-3, radius_is="outer",
                             material=mat).with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D)
    state = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))
    beams = {name: in_bore_modes(inst, state, 8, liner=name) for name in ("central", "point")}
    base = beams["central"].frequencies_hz
    print(f"## {section}: eta_c {1e3 * (inst.ref.geometry.outer - ring.section.y_alpha):.3f} mm")
    for name, b in beams.items():
        print(f"beam, liner {name}: {np.round(b.frequencies_hz, 2)} Hz")
    if section in BARREL:
        crown, rho, eta = crown_centre_modes(inst, state, 8, BARREL[section])
        print(f"beam, crown centre (rho {rho * 1e3:.2f} mm, eta_C {eta * 1e3:.2f} mm): "
              f"{np.round(crown.frequencies_hz, 2)} Hz, "
              f"{np.round(100 * (crown.frequencies_hz / base - 1), 2)} % of the default")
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
         [int(x) for x in (sys.argv[2] if len(sys.argv) > 2 else "2,3").split(",")])
