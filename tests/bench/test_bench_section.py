"""Benchmark: ringsuite's section pipeline versus sectionproperties (opt-in).

    python -m pytest -m bench --benchmark-enable tests/bench/test_bench_section.py -s

Both sides run the full pipeline (mesh + geometric + warping) on the same
polygon, at meshes that give J to the stated relative accuracy, in the same
process. The sectionproperties settings (uniform maximum element area, and
for the re-entrant section a hand-graded compound mesh around the corner) were
calibrated with ``python tests/bench/test_bench_section.py`` (it prints the error of
every candidate); ringsuite runs with ``rtol`` equal to the target accuracy.
Reference J: the series for the rectangle; for the ring sections ringsuite at
rtol=1e-9, cross-checked against sectionproperties' finest calibration mesh.
The test asserts both sides reach the accuracy and records the time ratio.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np
import pytest
from shapely.geometry import Polygon, box

from ringsuite.section import library_section, section_properties

# sectionproperties settings: case -> {tol: mesh spec}; a float is a uniform max element
# area [mm²]; a tuple (w0, levels, a_far, decay) grades nested boxes of half-width
# w0 4^-k around the re-entrant corner with element areas a_far decay^k
# (decay 0.115 follows h ~ r^0.78, the P2 grading for a 270° corner)
SP_MESH = {
    "paper_rectangle": {1e-4: 0.015, 1e-6: 0.0015},
    "taper_face": {1e-4: 0.015, 1e-6: 0.0013},
    "keystone_points": {1e-4: 0.02, 1e-6: 0.0015},
    "internal_step": {1e-6: (0.4, 6, 0.001, 0.115)},
}
CASES = [(name, tol) for name, tols in SP_MESH.items() for tol in tols]


def _series_rect(a: float, b: float) -> float:
    a, b = max(a, b), min(a, b)
    n = np.arange(1, 800, 2)
    s = np.sum(np.tanh(n * math.pi * a / (2 * b)) / n**5)
    return a * b**3 / 3 * (1 - 192 / math.pi**5 * b / a * s)


_REF: dict[str, float] = {}


def reference_J(name: str) -> float:
    """Reference J [mm⁴] of a library section."""
    if name not in _REF:
        if name == "paper_rectangle":
            _REF[name] = _series_rect(3.244, 1.067)
        else:
            _REF[name] = section_properties(library_section(name), rtol=1e-9).J * 1e12
    return _REF[name]


def _mm_polygon(name: str) -> Polygon:
    s = library_section(name)
    return Polygon(s.outer * 1e3, [h * 1e3 for h in s.holes])


def run_sectionproperties(name: str, spec) -> float:
    """Full sectionproperties pipeline in mm; returns J [mm⁴]."""
    from sectionproperties.analysis.section import Section as SPSection
    from sectionproperties.pre.geometry import CompoundGeometry, Geometry

    poly = _mm_polygon(name)
    if isinstance(spec, float):
        geom = Geometry(poly)
        geom.create_mesh(mesh_sizes=[spec])
    else:
        w0, levels, a_far, decay = spec
        s = library_section(name)
        from ringsuite.section.mesh import reentrant_corners

        cy, cz = reentrant_corners(s)[0][0] * 1e3
        pieces, sizes, inner = [], [], None
        rest = poly
        for k in range(levels):
            w = w0 * 0.25**k
            b = box(cy - w, cz - w, cy + w, cz + w)
            outer_piece = rest.difference(b)
            if not outer_piece.is_empty:
                pieces.append(outer_piece)
                sizes.append(a_far * decay**k)
            rest = rest.intersection(b)
            inner = rest
        pieces.append(inner)
        sizes.append(a_far * decay**levels)
        geoms = []
        for p, a in zip(pieces, sizes, strict=True):
            for part in getattr(p, "geoms", [p]):
                if part.area > 0:
                    geoms.append((Geometry(part), a))
        geom = CompoundGeometry([g for g, _ in geoms])
        geom.create_mesh(mesh_sizes=[a for _, a in geoms])
    sec = SPSection(geom)
    sec.calculate_geometric_properties()
    sec.calculate_warping_properties()
    return float(sec.get_j())


def run_ringsuite(name: str, tol: float) -> float:
    return section_properties(library_section(name), rtol=tol).J * 1e12


def _best_time(fn, repeat: int) -> tuple[float, float]:
    best, value = math.inf, math.nan
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


@pytest.mark.bench
@pytest.mark.parametrize(("name", "tol"), CASES)
def test_section_pipeline_vs_sectionproperties(benchmark, name, tol):
    pytest.importorskip("sectionproperties")
    ref = reference_J(name)
    j_rs = benchmark.pedantic(run_ringsuite, args=(name, tol), rounds=3, iterations=1)
    t_rs, _ = _best_time(lambda: run_ringsuite(name, tol), 3)
    t_sp, j_sp = _best_time(lambda: run_sectionproperties(name, SP_MESH[name][tol]), 2)
    err_rs, err_sp = abs(j_rs / ref - 1), abs(j_sp / ref - 1)
    ratio = t_sp / t_rs
    benchmark.extra_info.update(
        {"tol": tol, "err_ringsuite": err_rs, "err_sectionproperties": err_sp,
         "t_ringsuite": t_rs, "t_sectionproperties": t_sp, "speedup": ratio})
    print(f"\n{name} tol={tol:g}: ringsuite {t_rs:.3f} s (err {err_rs:.1e}), "
          f"sectionproperties {t_sp:.3f} s (err {err_sp:.1e}), ratio {ratio:.1f}x")
    assert err_rs <= tol
    assert err_sp <= tol
    assert ratio >= 5.0  # the goal of issue 2 (measured 9-20x under load)


def _calibrate(names: list[str]) -> None:  # pragma: no cover - manual tool
    for name in names:
        ref = reference_J(name)
        print(name, "reference J [mm^4] =", repr(ref))
        specs = ([0.04, 0.02, 0.01, 0.005, 0.0025, 0.0015, 0.001]
                 if name != "internal_step" else
                 [(0.4, 6, 0.001, 0.115), (0.4, 6, 0.0007, 0.115)])
        for spec in specs:
            t, j = _best_time(lambda spec=spec, name=name: run_sectionproperties(name, spec), 1)
            print(f"  {spec}: err {abs(j / ref - 1):.2e}  {t:.2f} s")


if __name__ == "__main__":  # pragma: no cover
    _calibrate(sys.argv[1:] or list(SP_MESH))
