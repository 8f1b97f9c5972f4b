"""How much each beam term moves the first six modes of a section (beam only, seconds).

    python tools/beam_term_sensitivity.py [SECTION]        # default l_headland

Prints, per boundary condition, the default curved beam's frequencies (G = E/2(1+ν), the
paper geometry of docs/asymmetric_sections.md) and the relative change [%] of each mode
when one term is switched off or one section constant is perturbed. Used to tell which
term a beam-vs-solid difference can come from (docs/asymmetric_sections.md).
"""

from __future__ import annotations

import dataclasses
import sys

from ringsuite.analysis.beam_vs_solid import beam_ring
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.section import library_section


def main(argv: list[str]) -> int:
    name = argv[0] if argv else "l_headland"
    ring = beam_ring(library_section(name), 42.878e-3, 11.92e-3)
    sec = ring.section

    def scaled(**factors):
        return dataclasses.replace(ring, section=dataclasses.replace(
            sec, **{k: getattr(sec, k) * v for k, v in factors.items()}))

    variants = [("no shear", ring, {"shear": False}),
                ("no warping", ring, {"warping": False}),
                ("no rotary inertia", ring, {"rotary_inertia": False}),
                ("J x 1.01", scaled(J=1.01), {}),
                ("Gamma x 1.1", scaled(Gamma=1.1), {}),
                ("Iyz x 1.02", scaled(Iyz=1.02), {}),
                ("Iyy x 1.01", scaled(Iyy=1.01), {}),
                ("Izz x 1.01", scaled(Izz=1.01), {})]
    for bc in ("free-free", "clamped-free"):
        base = solve_modes(build_model(ring, bc), 6)
        print(f"{name}, {bc}: " + ", ".join(f"{f:.3f}" for f in base.frequencies_hz) + " Hz")
        print("  " + " ".join(f"{k[:3]:>7}" for k in base.kinds))
        for label, r, kw in variants:
            f = solve_modes(build_model(r, bc, **kw), 6).frequencies_hz
            print(f"  {label:18s}" + " ".join(f"{x:+7.3f}" for x in
                                              100 * (f / base.frequencies_hz - 1)))
    return 0

if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
