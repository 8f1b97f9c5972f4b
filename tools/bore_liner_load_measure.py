"""The installed statics' second-order twist for each liner load (docs/bore.md, "The liner's
patch in the statics"): the flat internal bevel and step designed for a uniform pattern
(Ft 12 N, 89 mm bore, Euler beam), `central`, `point`, `patch` judged on the face's turn
and, for comparison, the flush patch (k h_f²/12 everywhere, the face's turn ignored), with
the share of the arc where the face stays pressed all over (|φ| h_f/2 ≤ q/k).

    OPENBLAS_NUM_THREADS=1 python tools/bore_liner_load_measure.py [internal_bevel,internal_step]
"""

import math
import sys

import numpy as np

from ringsuite.bore import second_order
from ringsuite.bore.bore import Bore
from ringsuite.bore.face import face_profile
from ringsuite.bore.install import Installation
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section

D = 89e-3


def arcmin(a: float) -> float:
    return math.degrees(a) * 60.0


def main(names: list[str]) -> None:
    for name in names:
        sec = library_section(name)
        des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec),
                                Material().E, ft=12.0)
        ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=Material())
        inst = Installation(ring, D, shear=False)
        h = face_profile(ring).height
        for k in (8.4e9, 1e11):
            for liner, passes in (("central", 8), ("point", 8), ("patch", 8), ("patch", 1)):
                second_order.PATCH_PASSES = passes      # 1: the flush patch alone
                r = inst.solve(Bore(D, contact_stiffness=k), liner=liner)
                back = int(np.argmin(np.abs(r.angle - math.pi)))
                pressed = np.mean(np.abs(r.twist) * h / 2 <= r.line_load / k)
                label = liner if passes > 1 or liner != "patch" else "patch flush"
                print(f"{name} {k:.2g} N/m^2 {label:11s}: back twist {arcmin(r.twist[back]):9.3f} "
                      f"arcmin (linear {arcmin(r.linear_twist[back]):.3f}), Lambda "
                      f"{r.eversion_load_factor:.4f}, face pressed over {pressed:.1%} of the arc")
        second_order.PATCH_PASSES = 8


if __name__ == "__main__":
    main(sys.argv[1].split(",") if len(sys.argv) > 1 else ["internal_bevel", "internal_step"])
