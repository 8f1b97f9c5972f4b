"""Curved beam model versus the 3D solid: the same ring, modes paired by MAC.

Both models see the same section polygon, centroid radius, gap, E, ρ and the
same shear modulus: the beam is built with ``G = E/2(1+ν)`` (what 3D
elasticity implies), not the paper's quoted 69.8 GPa, unless told otherwise.

Pairing. The beam's fields u, w are those of the shear-centre line; the solid
reduces each section to its centroid (:func:`ringsuite.solid.modes.centroid_line`).
The beam shapes are moved to the centroid, u_C = u − z_α φ, w_C = w + y_α φ
(docs/asymmetric_sections.md, "Kinematics"), sampled at the solid's node stations, and
both are stacked as (u, v, w, r_g φ) with r_g = √(I_p/A) the section's polar
radius of gyration (so that the twist enters the MAC with its kinetic-energy
weight). Each beam mode is paired with the solid mode of largest MAC.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringsuite.beam.model import build_model
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.modal.eigen import mac, solve_modes
from ringsuite.ring import BeamSection, Ring
from ringsuite.section.shape import Section
from ringsuite.solid.modes import SolidModalResult, solid_modes_for_section


@dataclass(frozen=True)
class ModePairs:
    """Beam modes paired with solid modes.

    Attributes
    ----------
    beam_hz : ndarray (k,)
        Beam frequencies [Hz], lowest first.
    beam_kinds : tuple of str
        ``in-plane`` / ``out-of-plane`` of each beam mode.
    solid_index : ndarray (k,)
        Index of the paired solid mode (0-based, among the solid's elastic modes).
    solid_hz : ndarray (k,)
        Frequency of the paired solid mode [Hz].
    mac : ndarray (k,)
        MAC of each pair [-].
    mac_matrix : ndarray (k, n_solid)
        All beam-vs-solid MAC values.
    radius : float
        Centroid radius both models used [m].
    solid : SolidModalResult
        The solid solution.
    beam_shares : ndarray (k, 4)
        Kinetic-energy shares radial, tangential, axial, twist of each beam mode on the
        centroid line, by the solid's formula (∫ρA u², ..., ∫ρ I_p φ²), so the plane
        coupling of both models can be compared with ``solid.fractions``.
    """

    beam_hz: np.ndarray
    beam_kinds: tuple
    solid_index: np.ndarray
    solid_hz: np.ndarray
    mac: np.ndarray
    mac_matrix: np.ndarray
    radius: float
    solid: SolidModalResult
    beam_shares: np.ndarray

    @property
    def difference(self) -> np.ndarray:
        """Beam / solid − 1 of each pair [-]."""
        return self.beam_hz / self.solid_hz - 1.0

    def first_of_each_plane(self, n: int = 3) -> np.ndarray:
        """Indices of the first ``n`` beam modes of each plane (in-plane first)."""
        kinds = np.asarray(self.beam_kinds)
        return np.concatenate([np.flatnonzero(kinds == k)[:n]
                               for k in ("in-plane", "out-of-plane")])

    def rows(self) -> list[tuple]:
        """(mode, kind, beam Hz, solid mode, solid Hz, difference, MAC) per beam mode."""
        return [(i + 1, k, float(fb), int(j) + 1, float(fs), float(d), float(m))
                for i, (k, fb, j, fs, d, m) in enumerate(zip(
                    self.beam_kinds, self.beam_hz, self.solid_index, self.solid_hz,
                    self.difference, self.mac, strict=True))]

    def to_markdown(self) -> str:
        """The pairs as a Markdown table."""
        lines = ["| beam mode | kind | beam [Hz] | solid mode | solid [Hz] | beam − solid | MAC |",
                 "|---|---|---|---|---|---|---|"]
        for i, k, fb, j, fs, d, m in self.rows():
            lines.append(f"| {i} | {k} | {fb:.2f} | {j} | {fs:.2f} | {100 * d:+.2f} % | "
                         f"{m:.4f} |")
        return "\n".join(lines)


def beam_ring(section: Section, radius: float, gap: float,
              material: Material | None = None, props=None) -> Ring:
    """The beam :class:`Ring` of a section, with G = E/2(1+ν) of ``material``.

    ``props`` (a :class:`ringsuite.section.SectionProperties`) skips the section analysis.
    """
    from ringsuite.section import section_properties

    mat = material or Material()
    props = props if props is not None else section_properties(section)
    beam_mat = Material(E=mat.E, G=mat.G_isotropic, rho=mat.rho, nu=mat.nu)
    return Ring(BeamSection.from_properties(props), beam_mat, radius, gap)


def beam_on_stations(result, ring: Ring, s: np.ndarray) -> np.ndarray:
    """Beam modes at arc ``s`` moved to the centroid line: (k, 4, ns) u, v, w, φ."""
    q = result.sample(s)
    sec = ring.section
    out = q.copy()
    out[:, 0] = q[:, 0] - sec.z_alpha * q[:, 3]
    out[:, 2] = q[:, 2] + sec.y_alpha * q[:, 3]
    return out


def pair_modes(beam_shapes: np.ndarray, solid: SolidModalResult) -> tuple[np.ndarray, ...]:
    """MAC matrix and best solid match of each beam mode.

    ``beam_shapes`` (k, 4, ns) at the solid's stations (centroid line).
    Returns (mac_matrix (k, n_solid), best index (k,), best MAC (k,)).
    """
    rg = _gyration_radius(solid)
    a = beam_shapes.copy()
    a[:, 3] *= rg
    b = np.stack([solid.u, solid.v, solid.w, rg * solid.phi], axis=1)
    m = mac(a, b)
    best = np.argmax(m, axis=1)
    return m, best, m[np.arange(len(best)), best]


def _area_polar(solid: SolidModalResult) -> tuple[float, float]:
    from ringsuite.solid.modes import centroid_line

    *_, area, ip = centroid_line(solid.mesh, solid.mode_shapes[:1])
    return area, ip


def _gyration_radius(solid: SolidModalResult) -> float:
    area, ip = _area_polar(solid)
    return math.sqrt(ip / area)


def kinetic_shares(shapes: np.ndarray, solid: SolidModalResult) -> np.ndarray:
    """Kinetic shares (k, 4) of centroid-line shapes (k, 4, ns) at the solid's stations."""
    from ringsuite.solid.modes import _station_weights

    area, ip = _area_polar(solid)
    wts = _station_weights(solid.mesh)
    e = np.stack([area * (shapes[:, 0] ** 2) @ wts, area * (shapes[:, 1] ** 2) @ wts,
                  area * (shapes[:, 2] ** 2) @ wts, ip * (shapes[:, 3] ** 2) @ wts], axis=1)
    return e / e.sum(axis=1, keepdims=True)


def compare_beam_solid(
    section: Section,
    radius: float,
    gap: float,
    bc: str = "free-free",
    n_beam: int = 6,
    n_solid: int | None = None,
    material: Material | None = None,
    props=None,
    beam_n: int | None = None,
    **solid_kwargs,
) -> ModePairs:
    """Solve the curved beam model and the 3D solid of one ring and pair their modes.

    Parameters
    ----------
    section : Section
        Section polygon [m].
    radius : float
        CENTROID radius [m].
    gap : float
        Gap arc length at the centroid radius [m].
    bc : {"free-free", "clamped-free"}
    n_beam : int
        Beam modes to pair.
    n_solid : int, optional
        Solid modes to search (default ``n_beam + 4``).
    material : Material, optional
        E, ν, ρ of both; the beam's G is E/2(1+ν).
    props : SectionProperties, optional
        Precomputed section properties.
    beam_n : int, optional
        Beam elements (default of the hermite5 discretisation).
    **solid_kwargs
        Passed to :func:`ringsuite.solid.modes.solid_modes` (``mesh``, ``size``, ``n_arc``, ...).
    """
    if n_beam < 1:
        raise RingsuiteError(f"n_beam must be >= 1, got {n_beam}")
    mat = material or Material()
    ring = beam_ring(section, radius, gap, mat, props)
    beam = solve_modes(build_model(ring, bc, "curved", "hermite5", beam_n), n_beam)
    solid = solid_modes_for_section(section, radius, gap, bc=bc, material=mat,
                                    n_modes=n_solid or n_beam + 4, **solid_kwargs)
    shapes = beam_on_stations(beam, ring, solid.s)
    m, best, best_mac = pair_modes(shapes, solid)
    return ModePairs(beam_hz=beam.frequencies_hz, beam_kinds=tuple(beam.kinds),
                     solid_index=best, solid_hz=solid.frequencies_hz[best], mac=best_mac,
                     mac_matrix=m, radius=float(radius), solid=solid,
                     beam_shares=kinetic_shares(shapes, solid))


def main(argv: list[str] | None = None) -> int:
    """Print the beam-vs-solid table of one ring (docs/solid_fea.md)."""
    import argparse

    from ringsuite.section import library_section, load_section
    from ringsuite.solid.mesh import section_centroid_radius

    ap = argparse.ArgumentParser(prog="python -m ringsuite.analysis.beam_vs_solid")
    ap.add_argument("--section", default="paper_table3", help="library name or section file")
    ap.add_argument("--radius", type=float, default=44.5e-3, help="ring radius [m]")
    ap.add_argument("--outer-radius", action="store_true", help="--radius is the outer radius")
    ap.add_argument("--gap", type=float, default=12e-3, help="gap [m]")
    ap.add_argument("--bc", choices=("free-free", "clamped-free"), default="free-free")
    ap.add_argument("--modes", type=int, default=6, help="beam modes to pair")
    ap.add_argument("--mesh", default="fine", help="solid mesh preset (ignored with --size)")
    ap.add_argument("--size", type=float, default=None, help="in-section element size [m]")
    ap.add_argument("--n-arc", type=int, default=None, help="solid elements along the arc")
    args = ap.parse_args(argv)
    try:
        sec = load_section(args.section) if args.section.lower().endswith(
            (".json", ".csv", ".dxf", ".svg")) else library_section(args.section)
        R = section_centroid_radius(args.radius, sec) if args.outer_radius else args.radius
        pairs = compare_beam_solid(sec, R, args.gap, args.bc, n_beam=args.modes,
                                   mesh=args.mesh, size=args.size, n_arc=args.n_arc)
    except RingsuiteError as exc:
        print(f"error: {exc}")
        return 2
    print(f"{sec.name or args.section}, {args.bc}, R_centroid = {1e3 * R:.4f} mm, "
          f"gap = {1e3 * args.gap:.4g} mm, solid {pairs.solid.n_dof} DOF")
    print(pairs.to_markdown())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
