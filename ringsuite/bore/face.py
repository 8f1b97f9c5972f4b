"""The running face's profile at the contact line and the liner's patch on it (docs/bore.md,
"The crowned face rolls: the liner's patch").

A Winkler liner of modulus k_a [N/m³] (pressure per penetration) over a face whose gap to
the liner is g(z) ≥ 0 (z axial), pressed by δ, carries p(z) = k_a (δ − g(z))₊. Its tangent
stiffness to the section's twist φ about the patch's centre z̄ is

    K_t = ∫ k_a (z − z̄)² dz   over the penetrated part (g < δ)    [N·m per m of bore]

(the penetrated springs' arm squared). On a crown g = (z − z_c)²/(2ρ) with the patch inside
the face, the patch is |z − z_c| < b = √(2ρδ), the load q = (4/3) k_a δ b and K_t = (2/3)
k_a b³ = q ρ whatever k_a: the load rolls with the crown, its line of action through the
crown's centre of curvature. A flat face (g = 0 over its height h_f) gives K_t = k_a h_f³/12
= k h_f²/12 with k = k_a h_f, the 3D solid's ``face`` contact; a crown pressed past the
face's edges the truncated integral.

k_a = k / h_f: the liner's stiffness k [N/m²] per unit bore length spread over the face's
height h_f, as the 3D solid's face contact.

A flat face turned by φ off the liner rests on a strip of width c = √(2 q h_f/(k |φ|)) at
its pressed edge (:func:`lifted_strip`); about that state the strip's tangent stiffness is
k c/h_f radially at the strip's centre and k c³/(12 h_f) to the face's rotation about it,
uncoupled there (docs/bore.md, "The lifted face's strip, linearised").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError

#: How the liner's contact load follows the twisting section, in the installed statics'
#: second-order twist and the in-bore modes alike
#: (:func:`ringsuite.bore.modes.prestress_stiffness`).
LINER_LOADS = ("central", "point", "patch", "dead")

#: The default of both: the liner's patch on the face's own profile (a crowned face rolls,
#: its load through the crown's centre: q ρ; a flat face k h_f²/12). Against the 3D solid
#: with its liner on the crown's pressed patch (``contact="patch"``), paper_table3's cold
#: case, rung 3: within −0.02…+0.12 % where "central" is 19 % low (docs/bore.md, "The
#: crowned face rolls").
DEFAULT_LINER_LOAD = "patch"

#: The liner loads a user chooses (``"dead"`` is the solid check's prescribed load):
#: ``--liner-load`` of ``bore``, ``modes --in-bore`` and ``compare --in-bore``, the study
#: key ``liner_load``.
IN_BORE_LINER_LOADS = ("patch", "central", "point")

#: Points of the dense 1-D integral over the face's height (the patch resolved to ~1e-4 h_f).
FACE_SAMPLES = 20001
#: A face whose points lie on a circle within this fraction of its drop is a circle arc.
ARC_TOLERANCE = 1e-4


@dataclass(frozen=True)
class FaceProfile:
    """The running face's gap to the liner at the installed contact (SI).

    Attributes
    ----------
    z : numpy.ndarray
        Axial positions [m] on the face (centroid-relative, increasing).
    gap : numpy.ndarray
        Radial distance [m] of the face inside its outermost point (0 there), at ``z``.
    crown_radius : float
        Radius ρ [m] of the circle arc the face's points lie on (``inf``: a flat face,
        ``nan``: neither, a polygon's own profile).
    """

    z: np.ndarray
    gap: np.ndarray
    crown_radius: float

    @property
    def height(self) -> float:
        """Axial extent h_f [m] of the running face."""
        return float(self.z[-1] - self.z[0])


def running_face(outer: np.ndarray) -> np.ndarray:
    """The outer loop's vertices (n, 2) in (y radial, z axial), counter-clockwise, that form
    the running face: the chain through the outermost points whose edges face outward
    (Δz > 0 on a counter-clockwise loop), ordered by z."""
    y, z = outer[:, 0], outer[:, 1]
    n = len(y)
    start = int(np.argmax(y))
    faces_out = np.roll(z, -1) - z > 1e-12 * (y.max() - y.min())   # edge i → i + 1
    lo = start
    while faces_out[(lo - 1) % n] and (lo - 1) % n != start:
        lo = (lo - 1) % n
    hi = start
    while faces_out[hi] and (hi + 1) % n != lo:
        hi = (hi + 1) % n
    idx = [(lo + k) % n for k in range(((hi - lo) % n) + 1)]
    pts = outer[idx]
    if pts.shape[0] < 2:
        raise RingsuiteError("the section has no running face facing the liner (no outward "
                             "edge at its outermost point)")
    return pts


def face_profile(ring) -> FaceProfile:
    """The running face of ``ring``'s section polygon (centroid-relative), its gap to the
    outermost point and, when its points lie on a circle within :data:`ARC_TOLERANCE` of the
    drop, the crown radius; a flat face ``inf``. Sampled on :data:`FACE_SAMPLES` points: the
    arc exactly, otherwise the polygon's straight edges."""
    if ring.shape is None:
        h = ring.section_depths()[1]
        z = np.linspace(-h / 2, h / 2, FACE_SAMPLES)
        return FaceProfile(z, np.zeros_like(z), float("inf"))
    from ringsuite.section.geometry import geometric_properties

    yc, zc = geometric_properties(ring.shape).centroid
    pts = running_face(np.asarray(ring.shape.outer, dtype=float)) - [yc, zc]
    y, z = pts[:, 0], pts[:, 1]
    drop = float(y.max() - y.min())
    zs = np.linspace(z.min(), z.max(), FACE_SAMPLES)
    if drop <= 1e-9 * (z.max() - z.min()):
        return FaceProfile(zs, np.zeros_like(zs), float("inf"))
    rho, z0, y0 = _circle(z, y)
    if np.isfinite(rho) and np.abs(np.hypot(z - z0, y - y0) - rho).max() < ARC_TOLERANCE * drop:
        top = y0 + rho
        return FaceProfile(zs, top - (y0 + np.sqrt(np.maximum(rho**2 - (zs - z0) ** 2, 0.0))),
                           float(rho))
    return FaceProfile(zs, y.max() - np.interp(zs, z, y), float("nan"))


