"""Numbers quoted in docs/bore.md: the installed ring against thin-ring closed forms.

    OPENBLAS_NUM_THREADS=1 python tools/bore_measure.py

Prints (1) the designed ring's installed pattern against its thin-ring design, for the paper
section and rectangles scaled down (a/R → 0), with and without shear; (2) the circular free
ring's tip force, back load and largest gap against the thin-ring lift-off solution;
(3) closed-ring conformability against Dunaevsky's A_n at the paper's a/R and thin;
(4) the cost of one installed state; (5) the split ring's conformability per order and
phase against Dunaevsky (and its multiplier-grid convergence); (6) the designed pattern in
the thin limit against the multiplier grid. Run one part: ``python tools/bore_measure.py 5``.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import brentq

from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation, conformability
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import fourier_pattern
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, library_section

D, MAT = 89e-3, Material()
BETA = brentq(lambda b: math.sin(b) * (2 - math.cos(b)) - b, 1.0, 3.0)


def sections():
    yield "paper_table3", library_section("paper_table3"), 1.0
    for s in (1.0, 0.25, 0.0625):
        yield f"rectangle x{s:g}", Section.rectangle(3.244e-3 * s, 1.067e-3 * s), s


def pattern_vs_design():
    print("(1) designed ring 1 - 0.336 cos 2θ, Ft = 12 N x scale^4: max |q/q_design - 1|")
    for name, sec, s in sections():
        ds = DesignSection.from_section(sec)
        des = design_free_shape(D, 0.3e-3, fourier_pattern({2: -0.336}), ds, MAT.E,
                                ft=12.0 * s**4)
        ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
        row = [name, f"e/R = {ds.outer / (D / 2 - ds.outer):.4f}"]
        for shear in (False, None):
            r = Installation(ring, D, shear=shear).solve(Bore(D))
            err = r.line_load / des.line_load(r.angle) - 1
            mid = err[(r.angle > r.angle[0] + 0.1) & (r.angle < r.angle[-1] - 0.1)]
            row.append(f"{'shear' if shear is None else 'no shear'}: all {np.abs(err).max():.2e}"
                       f" away from tips {np.abs(mid).max():.2e} tip F {r.tip_forces[0]:.3g} N"
                       f" Ft {r.tangential_force / des.tangential_force - 1:+.2e}")
        print("  " + "; ".join(row))


def circular_vs_thin():
    print("(2) circular free ring (outer radius D/2 + 0.6 mm x scale, gap 12 mm), no shear")
    for name, sec, _ in sections():
        ds = DesignSection.from_section(sec)
        Rf = D / 2 - ds.outer + 0.6e-3
        inst = Installation(Ring.from_section(sec, Rf, 12e-3, material=MAT), D, shear=False)
        r = inst.solve(Bore(D))
        R, EI = inst.ref.radius, MAT.E * inst.ring.section.Izz
        M0 = EI * (1 / R - 1 / Rf)
        tip, q0 = M0 / (R * math.sin(BETA)), M0 / (R * D / 2)
        c, sb, cb = R**2 * M0 / EI, math.sin(BETA), math.cos(BETA)
        phi = np.linspace(0, BETA, 4001)
        b = -(1 - cb + BETA * cb / (2 * sb)) / sb
        umax = np.abs(c * (1 + phi * np.cos(phi) / (2 * sb) - np.cos(phi) + b * np.sin(phi))).max()
        back = r.line_load[np.argmin(np.abs(r.angle - math.pi))]
        lit = r.light_gaps[0]
        print(f"  {name}: tip {r.tip_forces[0] / tip - 1:+.2e}, back q {back / q0 - 1:+.2e}, "
              f"largest gap {r.largest_gap / umax - 1:+.2e} ({umax * 1e6:.4g} um), light to "
              f"{math.degrees(lit[1]):.2f} deg (thin {math.degrees(inst.ref.theta_tip + BETA):.2f})"
              f", swaps {r.swaps}")


def dunaevsky():
    print("(3) closed ring, gas 1 bar: conformability / Dunaevsky A_n - 1, n = 2..8")
    for name, (a, h) in (("paper rectangle", (3.244e-3, 1.067e-3)),
                         ("a/R = 5.6e-4", (0.025e-3, 1e-3))):
        R = D / 2 - a / 2
        inst = Installation(Ring.from_section(Section.rectangle(a, h), R, 0.0, material=MAT), D,
                            shear=False, elements=96, intervals=96)
        bore = Bore(D, gas_pressure=1e5)
        q0 = 1e5 * h * (R - a / 2) / (D / 2)
        EI = MAT.E * a**3 * h / 12
        vals = [conformability(inst, bore, n) / (q0 * R**4 / (EI * (n * n - 1) ** 2)) - 1
                for n in range(2, 9)]
        print(f"  {name}: " + " ".join(f"{v:+.2e}" for v in vals))


def cost():
    sec = library_section("paper_table3")
    ring = Ring.from_section(sec, 45.1e-3, 12e-3, radius_is="outer", material=MAT)
    for _ in range(2):
        t0 = time.perf_counter()
        inst = Installation(ring, D)
        t1 = time.perf_counter()
        r = inst.solve(Bore(D, ((2, 5e-6, 0.0),)))
        t2 = time.perf_counter()
    print(f"(4) paper ring circular, 89 mm bore, n=2 5 um: setup {1e3 * (t1 - t0):.0f} ms, "
          f"solve {1e3 * (t2 - t1):.0f} ms ({r.swaps} swaps)")


def split_conformability():
    from ringsuite.bore.conformability import conformability_limit, preload

    print("(5) paper_table3, free shape uniform (R 44.5 mm, gap 11.9 mm), 89 mm bore, no shear:"
          " A / Dunaevsky, tip light arc and gap at A; crest | trough at the gap")
    ring = Ring.from_section(library_section("paper_table3"), 44.5e-3, 11.9e-3,
                             material=MAT).with_free_shape("uniform", 0.3e-3, D)
    for iv in (60, 120):
        inst = Installation(ring, D, shear=False, intervals=iv)
        q0 = preload(inst, Bore(D))
        print(f"  {iv} intervals, q0 = {q0:.4g} N/m")
        for n in range(2, 13):
            cells = []
            for ph in (0.0, math.pi / n):
                c = conformability_limit(inst, Bore(D), n, ph, q0=q0)
                cells.append(f"{c.amplitude / c.dunaevsky:.4f} ({math.degrees(c.tip_arc):.0f} "
                             f"deg, {c.tip_gap * 1e6:.3g} um, {c.solves} solves)")
            print(f"    n = {n:2d}: A_D {c.dunaevsky * 1e6:.4g} um  " + " | ".join(cells))


def thin_designed():
    print("(6) rectangle x scale designed for a pattern (thin statics), no shear: max |q/q_d - 1|")
    for pat in ({}, {2: -0.336}):
        for s in (0.0625, 0.015625):
            sec = Section.rectangle(3.244e-3 * s, 1.067e-3 * s)
            ds = DesignSection.from_section(sec)
            des = design_free_shape(D, 0.3e-3, fourier_pattern(pat), ds, MAT.E, ft=12.0 * s**4)
            ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
            row = []
            for iv in (120, 240, 480):
                r = Installation(ring, D, shear=False, intervals=iv,
                                 elements=96 if iv < 480 else 192).solve(Bore(D))
                err = np.abs(r.line_load / des.line_load(r.angle) - 1).max()
                row.append(f"{iv}: {err:.2e}{' light' if r.light_gaps else ''}")
            print(f"  {pat or 'uniform'} e/R = {ds.outer / (D / 2 - ds.outer):.2e}: "
                  + ", ".join(row))


PARTS = (pattern_vs_design, circular_vs_thin, dunaevsky, cost, split_conformability,
         thin_designed)

if __name__ == "__main__":
    import sys

    for k in sys.argv[1:] or range(1, len(PARTS) + 1):
        PARTS[int(k) - 1]()
