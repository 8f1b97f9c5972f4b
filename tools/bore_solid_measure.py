"""Numbers of docs/bore.md, "The 3D solid check": the beam's installed load on the 3D solid.

    OPENBLAS_NUM_THREADS=1 nice python tools/bore_solid_measure.py [--levels 1,2,3]

For the internal bevel and the internal step (uniform pattern, Ft = 12 N, closed gap
0.3 mm, 89 mm bore), the beam without and with shear deformation: the loaded solid's
running face against the bore (max |r − D/2| at the face's axial middle after the fitted
translation, over the free gap m; and without the fit), the twist at the back, the largest
twist difference (less a rigid tilt) over the largest twist, per mesh rung; the sections
scaled down (--thin: the differences against e/R). Then (--free)
the same load on a solid linear about the *free* shape, whose running face misses the bore
by the rotations' second order; then (--prestress) the twist with the installed
prestress's initial-stress stiffness against the beam's (docs/bore.md, "The second-order
twist").
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.interpolate import CubicSpline

from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.solid_check import face_positions, solid_check
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, library_section
from ringsuite.solid.loads import running_face_load
from ringsuite.solid.mesh import build_mesh, mesh_level
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.statics import solve_static

D, MAT, SECTIONS = 89e-3, Material(), ("internal_bevel", "internal_step")


def designed_ring(name: str) -> Ring:
    sec = library_section(name)
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E, ft=12.0)
    return Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)


def arcmin(x: float) -> float:
    return math.degrees(x) * 60.0


def table(levels: list[int]) -> None:
    print("| section | rung | DOF | beam | face / m | face / m, no fit | twist at back, solid "
          "(beam) [arcmin] | twist range, solid [arcmin] | max Δφ / max |φ| (no tilt fit) "
          "| wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in SECTIONS:
        ring = designed_ring(name)
        for level in levels:
            t0 = time.perf_counter()
            out = solid_check(ring, D, mesh_level(level))
            dt = time.perf_counter() - t0
            for sh, c in out.items():
                s, b = c.at_back()
                print(f"| {name} | {level} | {c.n_dof} | {'shear' if sh else 'no shear'} | "
                      f"{c.face_error:.3e} | {np.abs(c.face_deviation_raw).max() / c.free_gap:.3e}"
                      f" | {arcmin(s):.3f} ({arcmin(b):.3f}) | {arcmin(c.twist_solid.min()):.2f}"
                      f" … {arcmin(c.twist_solid.max()):.2f} | {c.twist_error:.2e} "
                      f"({c.twist_error_raw:.2e}) | {dt:.1f} |")
        c = out[False]
        print(f"|  | free gap m = {c.free_gap * 1e3:.4f} mm, closed gap s1 = "
              f"{c.closed_gap * 1e3:.4f} mm |")


def thin_limit(name: str, level: int) -> None:
    """The section scaled by 1, 1/2, 1/4 (Ft by the fourth power: the free shapes open
    alike): how the face and twist differences fall with e/R."""
    base = library_section(name)
    for s in (1.0, 0.5, 0.25):
        sec = Section.from_points(base.outer * s, name=f"{name} x{s:g}")
        des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E,
                                ft=12.0 * s**4)
        ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
        for sh, c in solid_check(ring, D, mesh_level(level)).items():
            print(f"{name} x{s:g} rung {level} {'shear' if sh else 'no shear'}: face "
                  f"{c.face_error:.2e} of m ({np.abs(c.face_deviation).max() * 1e6:.3f} um, "
                  f"m = {c.free_gap * 1e3:.3f} mm), twist {c.twist_error:.2e}")


def linear_about_free(name: str, level: int) -> None:
    """The beam's (no shear) load on the solid meshed along the free shape, linear: the
    face's distance from the bore circle best fitted to it (centre free, radius D/2)."""
    ring = designed_ring(name)
    inst = Installation(ring, D, shear=False)
    res = inst.solve(Bore(D))
    R, e = inst.ref.radius, inst.ref.geometry.outer
    q = CubicSpline(R * (res.angle - inst.ref.theta_tip), res.line_load)
    kf = ring.free_shape.kappa
    mesh = build_mesh(ring, mesh_level(level), "free-free")
    K, Ms = assemble_upper(mesh, MAT)
    # the same force per unit centroid arc: q (D/2)/R, over the free face's length (1 + e κ_f)
    f = running_face_load(mesh, lambda s: q(s) * (0.5 * D / R) / (1.0 + e * kf(s)),
                          res.tip_forces)
    u = solve_static(mesh, K, Ms, f).displacement
    m = ring.free_shape.gap(e)
    for scale, label in ((0.0, "free"), (1.0, "loaded, linear about the free shape")):
        p = face_positions(mesh, scale * u, inst.ref.geometry.z_contact)[:, :2]
        c = p.mean(axis=0)
        for _ in range(30):                     # Gauss–Newton: the bore's centre
            d = p - c
            r = np.hypot(d[:, 0], d[:, 1])
            c = c - np.linalg.lstsq(-d / r[:, None], r - 0.5 * D, rcond=None)[0]
        dev = np.hypot(*(p - c).T) - 0.5 * D
        print(f"{name} rung {level} ({mesh.n_dof} DOF), {label}: max |r - D/2| = "
              f"{np.abs(dev).max() * 1e6:.1f} um = {np.abs(dev).max() / m:.4f} m, "
              f"min {dev.min() * 1e6:.1f} um")


def prestressed_twist(name: str, level: int) -> None:
    """The twist with the installed prestress, solid against beam under the same problem
    (the linear installed loads held fixed, K + K_σ, the rigid motions held exactly:
    :func:`ringsuite.bore.solid_check.prestressed_check`), and the beam's installed
    second-order twist (in contact)."""
    from ringsuite.bore.solid_check import prestressed_check

    c = prestressed_check(designed_ring(name), D, mesh_level(level))
    j = int(np.argmin(np.abs(c.station_angle - math.pi)))
    solid, beam = c.back_factors()
    print(f"{name} rung {level} ({c.n_dof} DOF): largest |sigma0| {c.peak_stress / 1e6:.0f} "
          f"MPa; back twist linear {arcmin(c.linear_solid[j]):.2f} (beam "
          f"{arcmin(c.linear_beam[j]):.2f}), prestressed {arcmin(c.twist_solid[j]):.2f} (beam "
          f"{arcmin(c.twist_beam[j]):.2f}) arcmin: x{solid:.3f} (beam x{beam:.3f}); max "
          f"|dphi| / max |phi| {c.twist_error:.2e}; the beam installed "
          f"{arcmin(c.installed[j]):.2f} arcmin")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", default="1,2,3")
    ap.add_argument("--free", default="1,2", help="rungs of the linear-about-free solid")
    ap.add_argument("--prestress", default="1,2", help="rungs of the prestressed twist")
    ap.add_argument("--thin", type=int, default=2, help="rung of the scaled sections (0: skip)")
    a = ap.parse_args()
    table([int(x) for x in a.levels.split(",")])
    if a.thin:
        for name in SECTIONS:
            thin_limit(name, a.thin)
    for name in SECTIONS:
        for level in (int(x) for x in a.free.split(",") if x):
            linear_about_free(name, level)
    for name in SECTIONS:
        for level in (int(x) for x in a.prestress.split(",") if x):
            prestressed_twist(name, level)


if __name__ == "__main__":
    main()
