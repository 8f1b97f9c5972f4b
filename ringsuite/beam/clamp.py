"""The clamp over an arc: rigid, or an elastic foundation over the clamped arc.

The experiment clamps a block of the ring, s ∈ [0, c], not its end face. Two models
(derivation in ``docs/clamp.md``):

* **rigid arc**: every beam quantity is held over [0, c]. Over that arc the fields
  vanish identically, so the strain and kinetic energies of [0, c] vanish and what
  is left is the free ring s ∈ [c, L] clamped at s = c (u, v, w, the two section
  rotations, the twist and the warping held there): the model is built exactly on
  that shorter ring, in its own arc length s − c. No penalty, no extra DOFs.
* **elastic foundation**: the clamp holds the ring over [0, c] by distributed springs
  per unit length in each direction, radial ``u``, tangential ``v``, axial ``w``
  (N/m²) and twist ``phi`` (N·m/m per radian), the vocabulary of the point
  ``clamp springs``. The energy is ½ Σ_f k_f ∫₀ᶜ (f − f_g)² ds, with f_g the ground's
  motion, assembled with the element quadrature over a mesh that has a node at s = c.

Base excitation: the clamp block translates rigidly by ``d z_f(t)``. ``d`` is the
axial unit vector or the radial unit vector at the middle of the clamped arc,
θ₀ = c / 2R (for c = 0, the radial direction of the end s = 0). A rigid translation
along e_r(θ₀) moves the shear-centre line by u = cos(θ − θ₀), v = −sin(θ − θ₀) with
θ = s / R, and along e_z by w = 1; it rotates no section.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.discretisation import Discretisation
from ringsuite.errors import RingsuiteError

#: Clamped quantities at s = 0, in the order springs are given.
CLAMP_QUANTITIES: tuple[str, ...] = ("u", "v", "w", "rot_z", "rot_r", "phi")
CLAMP_UNITS: dict[str, str] = {"u": "N/m", "v": "N/m", "w": "N/m", "rot_z": "N*m/rad",
                               "rot_r": "N*m/rad", "phi": "N*m/rad"}
#: Directions of the elastic foundation over the clamped arc (the beam's fields).
FOUNDATION_QUANTITIES: tuple[str, ...] = ("u", "v", "w", "phi")
#: Units of the foundation stiffness per unit length of arc.
FOUNDATION_UNITS: dict[str, str] = {"u": "N/m^2", "v": "N/m^2", "w": "N/m^2",
                                    "phi": "N*m/m/rad"}
#: Quadrature points per element of the foundation integral (exact for quintic² + 3).
FOUNDATION_GAUSS = 8


@dataclass(frozen=True)
class ClampSpec:
    """The clamp of a beam model, validated on construction (:meth:`of`).

    Attributes
    ----------
    springs : dict
        Finite point-clamp stiffnesses by quantity (:data:`CLAMP_UNITS`); rigid ones absent.
    arc : float
        Clamped arc length c from s = 0 [m]; 0 for a clamp of the end face.
    foundation : dict
        Foundation stiffness over the arc by direction (:data:`FOUNDATION_UNITS`).
    has_foundation : bool
        An elastic foundation over the arc instead of a rigid clamp (no point clamp then).
    """

    springs: dict = field(default_factory=dict)
    arc: float = 0.0
    foundation: dict = field(default_factory=dict)
    has_foundation: bool = False

    @property
    def rigid_arc(self) -> bool:
        """A rigid clamp over an arc: the model is the free ring [c, L]."""
        return self.arc > 0.0 and not self.has_foundation

    @classmethod
    def of(cls, bc: str, length: float, discretisation: str,
           springs: Mapping[str, float] | None = None, arc: float | None = None,
           foundation: Mapping[str, float] | None = None) -> ClampSpec:
        """The clamp a ``build_model`` call asks for, every combination checked once."""
        clamped = bc == "clamped-free"
        if springs and not clamped:
            raise RingsuiteError("clamp springs apply to the clamped-free boundary condition "
                                 "only")
        if (arc is not None or foundation) and not clamped:
            raise RingsuiteError("a clamp arc (and its foundation) applies to the clamped-free "
                                 "boundary condition only")
        k = parse_springs(springs)
        c = check_clamp_arc(arc, length)
        if foundation is not None:
            if c == 0.0:
                raise RingsuiteError("a foundation needs a clamp arc > 0 to act over")
            if k:
                raise RingsuiteError("give either clamp springs (a point clamp) or a "
                                     "foundation over the clamp arc, not both")
            if discretisation == "fd":
                raise RingsuiteError("a clamp foundation needs a Hermite discretisation")
        slopes = {"rot_z", "rot_r"} & set(k)
        if discretisation == "fd" and slopes:
            raise RingsuiteError(
                f"finite differences build the clamp's zero slopes into the stencil; rotation "
                f"springs ({', '.join(sorted(slopes))}) need a Hermite discretisation")
        return cls(k, c, parse_foundation(foundation), foundation is not None)


def parse_springs(springs: Mapping[str, float] | None) -> dict[str, float]:
    """Finite clamp stiffnesses by quantity, checked (``inf`` or missing: rigid)."""
    out: dict[str, float] = {}
    for name, k in (springs or {}).items():
        if name not in CLAMP_QUANTITIES:
            raise RingsuiteError(f"unknown clamp spring {name!r}; springs are "
                                 f"{', '.join(CLAMP_QUANTITIES)}")
        k = float(k)
        if math.isnan(k) or k < 0.0:
            raise RingsuiteError(f"clamp spring {name} must be >= 0 ({CLAMP_UNITS[name]}), got {k}")
        if math.isfinite(k):
            out[name] = k
    return out


def check_clamp_arc(clamp_arc: float | None, length: float) -> float:
    """The clamped arc length c [m] checked against the ring's developed length."""
    if clamp_arc is None:
        return 0.0
    c = float(clamp_arc)
    if not (math.isfinite(c) and 0.0 <= c < length):
        raise RingsuiteError(f"clamp arc must lie in [0, {length:g}) m (the ring's developed "
                             f"length), got {clamp_arc!r}")
    return c


