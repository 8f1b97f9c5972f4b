"""``ringsuite free-shape``: the real ring's free shape from a pressure pattern, or back.

Design (``--pattern``): a ring closed into a round bore (``--bore``, ``--closed-gap``)
pressing with a pattern at one load level (``--ft``, ``--p0`` or ``--free-gap``) → its
free shape and the design quantities. Inverse (``--contour FILE``): a measured free
running face → the pattern it presses on that bore with. docs/free_shape.md.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from ringsuite.cli.options import (
    add_bore_option,
    add_material_options,
    add_section_options,
    bore_diameter,
    drawing,
    json_document,
    material_from_options,
    material_inputs,
    naming,
    quantity_option,
)
from ringsuite.cli.plots import Plots, add_plot_option
from ringsuite.errors import RingsuiteError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "free-shape", help="free shape of a ring from a pressure pattern, or back",
        description="The free shape a ring needs to press on a round bore with a pressure "
                    "pattern (the free gap m, Ft, p0, ovality, closing stress), or the "
                    "pattern a measured free shape presses with (--contour). Thin-ring "
                    "statics, docs/free_shape.md. Lengths accept units: 89mm.")
    add_section_options(p)
    where = p.add_mutually_exclusive_group(required=True)
    add_bore_option(where)
    where.add_argument("--radius", help="or the ring's radius closed in the bore, e.g. 44.5mm "
                                        "with --radius-is outer (the bore's radius)")
    p.add_argument("--radius-is", choices=("centroid", "outer"), default=None,
                   help="what --radius measures (default centroid: D = 2 (R + e), e the "
                        "centroid-to-running-face distance; needs --radius)")
    p.add_argument("--closed-gap", default=None,
                   help="closed gap s1 in the bore (running face), e.g. 0.3mm (design only; "
                        "a contour's follows from its length)")
    p.add_argument("--pattern", default=None, metavar="uniform|fourier:c2=..|FILE",
                   help="pressure pattern: uniform (default), fourier:c2=-0.336,c4=0.05 "
                        "(q/q_mean = 1 + sum cn cos n theta, theta from the gap) or a table "
                        "file of line load against angle ('# units: deg, N/m')")
    level = p.add_mutually_exclusive_group()
    level.add_argument("--ft", default=None, help="tangential force, e.g. 20N (newtons)")
    level.add_argument("--p0", default=None, help="nominal contact pressure 2 Ft/(D h1), "
                                                  "e.g. 0.2MPa")
    level.add_argument("--free-gap", default=None, help="free gap m (running face), e.g. 12mm")
    p.add_argument("--contour", default=None, metavar="FILE",
                   help="the inverse: a measured free running face ('# format: polar' or "
                        "'cartesian', '# units: mm') -> the pattern it presses with")
    p.add_argument("--contour-units", default=None,
                   help="length units of the contour file (default: its '# units:')")
    add_material_options(p, unused={
        k: "the free shape's thin-ring statics read Young's modulus alone (docs/free_shape.md)"
        for k in ("G", "rho", "nu")})
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    add_plot_option(p, "PREFIX-free-shape.png (the free running face beside the circle with "
                       "a gap of the same length and turning, the "
                       "radial difference magnified) and PREFIX-pattern.png (q, polar)")
    p.set_defaults(func=run)


def _level(args: argparse.Namespace) -> dict:
    if args.ft is not None:
        return {"ft": quantity_option(args, "--ft", "force")}
    if args.p0 is not None:
        return {"p0": quantity_option(args, "--p0", "pressure")}
    if args.free_gap is not None:
        return {"free_gap": quantity_option(args, "--free-gap", "length")}
    return {}


def _bore(args: argparse.Namespace, outer: float) -> float:
    """D [m]: ``--bore``, or twice the running face's radius of ``--radius``."""
    if args.bore is not None:
        return bore_diameter(args)
    r = quantity_option(args, "--radius", "length")
    return 2 * (r if args.radius_is == "outer" else r + outer)


