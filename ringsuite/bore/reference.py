"""The installed reference: the circle the ring is closed onto, and the free ring as a load on it.

Linearising about the free ring would move the tips by millimetres and turn the sections
by ~0.1 rad; about the installed circle (centroid radius R = D/2 − e, e the centroid to the
running face, the developed length L kept) the displacements are the bore's distortion and
the ring's own micrometres. The free ring is then a stress-free state of that circle: its
centroid curvature κ_f(s) differs from 1/R, and the strain energy is
½ ∫ (e − e*)ᵀ C (e − e*) ds with the free state's strains e*: in-plane curvature change
κ_ip* = 1/R − κ_f(s) (κ_ip is the beam's decrease of curvature), the centroid unstretched
(ε* = −y_α κ_ip*, the DOF line being the shear centres'), nothing else. Its load on the
beam is f* = ∫ Bᵀ C e* ds (docs/bore.md, "The free ring as an eigen-curvature").

Rigid motions: the bore centres the ring (the two in-plane translations are the contact's);
the rotation about the bore axis (free on a frictionless liner), the axial translation and
the two tilts (the groove's) are fixed by mass orthogonality, rᵀ M x = 0. The flexibility is
inertia relief: a load is freed of its rigid content (Πᵀ), solved on the ring pinned at one
point (six DOFs of node 0, statically determinate), and the rigid motion taken out (Π).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.csgraph import reverse_cuthill_mckee

from ringsuite.beam.model import BeamModel, build_model
from ringsuite.beam.strain_operators import (
    SHEAR_FIELDS,
    STRAINS,
    WARP_FIELD,
    beam_coefficients,
    strain_measures,
)
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import MAX_CLOSED_GAP_FRACTION
from ringsuite.ring import Ring

#: Rigid motions fixed by mass orthogonality, then the two the contact fixes.
HELD_MODES = ("rotation", "axial", "tilt_a", "tilt_b")
FREE_MODES = ("translation_x", "translation_y")
#: Beam elements of the installed ring (quintic Hermite).
DEFAULT_ELEMENTS = 96
#: Gauss points per element of the eigen-curvature load (the stiffness's own rule).
LOAD_GAUSS = 7


@dataclass(frozen=True)
class Geometry:
    """Where the section meets the liner and the gas (SI, centroid-relative, ring frame).

    Attributes
    ----------
    outer : float
        Centroid to the running face's outermost point, radially [m].
    inner : float
        Centroid to the innermost point, radially [m].
    z_contact : float
        Axial position of the contact line on the running face [m] (the middle of the
        outermost points).
    height : float
        Axial extent h of the section [m]: the inner face the gas presses on.
    z_gas : float
        Axial middle of the inner face [m]: ∫ z |dz| / h_g over it (the section's axial
        middle for a back without re-entrant steps).
    source : str
        ``polygon`` or ``equivalent rectangle`` (a ring given by its properties only).
    gas_height : float
        Axial projection h_g [m] of the inner face: Σ |Δz| over the outer loop's edges whose
        outward normal points towards the bore's axis (the faces the gas pushes outward;
        ``height`` for a back without re-entrant steps).
    gas_offset : float
        Radial offset y_g [m] from the centroid of the gas's radial resultant: Σ |Δz| y_mid /
        h_g over those edges, so the gas pushes with p h_g (R + y_g) per unit angle
        (−``inner`` for a straight back; a bevel or an inner step moves it outward).
    gas_spread : float
        ∫ (y − y_g)(z − z_gas) |dz| / h_g over those edges [m²] (0 for a straight back): the
        resultant's axial line moves to z_gas + gas_spread / (R + y_g)
        (:meth:`gas_axial`).
    """

    outer: float
    inner: float
    z_contact: float
    height: float
    z_gas: float
    source: str
    gas_height: float
    gas_offset: float
    gas_spread: float = 0.0

    def gas_axial(self, radius: float) -> float:
        """Axial position [m] (centroid-relative) of the gas's radial resultant on a ring of
        centroid radius ``radius`` [m]: ∫ r z |dz| / ∫ r |dz| over the inner face."""
        return self.z_gas + self.gas_spread / (radius + self.gas_offset)

    @classmethod
    def of(cls, ring: Ring) -> Geometry:
        """From the ring's polygon, or the rectangle of the same A, Izz, Iyy."""
        if ring.shape is None:
            a, h = ring.section_depths()
            return cls(a / 2, a / 2, 0.0, h, 0.0, "equivalent rectangle", h, -a / 2)
        from ringsuite.section.geometry import geometric_properties

        yc, zc = geometric_properties(ring.shape).centroid
        y, z = ring.shape.outer[:, 0] - yc, ring.shape.outer[:, 1] - zc
        top = y >= y.max() - 1e-6 * (y.max() - y.min())
        # the outer loop is counter-clockwise in (y, z): an edge's outward normal is
        # (Δz, −Δy)/|Δ|, towards the axis where Δz < 0
        dy, dz = np.roll(y, -1) - y, np.roll(z, -1) - z
        back = dz < -1e-9 * (z.max() - z.min())
        y0, z0, dy, w = y[back], z[back], dy[back], -dz[back]        # w = |Δz|, Δz = −w
        h_g = float(w.sum())
        y_g = float((w * (y0 + 0.5 * dy)).sum() / h_g)
        z_g = float((w * (z0 - 0.5 * w)).sum() / h_g)
        # ∫ y z |dz| along each straight edge (y, z linear in t ∈ [0, 1])
        yz = float((w * (y0 * z0 + 0.5 * (y0 * -w + z0 * dy) - dy * w / 3.0)).sum() / h_g)
        return cls(float(y.max()), float(-y.min()), float(0.5 * (z[top].min() + z[top].max())),
                   float(z.max() - z.min()), z_g, "polygon", h_g, y_g, yz - y_g * z_g)