def parse_foundation(foundation: Mapping[str, float] | None) -> dict[str, float]:
    """Foundation stiffnesses by direction (SI, see :data:`FOUNDATION_UNITS`), checked."""
    out: dict[str, float] = {}
    for name, k in (foundation or {}).items():
        if name not in FOUNDATION_QUANTITIES:
            raise RingsuiteError(f"unknown foundation direction {name!r}; directions are "
                                 f"{', '.join(FOUNDATION_QUANTITIES)}")
        k = float(k)
        if not (math.isfinite(k) and k >= 0.0):
            raise RingsuiteError(f"foundation stiffness {name} must be finite and >= 0 "
                                 f"({FOUNDATION_UNITS[name]}; a rigid clamp is the clamp arc "
                                 f"without a foundation), got {k}")
        out[name] = k
    return out


#: Elements over the clamped arc, uniform. (A grading toward s = c as (i/n)², the
#: first version, made the smallest element c/144; on the L headland section at
#: c = 5 mm its quintic Hermite stiffness lost so many digits that the soft-foundation
#: ring showed six "rigid" modes at 19.6 Hz and a stiff one negative frequencies, while
#: the rectangle, without coupling terms, hid it. Uniform elements of c/12 resolve the
#: stiff-foundation layer (4EI/k)^¼ ≈ 0.7 mm at k = 1e12 N/m² on the paper ring.)
ARC_ELEMENTS = 12


def clamp_model_kwargs(params: Mapping[str, float]) -> dict:
    """``build_model`` keywords from the flat parameters ``clamp_arc`` [m] and
    ``foundation_u``, ``foundation_v``, ``foundation_w``, ``foundation_phi`` (SI), the
    names the CLI options and the study files share; absent ones are omitted."""
    out: dict = {}
    if params.get("clamp_arc") is not None:
        out["clamp_arc"] = float(params["clamp_arc"])
    found = {q: float(params[f"foundation_{q}"]) for q in FOUNDATION_QUANTITIES
             if params.get(f"foundation_{q}") is not None}
    if found:
        out["foundation"] = found
    return out


def arc_nodes(length: float, clamp_arc: float, elements: int) -> np.ndarray:
    """Element nodes with one at s = c: ``elements`` uniform ones over the free part
    [c, L] and :data:`ARC_ELEMENTS` uniform ones over the clamped arc [0, c], fine
    enough for the boundary layer of a stiff foundation, of length (4 EI / k)^¼
    (docs/clamp.md). A grading toward c costs precision: the smallest element's
    stiffness grows as h⁻³ and more for the quintic slopes (see ARC_ELEMENTS)."""
    return np.r_[np.linspace(0.0, clamp_arc, ARC_ELEMENTS + 1),
                 np.linspace(clamp_arc, length, int(elements) + 1)[1:]]


