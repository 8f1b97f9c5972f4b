"""``ringsuite compare``: the curved beam beside the 3D solid, modes paired by MAC.

Both models see the same polygon, centroid radius, gap (or free shape, ``--free-shape``:
the beam's κ(s), the solid swept along the free centroid line), E, ν and ρ; the beam uses
the solid's shear modulus G = E/2(1+ν) (see
:func:`ringsuite.analysis.beam_vs_solid.compare_beam_solid`).
"""

from __future__ import annotations

import argparse
import json
import time

from ringsuite.cli import budget
from ringsuite.cli.budget import add_memory_option
from ringsuite.cli.compare_in_bore import (
    add_solid_contact_option,
    check_in_bore_options,
    run_compare_in_bore,
)
from ringsuite.cli.in_bore import add_in_bore_options, in_bore_requested
from ringsuite.cli.interrupt import interruptible
from ringsuite.cli.options import (
    add_clamp_arc_options,
    add_geometry_options,
    add_quiet_option,
    add_shear_option,
    add_solid_refinement_options,
    check_beam_resolves,
    check_gap_for_bc,
    check_start_within_max_dof,
    clamp_params_from_options,
    free_shape_note,
    json_document,
    progress_printer,
    refinement_from_options,
    ring_from_options,
    ring_inputs,
    tolerance_status,
)
from ringsuite.cli.parser import positive_int
from ringsuite.errors import RingsuiteError
from ringsuite.solid.mesh import MESH_PRESETS
from ringsuite.solid.modes import SOLID_BCS


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "compare", help="beam model vs 3D solid of one ring, modes paired by MAC",
        description="Solve the curved beam and the 3D solid of the same ring and print their "
        "modes side by side (beam G = E/2(1+ν), the solid's).")
    add_geometry_options(p, props=False, isotropic=True, free_shape=True)
    p.add_argument("--bc", choices=SOLID_BCS, default="free-free",
                   help="boundary condition (default free-free); closed: the closed ring, "
                        "with --gap 0")
    p.add_argument("--modes", type=positive_int, default=6,
                   help="beam modes to pair (default 6)")
    p.add_argument("--mesh", default="fine", choices=tuple(MESH_PRESETS),
                   help="solid mesh preset (default fine); with --estimate or --tol the "
                        "starting rung of the refinement ladder")
    p.add_argument("--estimate", action="store_true",
                   help="solve the solid on the preset and the two rungs below it and print "
                        "its error estimate next to each solid frequency")
    add_solid_refinement_options(p, " (implies --estimate)")
    add_shear_option(p)
    add_clamp_arc_options(p, foundation=False)  # the solid's clamp arc is rigid
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    add_memory_option(p)
    add_quiet_option(p)
    add_in_bore_options(p, "the installed beam's and the installed 3D solid's modes in a "
                           "bore of diameter D, e.g. 89mm, paired by MAC (a --free-shape is "
                           "designed for it unless --bore says otherwise)")
    add_solid_contact_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ringsuite.analysis.beam_vs_solid import compare_beam_solid

    check_in_bore_options(args)
    if in_bore_requested(args):
        return interruptible(run_compare_in_bore, args)
    t0 = time.perf_counter()
    ring = ring_from_options(args)
    check_gap_for_bc(args, ring)
    tol, max_dof = refinement_from_options(args)
    # checked by the library before each solid's mesh, assembly and factorisation
    memory = budget.memory_budget(args, budget.solid_advice(args))
    clamp_arc = clamp_params_from_options(args).get("clamp_arc")
    if clamp_arc is not None and args.bc != "clamped-free":
        raise RingsuiteError("--clamp-arc applies to --bc clamped-free only")
    # the beam's grid (pair_with_solid's) resolves the --modes asked, before the solid
    # solves --modes + 4 (500 modes on the fine mesh ran minutes, then the beam's 22)
    check_beam_resolves(args.modes, ring, args.bc, "curved", "hermite5", None, refine="",
                        clamp_arc=clamp_arc, shear=args.shear)
    progress = progress_printer(args, "compare")
    progress(f"solving the beam and the 3D solid ({args.mesh} mesh) ...")
    extra = {"memory": memory}
    if args.estimate or tol is not None:
        if tol is not None:
            check_start_within_max_dof(ring, args.bc, args.mesh, max_dof)
        extra.update(estimate=True, tol=tol, max_dof=max_dof, progress=progress)
    # a free-shape ring is given by its free shape alone (its radius and gap follow)
    circle = (None, None) if ring.free_shape is not None else (ring.radius, ring.gap)
    pairs = interruptible(compare_beam_solid, ring.shape, *circle, args.bc,
                          n_beam=args.modes, material=ring.material, mesh=args.mesh,
                          clamp_arc=clamp_arc, shear=args.shear, free_shape=ring.free_shape,
                          **extra)
    name = ring.shape.name or args.section
    if args.json:
        inputs = {**ring_inputs(args), "bc": args.bc, "clamp_arc_m": clamp_arc,
                  "modes": args.modes, "mesh": args.mesh, "estimate": bool(args.estimate),
                  "tol": args.tol, "max_dof": args.max_dof,
                  "shear": pairs.beam.extras.model.shear}
        results = {
            "bc": args.bc, "clamp_arc_m": clamp_arc, "solid_n_dof": int(pairs.solid.n_dof),
            "pairs": pairs.pair_records(),
            **({} if pairs.solid_estimate is None
               else {"solid_error_estimate": pairs.solid_estimate})}
        # both models take G = E/2(1+nu), the solid's (isotropic elasticity)
        material = {**ring.material.to_dict(), "G": ring.material.G_isotropic}
        timings = {"total": time.perf_counter() - t0}
        if "solid_error_estimate" in results:   # wall times under timings_s alone
            est_dict = dict(results["solid_error_estimate"])
            est_dict["rungs"] = [dict(r) for r in est_dict["rungs"]]
            timings["rungs"] = [r.pop("seconds", None) for r in est_dict["rungs"]]
            results["solid_error_estimate"] = est_dict
        print(json.dumps(json_document("compare", inputs, results, timings, ring=ring,
                                       material=material)))
        return tolerance_status(pairs.solid_estimate or {})
    print(f"{name}, {args.bc}, R_centroid = {1e3 * ring.radius:.4f} mm, "
          f"gap = {1e3 * ring.gap:.4g} mm{free_shape_note(ring)}, solid {pairs.solid.n_dof} DOF"
          + ("" if pairs.solid_estimate is None else
             f", solid error estimate by {pairs.solid_estimate['method']} "
             f"({pairs.solid_estimate['stop_reason']})")
          + "; beam G = E/2(1+nu)")
    print(pairs_table(pairs))
    return tolerance_status(pairs.solid_estimate or {})


