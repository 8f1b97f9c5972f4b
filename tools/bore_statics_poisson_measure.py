"""What the running face's Poisson contraction would do to the installed statics (docs/bore.md,
"The running face's Poisson contraction in the statics"): the statics take the rigid
section's contact line; here the face's radial motion is swapped in, as the derivation
gives it: the mortar's contact operator with the contraction (``contact_operator(...,
poisson=True)``, the in-bore modes' liner) on the displacement, and its free-state part in
the initial gap (the contraction follows the elastic strain e − e*: at the reference circle
the closing stress −C e* has already contracted the face by −ρ_r · e*).

    OPENBLAS_NUM_THREADS=1 python tools/bore_statics_poisson_measure.py [solid,statics,design,check]

* ``solid``: a closed rectangle ring (3.244 × 1.067 mm, R = 42.878 mm) with a uniform
  eigen-curvature κ* = 1 1/m in the 3D solid (rungs 1–3): the face's radial motion at its
  axial middle less the section's mean radial motion, against the beam's ρ_b κ_ip^el =
  −ρ_b κ* (the Saint-Venant field, ``poisson_radial_motion``).
* ``statics``: paper_table3 (45.1 mm outer, 12 mm gap; designed to press uniformly, and the
  circle), 89 mm bore, rigid and cast-iron liner, Euler and shear beam: the line load with the
  rigid section's line and with the face's motion, on the default and a doubled grid.
* ``design``: a design corrected for the contraction in thin-ring statics (docs/bore.md),
  κ_f = 1/R − M/(E I) − c_p q (1 + D/(2R))/(E I): c_p the face's radial motion per unit
  elastic κ_ip; the liner's force works through it, so E I κ_el + c_p q is the moment the
  pattern's statics give (−M, its free tips at zero), and the face on the bore moves the
  centroid out by c_p M/(E I), whose (u'' + u)/R² is c_p D q/(2 E I R); against the plain
  design, both in the statics with the face's motion: max |q/q_design − 1|, Euler beam.
* ``check``: the 3D solid check (bevel and step designed for a uniform pattern, Ft 12 N,
  rung 2) with the beam's load from either statics, and from the face's statics on the
  corrected design (its solid meshed on that free shape): the face's largest and mean
  distance from the bore.
"""

import math
import sys

import numpy as np

from ringsuite.beam.strain_operators import poisson_radial_motion
from ringsuite.bore import mortar, result
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import liner_stiffness
from ringsuite.bore.reference import Geometry
from ringsuite.free_shape import series
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM, parse_pattern
from ringsuite.free_shape.shape import FreeShape
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section
from ringsuite.section.library import library_section

D, MAT = 0.089, Material()
A, H, R0 = 3.244e-3, 1.067e-3, 42.878e-3
PLAIN_OPERATOR, PLAIN_GAP = mortar.contact_operator, Installation.initial_gap


def face_coefficients(ring: Ring) -> tuple[np.ndarray, float]:
    """ρ_r at the contact point (per ε, κ_ip, κ_op) and c_p = ρ_b − y_α ρ_e [m²]."""
    sec, geo = ring.section, Geometry.of(ring)
    rho = poisson_radial_motion(sec, ring.material.nu, geo.outer - sec.y_alpha,
                                geo.z_contact - sec.z_alpha)
    return rho, float(rho[1] - sec.y_alpha * rho[0])


def _gap_with_face(self, bore):
    """The initial gap less the face's free-state motion −ρ_r · e* = −c_p κ*."""
    s = self.mult.quad_s
    if self.mult.tips:
        s = np.r_[0.0, s, self.ref.model.ring.length]
    g = PLAIN_GAP(self, bore)
    if self.ref.closed:
        return g
    ring = self.ring
    kf = ring.free_shape.kappa(s) if ring.free_shape is not None else 1.0 / ring.radius
    return g + face_coefficients(self.ref.model.ring)[1] * (1.0 / self.ref.radius - kf)


def face_statics(on: bool) -> None:
    """Swap the face's Poisson motion into the statics (``on``) or back."""
    op = ((lambda ref, s, poisson=True: PLAIN_OPERATOR(ref, s, poisson=True)) if on
          else PLAIN_OPERATOR)
    mortar.contact_operator = result.contact_operator = op
    Installation.initial_gap = _gap_with_face if on else PLAIN_GAP


def solid() -> None:
    from ringsuite.solid.loads import eigenstrain_load
    from ringsuite.solid.mesh import build_mesh, mesh_level
    from ringsuite.solid.model import assemble_upper
    from ringsuite.solid.modes import centroid_line
    from ringsuite.solid.statics import solve_static

    ring = Ring.from_section(Section.rectangle(A, H), R0, 0.0, material=MAT)
    rho, _ = face_coefficients(ring)
    for level in (1, 2, 3):
        mesh = build_mesh(ring, mesh_level(level), "closed")
        K, Ms = assemble_upper(mesh, MAT)
        f, _ = eigenstrain_load(mesh, MAT, lambda s, eta, zeta: -eta * 1.0 / (1 + eta / R0))
        u = solve_static(mesh, K, Ms, f).displacement
        mean = centroid_line(mesh, u.reshape(1, -1, 3)).u[0].mean()
        X, uu = mesh.nodes, u.reshape(-1, 3)
        r = np.hypot(X[:, 0], X[:, 1])
        on_face = np.isclose(r, R0 + A / 2, atol=1e-9)
        zs = np.unique(np.round(X[on_face, 2], 12))
        mid = on_face & np.isclose(X[:, 2], zs[np.argmin(np.abs(zs - zs.mean()))], atol=1e-12)
        ur = (uu[:, 0] * X[:, 0] + uu[:, 1] * X[:, 1]) / r
        print(f"solid rung {level} ({mesh.n_dof} DOF): face - section mean "
              f"{ur[mid].mean() - mean:.4e} m per 1/m; beam -rho_b = {-rho[1]:.4e}")