def arc_stations(disc: Discretisation, clamp_arc: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre stations [m] and weights [m] of the elements of [0, c]."""
    nodes = np.asarray(disc.nodes, dtype=float)
    inside = np.flatnonzero(nodes[1:] <= clamp_arc * (1 + 1e-12))
    x, w = np.polynomial.legendre.leggauss(FOUNDATION_GAUSS)
    a = nodes[inside][:, None]
    h = (nodes[inside + 1] - nodes[inside])[:, None]
    return (a + 0.5 * h * (x + 1.0)).ravel(), (0.5 * h * w).ravel()


def ground_translation(s: np.ndarray, radius: float, clamp_arc: float,
                       direction: str, free_shape=None) -> dict[str, np.ndarray]:
    """The fields of a unit rigid translation of the clamp block at arc length ``s`` [m].

    ``direction`` ``axial`` (w = 1) or ``radial`` (along e_r at the arc's middle
    θ₀ = c / 2R: u = cos(θ − θ₀), v = −sin(θ − θ₀)); φ = 0 either way. Along a free shape
    θ − θ₀ is the tangent's turn from the arc's middle, φ_t(s) − φ_t(c/2).
    """
    s = np.atleast_1d(np.asarray(s, dtype=float))
    zero = np.zeros_like(s)
    if direction == "axial":
        return {"u": zero, "v": zero, "w": np.ones_like(s), "phi": zero}
    if direction == "radial":
        if free_shape is None:
            dt = (s - 0.5 * clamp_arc) / radius
        else:
            dt = free_shape.tangent_angle(s) - free_shape.tangent_angle(0.5 * clamp_arc)
        return {"u": np.cos(dt), "v": -np.sin(dt), "w": zero, "phi": zero}
    raise RingsuiteError(f"unknown excitation direction {direction!r}; choose axial, radial")


def foundation_stiffness(disc: Discretisation, clamp_arc: float,
                         foundation: Mapping[str, float]) -> sp.csr_matrix:
    """K_f = Σ_f k_f ∫₀ᶜ N_fᵀ N_f ds over the full DOFs (element Gauss quadrature)."""
    s, w = arc_stations(disc, clamp_arc)
    Kf = sp.csr_matrix((disc.ndof, disc.ndof))
    for name, k in foundation.items():
        if k > 0.0:
            N = disc.evaluate(s, name, 0)
            Kf = Kf + N.T @ sp.diags(k * w) @ N
    return ((Kf + Kf.T) * 0.5).tocsr()


def foundation_rotation_stiffness(disc: Discretisation, clamp_arc: float, k_v: float,
                                  coef, section) -> sp.csr_matrix:
    """The tangential foundation's hold on the section rotations of a shear-deformable beam.

    The clamp grips the section, not its centre: a tangential foundation ``k_v`` spread
    uniformly over the section resists the tangential motion v + β_z y − β_r z of every
    point, ½ (k_v/A) ∫ (β_z y − β_r z)² dA beyond its hold on v, i.e. the rotation
    stiffnesses k_v Izz/A, k_v Iyy/A and their Iyz coupling (centroidal moments). A
    shear-rigid beam's rotations are its slopes, which the translational foundation already
    holds over the arc; a shear-deformable section rotates on its own and, without this
    term, turns freely inside even a rigid grip (0.7 % soft on the paper ring at
    k = 1e13 N/m², tests/beam/test_clamp.py).
    """
    from ringsuite.beam.strain_operators import SHEAR_FIELDS, mass_kinematics

    s, w = arc_stations(disc, clamp_arc)
    d = {(f, o): disc.evaluate(s, f, o) for f in ("u", "v", "w", "phi") for o in (0, 1)}
    d.update({(f, 0): disc.evaluate(s, f, 0) for f in SHEAR_FIELDS})
    kin = mass_kinematics(coef.curvature, d, coef.lam, coef.y_alpha, coef.z_alpha)
    bz, br = kin["beta_z"], kin["beta_r"]
    A = section.area
    W = sp.diags(k_v * w / A)
    Kr = (section.Izz * (bz.T @ W @ bz) + section.Iyy * (br.T @ W @ br)
          - section.Iyz * (bz.T @ W @ br + br.T @ W @ bz))
    return ((Kr + Kr.T) * 0.5).tocsr()


def foundation_ground_load(disc: Discretisation, clamp_arc: float,
                           foundation: Mapping[str, float], radius: float,
                           direction: str, free_shape=None) -> np.ndarray:
    """Σ_f k_f ∫₀ᶜ N_fᵀ f_g ds: the load of a unit ground translation through the foundation."""
    s, w = arc_stations(disc, clamp_arc)
    g = ground_translation(s, radius, clamp_arc, direction, free_shape)
    out = np.zeros(disc.ndof)
    for name, k in foundation.items():
        if k > 0.0:
            out += disc.evaluate(s, name, 0).T @ (k * w * g[name])
    return out
