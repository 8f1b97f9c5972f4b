"""Closed rings across thickness: the converged 3D solid beside both beams (issue 23).

    python tools/closed_ring_measure.py [--out FILE.md] [--tol 1e-4] [--sides 16]
        [--h-over-r 0.01 0.03 ...] [--sections rectangle round] [--max-dof N]

For each section and each h/R the closed ring (gap 0, centroid radius R = 50 mm, steel
E = 200 GPa, ν = 0.3, ρ = 7850 kg/m³, G = E/2(1+ν) in both models):

* the 3D solid ``converged_modes(ring, "closed", tol=...)``, the preset ladder climbed until
  every estimate is below ``tol`` (or ``max_dof``: the table says what it reached);
* the curved beam without and with shear deformation, ``build_model(ring, "closed",
  shear=False / True)`` on 32 quintic Hermite elements, ``solve_modes``;
* every mode labelled by its plane (kinetic energy) and its circumferential order n (the
  dominant Fourier order of its centroid line,
  :meth:`ringsuite.modal.fractions.CentroidLine.circumferential_orders`); the pairs
  (cos nθ / sin nθ) of n = 2–6 of each plane compared by frequency, beam/solid − 1.

Sections: a ring-like rectangle, radial depth h × axial 1.1/3.2 h (the paper's
3.2 × 1.1 mm ring, scaled so that depth/R = h/R), and a round section of diameter h, a
regular polygon of ``--sides`` sides meshed with P2 triangles (its section mesh is set by
the polygon's vertices and does not refine up the ladder: the tool re-solves the thickest
round ring on a uniform P2 mesh of size h/8 and prints the change, the section's share of
the error). The round section's vanishing warping constant is dropped by the beam itself
(``WARPING_NEGLIGIBLE``); each beam's model-error estimate per pair is returned beside it.

Each case runs in a fresh process: its wall time and peak resident memory are the case's.
Writes the Markdown table to ``--out`` (default: stdout only).
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

RADIUS = 0.05
H_OVER_R = (0.01, 0.03, 0.05, 0.1, 0.15)
ORDERS = (2, 3, 4, 5, 6)
PLANES = ("in-plane", "out-of-plane")
AXIAL_OVER_RADIAL = 1.1 / 3.2
BEAM_ELEMENTS = 32
#: Solid modes solved: the round section's n = 2-6 pairs of both planes and the n = 0, 1
#: modes a thick ring adds; the flat rectangle's out-of-plane pairs up to n ≈ 10 lie
#: below its in-plane n = 6.
N_SOLID = {"rectangle": 36, "round": 26}
#: Arc elements (odd, docs/solid_fea.md "Closed rings"): the presets' 9 for both.
N_ARC = {"rectangle": 9, "round": 9}


def section_of(kind: str, h: float, sides: int):
    """The rectangle (radial h, axial 1.1/3.2 h) or the round polygon of diameter h [m]."""
    from ringsuite.section import Section

    if kind == "rectangle":
        return Section.rectangle(h, AXIAL_OVER_RADIAL * h)
    th = 2 * np.pi * np.arange(sides) / sides
    return Section.from_points(0.5 * h * np.c_[np.cos(th), np.sin(th)], units="m",
                               name=f"round{sides}")


def pair_table(result, line, values=None) -> dict:
    """{(plane, n): mean of the pair's ``values`` (default: the frequencies [Hz])} for n in
    ORDERS, from a ModalResult."""
    orders = line.circumferential_orders()
    kinds = np.asarray(result.kinds)
    values = result.frequencies_hz if values is None else np.asarray(values)
    out = {}
    for plane in PLANES:
        for n in ORDERS:
            f = values[(kinds == plane) & (orders == n)]
            out[(plane, n)] = float(f[:2].mean()) if f.size >= 2 else math.nan
    return out


def solve_case(kind: str, h_over_r: float, tol: float, sides: int, max_dof: int,
               n_solid: int | None = None) -> dict:
    """One ring: the converged solid, both beams, the wall time and peak memory.

    ``n_solid`` modes of both models (default :data:`N_SOLID` of the section: enough for
    n = 2-6 of both planes; fewer serve lower orders).
    """
    from ringsuite.analysis.beam_vs_solid import beam_ring
    from ringsuite.beam.model import build_model
    from ringsuite.beam.modes import beam_centroid_line, solve_modes
    from ringsuite.materials import Material
    from ringsuite.solid.refine import converged_modes

    t0 = time.perf_counter()
    mat = Material(E=200e9, rho=7850.0, nu=0.3)
    ring = beam_ring(section_of(kind, h_over_r * RADIUS, sides), RADIUS, 0.0, mat)
    n_solid = n_solid or N_SOLID[kind]
    conv = converged_modes(ring, "closed", n_solid, mesh="medium", tol=tol,
                           max_dof=max_dof, n_arc=N_ARC[kind])
    solid = conv.result
    t_solid = time.perf_counter() - t0
    est_by_mode = conv.relative_error_estimate
    orders = solid.centroid_line.circumferential_orders()
    kinds = np.asarray(solid.kinds)
    est = {}
    for p in PLANES:
        for n in ORDERS:
            sel = est_by_mode[(kinds == p) & (orders == n)]
            est[(p, n)] = float(sel.max()) if sel.size else math.nan
    beams, errors = {}, {}
    for shear in (False, True):
        model = build_model(ring, "closed", n=BEAM_ELEMENTS, shear=shear)
        res = solve_modes(model, n_solid)
        line = beam_centroid_line(model, res.shapes)
        beams[shear] = pair_table(res, line)
        errors[shear] = pair_table(res, line, res.extras.model_error)
    return {"kind": kind, "h_over_r": h_over_r, "solid": pair_table(solid, solid.centroid_line),
            "estimate": est, "beam": beams[False], "beam_shear": beams[True],
            "model_error": errors[False], "model_error_shear": errors[True],
            "stop_reason": conv.stop_reason, "n_dof": int(solid.n_dof),
            "worst_estimate": float(np.max(est_by_mode)),
            "rungs": [(r.spec.level, int(r.n_dof), float(r.seconds)) for r in conv.rungs],
            "seconds": time.perf_counter() - t0, "solid_seconds": t_solid,
            "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}


def section_check(h_over_r: float, sides: int, spec) -> dict:
    """The round ring at rung ``spec`` and with the section refined (``tri_n_thick`` 6:
    P2 triangles of size h/6 inside the polygon), the same arc: the change is the
    section mesh's share of the error, which the ladder's estimate does not see."""
    from dataclasses import replace

    from ringsuite.analysis.beam_vs_solid import beam_ring
    from ringsuite.materials import Material
    from ringsuite.solid.modes import solid_modes

    mat = Material(E=200e9, rho=7850.0, nu=0.3)
    ring = beam_ring(section_of("round", h_over_r * RADIUS, sides), RADIUS, 0.0, mat)
    out = {}
    for name, s in (("preset", spec), ("refined", replace(spec, tri_n_thick=6))):
        res = solid_modes(ring, "closed", N_SOLID["round"], mesh=s, n_arc=N_ARC["round"])
        out[name] = pair_table(res, res.centroid_line)
        out[name + "_cells"] = len(res.extras.mesh.section_cells)
        out[name + "_dof"] = int(res.n_dof)
    return out


def _pct(x: float) -> str:
    return "—" if not math.isfinite(x) else f"{100 * x:+.2f}"


def markdown(cases: list[dict], tol: float, check: dict | None, command: str) -> str:
    """The measured table: per section, h/R, plane and order n."""
    lines = [f"Command: `{command}` (solid tolerance {tol:g}).", "",
             "| section | h/R | plane | n | solid [Hz] | solid est. | beam − solid [%] | "
             "shear beam − solid [%] |", "|---|---|---|---|---|---|---|---|"]
    for c in cases:
        for plane in PLANES:
            for n in ORDERS:
                fs = c["solid"][(plane, n)]
                lines.append(
                    f"| {c['kind']} | {c['h_over_r']:g} | {plane} | {n} | {fs:.5g} | "
                    f"{c['estimate'][(plane, n)]:.1e} | {_pct(c['beam'][(plane, n)] / fs - 1)} | "
                    f"{_pct(c['beam_shear'][(plane, n)] / fs - 1)} |")
    lines += ["", "| section | h/R | solid stop | rungs (level: DOF, s) | finest DOF | case wall "
              "[s] | peak RSS [MiB] |", "|---|---|---|---|---|---|---|"]
    for c in cases:
        rungs = ", ".join(f"{lv}: {dof}, {t:.1f}" for lv, dof, t in c["rungs"])
        lines.append(f"| {c['kind']} | {c['h_over_r']:g} | {c['stop_reason']} | {rungs} | "
                     f"{c['n_dof']} | {c['seconds']:.1f} | {c['peak_mib']:.0f} |")
    if check is not None:
        lines += ["", f"Round section mesh check at h/R = {check['h_over_r']:g}: "
                  f"{check['preset_cells']} P2 cells ({check['preset_dof']} DOF) -> "
                  f"{check['refined_cells']} ({check['refined_dof']} DOF), same arc; "
                  "relative change per (plane, n):", ""]
        lines.append(", ".join(
            f"{p[:2]} {n}: {check['refined'][(p, n)] / check['preset'][(p, n)] - 1:+.1e}"
            for p in PLANES for n in ORDERS))
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=None, help="write the Markdown table here")
    ap.add_argument("--tol", type=float, default=1e-4)
    ap.add_argument("--sides", type=int, default=16, help="sides of the round polygon")
    ap.add_argument("--h-over-r", type=float, nargs="+", default=list(H_OVER_R))
    ap.add_argument("--sections", nargs="+", default=["rectangle", "round"],
                    choices=("rectangle", "round"))
    ap.add_argument("--max-dof", type=int, default=120_000)
    ap.add_argument("--no-section-check", action="store_true")
    args = ap.parse_args(argv)
    cases = []
    for kind in args.sections:
        for x in args.h_over_r:
            # a fresh process per case: its peak memory is the case's own
            with ProcessPoolExecutor(max_workers=1) as pool:
                c = pool.submit(solve_case, kind, x, args.tol, args.sides, args.max_dof).result()
            print(f"{kind} h/R={x:g}: {c['stop_reason']}, {c['n_dof']} DOF, {c['seconds']:.1f} s, "
                  f"{c['peak_mib']:.0f} MiB", file=sys.stderr, flush=True)
            cases.append(c)
    check = None
    rounds = [c for c in cases if c["kind"] == "round"]
    if rounds and not args.no_section_check:
        from ringsuite.solid.mesh import mesh_level

        thick = max(rounds, key=lambda c: c["h_over_r"])
        with ProcessPoolExecutor(max_workers=1) as pool:
            check = pool.submit(section_check, thick["h_over_r"], args.sides,
                                mesh_level(thick["rungs"][-1][0])).result()
        check["h_over_r"] = thick["h_over_r"]
    command = "python tools/closed_ring_measure.py " + " ".join(argv or sys.argv[1:])
    text = markdown(cases, args.tol, check, command.strip())
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