def _inputs(args: argparse.Namespace, level: dict, bore: float) -> dict:
    given = ({"radius_m": quantity_option(args, "--radius", "length"),
              "radius_is": args.radius_is or "centroid"} if args.radius is not None else {})
    return {"section": args.section, "units": args.units, **given, "bore_m": bore,
            "closed_gap_m": quantity_option(args, "--closed-gap", "length", positive=False,
                                            minimum=0),
            "pattern": args.pattern, "contour": args.contour,
            "ft_N": level.get("ft"), "p0_Pa": level.get("p0"),
            "free_gap_m": level.get("free_gap"), **material_inputs(args)}


def run(args: argparse.Namespace) -> int:
    plots = Plots.from_args(args)   # checked before any computing
    t0 = time.perf_counter()
    from ringsuite.free_shape.design import DesignSection

    if args.props is not None:
        raise RingsuiteError("--props has no section extents (the running face, the axial "
                             "height): the free shape needs --section")
    if args.radius_is is not None and args.radius is None:
        raise RingsuiteError(f"--radius-is {args.radius_is} says what --radius measures; "
                             "--bore gives the bore itself: drop --radius-is")
    if args.contour_units is not None and args.contour is None:
        raise RingsuiteError("--contour-units gives the units of a --contour file; there is "
                             "no --contour")
    level = _level(args)
    section = drawing(args)
    ds = DesignSection.from_section(section)
    inputs = _inputs(args, level, _bore(args, ds.outer))
    material = material_from_options(args)
    if args.contour is not None:
        if args.pattern is not None or level or args.closed_gap is not None:
            raise RingsuiteError("--contour gives the free shape: --pattern, --closed-gap and "
                                 "the load level (--ft, --p0, --free-gap) are for a design")
        return _inverse(args, plots, inputs, ds, material, t0)
    return _design(args, plots, inputs, ds, material, level, t0)


def _design(args, plots, inputs, ds, material, level, t0) -> int:
    from ringsuite.free_shape.design import design_free_shape
    from ringsuite.free_shape.pattern import UNIFORM, parse_pattern

    if inputs["closed_gap_m"] is None:
        raise RingsuiteError("--closed-gap is required for a design (the gap of the ring "
                             "closed in the bore, e.g. 0.3mm)")
    with naming("--pattern", args.pattern):
        pattern = UNIFORM if args.pattern is None else parse_pattern(args.pattern)
    design = design_free_shape(inputs["bore_m"], inputs["closed_gap_m"], pattern, ds,
                               material.E, **level)
    t_design = time.perf_counter() - t0
    if plots.enabled:
        _draw(plots, design.free_shape, design.bore, ds.outer, design.line_load,
              design.theta_tip, f"{pattern.name} design")
    if args.json:
        print(json.dumps(json_document(
            "free-shape", inputs, {"mode": "design", **design.to_dict()},
            {"design": t_design, "total": time.perf_counter() - t0},
            material=material.to_dict()), indent=2))
        return plots.finish()
    print(design.summary())
    return plots.finish()


def _inverse(args, plots, inputs, ds, material, t0) -> int:
    from pathlib import Path

    from ringsuite.free_shape.contour import (
        contour_free_shape,
        installed_resolution,
        read_contour,
    )
    from ringsuite.free_shape.installed import installed_pattern

    points = read_contour(args.contour, units=args.contour_units)
    fit = contour_free_shape(points, ds.outer, name=Path(args.contour).name)
    inst = installed_pattern(fit.free_shape, inputs["bore_m"], ds, material.E)
    res = installed_resolution(points, fit, inst, ds, material.E)
    t_total = time.perf_counter() - t0
    if plots.enabled:
        _draw(plots, fit.free_shape, inst.bore, ds.outer, inst.line_load, inst.theta_tip,
              Path(args.contour).name)
    if args.json:
        print(json.dumps(json_document(
            "free-shape", inputs,
            {"mode": "contour", "contour": fit.to_dict(), **_resolved_dict(inst, res)},
            {"total": t_total}, material=material.to_dict()), indent=2))
        return plots.finish()
    print(f"contour {args.contour}: {fit.points} points, fitted r(psi) of degree {fit.degree}, "
          f"residual RMS {fit.residual_rms * 1e6:.3g} um")
    print(f"  developed length L {fit.free_shape.length * 1e3:.6g} mm, free gap m "
          f"{fit.free_shape.gap(ds.outer) * 1e3:.5g} mm (running face)")
    print("\n".join(_installed_lines(inst, res, ds)))
    return plots.finish()