@dataclass(frozen=True, eq=False)
class Reference:
    """The installed reference circle and its beam (SI).

    Attributes
    ----------
    model : BeamModel
        The beam of the reference circle (free-free, or closed for a ring without gap).
    radius : float
        Centroid radius R of the reference circle [m].
    theta_tip : float
        Angle of the first tip from the gap's centre [rad] (0 for a closed ring).
    geometry : Geometry
    fields : tuple of str
        The discretisation's fields.
    eigen_load : numpy.ndarray
        f* over the DOFs [N or N·m per DOF].
    rigid : dict
        Rigid motions (DOF vectors) by name (:data:`HELD_MODES`, :data:`FREE_MODES`).
    """

    model: BeamModel
    radius: float
    theta_tip: float
    geometry: Geometry
    fields: tuple
    eigen_load: np.ndarray
    rigid: dict

    @property
    def closed(self) -> bool:
        """True for a ring without a gap."""
        return self.model.bc == "closed"

    def angle(self, s: np.ndarray) -> np.ndarray:
        """Angle from the gap's centre [rad] of the reference circle's arc length ``s`` [m]."""
        return self.theta_tip + np.asarray(s, dtype=float) / self.radius


def reference(ring: Ring, bore_diameter: float, *, elements: int = DEFAULT_ELEMENTS,
              shear: bool | None = None) -> Reference:
    """The reference circle of ``ring`` closed into a bore of ``bore_diameter`` [m].

    A split ring (gap > 0, or a free shape) is closed onto R = D/2 − e with its developed
    length L (θ_tip = π − L/2R); a closed ring (gap 0) keeps its own circle (its clearance or
    interference with the bore is a gap, not a load).

    Raises
    ------
    RingsuiteError
        If the bore is too small for the ring to close into (the tips would overlap).
    """
    geo = Geometry.of(ring)
    D = float(bore_diameter)
    if ring.gap == 0.0 and ring.free_shape is None:
        R, theta_t, ref_ring, bc = ring.radius, 0.0, ring, "closed"
    else:
        R = 0.5 * D - geo.outer
        L = ring.length
        if R <= geo.inner:
            raise RingsuiteError(f"bore {D * 1e3:.5g} mm is too small for the section "
                                 f"({(geo.outer + geo.inner) * 1e3:.4g} mm radially)")
        gap = 2.0 * math.pi * R - L
        if gap <= 0.0:
            raise RingsuiteError(
                f"bore {D * 1e3:.5g} mm is smaller than the ring can close into: its developed "
                f"length {L * 1e3:.5g} mm exceeds the centroid circle there "
                f"({2e3 * math.pi * R:.5g} mm), the tips would overlap by {-gap * 1e3:.4g} mm")
        if gap >= MAX_CLOSED_GAP_FRACTION * D:
            raise RingsuiteError(
                f"bore {D * 1e3:.5g} mm is too large for the ring: its developed length "
                f"{L * 1e3:.5g} mm closed there leaves a gap of {gap * 1e3:.5g} mm, more than "
                f"{MAX_CLOSED_GAP_FRACTION:g} of the bore: a ring that much smaller does not "
                "press on it (and the installation is linear about the bore's circle, for a "
                "ring that nearly closes in it); check the bore and its units, or give a "
                "larger ring")
        theta_t = math.pi - L / (2.0 * R)
        ref_ring = Ring(ring.section, ring.material, R, gap, ring.shape)
        bc = "free-free"
    model = build_model(ref_ring, bc, n=elements, shear=shear)
    fields = ("u", "v", "w", "phi") + ((WARP_FIELD,) if model.warping else ()) + (
        SHEAR_FIELDS if model.shear else ())
    f = np.zeros(model.disc.ndof) if bc == "closed" else _eigen_load(model, ring, R, fields)
    rigid = _rigid_modes(model, R, ring.section.y_alpha, theta_t)
    return Reference(model, R, theta_t, geo, fields, f, rigid)


