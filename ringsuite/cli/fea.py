"""``ringsuite fea``: natural modes of the 3D solid ring (the "FEA substitute").

Lengths on the command line (``--rect``, ``--radius``, ``--gap``, ``--size``,
``--clamp-arc``) are in ``--units`` (default m). ``--section`` is a section
file read by :func:`ringsuite.section.load_section` (JSON, CSV, DXF, SVG) or
a shipped library name (``ringsuite.section.library_names()``); its coordinates are in
the units the file declares (JSON ``units``, CSV ``# units:``, DXF
``$INSUNITS``, SVG ``width``/``viewBox``; a file that declares none needs them) unless
``--section-units`` says otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys

from ringsuite.cli.options import add_material_options, material_from_options
from ringsuite.section import Section, load_section
from ringsuite.solid.mesh import MESH_PRESETS, rectangle
from ringsuite.solid.modes import solid_modes_for_section
from ringsuite.units import length_scale


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "fea",
        help="natural modes of the 3D solid ring (quadratic elements)",
        description="3D solid finite-element modes of the incomplete ring (isotropic, E and ν; "
        "G = E/2(1+ν)). The section centroid is placed at --radius unless --outer-radius.",
    )
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument(
        "--section", metavar="FILE|NAME",
        help="section file (.json, .csv, .dxf, .svg) or shipped section name",
    )
    src.add_argument(
        "--rect", nargs=2, type=float, metavar=("WIDTH_RADIAL", "HEIGHT_AXIAL"),
        help="rectangular section (in --units)",
    )
    p.add_argument("--units", default="m", help="length units of the command line (default m)")
    p.add_argument(
        "--section-units", default=None,
        help="units of the --section file's coordinates (default: what the file declares)",
    )
    p.add_argument("--radius", type=float, required=True, help="centroid radius R")
    p.add_argument(
        "--outer-radius", action="store_true",
        help="--radius is the outer radius of the ring, not the centroid radius",
    )
    p.add_argument("--gap", type=float, required=True, help="gap arc length at R (0: closed ring)")
    p.add_argument("--bc", choices=("free-free", "clamped-free"), default="free-free")
    p.add_argument("--clamp-arc", type=float, default=None, help="clamped arc length from θ=0")
    p.add_argument("--modes", type=int, default=8, help="number of elastic modes (default 8)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--mesh", choices=tuple(MESH_PRESETS), default="medium")
    g.add_argument("--size", type=float, help="in-section element size (in --units)")
    p.add_argument("--n-arc", type=int, default=None, help="elements along the arc (override)")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.add_argument("--vtu", metavar="OUT.vtu", help="write mode shapes for ParaView")
    p.add_argument("--stl", metavar="OUT.stl", help="write the ring surface")
    add_material_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    k = length_scale(args.units)
    if args.section:
        section = load_section(args.section, args.section_units)
    else:
        section = Section(rectangle(args.rect[0] * k, args.rect[1] * k), name="rectangle")

    def progress(msg: str) -> None:
        print(f"fea: {msg}", file=sys.stderr, flush=True)

    material = material_from_options(args)  # the solid uses E, nu, rho (G = E/2(1+nu))
    res = solid_modes_for_section(
        section, args.radius * k, args.gap * k, material=material,
        radius_is="outer" if args.outer_radius else "centroid", bc=args.bc, n_modes=args.modes,
        mesh=args.mesh, size=None if args.size is None else args.size * k,
        clamp_arc=None if args.clamp_arc is None else args.clamp_arc * k,
        n_arc=args.n_arc, progress=progress,
    )
    ex = res.extras
    radius = ex.mesh.radius
    if args.vtu:
        from ringsuite.solid.export import write_vtu

        write_vtu(args.vtu, ex.mesh, res.shapes, res.frequencies_hz)
        progress(f"wrote {args.vtu}")
    if args.stl:
        from ringsuite.solid.export import write_stl

        write_stl(args.stl, ex.mesh)
        progress(f"wrote {args.stl}")
    if args.json:
        out = res.to_dict()  # the keys of `ringsuite modes --json`
        out["ring"] = {"radius_m": radius, "gap_m": args.gap * k,
                       "length_m": radius * ex.mesh.arc_angle, "section": section.name}
        out["material"] = material.to_dict()
        print(json.dumps(out))
        return 0
    print(f"3D solid ring, section {section.name or args.section}: "
          f"R = {radius * 1e3:.4g} mm (centroid), "
          f"gap = {args.gap * k * 1e3:.4g} mm, {args.bc}, "
          f"{ex.n_elements} {ex.element_type}, {res.n_dof} DOF, "
          f"{res.rigid_body_modes} rigid-body modes")
    print(f"{'mode':>4} {'f [Hz]':>12} {'kind':>13} {'radial':>7} {'tang.':>7} "
          f"{'axial':>7} {'twist':>7}")
    rows = zip(res.frequencies_hz, res.kinds, res.fractions, strict=True)
    for i, (f, kind, fr) in enumerate(rows):
        print(f"{i + 1:>4} {f:>12.3f} {kind:>13} {fr[0]:>7.3f} {fr[1]:>7.3f} "
              f"{fr[2]:>7.3f} {fr[3]:>7.3f}")
    return 0