def _circle(z: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle (ρ, z₀, y₀) through the points (the algebraic fit)."""
    if z.size < 3:
        return float("nan"), 0.0, 0.0
    A = np.c_[2 * z, 2 * y, np.ones_like(z)]
    c = np.linalg.lstsq(A, z**2 + y**2, rcond=None)[0]
    return float(np.sqrt(c[2] + c[0] ** 2 + c[1] ** 2)), float(c[0]), float(c[1])


def patch_twist_stiffness(q: np.ndarray, k_a: float, z: np.ndarray,
                          gap: np.ndarray) -> np.ndarray:
    """K_t [N·m per m of bore] of the Winkler patch carrying the line load ``q`` [N/m] (an
    array) on the profile ``gap(z)`` [m] at the modulus ``k_a`` [N/m³]: δ from
    ∫ k_a (δ − g)₊ dz = q, then ∫ k_a (z − z̄)² dz over g < δ, z̄ the patch's centre (the
    trapezoid rule on ``z``; the samples sorted by gap, so the patch of every load is a
    prefix and its moments cumulative sums). 0 where q ≤ 0."""
    q = np.atleast_1d(np.asarray(q, dtype=float))
    wz = np.r_[0.5 * (z[1] - z[0]), 0.5 * (z[2:] - z[:-2]), 0.5 * (z[-1] - z[-2])]
    order = np.argsort(gap, kind="stable")
    g, ww = gap[order], wz[order]
    zz = z[order] - z[order[0]]                 # about the face's outermost point
    S0, S1, S2 = np.cumsum(ww), np.cumsum(ww * zz), np.cumsum(ww * zz**2)
    # the load with δ at the j-th smallest gap, k_a (δ S0_j − Σ w g), rises with j
    load = k_a * (g * S0 - np.cumsum(ww * g))
    j = np.clip(np.searchsorted(load, q), 1, g.size) - 1     # the last penetrated sample
    out = k_a * (S2[j] - S1[j] ** 2 / S0[j])
    return np.where(q > 0.0, out, 0.0)


def crown_patch(q: float, k_a: float, rho: float) -> tuple[float, float]:
    """(δ, b) [m] of a crown of radius ``rho`` pressed by the line load ``q`` [N/m] on the
    Winkler modulus ``k_a`` [N/m³], the patch inside the face: q = (4/3) k_a δ b, b = √(2ρδ)."""
    delta = (3.0 * q / (4.0 * k_a * np.sqrt(2.0 * rho))) ** (2.0 / 3.0)
    return float(delta), float(np.sqrt(2.0 * rho * delta))


def liner_twist_support(profile: FaceProfile, q: np.ndarray, k: float | None,
                        twist: np.ndarray | None = None) -> np.ndarray:
    """The liner patch's twist stiffness K_t [N·m per m of bore] under the line load ``q``
    [N/m] on the liner ``k`` [N/m²] (k_a = k / h_f; None: a rigid liner), the face turned by
    ``twist`` [rad] (the installed twist at the same points; None: flush with the bore).

    q ρ on a crown whose patch stays inside the face (any k_a; b = 0 on a rigid liner),
    k h_f²/12 on a flat face, otherwise :func:`patch_twist_stiffness` on the face's profile
    (a symmetric crown pressed past its edges: k h_f²/12 again). The patch is only there
    while the turned face keeps it (docs/bore.md, "The liner's patch in the statics"):
    a crown rolls its contact by ρ φ and keeps the patch while ρ |φ| + b stays inside the
    face; a flat face stays pressed all over while |φ| h_f/2 ≤ δ = q/k, and on a rigid
    liner never (any twist puts it on an edge). Where the turned face has lost its patch it
    rests on an edge, a knife edge: K_t = 0 there (the knife edge's −q η_c is the caller's).
    A polygon's own profile (neither arc nor flat) is taken flush (not lift-checked) on an
    elastic liner, on an edge on a rigid one.
    """
    q = np.atleast_1d(np.asarray(q, dtype=float))
    phi = np.zeros(q.size) if twist is None else np.abs(np.broadcast_to(twist, q.shape))
    rigid = k is None or math.isinf(float(k))
    rho = profile.crown_radius
    out = np.zeros(q.size)
    pressed = q > 0.0
    if np.isinf(rho):                                           # a flat face, exactly
        if rigid:
            return out
        holds = pressed & (pressed_edge(profile, q, k, phi) == 0)
        return np.where(holds, float(k) * profile.height**2 / 12.0, 0.0)
    if not np.isfinite(rho):                                    # the polygon's own profile
        if not rigid and np.any(pressed):
            out[pressed] = patch_twist_stiffness(q[pressed], float(k) / profile.height,
                                                 profile.z, profile.gap)
        return out
    k_a = math.inf if rigid else float(k) / profile.height
    z0 = float(profile.z[np.argmin(profile.gap)])
    room = min(z0 - profile.z[0], profile.z[-1] - z0)
    delta = (3.0 * np.maximum(q, 0.0) / (4.0 * k_a * math.sqrt(2.0 * rho))) ** (2.0 / 3.0)
    b = np.sqrt(2.0 * rho * delta)                              # crown_patch, per load
    inside = pressed & (b < room)
    rolls = inside & (rho * phi + b <= room)
    out[rolls] = q[rolls] * rho
    past = pressed & ~inside                                    # pressed past the edges
    if np.any(past) and not rigid:
        out[past] = patch_twist_stiffness(q[past], k_a, profile.z, profile.gap)
    return out


#: The edges' turn |φ| h_f/2 [m] below which a flat face on a rigid liner counts as flush:
#: the round-off of a symmetric section's twist (~1e-18 m), far below any face's roughness.
FLUSH_TURN = 1e-12


def pressed_edge(profile: FaceProfile, q: np.ndarray, k: float | None,
                 twist: np.ndarray) -> np.ndarray:
    """Where a flat face pressed by the line load ``q`` [N/m] on the liner ``k`` [N/m²]
    (None: rigid) and turned by ``twist`` [rad] rests: +1 on its upper edge (z = +h_f/2
    from the face's middle), −1 on its lower one, 0 pressed all over (flush).

    The section's rigid turn moves a face point at ζ outward by ζ φ: the edge ζ = sign(φ)
    h_f/2 moves out most. The face stays pressed over its height while that turn,
    |φ| h_f/2, is below the liner's penetration δ = q/k (on a rigid liner below
    :data:`FLUSH_TURN`); past it the face rests on that edge, and off contact (q = 0) that
    edge is the one that touches first (docs/bore.md, "The flat face rests on an edge").
    A crowned face (finite ρ) is never on an edge here: its contact is the crown's tip,
    which rolls (0 everywhere)."""
    q = np.atleast_1d(np.asarray(q, dtype=float))
    phi = np.broadcast_to(np.asarray(twist, dtype=float), q.shape)
    if not np.isinf(profile.crown_radius):
        return np.zeros(q.size, dtype=int)
    rigid = k is None or math.isinf(float(k))
    sink = np.full(q.size, FLUSH_TURN) if rigid else np.maximum(q, 0.0) / float(k)
    lifted = np.abs(phi) * profile.height / 2.0 > sink
    return np.where(lifted, np.sign(phi), 0.0).astype(int)


@dataclass(frozen=True)
class LiftedStrip:
    """The pressed strip of a flat face turned off a Winkler liner, per contact point (SI).

    Attributes
    ----------
    lifted : numpy.ndarray
        True where the face rests on an edge (:func:`pressed_edge` ≠ 0) and presses (q > 0).
    width : numpy.ndarray
        The strip's width c [m] from the pressed edge (0 where not ``lifted``).
    centre : numpy.ndarray
        The strip's centre [m] axially from the face's middle, sign(φ) (h_f − c)/2.
    load_line : numpy.ndarray
        The line of action of the load [m] from the face's middle, sign(φ) (h_f/2 − c/3)
        (the centroid of the triangular pressure).
    radial : numpy.ndarray
        The strip's radial tangent stiffness k c/h_f [N/m²] at its centre.
    twist : numpy.ndarray
        The strip's tangent stiffness k c³/(12 h_f) [N·m/m per rad] to the face's rotation
        about its centre.
    """

    lifted: np.ndarray
    width: np.ndarray
    centre: np.ndarray
    load_line: np.ndarray
    radial: np.ndarray
    twist: np.ndarray


def lifted_strip(profile: FaceProfile, q: np.ndarray, k: float,
                 twist: np.ndarray) -> LiftedStrip:
    """The strip a flat face pressed by the line load ``q`` [N/m] on the Winkler liner ``k``
    [N/m²] (k_a = k/h_f) rests on where its turn ``twist`` [rad] lifts it (the
    :func:`pressed_edge` rule), and its tangent stiffness about that state.

    The face turned rigidly by φ presses k_a (δ_e − |φ| ξ)₊ at ξ from its pressed edge
    (δ_e the edge's penetration): the strip c = δ_e/|φ|, q = k_a |φ| c²/2, so
    c = √(2 q h_f/(k |φ|)), < h_f exactly where :func:`pressed_edge` says lifted. The
    energy U = k_a δ_e³/(6 |φ|) gives the edge's load q = ∂U/∂δ_e, its moment about the
    edge q c/3 and the Hessian [[k_a c, −k_a c²/2], [−k_a c²/2, k_a c³/3]] in (δ_e, |φ|):
    the strip's width moves, but the pressure is 0 where it does, so the tangent is the
    bonded strip's; about the strip's centre k_a c radially and k_a c³/12 to the rotation,
    uncoupled. At c = h_f these are the flush face's k and k h_f²/12; as k → ∞ the knife
    edge's (docs/bore.md, "The lifted face's strip, linearised"). A crowned face, or a
    rigid liner, has no strip (``lifted`` all False)."""
    q = np.atleast_1d(np.asarray(q, dtype=float))
    phi = np.broadcast_to(np.asarray(twist, dtype=float), q.shape)
    h = profile.height
    lifted = np.zeros(q.size, dtype=bool)
    if np.isinf(profile.crown_radius) and k is not None and not math.isinf(float(k)):
        lifted = (q > 0.0) & (pressed_edge(profile, q, k, phi) != 0)
    c, kk = np.zeros(q.size), 0.0
    if lifted.any():
        kk = float(k)
        c[lifted] = np.sqrt(2.0 * q[lifted] * h / (kk * np.abs(phi[lifted])))
    side = np.sign(phi) * lifted
    return LiftedStrip(lifted, c, side * (h - c) / 2.0, side * (h / 2.0 - c / 3.0),
                       kk * c / h, kk * c**3 / (12.0 * h))
