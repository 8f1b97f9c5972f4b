"""The in-bore modes of a twisted flat-faced ring under three liner models (docs/bore.md,
"The liner's patch in the statics"): the flush face (the whole face pressed, k at the face's
middle, twist support k h_f²/12: main's ``patch`` before the face's turn was judged), the
knife edge (``patch`` judged on the turn: the face lifted, K_t = 0, k kept at the face's
middle: what the package does) and the lifted face's strip as the same Winkler energy gives
it (the face on its pressed edge over a width c = √(2 q h_f/(k |φ|)), radial stiffness k c/h_f
at the strip's centre, twist support k c³/(12 h_f) about it), each with the knife edge's
load height.

    OPENBLAS_NUM_THREADS=1 python tools/bore_lifted_face_measure.py [modes,edge,solid]

``modes``: the internal bevel designed for a uniform pattern (45.1 mm outer, 12 mm gap,
89 mm bore, the cast-iron liner), with and without the groove's 1e9 N/m². ``edge``: the
statics with the contact line at the face's middle (the package) and moved to either edge
of the flat face (the first-order contact of a face resting on an edge), the bevel and the
step designed for a uniform pattern at Ft 12 N, Euler beam, rigid liner, ``point``: the
back's linear and second-order twist; then the package's own (the edge judged point by
point), dry and with 5 bar, rigid and cast-iron liner. ``solid``: the 3D solid check at the
validation rungs with the beam's contact line on the pressed edge and at the middle.
"""

import dataclasses
import math
import sys

import numpy as np
import scipy.sparse as sp

from ringsuite.bore import modes
from ringsuite.bore.bore import Bore
from ringsuite.bore.face import face_profile
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import liner_stiffness
from ringsuite.ring import Ring
from ringsuite.section.library import library_section

D = 0.089
PLAIN_FOUNDATION, PLAIN_PATCH = modes.contact_foundation, modes.liner_patch


def strip(inst, installed, k):
    """(c [m], ζ of the strip's centre from the shear centre [m]) at the quadrature points."""
    ref, m = inst.ref, inst.mult
    h = face_profile(ref.model.ring).height
    q = np.maximum(modes._touching(inst, installed), 0.0)
    phi, _ = modes.installed_twist(inst, installed, m.quad_s)
    c = np.minimum(np.sqrt(2.0 * q * h / (k * np.maximum(np.abs(phi), 1e-300))), h)
    zc = ref.geometry.z_contact - ref.model.ring.section.z_alpha
    return c, zc + np.sign(phi) * (h - c) / 2, q, h     # the pressed edge: sign(φ) h/2


def strip_foundation(inst, installed, stiffness):
    m = inst.mult
    c, zeta, q, h = strip(inst, installed, stiffness)
    d = inst.ref.model.disc
    N = d.evaluate(m.quad_s, "u", 0) + sp.diags(zeta) @ d.evaluate(m.quad_s, "phi", 0)
    w = stiffness * (c / h) * m.quad_w * (q > 0)
    Kf = N.T @ sp.diags(w) @ N
    return ((Kf + Kf.T) * 0.5).tocsr()


def strip_patch(inst, installed, stiffness=None, twist=None, F=None, P=None):
    Kt, tips = PLAIN_PATCH(inst, installed, stiffness, twist, F, P)
    k = stiffness if stiffness is not None else installed.bore.contact_stiffness
    c, _, q, h = strip(inst, installed, k)
    scale = 0.5 * inst.diameter / inst.ref.radius
    flush = Kt > 0
    lifted = (q > 0) & ~flush
    Kt = Kt.copy()
    Kt[lifted] = (k / h) * c[lifted] ** 3 / 12.0 * scale
    return Kt, tips


def flush_patch(inst, installed, stiffness=None, twist=None, F=None, P=None):
    n = inst.mult.quad_s.size
    return PLAIN_PATCH(inst, installed, stiffness, (np.zeros(n), np.zeros(2)), F, P)


