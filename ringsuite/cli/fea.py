"""``ringsuite fea``: natural modes of the 3D solid ring (the "FEA substitute").

The options are those of ``modes`` (:mod:`ringsuite.cli.options`): every length on the
command line (``--rect``, ``--radius``, ``--gap``, ``--size``, ``--clamp-arc``) takes units
(``44.5mm``; a bare number is metres), ``--radius-is centroid|outer`` says what the radius
measures, and ``--units`` gives the units of the ``--section`` drawing (default: what the
file declares; a file that declares none needs them).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from ringsuite.cli import budget
from ringsuite.cli.budget import add_memory_option
from ringsuite.cli.clamp_options import clamp_params_from_options
from ringsuite.cli.interrupt import interruptible
from ringsuite.cli.options import (
    add_geometry_options,
    add_quiet_option,
    add_solid_refinement_options,
    check_gap_for_bc,
    check_start_within_max_dof,
    free_shape_note,
    json_document,
    progress_printer,
    quantity_option,
    refinement_from_options,
    ring_from_options,
    ring_inputs,
    tolerance_status,
)
from ringsuite.cli.outputs import Outputs, output_file
from ringsuite.cli.parser import int_at_least, positive_int
from ringsuite.cli.plots import Plots, add_animate_option, animate_modes, animation_paths
from ringsuite.errors import RingsuiteError
from ringsuite.solid.mesh import MESH_PRESETS
from ringsuite.solid.modes import EIGENSOLVERS, SOLID_BCS, solid_modes
from ringsuite.solid.refine import LADDERS, converged_modes

#: Relative error estimate above which ``fea`` warns that a mode is not converged
#: (docs/solid_fea.md, "How many modes a mesh gives").
LOOSE_ESTIMATE = 0.01

#: Fewest arc elements ``--n-arc`` takes: fewer put more than a quarter of the ring into one
#: element, which cannot follow even the lowest modes' few waves along the arc.
MIN_N_ARC = 4


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "fea",
        help="natural modes of the 3D solid ring (quadratic elements)",
        description="3D solid finite-element modes of the incomplete ring (isotropic, E and ν; "
        "G = E/2(1+ν)). The section centroid is placed at --radius unless --radius-is outer. "
        "Lengths accept units: 44.5mm (bare numbers are metres).",
    )
    add_geometry_options(p, props=False, rect=True, isotropic=True, free_shape=True)
    p.add_argument("--bc", choices=SOLID_BCS, default="free-free",
                   help="boundary condition (default free-free); closed: the closed ring, "
                        "with --gap 0")
    p.add_argument("--clamp-arc", default=None,
                   help="clamped arc length from θ=0, e.g. 5mm (bare numbers are metres)")
    p.add_argument("--modes", type=positive_int, default=8,
                   help="number of elastic modes (default 8)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--mesh", choices=tuple(MESH_PRESETS), default="medium",
                   help="mesh preset: a rung of the refinement ladder (default medium)")
    g.add_argument("--size",
                   help="in-section element size of a uniform quadratic mesh, e.g. 0.5mm")
    p.add_argument("--n-arc", type=int_at_least(MIN_N_ARC), default=None,
                   help=f"elements along the arc (override; at least {MIN_N_ARC})")
    add_solid_refinement_options(p)
    p.add_argument("--ladder", choices=LADDERS, default=None,
                   help="how --tol refines: rungs (the presets' ladder, section and arc "
                        "orders together; default) or directions (a section and an arc "
                        "estimate, the dominant one refined, on 4 arc elements unless "
                        "--n-arc; docs/solid_fea.md)")
    p.add_argument("--eigensolver", choices=EIGENSOLVERS, default="direct",
                   help="direct (shift-invert Lanczos on the factor of K - sigma M; default) "
                        "or two-level (a block iteration preconditioned by the factor of the "
                        "ring at section order 2: about half the memory on meshes of section "
                        "order >= 3 on quadrilateral sections, which it applies to; "
                        "docs/solid_fea.md)")
    p.add_argument("--no-estimate", action="store_true",
                   help="solve the one mesh only (no error estimate)")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.add_argument("--vtu", metavar="OUT.vtu",
                   help="write mode shapes for ParaView (frequencies as field data)")
    p.add_argument("--stl", metavar="OUT.stl", help="write the ring surface")
    p.add_argument("--ccx", metavar="OUT.inp",
                   help="write the same ring as a CalculiX deck (C3D20R / C3D15, *FREQUENCY)")
    p.add_argument("--nastran", metavar="OUT.bdf",
                   help="write the same ring as a NASTRAN SOL 103 deck (CHEXA / CPENTA, "
                        "EIGRL; .bdf, .dat or .nas)")
    add_animate_option(p)
    add_memory_option(p)
    add_quiet_option(p)
    p.set_defaults(func=run)


def _outputs(args: argparse.Namespace) -> dict:
    """The output files, checked before any computing (:mod:`ringsuite.cli.outputs`)."""
    return {"--vtu": output_file(args.vtu, "--vtu", ("vtu",), "VTK unstructured grid"),
            "--stl": output_file(args.stl, "--stl", ("stl",), "STL surface"),
            "--ccx": output_file(args.ccx, "--ccx", ("inp",), "CalculiX input deck"),
            "--nastran": output_file(args.nastran, "--nastran", ("bdf", "dat", "nas"),
                                     "NASTRAN input deck")}


def run(args: argparse.Namespace) -> int:
    if args.ladder is not None and args.tol is None:
        raise RingsuiteError(f"--ladder {args.ladder} chooses how --tol refines: give --tol "
                             "too, or drop --ladder")
    if args.eigensolver == "two-level" and args.size is not None:
        raise RingsuiteError("--eigensolver two-level needs a preset mesh (its coarse mesh "
                             "is the preset at section order 2): drop --size")
    outputs = _outputs(args)   # checked before any computing
    anim = Plots.animations(args)
    t0 = time.perf_counter()
    ring = ring_from_options(args)   # the one reading of section, radius and gap
    check_gap_for_bc(args, ring)
    tol, max_dof = refinement_from_options(args)
    size = quantity_option(args, "--size", "length")
    # the library checks each solve's estimated peak against it, before the mesh, the
    # assembly and the numeric factorisation; a --tol ladder stops at the last rung
    # that fits (ringsuite.solid.memory)
    memory = budget.memory_budget(args, budget.solid_advice(args))

    progress = progress_printer(args, "fea")

    # the solid uses E, nu, rho (G = E/2(1+nu)) of the ring's material
    clamp = clamp_params_from_options(args).get("clamp_arc")   # the one check: >= 0
    common = dict(n_arc=args.n_arc, clamp_arc=clamp, eigensolver=args.eigensolver,
                  progress=progress, memory=memory)
    conv = None
    if args.size is not None or args.no_estimate:
        if tol is not None:
            raise RingsuiteError("--tol refines the presets: it cannot be used with --size or "
                                 "--no-estimate")
        res = interruptible(solid_modes, ring, args.bc, args.modes, mesh=args.mesh,
                            size=size, **common)
    else:
        if tol is not None:
            check_start_within_max_dof(ring, args.bc, args.mesh, max_dof, n_arc=args.n_arc)
        conv = interruptible(converged_modes, ring, args.bc, args.modes, mesh=args.mesh,
                             tol=tol, max_dof=max_dof, ladder=args.ladder or "rungs",
                             **common)
        res = conv.result
    t_solve = time.perf_counter() - t0
    if conv is not None and conv.tol is None:
        rel = conv.relative_error_estimate
        loose = np.flatnonzero(rel > LOOSE_ESTIMATE)
        if loose.size:
            print(f"fea: warning: {loose.size} of {rel.size} modes (from mode "
                  f"{loose[0] + 1}) have an estimated error above {LOOSE_ESTIMATE:.0%} "
                  f"(largest {rel.max():.1%}): a finer --mesh or --tol refines",
                  file=sys.stderr)
    if args.json:
        _print_json(args, ring, res, conv, clamp, t0, t_solve,
                    animation_paths(anim, len(res.frequencies_hz)))
    else:
        _print_table(args, ring, res, conv)
    status = _write_outputs(outputs, ring, res, args.bc, args.modes, clamp)
    if anim.enabled:
        progress(f"drawing {len(res.frequencies_hz)} mode animations ...")
        animate_modes(anim, res, ring.radius, ring.gap)
    status = max(status, anim.finish())
    if conv is not None:
        return tolerance_status(conv.estimate_dict(), status)
    return status


def _write_outputs(outputs: dict, ring, res, bc: str, n_modes: int, clamp) -> int:
    """Write ``--vtu``, ``--stl``, ``--ccx``, ``--nastran`` (after the results were
    printed)."""
    mesh = res.extras.mesh
    out = Outputs()
    if outputs["--vtu"] is not None:
        from ringsuite.solid.export import write_vtu

        out.write("--vtu", outputs["--vtu"],
                  lambda p: write_vtu(p, mesh, res.shapes, res.frequencies_hz))
    if outputs["--stl"] is not None:
        from ringsuite.solid.export import write_stl

        out.write("--stl", outputs["--stl"], lambda p: write_stl(p, mesh))
    if outputs["--ccx"] is not None or outputs["--nastran"] is not None:
        from ringsuite.solid.calculix import ccx_mesh, write_ccx_deck
        from ringsuite.solid.nastran import write_nastran_deck

        deck_mesh = []  # the quadratic mesh both decks take (the same ring), made once

        def deck(p, write):
            if not deck_mesh:
                deck_mesh.append(ccx_mesh(ring, mesh, bc))
            write(p, deck_mesh[0], bc=bc, n_modes=n_modes, clamp_arc=clamp,
                  material=ring.material)
            return f"({deck_mesh[0].n_dof} DOF before the clamp)"

        out.write("--ccx", outputs["--ccx"], lambda p: deck(p, write_ccx_deck))
        out.write("--nastran", outputs["--nastran"], lambda p: deck(p, write_nastran_deck))
    return out.finish()


def _print_json(args, ring, res, conv, clamp, t0: float, t_solve: float,
                animations: list[str]) -> None:
    """The one JSON document (docs/cli_json.md)."""
    # results: the keys of `ringsuite modes --json`; the fea-only error estimates under
    # "error_estimate" alone
    results = conv.to_dict() if conv is not None else res.to_dict()
    results["clamp"] = {"clamp_arc_m": clamp, "foundation": {}}  # as `ringsuite modes`
    results["animations"] = animations  # the --animate files (as `ringsuite modes`)
    inputs = {**ring_inputs(args), "bc": args.bc, "clamp_arc_m": clamp,
              "modes": args.modes, "mesh": None if args.size else args.mesh,
              "size_m": quantity_option(args, "--size", "length"), "n_arc": args.n_arc,
              "tol": args.tol, "max_dof": args.max_dof, "ladder": args.ladder,
              "eigensolver": args.eigensolver,
              "estimate": not args.no_estimate}
    # wall times go under timings_s alone (results compare equal between runs)
    timings = {"solve": t_solve, "total": time.perf_counter() - t0,
               "solid": results["extras"].pop("timings_s", {})}
    if conv is not None:
        timings["rungs"] = [rung.pop("seconds") for rung in results["error_estimate"]["rungs"]]
        timings["rungs_cpu"] = [rung.cpu_seconds for rung in conv.rungs]
    # the material the solid used: isotropic, G = E/2(1+nu)
    material = {**ring.material.to_dict(), "G": ring.material.G_isotropic}
    print(json.dumps(json_document("fea", inputs, results, timings, ring=ring,
                                   material=material)))


def _estimated(f: float, est: float | None) -> tuple[str, str]:
    """A mode's frequency [Hz] to the digits its error estimate determines, and the
    estimate's columns (``± est``, relative): the estimate rounded up to one significant
    figure (two when it is 1), the frequency to the same decimal (at most 4; before, 4
    decimals always: "82.5967 ± 7.4137"). Without an estimate, 4 decimals and dashes."""
    from ringsuite.report.numbers import plus_minus

    if est is None or not math.isfinite(est):
        return f"{f:.4f}", f"{'-':>11} {'-':>8}"
    value, _, error = plus_minus(f, est, 4).partition(" ± ")
    return value, f"{error or f'{est:.1g}':>11} {est / f:>8.1e}"


def _print_table(args, ring, res, conv) -> None:
    """The human table: one line per mode, the estimate, the ladder."""
    ex = res.extras
    print(f"3D solid ring, section {ring.shape.name or args.section}: "
          f"R = {ex.mesh.radius * 1e3:.4g} mm (centroid), "
          f"gap = {ring.gap * 1e3:.4g} mm{free_shape_note(ring)}, {args.bc}, "
          f"{ex.n_elements} {ex.element_type}, {res.n_dof} DOF, "
          f"{res.rigid_body_modes} rigid-body modes")
    est = conv.error_estimate_hz if conv is not None else None
    print(f"{'mode':>4} {'f [Hz]':>12} {'± est [Hz]':>11} {'rel.':>8} {'kind':>13} "
          f"{'radial':>7} {'tang.':>7} {'axial':>7} {'twist':>7}")
    rows = zip(res.frequencies_hz, res.kinds, res.fractions, strict=True)
    for i, (f, kind, fr) in enumerate(rows):
        f_text, e = _estimated(f, None if est is None else est[i])
        print(f"{i + 1:>4} {f_text:>12} {e} {kind:>13} {fr[0]:>7.3f} "
              f"{fr[1]:>7.3f} {fr[2]:>7.3f} {fr[3]:>7.3f}")
    if conv is not None:
        ladder = ", ".join(f"{r.n_dof} DOF" for r in conv.rungs)
        method = conv.estimate_dict()["method"]
        note = f"; tolerance {conv.tol:g}: {conv.stop_reason}" if conv.tol is not None else ""
        print(f"error estimate ({method}) from the rungs solved: {ladder}{note}")
