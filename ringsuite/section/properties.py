"""Section properties of a ring cross-section: the public API.

    >>> from ringsuite.section import Section, section_properties
    >>> sec = Section.from_points([(0, 0), (3.244, 0), (3.244, 1.067), (0, 1.067)], units="mm")
    >>> props = section_properties(sec)          # J to rtol=1e-6 by default
    >>> props.to_dict()["J"]                     # doctest: +SKIP

Pipeline: :class:`Section` (validated SI polygon) →
:func:`~ringsuite.section.geometry.geometric_properties` (exact polygon
integrals) → graded quality mesh → P2 warping and shear functions
(:mod:`ringsuite.section.warping`) → :class:`SectionProperties`.

Accuracy control
----------------
J converges from above like N^{-2} in the number of P2 nodes N (h^4) on
meshes graded toward re-entrant corners. Each solve is paired with one on a
mesh √2 coarser, and the error of the fine value is estimated by Richardson's
rule, e ≈ (J_c − J_f) / ((N_f/N_c)² − 1). The mesh is refined until
e ≤ rtol · J; the fine J and e are reported.
"""

from __future__ import annotations

import json
import math
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

from ringsuite.errors import RingsuiteError, checked_call, read_text
from ringsuite.materials import PAPER_MATERIAL
from ringsuite.resources.eta import scaled_seconds
from ringsuite.section.geometry import geometric_properties, third_moments
from ringsuite.section.mesh import (
    graded_mesh,
    quadratic_mesh,
    thickness_scale,
)
from ringsuite.section.shape import Section
from ringsuite.section.warping import WarpingSolution, solve_warping

__all__ = ["PROPERTY_KEYS", "SectionProperties", "load_section_properties", "section_properties"]

#: keys every properties file carries (the interface later commands read)
PROPERTY_KEYS = (
    "area", "centroid", "Iyy", "Izz", "Iyz", "I11", "I22", "principal_angle",
    "J", "shear_centre", "y_alpha", "z_alpha", "Is",
)

# empirical constant of the a-priori estimate  rel. error(J) ≈ C (h / t)^4,  t = 2A/P
_C_APRIORI = 0.01


