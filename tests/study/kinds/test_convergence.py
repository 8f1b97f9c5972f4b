"""Convergence case kinds (section J, 3D solid) and the convergence renderer.

A tiny study with every kind runs through the runner; the checks are
independent of the code under test: the rectangle's J against the series
computed here, the fd beam's second order, P2 rates at a re-entrant corner
(uniform q ≈ 2/3) and at a rectangle (q ≈ 2), the solid's DOF count and
its upper-bound convergence.
"""

import math

import numpy as np
import pytest
import tomllib

from ringsuite.errors import RingsuiteError
from ringsuite.report.writer import render_study
from ringsuite.study import registry
from ringsuite.study.file import load_study, parse_study
from ringsuite.study.runner import run_study
from ringsuite.study.schema import validate_store
from ringsuite.study.store import open_study
from tests.paths import STUDIES

A_RECT, B_RECT = 3.244e-3, 1.067e-3

TINY = """
[study]
name = "conv_tiny"
kinds = ["beam_convergence", "solid_convergence", "section_convergence"]
renderer = "convergence"

[[case]]
id = "solid"
kind = "solid_convergence"
n_modes = 2
arc_elements = [12, 16, 20]
section_divisions = [1]
base_thick = 1
base_arc = 12

[[case]]
id = "fd"
kind = "beam_convergence"
section = "paper_table3"
discretisation = "fd"
sizes = [51, 101, 201]
n_modes = 3

[[case]]
id = "J-rect"
kind = "section_convergence"
section = "paper_rectangle"
reference = "series"
h_over_t = [0.5, 0.25, 0.125]
repeat = 1

[[case]]
id = "J-step-uniform"
kind = "section_convergence"
section = "internal_step"
grade = false
reference_rtol = 1e-6
h_over_t = [0.5, 0.25, 0.125]
repeat = 1
"""


def rectangle_j(a: float, b: float) -> float:
    n = np.arange(1, 8000, 2)
    return a * b**3 / 3 * (1 - 192 / math.pi**5 * b / a
                           * np.sum(np.tanh(n * math.pi * a / (2 * b)) / n**5))


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    out = tmp_path_factory.mktemp("conv")
    study = out / "tiny.toml"
    study.write_text(TINY)
    run_study(study, out, jobs=1, progress=False)
    return out / "conv_tiny.h5"


def test_store_validates(store):
    assert validate_store(store) == []
    s = open_study(store)
    assert set(s.cases) == {"solid", "fd", "J-rect", "J-step-uniform"}
    assert len(s.table("J_convergence")) == 6          # 2 cases x 3 meshes, stacked
    assert len(s.table("solid_convergence")) == 4      # 3 arc + 1 section meshes
    assert len(s.table("convergence")) == 3            # the beam case


def test_rectangle_j_against_the_series(store):
    c = open_study(store).case("J-rect")
    ref = rectangle_j(A_RECT, B_RECT)
    assert c.result.attrs["J_reference"].value == pytest.approx(ref, rel=1e-12, abs=0)
    J = c.result.arrays["J"].value
    err = np.abs(J / ref - 1)
    np.testing.assert_allclose(c.result.arrays["errors"].value, err, rtol=1e-9)
    assert err[-1] < 1e-5 and np.all(np.diff(err) < 0)
    assert np.all(J >= ref * (1 - 1e-12))            # the P2 J converges from above
    assert 1.6 < c.result.attrs["rate_in_nodes"].value < 2.5   # h⁴ = N⁻²


def test_reentrant_corner_limits_uniform_meshes(store):
    q = open_study(store).case("J-step-uniform").result.attrs["rate_in_nodes"].value
    assert 0.45 < q < 0.95                            # 270° corner: λ = 2/3, N^(-λ)


def test_fd_beam_is_second_order(store):
    c = open_study(store).case("fd")
    assert abs(c.result.attrs["order"].value - 2.0) < 0.1
    err = c.result.arrays["errors"].value.max(axis=1)
    assert 3.5 < err[0] / err[1] < 4.5 and 3.5 < err[1] / err[2] < 4.5   # h halves


