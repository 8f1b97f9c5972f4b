"""The in-bore modes of a twisted flat-faced ring under the liner's models (docs/bore.md,
"The lifted face's strip, linearised"): the flush face (the whole face pressed, k h_f²/12),
the knife edge (k on the pressed edge's line, K_t = 0: the package before) and the pressed
strip point by point (k c/h_f at the strip's centre, k c³/(12 h_f) about it, c =
√(2 q h_f/(k |φ|)) from the installed load and twist: the package), each with the knife
edge's load height; and the strip on the linear twist (the 3D reference's state).

    OPENBLAS_NUM_THREADS=1 python tools/bore_lifted_face_measure.py [modes,centroid,edge,solid]

``modes``: the internal bevel and step designed for a uniform pattern (45.1 mm outer, 12 mm
gap, 89 mm bore, the cast-iron liner), with and without the groove's 1e9 N/m².
``centroid``: the statics' load line moved from the pressed edge to the strip's centroid
(c/3 from it, iterated) on the same rings. ``edge``: the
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

from ringsuite.bore import modes
from ringsuite.bore.bore import Bore
from ringsuite.bore.face import face_profile
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import liner_stiffness
from ringsuite.ring import Ring
from ringsuite.section.library import library_section

D = 0.089
PLAIN_FOUNDATION, PLAIN_PATCH = modes.contact_foundation, modes.liner_patch


def flush_patch(inst, installed, stiffness=None, twist=None, F=None, P=None):
    n = inst.mult.quad_s.size
    return PLAIN_PATCH(inst, installed, stiffness, (np.zeros(n), np.zeros(2)), F, P)


def knife_edge(inst, installed, stiffness, strip=False):
    """The package before the strip: k on the statics' line, K_t = 0 where lifted."""
    return PLAIN_FOUNDATION(inst, installed, stiffness, strip=False)


def designed(name):
    return Ring.from_section(library_section(name), 45.1e-3, 12e-3,
                             radius_is="outer").with_free_shape("uniform", 0.3e-3, D)


def _line(freqs, kinds):
    return ", ".join(f"{f:.1f} {kd[:2]}" for f, kd in zip(freqs, kinds, strict=True))


def run():
    """The in-bore modes of the designed bevel and step on three liner models: the flush
    face, the knife edge (the package before) and the pressed strip point by point (the
    package: ``contact_foundation(..., strip=True)``); and the strip taken from the linear
    twist (the 3D reference's state, which is linear) instead of the second-order one."""
    k = liner_stiffness(D)
    for name in ("internal_bevel", "internal_step"):
        inst = Installation(designed(name), D)
        for groove in (0.0, 1e9):
            state = inst.solve(Bore(D, contact_stiffness=k), groove_stiffness=groove)
            inst.use_line_of(state)
            on = modes.lifted_face_strip(inst, state, k)
            h = face_profile(inst.ref.model.ring).height
            print(f"{name}, groove {groove:g}: lifted {on.lifted.mean():.3f} of the points, "
                  f"strip c/h_f {np.min(on.width[on.lifted] / h):.3f}.."
                  f"{np.max(on.width[on.lifted] / h):.3f}")
            for label, found, patch, st in (
                    ("flush", PLAIN_FOUNDATION, flush_patch, state),
                    ("knife edge (before)", knife_edge, PLAIN_PATCH, state),
                    ("the strip (the package)", PLAIN_FOUNDATION, PLAIN_PATCH, state),
                    ("the strip on the linear twist", PLAIN_FOUNDATION, PLAIN_PATCH,
                     dataclasses.replace(state, twist=state.linear_twist))):
                modes.contact_foundation, modes.liner_patch = found, patch
                try:
                    r = modes.in_bore_modes(inst, st, 6, groove_stiffness=groove)
                    print(f"  {label}: {_line(r.frequencies_hz, r.kinds)}")
                except Exception as exc:
                    print(f"  {label}: {str(exc)[:120]}")
            modes.contact_foundation, modes.liner_patch = PLAIN_FOUNDATION, PLAIN_PATCH


def centroid():
    """The statics' load line moved from the pressed edge to the strip's centroid, c/3 from
    the edge (c from the state, iterated), against the package's edge line: the back's
    twist and the in-bore modes (the designed bevel and step, cast-iron liner)."""
    from ringsuite.bore import install

    k = liner_stiffness(D)
    plain_mult, plain_offset = install.edge_multipliers, install.Installation.contact_offset
    shift = {"c3": None}

    def moved(offset):
        c3 = shift["c3"]
        return offset if c3 is None else offset - np.sign(offset) * c3

    def mult(m, ref, offset):
        return plain_mult(m, ref, moved(offset))

    plain_line = install.Installation._contact_line

    def line(self, edge):           # the held mean plane neutral to the moved line too
        out = plain_line(self, edge)
        off = edge * (0.5 * self._face_profile.height)
        m, n = out["mult"], out["mult"].quad_s.size
        dz = float(m.quad_w @ (moved(off)[:n] - off[:n])) / float(m.quad_w.sum())
        rig, R4 = self.ref.rigid, out["R4"].copy()
        R4[:, 2] += dz * rig["translation_y"]
        R4[:, 3] += dz * rig["translation_x"]
        out.update(R4=R4, MR4=self.ref.model.M @ R4)
        return out

    for name in ("internal_bevel", "internal_step"):
        for groove in (0.0, 1e9):
            shift["c3"] = None
            install.edge_multipliers, install.Installation._contact_line = mult, line
            install.Installation.contact_offset = property(lambda self: moved(
                plain_offset.fget(self)))
            try:
                inst = Installation(designed(name), D)
                for it in range(4):
                    inst._lines.clear()
                    state = inst.solve(Bore(D, contact_stiffness=k), groove_stiffness=groove)
                    back = int(np.argmin(np.abs(state.angle - math.pi)))
                    r = modes.in_bore_modes(inst, state, 6, groove_stiffness=groove)
                    on = modes.lifted_face_strip(inst, state, k)
                    print(f"{name}, groove {groove:g}, load line "
                          f"{'edge' if it == 0 else f'c/3, pass {it}'}: back twist "
                          f"{math.degrees(state.twist[back]) * 60:.3f} arcmin (linear "
                          f"{math.degrees(state.linear_twist[back]) * 60:.3f}), Lambda "
                          f"{state.eversion_load_factor:.3f}; {_line(r.frequencies_hz, r.kinds)}")
                    # c/3 to 1 µm (a few lines: K_σ is assembled per distinct line)
                    shift["c3"] = np.r_[np.round(on.width / 3.0, 6), 0.0, 0.0]
            finally:
                install.edge_multipliers = plain_mult
                install.Installation._contact_line = plain_line
                install.Installation.contact_offset = plain_offset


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
        {"modes": run, "edge": edge, "solid": solid, "centroid": centroid}[part]()