@dataclass(frozen=True)
class SectionProperties:
    """Section properties in SI units (ring frame: y radial, z axial).

    Attributes
    ----------
    area : float
        Cross-sectional area A [m²].
    centroid : tuple of float
        Centroid (y_c, z_c) [m].
    Iyy : float
        ∫ z² dA about the centroid [m⁴] (the paper's Jyy; axial bending).
    Izz : float
        ∫ y² dA about the centroid [m⁴] (the paper's Jzz; radial bending).
    Iyz : float
        ∫ y z dA about the centroid [m⁴].
    I11, I22 : float
        Principal second moments, I11 ≥ I22 [m⁴].
    principal_angle : float
        Angle from +y to the I11 axis, in (−π/2, π/2] [rad].
    J : float
        Saint-Venant torsion constant [m⁴] (the paper's Jp as a stiffness).
    shear_centre : tuple of float
        Elasticity-based shear centre (y_s, z_s) [m].
    y_alpha, z_alpha : float
        Shear centre minus centroid, in y and z [m].
    Is : float
        Polar second moment about the shear centre,
        Iyy + Izz + A (y_α² + z_α²) [m⁴].
    shear_centre_trefftz : tuple of float
        Trefftz shear centre (y, z) [m].
    J_error_estimate : float
        Estimated absolute error of J [m⁴] (Richardson, two meshes).
    shear_centre_error_estimate : tuple of float
        Bound on the discretisation error of the shear centre (y, z) [m]: its change
        between the two meshes of J's estimate (the coarser one √2 h), which bounds the
        finer mesh's error when that error at least halves from the coarser to it (P2,
        order ≥ 2 in h; docs/reproducibility.md).
    Gamma : float
        Warping constant about the shear centre, ∫ ω_S² dA [m⁶] (Vlasov's Γ,
        the E Γ φ'' term of non-uniform torsion).
    shear_area_y, shear_area_z : float
        Shear areas for shear along y (radial) and z (axial) [m²], from the
        energy of the elasticity shear-stress fields (Δs²/κ, see
        :mod:`ringsuite.section.warping`).
    shear_coupling : float
        Correlation κ_yz/√(κ_yy κ_zz) of the two shear-stress fields [-]
        (0 for sections symmetric about y or z).
    Iyyy, Iyyz, Iyzz, Izzz : float
        Third moments ∫y³, ∫y²z, ∫yz², ∫z³ dA about the centroid [m⁵] (the
        curved beam's first-order curvature corrections use them).
    dJ_dk : float
        First-order change of J with the ring curvature k = 1/R [m⁵]: a ring of
        centroid radius R has the torsion constant J + dJ_dk / R (the curved
        bar's Saint-Venant torsion, :mod:`ringsuite.section.warping`).
    nu : float
        Poisson's ratio used for the elasticity shear centre [-].
    mesh_nodes, mesh_elements : int
        Size of the finest P2 mesh.
    name : str
        Label of the section.
    """

    area: float
    centroid: tuple[float, float]
    Iyy: float
    Izz: float
    Iyz: float
    I11: float
    I22: float
    principal_angle: float
    J: float
    shear_centre: tuple[float, float]
    y_alpha: float
    z_alpha: float
    Is: float
    shear_centre_trefftz: tuple[float, float] = (math.nan, math.nan)
    J_error_estimate: float = math.nan
    shear_centre_error_estimate: tuple[float, float] = (math.nan, math.nan)
    Gamma: float = math.nan
    shear_area_y: float = math.nan
    shear_area_z: float = math.nan
    shear_coupling: float = 0.0
    Iyyy: float = math.nan
    Iyyz: float = math.nan
    Iyzz: float = math.nan
    Izzz: float = math.nan
    dJ_dk: float = math.nan
    nu: float = PAPER_MATERIAL.nu
    mesh_nodes: int = 0
    mesh_elements: int = 0
    name: str = ""

    def summary(self) -> str:
        """One screen of the main properties (mm, mm², mm⁴; angles in degrees)."""
        mm2, mm4 = 1e6, 1e12
        rows = [("area A", self.area * mm2, "mm^2"),
                ("centroid y, z", f"{self.centroid[0] * 1e3:.4f}, {self.centroid[1] * 1e3:.4f}",
                 "mm"),
                ("Iyy (axial bending)", self.Iyy * mm4, "mm^4"),
                ("Izz (radial bending)", self.Izz * mm4, "mm^4"), ("Iyz", self.Iyz * mm4, "mm^4"),
                ("principal angle", math.degrees(self.principal_angle), "deg"),
                ("torsion constant J", self.J * mm4, "mm^4"),
                ("shear centre - centroid", f"{self.y_alpha * 1e3:.4f}, {self.z_alpha * 1e3:.4f}",
                 "mm")]
        head = f"section {self.name!r}" if getattr(self, "name", "") else "section"
        return "\n".join([head] + [f"  {k:<24} {v:>14.6g} {u}" if not isinstance(v, str)
                                    else f"  {k:<24} {v:>14} {u}" for k, v, u in rows])

    def to_dict(self) -> dict:
        """JSON-ready dict: the :data:`PROPERTY_KEYS` plus the extra fields (SI)."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            out[f.name] = [float(x) for x in v] if isinstance(v, tuple) else v
        return out

    @classmethod
    def from_dict(cls, data: dict) -> SectionProperties:
        """Inverse of :meth:`to_dict`; only the :data:`PROPERTY_KEYS` are required.

        Raises
        ------
        RingsuiteError
            If a required key is missing or not a finite number.
        """
        missing = [k for k in PROPERTY_KEYS if k not in data]
        if missing:
            raise RingsuiteError(f"properties file lacks the keys {missing}")
        kw = {}
        names = {f.name for f in fields(cls)}
        for key, value in data.items():
            if key not in names:
                continue
            if key in ("centroid", "shear_centre", "shear_centre_trefftz",
                       "shear_centre_error_estimate"):
                arr = np.asarray(value, dtype=float)
                finite = key in ("shear_centre_trefftz", "shear_centre_error_estimate") or (
                    np.all(np.isfinite(arr)))
                if arr.shape != (2,) or not finite:
                    raise RingsuiteError(f"properties key {key!r} must be a pair of numbers")
                kw[key] = (float(arr[0]), float(arr[1]))
            elif key == "name":
                kw[key] = str(value)
            elif key in ("mesh_nodes", "mesh_elements"):
                kw[key] = int(value)
            else:
                v = float(value)
                if key in PROPERTY_KEYS and not math.isfinite(v):
                    raise RingsuiteError(f"properties key {key!r} must be finite, got {value!r}")
                kw[key] = v
        return cls(**kw)


def load_section_properties(path: str | Path) -> SectionProperties:
    """Read a properties JSON file (as written by ``ringsuite section --json``)."""
    try:
        data = json.loads(read_text(path, "properties file"))
    except json.JSONDecodeError as exc:
        raise RingsuiteError(f"{path}: not valid JSON ({exc})") from exc
    if not isinstance(data, dict):
        raise RingsuiteError(f"{path}: expected a JSON object")
    return SectionProperties.from_dict(data)


class _Meshes:
    """The J meshes solved so far, told to ``progress(msg)``: a line before each mesh's
    meshing and one before its solve, each with its estimated time from the meshes done
    (:func:`ringsuite.resources.eta.scaled_seconds`, time ∝ nodes^p; the mesh's nodes estimated
    from the last mesh's as 1/h²)."""

    def __init__(self, progress: Callable[[str], None] | None) -> None:
        self.progress = progress
        self.meshing: list[tuple[float, float]] = []   # (nodes, seconds)
        self.solving: list[tuple[float, float]] = []
        self.h: list[float] = []

    def say(self, msg: str, eta: float | None) -> None:
        if self.progress is not None:
            self.progress(msg + (f", ETA {eta:.0f} s (the meshes so far scaled as time ∝ "
                                 "nodes^p)" if eta is not None else "") + " ...")

    def solve(self, section: Section, geo, h: float, nu: float, grade: bool,
              why: str) -> WarpingSolution:
        i = len(self.solving) + 1
        guess = self.meshing[-1][0] * (self.h[-1] / h) ** 2 if self.h else None
        self.say(f"J mesh {i} ({why}, h = {h * 1e3:.3g} mm): meshing"
                 + (f" about {guess:,.0f} nodes" if guess else ""),
                 scaled_seconds(self.meshing, guess or 0, p_default=1.0))
        t0 = time.perf_counter()
        pts, tris = graded_mesh(section, h, grade=grade)
        nodes, elems = quadratic_mesh(pts, tris)
        t1 = time.perf_counter()
        self.meshing.append((len(nodes), t1 - t0))
        self.h.append(h)
        self.say(f"J mesh {i}: {len(nodes):,} nodes, solving",
                 scaled_seconds(self.solving, len(nodes), p_default=1.25))
        sol = solve_warping(nodes, elems, geo.centroid, geo.Iyy, geo.Izz, geo.Iyz, nu=nu)
        self.solving.append((len(nodes), time.perf_counter() - t1))
        return sol


@checked_call
def section_properties(
    section: Section,
    rtol: float = 1e-6,
    mesh_size: float | None = None,
    nu: float = PAPER_MATERIAL.nu,
    grade: bool = True,
    max_refinements: int = 6,
    progress: Callable[[str], None] | None = None,
) -> SectionProperties:
    """Compute all properties of ``section``.

    Parameters
    ----------
    section : Section
        The validated polygon [m].
    rtol : float
        Target relative error of J (estimated; the mesh is refined until met).
    mesh_size : float, optional
        Fix the element size away from corners [m] instead (one fine and one
        √2-coarser solve, no refinement loop).
    nu : float
        Poisson's ratio for the elasticity shear centre.
    grade : bool
        Grade the mesh toward re-entrant corners (default True).
    max_refinements : int
        Cap on the refinement loop.
    progress : callable(str), optional
        Told each J mesh before it is meshed and before it is solved (its nodes, and from
        the second on the estimated time of its solve); a memoised result says nothing.

    Returns
    -------
    SectionProperties
    """
    if not isinstance(section, Section):
        raise RingsuiteError(f"expected a Section, got {type(section).__name__}")
    key = (section.outer.tobytes(), tuple(h.tobytes() for h in section.holes), len(section.outer),
           rtol, mesh_size, nu, grade, max_refinements)
    hit = _MEMO.get(key)
    if hit is not None:
        _MEMO.move_to_end(key)
        return replace(hit, name=section.name)
    props = _compute(section, rtol, mesh_size, nu, grade, max_refinements, _Meshes(progress))
    _MEMO[key] = props
    if len(_MEMO) > _MEMO_SIZE:
        _MEMO.popitem(last=False)
    return props


#: Properties of the polygons analysed in this process, newest last: a section is
#: analysed once however many rings, study cases or solids are built from it (the
#: result is frozen, so sharing it is safe; the name is the caller's).
_MEMO: OrderedDict = OrderedDict()
_MEMO_SIZE = 64


def _compute(section: Section, rtol: float, mesh_size: float | None, nu: float, grade: bool,
             max_refinements: int, meshes: _Meshes) -> SectionProperties:
    if not (math.isfinite(rtol) and 1e-12 <= rtol < 1):
        raise RingsuiteError(f"rtol must lie in [1e-12, 1), got {rtol!r}")
    if not (math.isfinite(nu) and -1 < nu < 0.5):
        raise RingsuiteError(f"Poisson's ratio must lie in (-1, 0.5), got {nu!r}")
    geo = geometric_properties(section)
    t = thickness_scale(section)
    if mesh_size is not None:
        if not (math.isfinite(mesh_size) and mesh_size > 0):
            raise RingsuiteError(f"mesh_size must be a positive length, got {mesh_size!r}")
        h = float(mesh_size)
    else:
        h = t * (0.5 * rtol / _C_APRIORI) ** 0.25
    h = min(h, t)
    coarse = meshes.solve(section, geo, h * math.sqrt(2.0), nu, grade, "coarse, for the estimate")
    fine = meshes.solve(section, geo, h, nu, grade, "fine")
    for _ in range(max_refinements):
        ratio = (fine.n_nodes / coarse.n_nodes) ** 2
        est = abs(coarse.J - fine.J) / max(ratio - 1.0, 1e-3)
        if mesh_size is not None or est <= rtol * fine.J:
            break
        shrink = min(max((0.7 * rtol * fine.J / est) ** 0.25, 0.3), 0.8)
        h *= shrink
        coarse, fine = fine, meshes.solve(section, geo, h, nu, grade,
                                          f"refined: J error estimate {est / fine.J:.1e} > "
                                          f"rtol {rtol:g}")
    else:
        ratio = (fine.n_nodes / coarse.n_nodes) ** 2
        est = abs(coarse.J - fine.J) / max(ratio - 1.0, 1e-3)

    yc, zc = geo.centroid
    ya, za = fine.shear_centre
    m3 = third_moments(section)
    is_ = geo.Iyy + geo.Izz + geo.area * (ya * ya + za * za)
    return SectionProperties(
        area=geo.area,
        centroid=(yc, zc),
        Iyy=geo.Iyy,
        Izz=geo.Izz,
        Iyz=geo.Iyz,
        I11=geo.I11,
        I22=geo.I22,
        principal_angle=geo.principal_angle,
        J=fine.J,
        shear_centre=(yc + ya, zc + za),
        y_alpha=ya,
        z_alpha=za,
        Is=is_,
        shear_centre_trefftz=(yc + fine.shear_centre_trefftz[0],
                              zc + fine.shear_centre_trefftz[1]),
        J_error_estimate=est,
        shear_centre_error_estimate=(abs(coarse.shear_centre[0] - ya),
                                     abs(coarse.shear_centre[1] - za)),
        Gamma=fine.Gamma,
        shear_area_y=fine.shear_area_y,
        shear_area_z=fine.shear_area_z,
        shear_coupling=fine.shear_coupling,
        Iyyy=m3[0],
        Iyyz=m3[1],
        Iyzz=m3[2],
        Izzz=m3[3],
        dJ_dk=fine.dJ_dk,
        nu=nu,
        mesh_nodes=fine.n_nodes,
        mesh_elements=fine.n_elements,
        name=section.name,
    )
