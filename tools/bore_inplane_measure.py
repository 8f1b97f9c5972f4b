"""Measure the in-plane (extensional) family of the ring on its liner, solid against beam,
candidate by candidate (docs/bore.md, "The in-plane family: the section's Poisson
contraction").

    OPENBLAS_NUM_THREADS=1 python tools/bore_inplane_measure.py [rung]

(rung of the split ring's solid, default 2; the closed rings take rung 1, converged there
to 4e-5.) Prints

* a closed rectangle ring (3.244 × 1.067 mm, 1 µm larger than the 89 mm bore) on the
  cast-iron liner (8.42e9 N/m²), no pre-stress, the extensional pairs n = 1, 2: the solid
  against the beam's Fourier form with the face's Poisson contraction (``poisson``) and
  without (``rigid``, the beam before), for ν = 0.3 and ν = 0 (G = E/2(1+ν) each) and the
  section's radial depth a halved and doubled, beside the predicted shift ν a / (2R);
* the paper's rectangle split ring and paper_table3's on its crown line (45.1 mm outer,
  12 mm gap, free shape for a uniform pressure on the 89 mm bore, line contact, groove
  1e10 N/m², pre-stress on, G = E/2(1+ν)),
  its in-plane modes paired with the solid's by MAC: solid/beam − 1 for the beam as it is,
  the rigid section's liner (the beam before), ν = 0, no pre-stress; and what the liner's
  own stiffness does to the beam (k × R_face/R_c, k × 2), the candidates of issue 22.
"""

import contextlib
import math
import sys
import time

import numpy as np

from ringsuite.analysis.beam_vs_solid import pair_modes
from ringsuite.beam.modes import beam_centroid_line
from ringsuite.bore import modes as bore_modes
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.bore.mortar import contact_operator
from ringsuite.bore.solid_modes import solid_in_bore_modes
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import mesh_level
from tests.bore.test_modes import fourier_in_plane

D = 0.089
K = liner_stiffness(D)


def material(nu: float) -> Material:
    """The default E and ρ with ``nu`` and G = E/2(1+ν) (the solid's)."""
    m = Material()
    return Material(E=m.E, G=m.E / (2.0 * (1.0 + nu)), rho=m.rho, nu=nu)


@contextlib.contextmanager
def rigid_section_liner():
    """The beam's liner on the rigid section's contact line (the model before the face's
    Poisson contraction), for the paired comparison."""
    saved = bore_modes.contact_operator
    bore_modes.contact_operator = lambda ref, s, poisson=False: contact_operator(ref, s)
    try:
        yield
    finally:
        bore_modes.contact_operator = saved


def _in_plane(res) -> np.ndarray:
    return np.unique(np.round(res.frequencies_hz[np.array(res.kinds) == "in-plane"], 2))


def closed_ring(a: float, h: float, nu: float) -> None:
    ring = Ring.from_section(Section.rectangle(a, h), D / 2 - a / 2 + 1e-6, 0.0,
                             material=material(nu))
    inst = Installation(ring, D, shear=False, elements=96, intervals=96)
    state = inst.solve(Bore(D, contact_stiffness=1e7))
    t = time.process_time()
    fs = _in_plane(solid_in_bore_modes(inst, state, 80, spec=mesh_level(1), stiffness=K,
                                       prestress=False))
    cpu = time.process_time() - t
    cells = []
    for n in (1, 2):
        poisson = fourier_in_plane(ring, n, K)[0] / (2 * math.pi)
        rigid = fourier_in_plane(ring, n, K, poisson=False)[0] / (2 * math.pi)
        s = fs[np.argmin(np.abs(fs / poisson - 1))]
        cells.append(f"n={n}: solid {s:.1f} Hz, rigid {s / rigid - 1:+.3%}, "
                     f"poisson {s / poisson - 1:+.3%}")
    print(f"a = {a * 1e3:.3f} mm, nu = {nu}: nu a/(2R) = {nu * a / (2 * ring.radius):.3%}; "
          + "; ".join(cells) + f" ({cpu:.1f} s CPU)")


def paper_ring(section: str = "paper_rectangle", nu: float = 0.3):
    ring = Ring.from_section(library_section(section), 45.1e-3, 12e-3,
                             radius_is="outer", material=material(nu)
                             ).with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D)
    return inst, inst.solve(Bore(D, contact_stiffness=K))


def split_ring(label: str, inst, state, rung: int, rigid: bool = False, **kw) -> np.ndarray:
    """solid/beam − 1 of the beam's in-plane modes among the first eight."""
    with rigid_section_liner() if rigid else contextlib.nullcontext():
        beam = in_bore_modes(inst, state, 8, groove_stiffness=1e10, **kw)
    t = time.process_time()
    sol = solid_in_bore_modes(inst, state, 12, spec=mesh_level(rung), groove_stiffness=1e10,
                              contact="line", **kw)
    cpu = time.process_time() - t
    sl = sol.centroid_line
    on = beam_centroid_line(beam.extras.model, beam.shapes, sl.s, sl.weights)
    _, best, mac = pair_modes(on, sl, sol.frequencies_hz)
    ip = np.flatnonzero(np.array(beam.kinds) == "in-plane")
    diff = sol.frequencies_hz[best][ip] / beam.frequencies_hz[ip] - 1
    print(f"{label}: beam {np.round(beam.frequencies_hz[ip], 1)} Hz (modes {ip + 1}), "
          f"solid/beam - 1 {np.round(100 * diff, 2)} %, MAC {np.round(mac[ip], 4)} "
          f"({sol.n_dof} DOF, {cpu:.1f} s CPU)")
    return beam.frequencies_hz[ip]


def liner_sensitivity(inst, state) -> None:
    """What the liner's own stiffness does to the beam's in-plane modes."""
    base = in_bore_modes(inst, state, 8, groove_stiffness=1e10)
    ip = np.array(base.kinds) == "in-plane"
    geo, R = inst.ref.geometry, inst.ref.radius
    for label, factor in ((f"k x R_face/R_c = {(R + geo.outer) / R:.4f}", (R + geo.outer) / R),
                          ("k x 2", 2.0)):
        f = in_bore_modes(inst, state, 8, stiffness=K * factor, groove_stiffness=1e10)
        shift = f.frequencies_hz[ip] / base.frequencies_hz[ip] - 1
        print(f"beam, {label}: in-plane {np.round(100 * shift, 3)} %")


if __name__ == "__main__":
    rung = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    print("## closed rectangle ring on the liner, no pre-stress, extensional pairs, rung 1")
    for a, nu in ((3.244e-3, 0.3), (3.244e-3, 0.0), (1.622e-3, 0.3), (6.488e-3, 0.3)):
        closed_ring(a, 1.067e-3, nu)
    print(f"\n## paper_rectangle split ring, line, groove 1e10 N/m^2, rung {rung}")
    inst, state = paper_ring()
    split_ring("as is", inst, state, rung)
    split_ring("rigid section's liner (before)", inst, state, rung, rigid=True)
    split_ring("no pre-stress", inst, state, rung, prestress=False)
    split_ring("nu = 0", *paper_ring(nu=0.0), rung)
    liner_sensitivity(inst, state)
    print(f"\n## paper_table3 split ring on its crown line, groove 1e10 N/m^2, rung {rung}")
    inst, state = paper_ring("paper_table3")
    split_ring("as is", inst, state, rung)
    split_ring("rigid section's liner (before)", inst, state, rung, rigid=True)
    split_ring("nu = 0", *paper_ring("paper_table3", 0.0), rung)
