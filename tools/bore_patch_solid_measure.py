"""Measure the beam's ``liner="patch"`` against the 3D solid whose liner springs cover only
the crown's penetrated patch (docs/bore.md, "The crowned face rolls: the liner's patch").

    OPENBLAS_NUM_THREADS=1 python tools/bore_patch_solid_measure.py [rungs [groove]]

(rungs default 1,2,3; groove [N/m²] default 1e10, 0: none, the beam's mean plane held.)
paper_table3 (45.1 mm outer, 12 mm gap, the free shape pressing uniformly on the 89 mm bore,
pre-stress on, G = E/2(1+ν)). The liner: a Winkler modulus k_a = k/h_f (k the cast-iron
estimate, 8.42e9 N/m², h_f the face's height) on the crown: at the mean line load q the
patch is |z − z_c| < b = √(2ρδ), q = (4/3) k_a δ b. The solid (not in the package: the
liner's points replaced here) carries springs k_a dz on the exact patch (Gauss points on
the sub-intervals of the face's mesh edges inside it, whatever the mesh) and the load
spread over it (weights dz / 2b); the springs' line stiffness is then 2 k_a b, which the
beam's installation and liner take too (both models on the same radial liner). The beam:
``liner`` central, point and patch, each solid mode paired by MAC (with the patch's).
Without the groove the solid holds its mean plane as the beam (its path of the contact
line, ``contact="line"``: the patch's springs hold the tilts too weakly to be elastic modes
the eigensolver separates from the rigid ones).
"""

import sys
import time

import numpy as np
import scipy.sparse as sp

from ringsuite.analysis.beam_vs_solid import compare_in_bore
from ringsuite.bore import solid_modes
from ringsuite.bore.bore import Bore
from ringsuite.bore.face import crown_patch, face_profile
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.bore.reference import Geometry
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.solid.elements import lagrange_line
from ringsuite.solid.loads import _cell_edges
from ringsuite.solid.mesh import mesh_level

D = 0.089
GAUSS = 8


def face_edges(mesh, drop: float) -> np.ndarray:
    """The section's boundary edges (node indices, ordered) on the running face: both ends
    within 1.05 × the face's drop of its outermost radius."""
    edges, _ = _cell_edges(mesh.section_cell_type)
    cand = mesh.section_cells[:, edges].reshape(-1, edges.shape[1])
    key = np.sort(cand[:, [0, -1]], axis=1)
    _, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = cand[count[inv.ravel()] == 1]
    y = mesh.section_points[:, 0]
    on = np.all(y[boundary[:, [0, -1]]] >= y.max() - 1.05 * drop, axis=1)
    return boundary[on]


def patch_line(mesh, z_c: float, b: float, drop: float):
    """The solid's liner points on |z − z_c| < b, weights dz / 2b (summing to 1)."""
    _, ref = _cell_edges(mesh.section_cell_type)
    g, gw = np.polynomial.legendre.leggauss(GAUSS)
    pts = mesh.section_points
    rows, cols, vals, weights = [], [], [], []
    for e in face_edges(mesh, drop):
        z0, z1 = pts[e[0], 1], pts[e[-1], 1]
        lo, hi = max(min(z0, z1), z_c - b), min(max(z0, z1), z_c + b)
        if hi <= lo:
            continue
        z = 0.5 * (lo + hi) + 0.5 * (hi - lo) * g
        xi = 2.0 * (z - z0) / (z1 - z0) - 1.0
        lx, _ = lagrange_line(xi, ref)
        for i in range(GAUSS):
            r = len(weights)
            rows += [r] * ref.size
            cols += list(e)
            vals += list(lx[i])
            weights.append(0.5 * (hi - lo) * gw[i] / (2 * b))
    interp = sp.csr_matrix((vals, (rows, cols)), shape=(len(weights), len(pts)))
    w = np.array(weights)
    assert abs(w.sum() - 1.0) < 1e-9, w.sum()
    return solid_modes.SectionLine(interp, w, interp @ pts[:, 0])


def main(rungs: list[int], groove: float) -> None:
    m = Material()
    mat = Material(E=m.E, G=m.G_isotropic, rho=m.rho, nu=m.nu)
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                             radius_is="outer", material=mat).with_free_shape("uniform",
                                                                              0.3e-3, D)
    prof = face_profile(ring)
    k = liner_stiffness(D)
    k_a = k / prof.height
    probe = compare_probe(ring, k)
    delta, b = crown_patch(probe, k_a, prof.crown_radius)
    k_patch = 2 * k_a * b
    z_c = Geometry.of(ring).z_contact
    drop = float(prof.gap.max())
    print(f"rho {prof.crown_radius * 1e3:.3f} mm, mean q {probe:.1f} N/m, k_a {k_a:.3g} N/m^3"
          f": delta {delta * 1e9:.1f} nm, b {b * 1e6:.1f} um, the patch's line stiffness "
          f"2 k_a b = {k_patch:.3g} N/m^2; groove {groove:g} N/m^2")
    bore = Bore(D, contact_stiffness=k_patch)
    original = solid_modes.contact_points
    solid_modes.contact_points = lambda mesh, contact: patch_line(mesh, z_c, b, drop)
    try:
        for lvl in rungs:
            t = time.process_time()
            cmp = compare_in_bore(ring, bore, 8, spec=mesh_level(lvl),
                                  groove_stiffness=groove, liner="patch",
                                  contact="face" if groove > 0 else "line")
            cpu = time.process_time() - t
            inst, state, pairs = cmp.installation, cmp.installed, cmp.pairs
            print(f"rung {lvl}: {pairs.solid.n_dof} DOF, {cpu:.1f} s CPU; solid "
                  f"{np.round(pairs.solid_hz, 2)} Hz")
            for liner in ("central", "point", "patch"):
                beam = in_bore_modes(inst, state, 8, groove_stiffness=groove, liner=liner)
                f = beam.frequencies_hz
                print(f"  beam {liner:>7}: {np.round(f, 2)} Hz; solid/beam - 1 "
                      f"{np.round(100 * (pairs.solid_hz / f - 1), 2)} % (MAC >= "
                      f"{pairs.mac.min():.4f}, kinds {''.join(k[0] for k in beam.kinds)})")
    finally:
        solid_modes.contact_points = original


def compare_probe(ring, k: float) -> float:
    """The mean line load [N/m] of the ring installed on the liner ``k``."""
    from ringsuite.bore.install import Installation

    state = Installation(ring, D).solve(Bore(D, contact_stiffness=k))
    q = np.asarray(state.line_load)
    return float(q[q > 0].mean())


if __name__ == "__main__":
    main([int(x) for x in (sys.argv[1] if len(sys.argv) > 1 else "1,2,3").split(",")],
         float(sys.argv[2]) if len(sys.argv) > 2 else 1e10)