def pairs_table(pairs) -> str:
    """The pairs (:class:`~ringsuite.analysis.beam_vs_solid.ModePairs`) as a Markdown
    table; with the solid's error estimate, the solid's frequency ± it and the difference
    to the same relative decimal (:func:`ringsuite.report.numbers.plus_minus`): a coarse
    solid ± 8.9 % printed "beam − solid -1.692 %" before, digits its estimate does not
    determine."""
    from ringsuite.report.numbers import plus_minus

    est = pairs.solid_relative_error
    if est is None:
        return pairs.to_markdown()
    lines = ["| beam mode | kind | beam [Hz] | solid mode | solid [Hz] | solid ± (est.) | "
             "beam − solid | MAC |", "|---|---|---|---|---|---|---|---|"]
    for n, (i, k, fb, j, fs, d, m) in enumerate(pairs.rows()):
        err = float(pairs.solid_error_hz[n])
        diff = plus_minus(100 * d, 100 * est[n], 3).partition(" ± ")[0]
        lines.append(f"| {i} | {k} | {fb:.3f} | {j} | {plus_minus(fs, err, 3)} | "
                     f"{100 * est[n]:.2g} % | {'+' * (d > 0 and diff.strip('0.') != '')}"
                     f"{diff} % | {m:.4f} |")
    return "\n".join(lines)
