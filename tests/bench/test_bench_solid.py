"""Opt-in: accuracy/cost of the 'fine' preset on the paper's ring, and long verification runs."""

import math
import subprocess
import sys

import numpy as np
import pytest

from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.convergence import convergence_study
from ringsuite.solid.modes import solid_modes

B, H, R, GAP = 3.244e-3, 1.067e-3, 44.5e-3, 10e-3


@pytest.mark.bench
def test_bench_paper_ring_fine_preset(benchmark):
    """First 8 elastic modes of the paper's rectangle, free-free, to 0.1 % (goal < 10 s, < 2 GB)."""
    res = benchmark.pedantic(
        solid_modes, args=(Ring.from_section(Section.rectangle(B, H), R, GAP),),
        kwargs={"mesh": "fine"},
        rounds=1, iterations=1,
    )
    # reference from refinement in both directions (Richardson along the arc)
    st = convergence_study(
        Ring.from_section(Section.rectangle(B, H), R, GAP),
        arc_elements=(80, 100, 130),
        section_divisions=(2, 3),
        base_arc=50,
    )
    err = res.frequencies_hz / st.reference_hz - 1
    # peak memory of one fine solve in a fresh process: VmHWM of its own address space
    # (ru_maxrss is not usable here: Linux carries the forking parent's peak RSS across
    # exec into it, which reported pytest's 2 GB after the section benchmark)
    code = (
        "from ringsuite.ring import Ring; from ringsuite.section import Section; "
        "from ringsuite.solid.modes import solid_modes; "
        f"solid_modes(Ring.from_section(Section.rectangle({B}, {H}), {R}, {GAP}), mesh='fine'); "
        "print(next(int(l.split()[1]) for l in open('/proc/self/status') "
        "if l.startswith('VmHWM')))"
    )
    rss_kb = int(
        subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout.strip()
    )
    benchmark.extra_info.update(
        {
            "n_dof": res.n_dof,
            "timings": res.extras.timings,
            "peak_rss_mb": rss_kb / 1024,
            "max_rel_error": float(np.abs(err).max()),
            "frequencies_hz": res.frequencies_hz.tolist(),
        }
    )
    assert res.rigid_body_modes == 6
    assert np.all(np.abs(err) < 1e-3), err
    assert rss_kb / 1024 < 2048


@pytest.mark.slow
def test_closed_ring_hoppe_fine():
    """Closed thin ring, finer mesh: n = 2, 3 within 0.3 %, n = 4 within 0.6 % of Hoppe."""
    br, ha, radius, mat = 1e-3, 1.5e-3, 40e-3, Material()
    res = solid_modes(
        Ring.from_section(Section.rectangle(br, ha), radius, 0.0),
        "closed",
        n_modes=12,
        size=br / 2,
        n_arc=144,
    )
    a, b = max(br, ha), min(br, ha)
    series = sum(math.tanh(k * math.pi * a / (2 * b)) / k**5 for k in range(1, 60, 2))
    j = a * b**3 / 3 * (1 - 192 / math.pi**5 * b / a * series)
    area, izz, iyy = br * ha, br**3 * ha / 12, br * ha**3 / 12
    ip = [f for f, k in zip(res.frequencies_hz, res.kinds, strict=True) if k == "in-plane"]
    op = [f for f, k in zip(res.frequencies_hz, res.kinds, strict=True) if k != "in-plane"]
    for i, n in enumerate((2, 3, 4)):
        c = mat.E / (mat.rho * area * radius**4) * n**2 * (n**2 - 1) ** 2
        f_ip = math.sqrt(c * izz / (n**2 + 1)) / (2 * math.pi)
        f_op = math.sqrt(c * iyy / (n**2 + mat.E * iyy / (mat.G_isotropic * j))) / (2 * math.pi)
        # the thin-ring formulas neglect shear and rotary inertia, ∝ (n t / R)²: the solid
        # falls below them by 0.34 % at n = 4 out-of-plane
        tol = 3e-3 if n < 4 else 6e-3
        assert ip[2 * i] == pytest.approx(f_ip, rel=tol)
        assert op[2 * i] == pytest.approx(f_op, rel=tol)


@pytest.mark.slow
def test_section_refinement_converges_from_above():
    rows = [
        solid_modes(
            Ring.from_section(Section.rectangle(B, H), R, GAP), n_modes=8, size=H / t, n_arc=40
        )
        for t in (1, 2, 3)
    ]
    f = np.array([r.frequencies_hz for r in rows])
    assert np.all(np.diff(f, axis=0) <= 1e-9 * f[0])
    # a triangulated (wedge18) section converges to the same limit as the structured one
    tri = solid_modes(
        Ring.from_section(Section.rectangle(B, H), R, GAP),
        n_modes=8,
        size=H / 3,
        n_arc=40,
        cell="tri",
    )
    np.testing.assert_allclose(tri.frequencies_hz, f[-1], rtol=2e-3)
