"""Measure where the flat face's residual comes from (docs/bore.md, "The flat face's
residual"): the closed rectangle ring (3.244 × 1.067 mm, 1 µm over the 89 mm bore, no
pre-stress) on a liner k spread over its running face (the solid's ``face`` contact),
its out-of-plane orders n = 1-4 against the beam's Fourier form with the face's twist
foundation k h_f²/12 on (a) the section's twist φ, (b) the face's own rotation
φ_f = φ + c κ_op, c = ∂ρ_r/∂ζ at the face (the section's anticlastic Poisson field:
``poisson_face_rotation``: ∂ρ_r/∂ζ, ν a/2 per κ_op).

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python tools/bore_flat_face_measure.py [rungs [k [nu
        [groove]]]]

(rungs default 1,2,3; k [N/m²] default 1e8,1e9,8.42e9; nu default 0.3,0: ν = 0 takes the
Poisson field away in both models, G = E/2(1+ν) in both; groove [N/m²] default 0: with it
the groove's axial line at the lower flank's radial middle in both (the Fourier form's
w − η_g φ there), orders n = 0-8 in order: the solid's n = 0 single, the others pairs.)
"""

import sys

import numpy as np

from ringsuite.beam.strain_operators import beam_coefficients, poisson_face_rotation
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.reference import reference
from ringsuite.bore.solid_modes import solid_in_bore_modes
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import mesh_level
from tests.bore import fourier

D, A, H = 89e-3, 3.244e-3, 1.067e-3


def beam(ring, ref, n: int, k: float, c, groove: float = 0.0) -> float:
    """The Fourier form's lowest out-of-plane frequency of order n [Hz] with the face's
    twist foundation on φ (c None) or on φ + c · (ε, κ_ip, κ_op), and the groove."""
    coef = beam_coefficients(ring, "curved", warping=ref.model.warping, shear=False)
    K, M, d, w = fourier.ring_matrices(coef, n, ref.fields)
    K = K + fourier.face_twist_foundation(coef, d, w * (0.5 * D) / ref.radius,
                                          k * H**2 / 12, c)
    if groove:
        eta_g = -ring.section.y_alpha                  # the flank's radial middle
        K = K + groove * fourier.gram(w * (ref.radius + eta_g) / ref.radius,
                                      d["w", 0] - eta_g * d["phi", 0])
    op = np.ix_(*[[i for i in fourier.OUT_OF_PLANE if M[i, i] > 0]] * 2)
    return float(fourier.frequencies(K[op], M[op])[0])


def main(rungs, ks, nus, groove: float = 0.0) -> None:
    base = Material()
    orders = np.arange(9) if groove else np.arange(1, 5)
    for nu in nus:
        mat = Material(E=base.E, G=base.E / (2 * (1 + nu)), rho=base.rho, nu=nu)
        ring = Ring.from_section(Section.rectangle(A, H), D / 2 - A / 2 + 1e-6, 0.0,
                                 material=mat)
        ref = reference(ring, D, elements=48, shear=False)
        sec = ring.section
        c = poisson_face_rotation(sec, nu, A / 2 - sec.y_alpha, -sec.z_alpha)
        print(f"nu {nu}: c = dρ_r/dζ per κ_op at the face {c[2] * 1e3:.4f} mm "
              f"(ν a/2 = {nu * A / 2 * 1e3:.4f} mm); groove {groove:g} N/m^2")
        for k in ks:
            inst = Installation(ring, D, shear=False, elements=48, intervals=48)
            state = inst.solve(Bore(D, contact_stiffness=k))
            fb = np.array([beam(ring, ref, n, k, None, groove) for n in orders])
            fc = np.array([beam(ring, ref, n, k, c, groove) for n in orders])
            print(f"  k {k:.3g}: orders {orders}: beam φ {np.round(fb, 2)} Hz, beam φ + c "
                  f"κ_op {np.round(fc, 2)} Hz")
            for lvl in rungs:
                res = solid_in_bore_modes(inst, state, 12 + 3 * groove_modes(groove),
                                          spec=mesh_level(lvl), prestress=False,
                                          groove_stiffness=groove)
                f, count = np.unique(np.round(res.frequencies_hz[np.array(res.kinds)
                                                                 == "out-of-plane"], 1),
                                     return_counts=True)
                f, count = f[:orders.size], count[:orders.size]
                j = np.arange(f.size)          # in order: n = 0 single, then the pairs
                print(f"    rung {lvl} ({res.n_dof} DOF): solid {np.round(f, 2)} Hz "
                      f"(multiplicity {count}); / beam φ − 1 "
                      f"{np.round(100 * (f / fb[j] - 1), 3)} %; / beam φ + c κ − 1 "
                      f"{np.round(100 * (f / fc[j] - 1), 3)} %")


def groove_modes(groove: float) -> int:
    """Extra modes asked for with the groove (its orders 0-8 lie among in-plane ones)."""
    return 6 if groove else 0


if __name__ == "__main__":
    arg = sys.argv[1:]
    main([int(x) for x in (arg[0] if arg else "1,2,3").split(",")],
         [float(x) for x in (arg[1] if len(arg) > 1 else "1e8,1e9,8.42e9").split(",")],
         [float(x) for x in (arg[2] if len(arg) > 2 else "0.3,0").split(",")],
         float(arg[3]) if len(arg) > 3 else 0.0)