def _installed_lines(inst, res, ds) -> list[str]:
    """The inverse's results to what the contour resolves (``res``): a value below its
    resolution is 0, not round-off printed as a number (a circle of the bore's radius
    printed Ft -1.5213e-08 N and "the ring lifts off there")."""
    from ringsuite.report.numbers import plain, resolved

    th = np.linspace(inst.theta_tip, 2 * math.pi - inst.theta_tip, 721)
    q = inst.line_load(th)
    ft = resolved(inst.tangential_force, res.tangential_force)
    p0 = resolved(inst.p0 / 1e6, 2e-6 * res.tangential_force / (inst.bore * ds.axial_height))
    lines = [f"  in a {inst.bore * 1e3:.5g} mm bore: closed gap {inst.closed_gap * 1e3:.5g} mm, "
             f"Ft {ft} N, p0 {p0} MPa"]
    if np.abs(q).max() <= res.line_load:
        lines.append(f"  line load q: 0 everywhere within ±{plain(res.line_load)} N/m (what the "
                     "contour resolves): it presses on nothing")
    else:
        lift = "  (negative: the ring lifts off there)" if q.min() < -res.line_load else ""
        lines.append(f"  line load q: mean {resolved(inst.mean_line_load, res.line_load)} N/m, "
                     f"{resolved(q.min(), res.line_load)} .. {resolved(q.max(), res.line_load)}"
                     f" N/m{lift}")
    m0, m1 = (resolved(m, res.tip_moment) for m in inst.tip_moments)
    lines.append(f"  moments at the tips {m0}, {m1} N m (0 for a shape a line load closes; "
                 f"resolved to ±{plain(res.tip_moment)} N m)")
    return lines


def _resolved_dict(inst, res) -> dict:
    """``inst.to_dict()`` with each value below its resolution 0.0 and the resolutions
    beside them (``resolution``)."""
    out = inst.to_dict()

    def snap(x, r):
        return 0.0 if abs(x) <= r else x

    ft = snap(out["tangential_force_N"], res.tangential_force)
    out.update(tangential_force_N=ft, p0_Pa=out["p0_Pa"] if ft else 0.0,
               mean_line_load_N_per_m=snap(out["mean_line_load_N_per_m"], res.line_load),
               min_line_load_N_per_m=snap(out["min_line_load_N_per_m"], res.line_load),
               tip_moments_Nm=[snap(m, res.tip_moment) for m in out["tip_moments_Nm"]])
    installed = out["installed"]
    installed["line_load_N_per_m"] = [snap(q, res.line_load)
                                      for q in installed["line_load_N_per_m"]]
    installed["moment_Nm"] = [snap(m, res.tip_moment) for m in installed["moment_Nm"]]
    out["resolution"] = res.to_dict()
    return out


def _draw(plots, shape, bore, outer, line_load, theta_tip, title) -> None:
    from ringsuite.free_shape.plot import free_shape_figure, pattern_figure

    th = np.linspace(theta_tip, 2 * math.pi - theta_tip, 721)
    plots.save({"free-shape": free_shape_figure(shape, bore, outer, title),
                "pattern": pattern_figure(th, line_load(th), title)})
