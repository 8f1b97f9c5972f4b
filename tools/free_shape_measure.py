"""The table of docs/free_shape.md, "The beam against the solid along the free shape".

    nice python tools/free_shape_measure.py                 # tol 5e-4, max_dof 120 000
    nice python tools/free_shape_measure.py --tol 1e-3 --max-dof 60000 --mesh coarse

The paper's ring (``paper_table3`` section, paper steel; the beam with G = E/2(1+ν), the
solid's) designed in an 89 mm bore with a closed gap of 0.3 mm and a free gap of 11.92 mm
on the running face, for three pressure patterns: uniform, 1 − 0.336 cos 2θ and
1 + 0.336 cos 2θ. For each, free-free and clamped-free, the curved beam along the free
shape (its κ(s)) beside the 3D solid swept along the same free centroid line, refined
up the preset ladder (:func:`ringsuite.solid.refine.converged_modes`) until every
frequency's error estimate is below ``--tol`` or the next rung would exceed
``--max-dof``; modes paired by MAC on the centroid line. Prints one Markdown table, the
solid's ladder and stop reason per case on stderr and below the table.
"""

from __future__ import annotations

import argparse
import sys
import time

from ringsuite.analysis.beam_vs_solid import compare_beam_solid
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM, fourier_pattern
from ringsuite.materials import Material
from ringsuite.section import library_section

BORE, CLOSED_GAP, FREE_GAP = 89e-3, 0.3e-3, 11.92e-3
PATTERNS = {"uniform": UNIFORM, "1 − 0.336 cos 2θ": fourier_pattern({2: -0.336}),
            "1 + 0.336 cos 2θ": fourier_pattern({2: 0.336})}


def paper_free_shape(pattern):
    """The free shape of the paper's ring designed for ``pattern`` (module docstring)."""
    section = library_section("paper_table3")
    design = design_free_shape(BORE, CLOSED_GAP, pattern, DesignSection.from_section(section),
                               Material().E, free_gap=FREE_GAP)
    return section, design.free_shape


def measure(name: str, pattern, bc: str, args) -> tuple[list[str], str]:
    """Table rows of one pattern and bc, and the solid's ladder line."""
    section, shape = paper_free_shape(pattern)
    t0 = time.perf_counter()
    pairs = compare_beam_solid(
        section, None, None, bc, n_beam=6, free_shape=shape, tol=args.tol,
        max_dof=args.max_dof, mesh=args.mesh,
        progress=lambda m: print(f"  {name}, {bc}: {m}", file=sys.stderr, flush=True))
    seconds = time.perf_counter() - t0
    est = pairs.solid_relative_error
    rows = []
    for n, (i, kind, fb, j, fs, d, mac) in enumerate(pairs.rows()):
        same = "yes" if pairs.solid.kinds[j - 1] == kind else "**no**"
        rows.append(f"| {name} | {bc} | {i} | {kind} | {same} | {fb:.3f} | {fs:.3f} | "
                    f"{100 * est[n]:.3f} % | {100 * d:+.3f} % | {mac:.4f} |")
    e = pairs.solid_estimate
    ladder = ", ".join(f"{r['n_dof']}" for r in e["rungs"])
    line = (f"- {name}, {bc}: rungs {ladder} DOF, {e['stop_reason']} ({seconds:.0f} s); "
            f"largest |beam − solid| {100 * abs(pairs.difference).max():.3f} %, "
            f"largest solid estimate {100 * est.max():.3f} %")
    return rows, line


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tol", type=float, default=5e-4)
    p.add_argument("--max-dof", type=int, default=120_000)
    p.add_argument("--mesh", default="medium", help="starting rung (default medium)")
    p.add_argument("--pattern", choices=tuple(PATTERNS), action="append", default=None)
    p.add_argument("--bc", choices=("free-free", "clamped-free"), action="append",
                   default=None)
    args = p.parse_args(argv)
    rows, notes = [], []
    for name in args.pattern or PATTERNS:
        for bc in args.bc or ("free-free", "clamped-free"):
            r, line = measure(name, PATTERNS[name], bc, args)
            print(line, file=sys.stderr, flush=True)
            rows += r
            notes.append(line)
    print("| pattern | bc | mode | kind (beam) | solid's plane the same | beam [Hz] "
          "| solid [Hz] | solid ± (est.) | beam − solid | MAC |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    print()
    print("\n".join(notes))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