def test_solid_dof_count_and_upper_bound_convergence(store):
    c = open_study(store).case("solid")
    a = {k: np.asarray(v.value) for k, v in c.result.arrays.items()}
    # swept hex27, structured quads: (a/b) t × t elements in the section, free-free
    n_rad = np.ceil(A_RECT / B_RECT * a["n_thick"] - 1e-9)  # ⌈3.04 t⌉ radially
    expected = 3 * (2 * n_rad + 1) * (2 * a["n_thick"] + 1) * (2 * a["n_arc"] + 1)
    np.testing.assert_array_equal(a["n_dof"], expected)
    arc = a["series"] == "arc"
    F = a["frequencies"][arc]
    assert np.all(np.diff(F, axis=0) < 0)             # conforming FE: from above
    assert np.all(F[-1] > a["reference"])             # the limit lies below the finest
    assert np.all((a["arc_order"] > 1.5) & (a["arc_order"] < 5.0))


def test_renderer_tables_from_the_store_alone(store, monkeypatch):
    def refuse(params):
        raise AssertionError("the report must not recompute")

    for name in ("beam_convergence", "solid_convergence", "section_convergence"):
        kind = registry.get_case_kind(name)
        monkeypatch.setitem(registry._KINDS, name, registry.CaseKind(name, refuse, kind.params))
    (r,) = render_study(open_study(store))
    md = r.markdown
    s = open_study(store)
    order = s.case("fd").result.attrs["order"].value
    assert f"| beam | fd, curved, free-free | {order:.1f} (h) |" in md   # orders to 0.1
    assert "| 3D solid (hex27) |" in md
    assert "| section J (P2) | paper_rectangle, graded, vs series |" in md
    assert "| section J (P2) | internal_step, uniform, vs fine |" in md
    assert "reference f*" in md and "arc order p" in md
    assert set(r.figures) == {"beam", "solid", "section"}
    # the eigensolver's switch is the store's record, not an import of the solver
    from ringsuite.modal.solve import DENSE_LIMIT
    assert s.case("fd").result.attrs["dense_limit"].value == DENSE_LIMIT
    assert f"`ringsuite.modal.solve.DENSE_LIMIT` = {DENSE_LIMIT} DOF" in md


def test_convergence_study_file_and_paper_set():
    spec = load_study(STUDIES / "convergence.toml")
    kinds = {c.kind for c in spec.cases}
    assert kinds == {"beam_convergence", "solid_convergence", "section_convergence"}
    beam = {(c.params["discretisation"], c.params["formulation"], c.params["bc"])
            for c in spec.cases if c.kind == "beam_convergence"}
    assert len(beam) == 12
    papers = tomllib.loads((STUDIES / "paper.toml").read_text())["reproduce"]["studies"]
    assert "convergence.toml" in papers


def test_bad_parameters_are_clear_errors():
    head = '[study]\nname = "x"\nkind = "{}"\n[[case]]\n'
    with pytest.raises(RingsuiteError, match=r"x\.toml:5: .*'series' needs a rectangle"):
        parse_study(head.format("section_convergence")
                    + 'reference = "series"\nsection = "napier"\n', "x.toml")
    with pytest.raises(RingsuiteError, match="base_thick = 4 must be one of"):
        parse_study(head.format("solid_convergence") + "base_thick = 4\n", "x.toml")
    with pytest.raises(RingsuiteError, match="at least 3 different meshes"):
        parse_study(head.format("solid_convergence") + "arc_elements = [10, 20, 20]\n",
                    "x.toml")


def test_cli_runs_one_blas_thread_per_process():
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    code = ("import sys, os, ringsuite.cli.main; assert 'numpy' not in sys.modules; "
            "print(os.environ['OPENBLAS_NUM_THREADS'])")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         cwd=STUDIES.parent, check=True).stdout
    assert out.strip() == "1"
    env["OPENBLAS_NUM_THREADS"] = "2"                 # a user's setting wins
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         cwd=STUDIES.parent, check=True).stdout
    assert out.strip() == "2"