def element_quadrature(model: BeamModel, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre points [m] and weights [m] of ``n`` points in every element."""
    nodes = np.asarray(model.disc.nodes, dtype=float)
    edges = np.append(nodes, model.ring.length) if model.disc.periodic else nodes
    x, w = np.polynomial.legendre.leggauss(n)
    h = np.diff(edges)[:, None]
    return (edges[:-1, None] + 0.5 * h * (x + 1.0)).ravel(), (0.5 * h * w).ravel()


def _eigen_load(model: BeamModel, ring: Ring, R: float, fields: tuple) -> np.ndarray:
    """f* = ∫ Bᵀ C e* ds of the free centroid curvature κ_f(s) on the circle R."""
    s, w = element_quadrature(model, LOAD_GAUSS)
    if ring.free_shape is not None:
        kf = ring.free_shape.kappa(s)
    else:
        kf = np.full_like(s, 1.0 / ring.radius)
    ya = ring.section.y_alpha
    d = {(f, o): model.disc.evaluate(s, f, o) for f in fields for o in (0, 1, 2)}
    eps = strain_measures(1.0 / R, d, R / (R + ya))
    C = beam_coefficients(model.ring, "curved", warping=model.warping, shear=model.shear).C
    e_star = np.zeros((C.shape[0], s.size))
    e_star[1] = 1.0 / R - kf
    e_star[0] = -ya * e_star[1]
    stress = C @ e_star
    out = np.zeros(model.disc.ndof)
    for a, name in enumerate(STRAINS):
        if name in eps and np.any(stress[a]):
            out += eps[name].T @ (w * stress[a])
    return out


def _rigid_modes(model: BeamModel, R: float, ya: float, theta_t: float) -> dict:
    """The six rigid motions of the reference circle as DOF vectors (strain-free, tested)."""
    Rs = R + ya

    def trig(kind: str, amp: float):
        def f(s, j):
            t = theta_t + s / R
            c = [np.cos(t), -np.sin(t), -np.cos(t)] if kind == "cos" else \
                [np.sin(t), np.cos(t), -np.sin(t)]
            return amp * c[j] / R**j
        return f

    def const(amp: float):
        return lambda s, j: np.full_like(s, amp if j == 0 else 0.0)

    modes = {"rotation": {"v": const(Rs)}, "axial": {"w": const(1.0)},
             "tilt_a": {"w": trig("sin", Rs), "phi": trig("sin", -1.0)},
             "tilt_b": {"w": trig("cos", Rs), "phi": trig("cos", -1.0)},
             "translation_x": {"u": trig("cos", 1.0), "v": trig("sin", -1.0)},
             "translation_y": {"u": trig("sin", 1.0), "v": trig("cos", 1.0)}}
    return {k: model.disc.interpolate(v) for k, v in modes.items()}


class Flexibility:
    """Inertia-relief solutions x = Π K_c⁻¹ Πᵀ y of the reference beam (banded Cholesky).

    K_c is K with six DOFs of node 0 removed (u, u', v, w, w', φ: statically determinate, no
    reaction for a self-equilibrated load), reordered by reverse Cuthill–McKee (the closed
    ring's wrap too) and factored once as a band.
    """

    def __init__(self, ref: Reference) -> None:
        model = ref.model
        n = model.disc.ndof
        nb = 3 if model.disc.name == "hermite5" else 2
        at = {f: ref.fields.index(f) * nb for f in ref.fields}
        pins = [at["u"], at["u"] + 1, at["v"], at["w"], at["w"] + 1, at["phi"]]
        self.keep = np.setdiff1d(np.arange(n), pins)
        Kc = model.K.tocsr()[self.keep][:, self.keep]
        perm = reverse_cuthill_mckee(Kc, symmetric_mode=True)
        Kp = sp.coo_matrix(Kc[perm][:, perm])
        low = Kp.row >= Kp.col
        band = int(np.max(Kp.row - Kp.col))
        ab = np.zeros((band + 1, Kp.shape[0]))
        ab[(Kp.row - Kp.col)[low], Kp.col[low]] = Kp.data[low]
        self.factor = la.cholesky_banded(ab, lower=True, check_finite=False)
        self.perm = perm
        self.inv = np.argsort(perm)
        R6 = np.column_stack([ref.rigid[k] for k in HELD_MODES + FREE_MODES])
        self.R6 = R6
        self.MR = model.M @ R6
        self.gram = R6.T @ self.MR
        self.n = n

    def relieve(self, Y: np.ndarray) -> np.ndarray:
        """Πᵀ Y: loads freed of their rigid content (inertia relief)."""
        return Y - self.MR @ np.linalg.solve(self.gram, self.R6.T @ Y)

    def project(self, X: np.ndarray) -> np.ndarray:
        """Π X: displacements with no rigid content (mass-orthogonal to all six)."""
        return X - self.R6 @ np.linalg.solve(self.gram, self.MR.T @ X)

    def solve(self, Y: np.ndarray) -> np.ndarray:
        """Π K_c⁻¹ Πᵀ Y for loads ``Y`` (ndof,) or (ndof, k)."""
        Y = self.relieve(np.asarray(Y, dtype=float))
        X = np.zeros_like(Y)
        X[self.keep] = self.pinned(Y[self.keep])
        return self.project(X)

    def pinned(self, Yk: np.ndarray) -> np.ndarray:
        """K_c⁻¹ Yk: the pinned beam's response to loads on the kept DOFs (no relief)."""
        return la.cho_solve_banded((self.factor, True), Yk[self.perm],
                                   check_finite=False)[self.inv]