def _ring(shape: str) -> Ring:
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3, radius_is="outer")
    return ring.with_free_shape("uniform", 0.3e-3, D) if shape == "uniform" else ring


def statics() -> None:
    for shape in ("uniform", "circle"):
        for shear in (False, True):
            for k in (None, liner_stiffness(D)):
                for el, iv in ((96, 120), (192, 240)):
                    row = []
                    for on in (False, True):
                        face_statics(on)
                        inst = Installation(_ring(shape), D, shear=shear, elements=el,
                                            intervals=iv)
                        st = inst.solve(Bore(D, contact_stiffness=k), second_order=False)
                        bulk = np.abs(np.degrees(st.angle - math.pi)) < 170.0
                        row.append(f"q {st.line_load.min():.1f}..{st.line_load.max():.1f} "
                                   f"(beyond 10 deg of the tips {st.line_load[bulk].min():.2f}.."
                                   f"{st.line_load[bulk].max():.2f}), tips "
                                   f"{st.tip_forces[0]:.4f} N, gap {st.largest_gap * 1e6:.3f} um")
                    face_statics(False)
                    liner = "rigid" if k is None else f"{k:.3g}"
                    print(f"{shape}, shear {shear}, {liner}, {el}/{iv}: line {row[0]} | face "
                          f"{row[1]}")


def corrected_design(sec, des) -> tuple[Ring, float]:
    """The design's free shape with the thin-ring Poisson correction (module docstring)."""
    probe = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    _, cp = face_coefficients(probe)
    a, b = des.theta_tip, 2 * math.pi - des.theta_tip
    th = series.nodes(a, b, 200)
    M = series.evaluate(des.moment_coefficients, a, b, th)
    q = series.evaluate(des.q_coefficients, a, b, th)
    EI = MAT.E * DesignSection.from_section(sec).Izz
    kf = 1 / des.radius - M / EI - cp * q * (1.0 + D / (2 * des.radius)) / EI
    shape = FreeShape.from_curvature(kf, des.free_shape.length, "design, Poisson-corrected")
    return Ring.from_section(sec, None, None, free_shape=shape, material=MAT), cp


def design() -> None:
    base = Section.rectangle(A, H)
    cases = [(library_section("paper_table3"), 8.5, "paper_table3", 120),
             *((Section.from_points(base.outer * sc, name=f"rectangle x {sc:g}"),
                12.0 * sc**4, f"rectangle x {sc:g}", 240) for sc in (1 / 16, 1 / 64))]
    face_statics(True)
    for sec, ft, label, iv in cases:
        for pattern in (UNIFORM, parse_pattern("fourier:c2=-0.336")):
            des = design_free_shape(D, 0.3e-3, pattern, DesignSection.from_section(sec),
                                    MAT.E, ft=ft)
            plain = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
            fixed, cp = corrected_design(sec, des)
            out = []
            for ring in (plain, fixed):
                st = Installation(ring, D, shear=False, intervals=iv).solve(
                    Bore(D), second_order=False)
                qd = series.evaluate(des.q_coefficients, des.theta_tip,
                                     2 * math.pi - des.theta_tip, st.angle)
                err = np.abs(st.line_load / qd - 1)
                j = int(np.argmax(err))
                out.append(f"{err.max():.3e} at {math.degrees(st.angle[j]):.2f} deg")
            print(f"{label}, {pattern.name}, c_p {cp:.3e} m^2: max |q/q_design - 1| plain "
                  f"{out[0]}, corrected {out[1]}")
    face_statics(False)


def check() -> None:
    from ringsuite.bore.solid_check import solid_check
    from ringsuite.solid.mesh import mesh_level

    for name in ("internal_bevel", "internal_step"):
        sec = library_section(name)
        des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E,
                                ft=12.0)
        plain = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
        fixed = corrected_design(sec, des)[0]
        for on, ring, label in ((False, plain, "line statics"), (True, plain, "face statics"),
                                (True, fixed, "face statics, corrected design")):
            face_statics(on)
            for sh, c in solid_check(ring, D, mesh_level(2)).items():
                dev = c.face_deviation
                print(f"{name} rung 2, shear {sh}, {label}: face max "
                      f"{np.abs(dev).max() * 1e6:.3f} um ({c.face_error:.3e} m), mean "
                      f"{dev.mean() * 1e6:+.3f} um, twist error {c.twist_error:.2e}")
        face_statics(False)


if __name__ == "__main__":
    parts = sys.argv[1].split(",") if len(sys.argv) > 1 else ["solid", "statics", "design",
                                                              "check"]
    for part in parts:
        {"solid": solid, "statics": statics, "design": design, "check": check}[part]()
