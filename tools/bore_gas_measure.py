"""Numbers of docs/bore.md on the gas behind the ring on the 3D solid ("The gas on the solid").

    OPENBLAS_NUM_THREADS=1 nice python tools/bore_gas_measure.py [--levels 1,2] [--modes 1,2]

1. The gas's radial resultant per unit angle: the beam's p h_g (R + y_g) against the old
   p h r_i, per library section with a cylindrical running face and paper_table3.
2. The solid's contact line load added by the gas (``gas_contact_load``): the uniform line
   load that holds the face against 5 bar on the inner face, against the closed form
   p ∫ r |dz| / (D/2) and the beam's q(gas) − q(no gas), on the internal bevel, the
   internal step and the paper rectangle designed for a uniform pattern (Ft 12 N, closed
   gap 0.3 mm, 89 mm bore), per mesh rung.
3. The solid check with and without 5 bar: face / m, twist error, back twist of both.
4. The in-bore modes with and without 5 bar (paper rectangle, groove 1e10 N/m², per rung
   of ``--modes``): the beam in its bore, the beam with its liner load at the contact
   line's material point (``liner='point'``), the solid on the line and on the face.
5. The cold case (paper_table3, 12 mm gap, the mean plane held; G = E/2(1+ν)): the beam in
   its bore and with ``liner='point'``, beside the solid's of
   tools/bore_solid_modes_measure.py.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.bore.reference import Geometry
from ringsuite.bore.solid_check import gas_contact_load, solid_check
from ringsuite.bore.solid_modes import solid_in_bore_modes
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.solid.mesh import mesh_level

D, MAT, P = 89e-3, Material(), 5e5
SECTIONS = ("paper_rectangle", "internal_bevel", "internal_step")


def designed(name: str) -> Ring:
    sec = library_section(name)
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E, ft=12.0)
    return Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)


def resultants() -> None:
    print("\n1. gas resultant per unit angle, p h_g (R + y_g) / (p h r_i) - 1 (R = 42.9 mm)")
    for name in (*SECTIONS, "paper_table3"):
        ring = Ring.from_section(library_section(name), 42.9e-3, 10e-3, material=MAT)
        g = Geometry.of(ring)
        new = g.gas_height * (ring.radius + g.gas_offset)
        old = g.height * (ring.radius - g.inner)
        z = g.gas_axial(ring.radius) * 1e6
        print(f"  {name:16s} {new / old - 1:+.2e}   axial line {z:+.3f} um from the centroid"
              f" (mid-height {g.z_gas * 1e6:+.3f} um)")


def contact_loads(levels) -> None:
    print("\n2. the contact line load added by 5 bar [N/m]")
    print("  section           rung  solid      closed form  solid/cf-1  left    beam mean  "
          "beam max|dev|  CPU s")
    for name in SECTIONS:
        ring = designed(name)
        for lv in levels:
            t = time.process_time()
            g = gas_contact_load(ring, D, P, mesh_level(lv))
            print(f"  {name:16s} {lv:>4}  {g.solid:9.4f}  {g.closed_form:9.4f}    "
                  f"{g.solid / g.closed_form - 1:+.1e}    {g.solid_residual:.1e}  "
                  f"{np.mean(g.beam):9.4f}  {np.abs(g.beam / g.beam_closed_form - 1).max():.1e}"
                  f"        {time.process_time() - t:.1f}")


def checks(levels) -> None:
    print("\n3. the solid check without / with 5 bar (Euler beam's load; shear beam's alike)")
    arcmin = 60 * 180 / math.pi
    for name in SECTIONS[1:]:
        ring = designed(name)
        for lv in levels:
            t = time.process_time()
            a = solid_check(ring, D, mesh_level(lv), shears=(False,))[False]
            b = solid_check(ring, D, mesh_level(lv), shears=(False,), gas_pressure=P)[False]
            (sa, ba), (sb, bb) = a.at_back(), b.at_back()
            print(f"  {name:16s} rung {lv} ({a.n_dof} DOF): face/m {a.face_error:.2e} / "
                  f"{b.face_error:.2e}, twist error {a.twist_error:.2e} / {b.twist_error:.2e}, "
                  f"back twist shift solid {(sb - sa) * arcmin:+.4f}, beam "
                  f"{(bb - ba) * arcmin:+.4f} arcmin  ({time.process_time() - t:.1f} s CPU)")


def modes(levels) -> None:
    print("\n4. in-bore modes without / with 5 bar, paper rectangle, groove 1e10 [Hz]")
    ring = Ring.from_section(library_section("paper_rectangle"), 45.1e-3, 12e-3,
                             radius_is="outer").with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D)
    k = liner_stiffness(D)
    states = [inst.solve(Bore(D, contact_stiffness=k, gas_pressure=p)) for p in (0.0, P)]
    for label, liner in (("beam in its bore", "central"),
                         ("beam, liner at the line", "point")):
        f = [in_bore_modes(inst, s, 6, groove_stiffness=1e10, liner=liner).frequencies_hz
             for s in states]
        print(f"  {label:26s} {np.round(f[0], 1)}\n  {'':26s} {np.round(f[1], 1)}")
    for lv in levels:
        for contact in ("line", "face"):
            t = time.process_time()
            f = [solid_in_bore_modes(inst, s, 8, spec=mesh_level(lv), groove_stiffness=1e10,
                                     contact=contact).frequencies_hz[:6] for s in states]
            print(f"  solid rung {lv}, {contact:4s}        {np.round(f[0], 1)}\n"
                  f"  {'':26s} {np.round(f[1], 1)}  ({time.process_time() - t:.1f} s CPU)")


def cold() -> None:
    print("\n5. the cold case, paper_table3 (44.5 mm, 12 mm gap, uniform, 89 mm bore) [Hz]")
    iso = Material(E=MAT.E, G=MAT.G_isotropic, rho=MAT.rho, nu=MAT.nu)
    ring = Ring.from_section(library_section("paper_table3"), 44.5e-3, 12e-3, material=iso
                             ).with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D)
    state = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))
    f = {liner: in_bore_modes(inst, state, 8, liner=liner).frequencies_hz
         for liner in ("central", "point")}
    for liner, v in f.items():
        print(f"  beam, liner {liner:9s} {np.round(v, 2)}")
    print(f"  point / central - 1 [%] {np.round(100 * (f['point'] / f['central'] - 1), 2)}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", default="1,2")
    ap.add_argument("--modes", default="1,2")
    a = ap.parse_args()
    levels = [int(x) for x in a.levels.split(",")]
    resultants()
    contact_loads(levels)
    checks(levels)
    modes([int(x) for x in a.modes.split(",")])
    cold()


if __name__ == "__main__":
    main()
