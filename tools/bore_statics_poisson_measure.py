"""Measure what the section's Poisson contraction at the contact line would do to the
installed statics (docs/bore.md, "In-bore modes", term 1): the statics take the rigid
section's contact line; here the mortar's contact operator is swapped for the one with the
contraction (``contact_operator(..., poisson=True)``, the in-bore modes' liner) and the
installed line load compared.

    OPENBLAS_NUM_THREADS=1 python tools/bore_statics_poisson_measure.py

paper_table3, 45.1 mm outer, 12 mm gap, the 89 mm bore, the cast-iron liner: the free shape
designed to press uniformly, and the circle with the gap.
"""

import numpy as np

from ringsuite.bore import mortar, result
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import liner_stiffness
from ringsuite.ring import Ring
from ringsuite.section.library import library_section

D = 0.089


def installed(label: str) -> dict:
    out = {}
    for shape in ("uniform", "circle"):
        ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                                 radius_is="outer")
        if shape == "uniform":
            ring = ring.with_free_shape("uniform", 0.3e-3, D)
        state = Installation(ring, D).solve(Bore(D, contact_stiffness=liner_stiffness(D)))
        out[shape] = state
        light = [(float(round(np.degrees(a), 2)), float(round(np.degrees(b), 2)))
                 for a, b, _ in state.light_gaps]
        print(f"{label}, {shape}: q {state.line_load.min():.2f}..{state.line_load.max():.2f} "
              f"N/m, tips {np.round(state.tip_forces, 4)} N, light arcs {light} deg")
    return out


if __name__ == "__main__":
    rigid = installed("rigid section's line")
    plain = mortar.contact_operator
    with_poisson = lambda ref, s, poisson=True: plain(ref, s, poisson=True)  # noqa: E731
    mortar.contact_operator = result.contact_operator = with_poisson
    poisson = installed("with the Poisson contraction")
    for shape, state in rigid.items():
        dq = np.abs(poisson[shape].line_load - state.line_load).max()
        print(f"{shape}: max |dq| {dq:.2f} N/m, {dq / state.line_load.mean():.1%} of the mean q")
