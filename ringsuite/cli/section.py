"""``ringsuite section FILE``: section properties of a drawing or point list."""

from __future__ import annotations

import argparse
import json
import math

from ringsuite.cli import budget
from ringsuite.cli.budget import add_memory_option
from ringsuite.cli.interrupt import interruptible
from ringsuite.cli.options import add_quiet_option, drawing, progress_printer
from ringsuite.cli.parser import fraction, poisson_ratio, positive_float
from ringsuite.cli.plots import Plots, add_plot_option
from ringsuite.errors import RingsuiteError
from ringsuite.section import section_properties
from ringsuite.section.readers import DEFAULT_CHORD_TOL


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "section",
        help="section properties (A, I, J, shear centre, Gamma, shear areas) of a section file",
        description="Compute A, centroid, second moments, principal axes, the torsion "
        "constant J, the shear centre, the warping constant Gamma and the shear areas of a "
        "section file (.json, .csv, .dxf, .svg).",
    )
    p.add_argument("file", help="section file (.json, .csv, .dxf or .svg)")
    p.add_argument("--units", default=None,
                   help="length units of the file (m, mm, cm, um, in); default: the file's "
                   "declared units, else m (JSON/CSV) or mm (DXF/SVG)")
    p.add_argument("--chord-tol", type=positive_float, default=None, metavar="M",
                   help="chord tolerance for arcs and splines in DXF/SVG drawings [m] "
                   f"(default {DEFAULT_CHORD_TOL:g}; refused for JSON and CSV point lists)")
    p.add_argument("--rtol", type=fraction, default=1e-6,
                   help="target relative error of J, in (0, 1) (default 1e-6)")
    p.add_argument("--nu", type=poisson_ratio, default=0.3,
                   help="Poisson's ratio for the elasticity shear centre (default 0.3)")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    add_memory_option(p)
    add_quiet_option(p)
    add_plot_option(p, "PREFIX-section.png (the section, its mesh, centroid, shear centre "
                       "and principal axes)")
    p.set_defaults(func=run)


def _table(props) -> str:
    """The properties for people, to the digits the method determines (the report's section
    table's rules, :func:`ringsuite.report.section.section_rows`): the exact polygon
    integrals to fixed decimals in mm (a round-off Iyz of 3e-17 mm⁴ prints 0.00000), J, the
    shear centre and Is to the digits their error bounds give; --json keeps the SI values."""
    from ringsuite.report.numbers import fixed, to_error

    mm, mm2, mm4 = 1e3, 1e6, 1e12
    yc, zc = props.centroid
    ys, zs = props.shear_centre
    yt, zt = props.shear_centre_trefftz
    ey, ez = (mm * e for e in props.shear_centre_error_estimate)
    ya, za = mm * props.y_alpha, mm * props.z_alpha
    e_is = 2 * mm2 * props.area * (abs(ya) * ey + abs(za) * ez)
    e_j = mm4 * props.J_error_estimate
    rel = props.J_error_estimate / props.J
    e_dj = rel * props.J * mm4 * math.sqrt(props.area * mm2)   # J's error times the size [mm⁵]
    rows = [
        ("area A", fixed(props.area * mm2, 6), "mm²"),
        ("centroid (y, z)", f"({fixed(yc * mm, 6)}, {fixed(zc * mm, 6)})", "mm"),
        ("Iyy = ∫z² dA", fixed(props.Iyy * mm4, 6), "mm⁴"),
        ("Izz = ∫y² dA", fixed(props.Izz * mm4, 6), "mm⁴"),
        ("Iyz = ∫yz dA", fixed(props.Iyz * mm4, 6, sign=True), "mm⁴"),
        ("I11 (major)", fixed(props.I11 * mm4, 6), "mm⁴"),
        ("I22 (minor)", fixed(props.I22 * mm4, 6), "mm⁴"),
        ("principal angle", fixed(math.degrees(props.principal_angle), 4), "deg"),
        ("torsion constant J", to_error(props.J * mm4, e_j, 7), "mm⁴"),
        ("  J error estimate", f"{rel:.1e}", "relative"),
        ("  dJ_dk (ring: J + dJ_dk/R)", to_error(props.dJ_dk * 1e15, e_dj, 7, sign=True),
         "mm⁵"),
        ("shear centre (y, z)", f"({to_error(ys * mm, ey, 6)}, {to_error(zs * mm, ez, 6)})",
         "mm"),
        ("  Trefftz (y, z)", f"({to_error(yt * mm, ey, 6)}, {to_error(zt * mm, ez, 6)})", "mm"),
        ("y_alpha, z_alpha", f"({to_error(ya, ey, 6, sign=True)}, "
                             f"{to_error(za, ez, 6, sign=True)})", "mm"),
        ("Is (about shear centre)", to_error(props.Is * mm4, e_is, 6), "mm⁴"),
        ("warping constant Gamma", f"{props.Gamma * 1e18:.6g}", "mm⁶"),
        ("shear area y (radial)", f"{props.shear_area_y * mm2:.6g}", "mm²"),
        ("shear area z (axial)", f"{props.shear_area_z * mm2:.6g}", "mm²"),
        ("  shear coupling", to_error(props.shear_coupling, rel, 6, sign=True), ""),
        ("mesh", f"{props.mesh_elements} P2 triangles, {props.mesh_nodes} nodes", ""),
    ]
    width = max(len(r[0]) for r in rows)
    lines = [f"section {props.name}  (nu = {props.nu:g}; to the digits the method determines; "
             f"SI values with --json)"]
    lines += [f"  {name:<{width}}  {value}  {unit}".rstrip() for name, value, unit in rows]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    plots = Plots.from_args(args)   # checked before any computing
    chord_tol = DEFAULT_CHORD_TOL
    if args.chord_tol is not None:
        from pathlib import Path

        from ringsuite.section.library import library_suffix

        kind = Path(args.file).suffix.lower() or library_suffix(args.file)
        if kind not in (".dxf", ".svg"):
            raise RingsuiteError(f"--chord-tol applies to the arcs of DXF and SVG drawings; "
                                 f"{args.file} is a {kind or 'section'} point list")
        chord_tol = args.chord_tol
    section = drawing(args, args.file, chord_tol=chord_tol)
    from ringsuite.section.geometry import geometric_properties
    from ringsuite.section.mesh import thickness_scale

    vertices = sum(len(loop) for loop in section.loops)
    budget.check(args, f"the torsion meshes of {section.name} ({vertices} vertices, wall "
                       f"{thickness_scale(section) * 1e3:.3g} mm) at --rtol {args.rtol:g}",
                 budget.section_bytes(geometric_properties(section).area,
                                      thickness_scale(section), args.rtol, vertices),
                 "a larger --rtol" + (" or --chord-tol" if args.chord_tol is not None else ""))
    progress = progress_printer(args, "section")
    progress(f"computing properties of {section.name} ...")
    # Ctrl-C at once, also inside the sparse solve of a fine J mesh (cli/interrupt.py)
    props = interruptible(section_properties, section, rtol=args.rtol, nu=args.nu,
                          progress=progress)
    if args.json:
        print(json.dumps(props.to_dict()))
    else:
        print(_table(props))
    if plots.enabled:
        from ringsuite.section.plot import section_figure

        plots.save({"section": section_figure(section, props)}, dpi=150)
    return plots.finish()
