"""Beam versus converged solid on asymmetric ring sections (docs/asymmetric_sections.md).

    python docs/asymmetric_sections_measure.py --solids   # solve and cache the solids
    python docs/asymmetric_sections_measure.py            # the table (solves what is missing)

The solid is ringsuite's hex27 model (``ringsuite.solid.model.assemble``, the
centroid-line reduction of ``ringsuite.solid.modes``) on structured, graded Q2
section meshes built here from bilinear blocks (the shipped presets mesh
non-rectangular sections with uniform triangles). Each reference frequency is
the finest section mesh at 50 arc elements plus a section Richardson
correction (h⁴) and an arc correction (extrapolated with the observed ratio),
see :func:`estimate`. The beam uses G = E/2(1+ν) like the solid. Cache:
``$RINGSUITE_MEASURE_CACHE`` (default /tmp/ringsuite_measure).
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import sample_shapes, solve_modes
from ringsuite.materials import Material
from ringsuite.modal.mac import mac
from ringsuite.modal.solve import first_bending_omega2, solve_eigenproblem
from ringsuite.ring import BeamSection, Ring
from ringsuite.section import Section, section_properties
from ringsuite.solid.elements import section_cell
from ringsuite.solid.mesh import SolidMesh
from ringsuite.solid.model import assemble
from ringsuite.solid.modes import centroid_line

CACHE = Path(os.environ.get("RINGSUITE_MEASURE_CACHE", "/tmp/ringsuite_measure"))
R_C, GAP = 42.878e-3, 11.92e-3
A_RAD, H_AX = 3.244, 1.067  # mm
MAT = Material()
BEAM_MAT = Material(G=MAT.G_isotropic)


def rotated_rectangle(deg: float) -> list:
    t = math.radians(deg)
    c = np.array([A_RAD / 2, H_AX / 2])
    q = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    return [tuple(c + q @ (np.array(p) - c))
            for p in [(0, 0), (A_RAD, 0), (A_RAD, H_AX), (0, H_AX)]]


def outlines() -> dict:
    """The measured sections, (y, z) in mm."""
    a, h, drop = A_RAD, H_AX, A_RAD * math.tan(math.radians(3.0))
    return {
        "rect": [(0, 0), (a, 0), (a, h), (0, h)],
        "chamfer": [(0, 0), (a, 0), (a, h), (0.5, h), (0, h - 0.5)],
        "trapezoid": [(0, drop), (a, 0), (a, 1.5), (0, 1.5 - drop)],
        "L": [(0, 0.8), (a - 0.5, 0.8), (a - 0.5, 0), (a, 0), (a, 1.8), (0, 1.8)],
        "rot15": rotated_rectangle(15.0),
        "rot30": rotated_rectangle(30.0),
        # shipped library shapes (ringsuite/section/library, tools/make_sections.py)
        "taper_face": [(0, 0), (a, 0), (a - 0.05, h), (0, h)],
        "internal_bevel": [(0, 0), (a, 0), (a, h), (0.6, h), (0, h - 0.35)],
        "internal_step": [(0, 0), (a, 0), (a, h), (0.7, h), (0.7, h - 0.4), (0, h - 0.4)],
    }


# ------------------------------------------------------------------ structured Q2 meshes
def graded(n: int, ratio: float = 1.0, toward: str = "none") -> np.ndarray:
    """n intervals on [0, 1], geometric sizes with largest/smallest = ratio."""
    if toward == "none" or ratio == 1.0:
        return np.linspace(0, 1, n + 1)
    d = (ratio ** (1.0 / max(n - 1, 1))) ** np.arange(n)
    x = np.r_[0, np.cumsum(d if toward == "lo" else d[::-1])]
    return x / x[-1]


def block(corners, xi: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """Q2 node grid of a bilinear block (corners p00, p10, p11, p01) [same units]."""
    p00, p10, p11, p01 = (np.asarray(c, float) for c in corners)

    def mids(t):
        out = np.empty(2 * len(t) - 1)
        out[::2], out[1::2] = t, 0.5 * (t[1:] + t[:-1])
        return out

    X, E = np.meshgrid(mids(xi), mids(eta), indexing="xy")
    return (((1 - X) * (1 - E))[..., None] * p00 + (X * (1 - E))[..., None] * p10
            + (X * E)[..., None] * p11 + ((1 - X) * E)[..., None] * p01)


def merge(blocks) -> tuple[np.ndarray, np.ndarray]:
    pts, cells, base = [], [], 0
    for P in blocks:
        nz2, ny2 = P.shape[:2]
        ci, cj = np.meshgrid(np.arange((ny2 - 1) // 2), np.arange((nz2 - 1) // 2),
                             indexing="xy")
        b = (2 * cj * ny2 + 2 * ci).ravel()
        local = np.array([j * ny2 + i for j in range(3) for i in range(3)])
        cells.append(base + b[:, None] + local[None, :])
        pts.append(P.reshape(-1, 2))
        base += len(pts[-1])
    pts, cells = np.vstack(pts), np.vstack(cells)
    _, first, inv = np.unique(np.round(pts / 1e-12).astype(np.int64), axis=0,
                              return_index=True, return_inverse=True)
    return pts[first], inv.ravel()[cells]


def section_mesh(name: str, level: float, grade: float = 4.0) -> tuple[np.ndarray, ...]:
    """Q2 section mesh [m]; ``level`` elements across the thinnest wall."""
    a, h, n = A_RAD, H_AX, math.ceil(level - 1e-9)

    def nn(length, t):
        return max(1, math.ceil(level * length / t - 1e-9))

    if name.startswith("rot"):
        blocks = [block(rotated_rectangle(float(name[3:])), graded(nn(a, h)), graded(n))]
    elif name == "rect":
        blocks = [block([(0, 0), (a, 0), (a, h), (0, h)], graded(nn(a, h)), graded(n))]
    elif name == "trapezoid":
        drop = a * math.tan(math.radians(3.0))
        blocks = [block([(0, drop), (a, 0), (a, 1.5), (0, 1.5 - drop)],
                        graded(nn(a, 1.5 - 2 * drop)), graded(n))]
    elif name == "chamfer":
        eta = graded(n)
        blocks = [block([(0.5, 0), (a, 0), (a, h), (0.5, h)], graded(nn(a - 0.5, h)), eta),
                  block([(0, 0), (0.5, 0), (0.5, h), (0, h - 0.5)], graded(nn(0.5, h)), eta)]
    elif name == "taper_face":
        blocks = [block([(0, 0), (a, 0), (a - 0.05, h), (0, h)], graded(nn(a, h)), graded(n))]
    elif name == "internal_bevel":
        eta = graded(n)
        blocks = [block([(0.6, 0), (a, 0), (a, h), (0.6, h)], graded(nn(a - 0.6, h)), eta),
                  block([(0, 0), (0.6, 0), (0.6, h), (0, h - 0.35)], graded(nn(0.6, h)), eta)]
    elif name == "internal_step":
        yc, zc, t = 0.7, h - 0.4, 0.4
        y1, y2 = graded(nn(yc, t), grade, "hi"), graded(nn(a - yc, t), grade, "lo")
        z1, z2 = graded(nn(zc, t), grade, "hi"), graded(n, grade, "lo")
        blocks = [block([(0, 0), (yc, 0), (yc, zc), (0, zc)], y1, z1),
                  block([(yc, 0), (a, 0), (a, zc), (yc, zc)], y2, z1),
                  block([(yc, zc), (a, zc), (a, h), (yc, h)], y2, z2)]
    elif name == "L":
        yc, zc, t = a - 0.5, 0.8, 0.5
        y1, y2 = graded(nn(yc, t), grade, "hi"), graded(n, grade, "lo")
        z1, z2 = graded(nn(zc, t), grade, "hi"), graded(nn(1.0, t), grade, "lo")
        blocks = [block([(0, zc), (yc, zc), (yc, 1.8), (0, 1.8)], y1, z2),
                  block([(yc, zc), (a, zc), (a, 1.8), (yc, 1.8)], y2, z2),
                  block([(yc, 0), (a, 0), (a, zc), (yc, zc)], y2, z1)]
    else:
        raise KeyError(name)
    return merge([b * 1e-3 for b in blocks])


def sweep(pts: np.ndarray, cells: np.ndarray, radius: float, gap: float, n_arc: int
          ) -> SolidMesh:
    """Sweep a Q2 section mesh around the axis (as ringsuite.solid.mesh.sweep_mesh)."""
    c = section_cell("quad9")
    xe = pts[cells]
    det = np.linalg.det(np.einsum("cad,qae->cqde", xe, c.dN))
    if det.min() <= 0:
        raise ValueError("inverted section cell")
    w = det * c.weights[None, :]
    cen = (w[..., None] * np.einsum("qa,cad->cqd", c.N, xe)).sum(axis=(0, 1)) / w.sum()
    loc = pts - cen
    theta_max = 2 * math.pi - gap / radius
    n_st, m = 2 * n_arc + 1, len(loc)
    theta = np.arange(n_st) * theta_max / (2 * n_arc)
    r = radius + loc[:, 0]
    nodes = np.stack([np.cos(theta)[:, None] * r, np.sin(theta)[:, None] * r,
                      np.broadcast_to(loc[:, 1], (n_st, m))], axis=-1)
    station = np.repeat(np.arange(n_st), m)
    layers = 2 * np.arange(n_arc)[:, None] + np.arange(3)[None, :]
    elements = (layers[:, None, :, None] * m + cells[None, :, None, :]).reshape(-1, 27)
    return SolidMesh(nodes=nodes.reshape(-1, 3), elements=elements.astype(np.int64),
                     element_type="hex27", arc=radius * theta[station], theta=theta,
                     station=station, end_faces=(np.arange(m), (n_st - 1) * m + np.arange(m)),
                     section_points=loc, section_cells=cells, radius=float(radius),
                     gap=float(gap), arc_angle=theta_max, n_arc=n_arc)


def solid(name: str, bc: str, level: float, n_arc: int, radius: float = R_C,
          n_modes: int = 10) -> dict:
    """Cached solid modes: frequencies and centroid-line shapes."""
    CACHE.mkdir(parents=True, exist_ok=True)
    f = CACHE / f"{name}_{bc}_{level:g}_{n_arc}_{radius * 1e3:g}.npz"
    if f.exists():
        d = np.load(f)
        return {k: d[k] for k in d.files}
    t0 = time.perf_counter()
    grade = 4.0 if name in ("L", "internal_step") else 1.0
    m = sweep(*section_mesh(name, level, grade), radius, GAP, n_arc)
    K, M = assemble(m, MAT)
    fixed = np.zeros(m.n_nodes, bool)
    if bc == "clamped-free":
        fixed[m.end_faces[0]] = True
    free = np.flatnonzero(~np.repeat(fixed, 3))
    Kf, Mf = K[free][:, free].tocsc(), M[free][:, free].tocsc()
    n_r = 6 if bc == "free-free" else 0
    length = radius * m.arc_angle
    area_est = float(np.ptp(m.section_points, axis=0).prod())
    thin = float(np.ptp(m.section_points, axis=0).min())
    w2 = first_bending_omega2(MAT.E, MAT.rho, area_est, area_est * thin**2 / 12.0, length, bc)
    eig = solve_eigenproblem(Kf, Mf, n_modes=n_modes, rigid_modes=n_r, shift_scale=w2)
    shapes = np.zeros((eig.frequencies_hz.size, m.n_dof))
    shapes[:, free] = eig.shapes
    el = shapes.reshape(-1, m.n_nodes, 3)
    cl = centroid_line(m, el)
    out = dict(f=eig.frequencies_hz, s=cl.s, u=cl.u, v=cl.v, w=cl.w, phi=cl.phi,
               rg=math.sqrt(cl.polar_moment / cl.area), ndof=len(free),
               time=time.perf_counter() - t0)
    np.savez(f, **out)
    print(f"solid {f.stem}: {len(free)} DOF, {out['time']:.0f} s", file=sys.stderr)
    return out


# ------------------------------------------------------------------ estimates and table
#: name: (section levels coarse/fine at 50 arc elements, arc level, arc sizes, radius)
PLAN = {
    "rect": ((2, 3), 2, (50, 100, 200), R_C),
    "chamfer": ((2, 3), 2, (50, 100, 200), R_C),
    "trapezoid": ((2, 3), 2, (50, 100, 200), R_C),
    "L": ((1.5, 2), 1, (50, 100, 200, 400), R_C),
    "rot15": ((2, 3), 2, (50, 200), R_C),
    "rot30": ((2, 3), 2, (50, 200), R_C),
    "rect25": ((2, 3), 2, (50, 200), 25e-3),
    "taper_face": ((2, 3), 2, (50, 100, 200), R_C),
    "internal_bevel": ((2, 3), 2, (50, 100, 200), R_C),
    "internal_step": ((1, 1.5), 1, (50, 100, 200), R_C),
}


def _shapes(d: dict, stride: int = 1) -> np.ndarray:
    return np.stack([d["u"][:, ::stride], d["v"][:, ::stride], d["w"][:, ::stride],
                     float(d["rg"]) * d["phi"][:, ::stride]], axis=1)


def _matched(ref: dict, other: dict, stride: int) -> np.ndarray:
    return np.asarray(other["f"])[mac(_shapes(ref), _shapes(other, stride)).argmax(axis=1)]


def estimate(name: str, bc: str) -> tuple[dict, np.ndarray, np.ndarray]:
    """Finest solid, its extrapolated frequencies and their estimated error [Hz]."""
    (l0, l1), la, ns, radius = PLAN[name]
    geo = "rect" if name == "rect25" else name
    ref = solid(geo, bc, l1, 50, radius)
    f1 = np.asarray(ref["f"])
    f0 = _matched(ref, solid(geo, bc, l0, 50, radius), 1)
    sec_corr = (f1 - f0) / ((l1 / l0) ** 4 - 1)
    arc = [_matched(ref, solid(geo, bc, la, n, radius), n // 50) for n in ns]
    if len(arc) >= 3:
        d1, d2 = arc[-3] - arc[-2], arc[-2] - arc[-1]
        ratio = np.clip(np.abs(d1 / np.where(d2 == 0, 1e-30, d2)), 2**1.5, 16.0)
        arc_inf, arc_err = arc[-1] + d2 / (ratio - 1), np.abs(d2 / (ratio - 1))
    else:
        arc_inf, arc_err = arc[-1], np.abs(arc[-1] - arc[0]) / 15
    return ref, f1 + sec_corr + (arc_inf - arc[0]), np.abs(sec_corr) + arc_err


def beam_ring(name: str) -> Ring:
    geo = "rect" if name == "rect25" else name
    props = section_properties(Section.from_points(outlines()[geo], units="mm"), rtol=1e-6)
    return Ring(BeamSection.from_properties(props), BEAM_MAT, PLAN[name][3], GAP)


def compare(name: str, bc: str, **build_kw) -> tuple[np.ndarray, ...]:
    """Beam / solid − 1 of the first six beam modes (MAC-paired), kinds, MAC, solid error."""
    ref, f_star, err = estimate(name, bc)
    ring = beam_ring(name)
    beam = solve_modes(build_model(ring, bc, **build_kw), 6)
    q = sample_shapes(beam, ref["s"])
    sec = ring.section
    b = q.copy()
    b[:, 0] = q[:, 0] - sec.z_alpha * q[:, 3]
    b[:, 2] = q[:, 2] + sec.y_alpha * q[:, 3]
    b[:, 3] *= float(ref["rg"])
    M = mac(b, _shapes(ref))
    best = M.argmax(axis=1)
    return (beam.frequencies_hz / f_star[best] - 1, np.array(beam.kinds),
            M[np.arange(6), best], err[best] / f_star[best])


def main(argv: list[str]) -> int:
    if "--solids" in argv:
        for name in PLAN:
            for bc in ("free-free", "clamped-free"):
                estimate(name, bc)
    kw = json.loads(os.environ.get("BUILD_KW", "{}"))
    print("| section | bc | worst beam/solid − 1 | mode | kind | min MAC | solid ± |")
    print("|---|---|---|---|---|---|---|")
    for name in PLAN:
        for bc in ("free-free", "clamped-free"):
            d, kinds, macs, err = compare(name, bc, **kw)
            i = int(np.argmax(np.abs(d)))
            print(f"| {name} | {bc} | {100 * d[i]:+.3f} % | {i + 1} | {kinds[i]} | "
                  f"{macs.min():.4f} | {100 * err.max():.3f} % |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