def run():
    ring = Ring.from_section(library_section("internal_bevel"), 45.1e-3, 12e-3,
                             radius_is="outer").with_free_shape("uniform", 0.3e-3, D)
    k = liner_stiffness(D)
    inst = Installation(ring, D)
    for groove in (0.0, 1e9):
        state = inst.solve(Bore(D, contact_stiffness=k), groove_stiffness=groove)
        c, _, q, h = strip(inst, state, k)
        touching = q > 0
        print(f"groove {groove:g}: strip width c/h_f {np.min(c[touching] / h):.3f}.."
              f"{np.max(c[touching] / h):.3f}")
        for label, found, patch in (("flush", PLAIN_FOUNDATION, flush_patch),
                                    ("knife edge (the package)", PLAIN_FOUNDATION, PLAIN_PATCH),
                                    ("lifted strip", strip_foundation, strip_patch)):
            modes.contact_foundation, modes.liner_patch = found, patch
            try:
                r = modes.in_bore_modes(inst, state, 6, groove_stiffness=groove)
                print(f"  {label}: " + ", ".join(f"{f:.1f} {kd[:2]}" for f, kd in
                                                 zip(r.frequencies_hz, r.kinds, strict=True)))
            except Exception as exc:
                print(f"  {label}: {str(exc)[:120]}")
        modes.contact_foundation, modes.liner_patch = PLAIN_FOUNDATION, PLAIN_PATCH


def edge():
    from ringsuite.bore import install
    from ringsuite.free_shape.design import DesignSection, design_free_shape
    from ringsuite.free_shape.pattern import UNIFORM
    from ringsuite.materials import Material

    plain, mat = install.reference, Material()
    for name in ("internal_bevel", "internal_step"):
        sec = library_section(name)
        des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), mat.E,
                                ft=12.0)
        ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=mat)
        h = face_profile(ring).height
        for shift, label in ((0.0, "middle"), (-h / 2, "lower edge"), (h / 2, "upper edge")):
            def at(*a, shift=shift, **kw):
                r = plain(*a, **kw)
                g = dataclasses.replace(r.geometry, z_contact=r.geometry.z_contact + shift)
                return dataclasses.replace(r, geometry=g)

            install.reference = at
            st = install.Installation(ring, D, shear=False).solve(Bore(D), liner="point",
                                                                  edges=False)
            back = int(np.argmin(np.abs(st.angle - math.pi)))
            print(f"{name}, contact at the face's {label}: back twist linear "
                  f"{math.degrees(st.linear_twist[back]) * 60:.2f}, second order "
                  f"{math.degrees(st.twist[back]) * 60:.2f} arcmin, Lambda "
                  f"{st.eversion_load_factor:.3f}")
        install.reference = plain
        for gas in (0.0, 5e5):
            for k in (None, liner_stiffness(D)):
                st = install.Installation(ring, D, shear=False).solve(
                    Bore(D, contact_stiffness=k, gas_pressure=gas), liner="point")
                back = int(np.argmin(np.abs(st.angle - math.pi)))
                shares = ", ".join(f"{a} {v:.3f}" for a, v in st.contact_edges().items())
                print(f"{name}, the package (edge judged), gas {gas / 1e5:g} bar, liner "
                      f"{k or 'rigid'}: back twist linear "
                      f"{math.degrees(st.linear_twist[back]) * 60:.2f}, second order "
                      f"{math.degrees(st.twist[back]) * 60:.2f} arcmin, Lambda "
                      f"{st.eversion_load_factor:.3f}; contact force on the {shares}")


def solid():
    """The 3D solid check at the validation rungs (tests/validation/test_bore_solid.py),
    the beam's contact line on the pressed edge (the package) and at the face's middle."""
    from ringsuite.bore.solid_check import prestressed_check, solid_check
    from ringsuite.free_shape.design import DesignSection, design_free_shape
    from ringsuite.free_shape.pattern import UNIFORM
    from ringsuite.materials import Material
    from ringsuite.solid.mesh import mesh_level

    mat = Material()
    for name, rung in (("internal_bevel", 3), ("internal_step", 2)):
        sec = library_section(name)
        des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), mat.E,
                                ft=12.0)
        ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=mat)
        for edges in (True, False):
            for sh, r in solid_check(ring, D, mesh_level(rung), edges=edges).items():
                s, b = (math.degrees(v) * 60 for v in r.at_back())
                print(f"{name} rung {rung}, {'edge' if edges else 'middle'}, shear {sh}: "
                      f"face {r.face_error:.2e}, twist {r.twist_error:.2e} "
                      f"({r.twist_error_raw:.2e}), back {s:.3f} ({b:.3f}) arcmin")
        p = prestressed_check(ring, D, mesh_level(2))
        print(f"{name} prestressed rung 2: twist {p.twist_error:.2e}, back factors "
              f"{p.back_factors()[0]:.3f} ({p.back_factors()[1]:.3f})")


if __name__ == "__main__":
    for part in (sys.argv[1].split(",") if len(sys.argv) > 1 else ["modes", "edge"]):
        {"modes": run, "edge": edge, "solid": solid}[part]()
