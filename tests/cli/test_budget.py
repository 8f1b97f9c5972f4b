"""Resources estimated before they are spent (issue 20): at a budget of 1 GB every
command that allocates by its options refuses the oversized request within 2 s, with one
error line naming the estimate and the option to change; the estimates follow the
measured laws of ringsuite/cli/budget.py."""

import importlib
import time

import numpy as np
import pytest

from ringsuite.cli import budget
from ringsuite.cli.main import build_parser, main
from ringsuite.cli.sweep import _params as sweep_params
from ringsuite.errors import RingsuiteError

RING = ["--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm"]

#: (id, argv, words of the error line); each at --max-memory 1GB
CASES = [
    ("sweep-rate", ["sweep", *RING, "--rate", "10MHz", "--out", "s.h5"], ["--rate"]),
    ("sweep-duration", ["sweep", *RING, "--duration", "1e6s", "--out", "s.h5"],
     ["--duration"]),
    ("modes-nodes", ["modes", *RING, "--nodes", "200000"], ["200000 nodes", "--nodes"]),
    # the Lanczos basis of 2k + 1 vectors (a 4.70 GiB NumPy traceback before)
    ("modes-modes", ["modes", *RING, "--nodes", "3000", "--modes", "5000"],
     ["5000 modes", "--modes"]),
    # the installed beam's dense compliances: 1.5 GB at 1500 elements (the free beam's
    # law said 0.4 GB and let it run)
    # a free shape's pre-stressed in-bore stiffness is dense: elements² (an 8 GB
    # ArrayMemoryError traceback at 500 before)
    ("modes-in-bore-free-shape", ["modes", *RING, "--free-shape", "uniform", "--in-bore",
                                  "89mm", "--nodes", "500"], ["500 elements", "--nodes"]),
    # the held mean plane (pre-stress, no groove) makes the reduced K dense on the circle
    # too: 8.5 GB at 500 elements past a linear estimate (counted as the free shape's)
    ("modes-in-bore-mean-plane", ["modes", *RING, "--in-bore", "89mm", "--nodes", "500"],
     ["500 elements", "--nodes"]),
    ("modes-in-bore", ["modes", *RING, "--in-bore", "89mm", "--groove-stiffness", "1e9",
                       "--nodes", "1500"], ["installed beam of 1500 elements", "--nodes"]),
    ("fea-n-arc", ["fea", *RING, "--n-arc", "100000"], ["3D solid", "--n-arc"]),
    ("fea-size", ["fea", *RING, "--size", "0.01mm"], ["3D solid", "--size"]),
    ("compare-mesh", ["compare", *RING, "--mesh", "finer"], ["3D solid", "--mesh"]),
    ("section-rtol", ["section", "paper_table3", "--rtol", "1e-12"], ["--rtol 1e-12"]),
    # the plain sweep (347 MB estimated, 271 MB measured) passes at 1 GB; its truncation
    # check of 1 s (2.83 GB measured) does not
    ("sweep-truncation", ["sweep", *RING, "--check-truncation", "1s", "--out", "s.h5"],
     ["truncation check of 1 s", "all 686 modes", "--check-truncation"]),
    ("analyse-order", ["analyse", "rec.csv", "--excitation", "x", "--response", "y",
                       "--max-order", "100000"], ["order 100000", "--max-order"]),
]


@pytest.fixture(scope="module", autouse=True)
def warm():
    """Imports and the memoised section properties: the 2 s are the command's own."""
    from ringsuite.section import library_section, section_properties

    for name in ("sweep", "modes", "fea", "compare", "section", "analyse"):
        importlib.import_module(f"ringsuite.cli.{name}")
    importlib.import_module("ringsuite.study.kinds.sweep")
    section_properties(library_section("paper_table3"))


@pytest.mark.parametrize("argv, words", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_refused_within_two_seconds_at_1_gb(argv, words, tmp_path, monkeypatch, capsys):
    t = np.arange(2000) / 1000.0
    np.savetxt(tmp_path / "rec.csv", np.column_stack([t, np.sin(40 * t), np.cos(40 * t)]),
               delimiter=",", header="t,x,y", comments="")
    monkeypatch.chdir(tmp_path)
    t0 = time.process_time()   # CPU, not wall: the refusal comes before the work
    assert main([*argv, "--max-memory", "1GB"]) == 2
    assert time.process_time() - t0 < 2.0
    errors = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1
    for w in ("would need about", "above the memory budget of 1 GB", "--max-memory", *words):
        assert w in errors[0], (w, errors[0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rec.csv"]


def test_sizes_read_with_units():
    assert budget.parse_bytes("1GB") == 1e9
    assert budget.parse_bytes("512MiB") == 512 * 2**20
    assert budget.parse_bytes("2e9") == 2e9
    for bad in ("-1GB", "0", "1 parsec", ""):
        with pytest.raises(RingsuiteError, match="--max-memory"):
            budget.parse_bytes(bad)


def test_the_default_budget_is_a_share_of_the_available_memory():
    class Args:
        max_memory = None

    avail = budget.available_memory()
    assert 0 < avail < 1e15
    assert budget.budget(Args()) == pytest.approx(budget.DEFAULT_FRACTION * avail, rel=0.2)


def test_the_budget_stays_inside_the_process_address_space_limit(monkeypatch):
    """Under ``prlimit --as`` (``ulimit -v``) the machine's free memory is not what the
    process may map: the budget is the limit minus what is mapped already."""
    import resource

    with open("/proc/self/status", encoding="ascii") as f:
        vm = next(float(ln.split()[1]) * 1024 for ln in f if ln.startswith("VmSize:"))
    # (1 GB above what this process maps now: a test process that ran solid solves maps
    # 2-4 GB of address space, thread arenas mostly, so a fixed 3 GB limit was below it)
    limit = int(vm) + 1_000_000_000
    monkeypatch.setattr(resource, "getrlimit", lambda what: (limit, limit))
    left = budget._address_space_left()
    assert 0 <= left <= limit - 0.9 * vm
    assert budget.available_memory() <= left
    monkeypatch.setattr(resource, "getrlimit",
                        lambda what: (resource.RLIM_INFINITY, resource.RLIM_INFINITY))
    assert budget._address_space_left() == float("inf")


def test_a_drawing_s_vertices_count_in_the_section_estimate():
    """The J mesh is graded down to a polygon's short edges: SECTION_NODES_PER_VERTEX
    nodes per vertex on top of the area term (docs/resources.md)."""
    base = budget.section_bytes(4.3e-6, 0.95e-3, 1e-6)
    more = budget.section_bytes(4.3e-6, 0.95e-3, 1e-6, vertices=10_000)
    assert more - base == pytest.approx(
        10_000 * budget.SECTION_NODES_PER_VERTEX * budget.SECTION_BYTES_PER_NODE)


def test_estimates_follow_their_laws():
    """Linear in samples and DOF; the section mesh grows as rtol^(-1/2) (h ∝ rtol^(1/4)),
    the LSCF matrices as the order squared."""
    base = budget.BASE_BYTES
    s1, s2 = (budget.sweep_bytes(d, 8000.0, 2000.0) - base for d in (10.0, 40.0))
    assert s2 == pytest.approx(4 * s1)
    a1, a2 = (budget.section_bytes(3.5e-6, 1.07e-3, r) - base for r in (1e-6, 1e-8))
    assert a2 == pytest.approx(10 * a1)
    o1, o2 = (budget.lscf_bytes(p - 1, 1) - base for p in (100, 1000))
    assert o2 == pytest.approx(100 * o1)
    # the measured peaks the constants were fitted to (docs/resources.md), within 2x
    assert 0.5 < budget.sweep_bytes(10.0, 8000.0, 2000.0) / 274e6 < 2
    assert 0.5 < budget.beam_bytes(16000) / 1845e6 < 2
    # 3000 elements, 5000 modes: ARPACK asked NumPy for a (63021, 10013) float64 basis
    assert budget.beam_bytes(3000, 5000) - budget.beam_bytes(3000) > 63021 * 10013 * 8
    assert 0.5 < budget.section_bytes(3.486e-6, 1.067e-3, 1e-9) / 916e6 < 2


@pytest.mark.parametrize("elements, measured", [(250, 410e6), (500, 663e6), (1000, 1185e6),
                                               (2000, 2189e6)])
def test_the_in_bore_estimate_is_above_its_measured_peak(elements, measured):
    """``modes --in-bore 89mm --groove-stiffness 1e9 --nodes N --modes 4`` on paper_table3,
    peak RSS (docs/resources.md): the estimate at or above it, within 1.2x."""
    assert 1.0 <= budget.in_bore_bytes(elements, 4) / measured < 1.2


@pytest.mark.parametrize("elements, measured", [(100, 617e6), (200, 1632e6), (300, 3226e6)])
def test_a_free_shape_s_in_bore_estimate_is_above_its_measured_peak(elements, measured):
    """``modes --free-shape uniform --in-bore 89mm --nodes N`` (8 modes, pre-stress on) on
    paper_table3, peak RSS: its stiffness is dense, the peak grows as N²; the estimate at
    or above it, within 1.2x (the circle's law alone said 0.31-0.53 GB)."""
    assert 1.0 <= budget.in_bore_bytes(elements, 8, dense=True) / measured < 1.2


@pytest.mark.parametrize("elements, measured", [(96, 525.6e6), (150, 988.9e6),
                                               (250, 2302e6)])
def test_the_held_mean_plane_s_estimate_is_above_its_measured_peak(elements, measured):
    """``modes --section paper_table3 --radius 45.1mm --radius-is outer --gap 12mm
    --in-bore 89mm --nodes N --modes 10`` (the circle, pre-stress on, no groove), peak RSS:
    the mean plane held makes the reduced stiffness dense, the peak grows as N² as the free
    shape's; the estimate at or above it, within 1.2x (``--nodes 2000`` passed a linear
    estimate to the kernel's OOM kill at 21.7 GB). The condition is the modes' own."""
    from ringsuite.bore.modes import holds_mean_plane

    assert holds_mean_plane(True, 0.0) and not holds_mean_plane(True, 1e9)
    assert not holds_mean_plane(False, 0.0)
    assert 1.0 <= budget.in_bore_bytes(elements, 10, dense=True) / measured < 1.2


def test_the_plain_sweep_fits_the_budget_its_truncation_check_exceeds():
    """The 1 GB refusal of ``--check-truncation 1s`` above is the check's own."""
    assert budget.sweep_bytes(10.0, 8000.0, 2000.0) < 0.5e9


@pytest.mark.parametrize("window, rate, measured", [(0.05, 8000.0, 302e6), (0.1, 8000.0, 434e6),
                                                    (0.2, 8000.0, 698e6), (1.0, 8000.0, 2.83e9),
                                                    (0.2, 4000.0, 712e6)])
def test_the_truncation_check_estimate_follows_the_measured_peaks(window, rate, measured):
    """Peak RSS of ``sweep`` (paper_table3, 44.5 mm, 12 mm gap) with ``--check-truncation``
    (docs/resources.md): the sweep's estimate plus the check's, within 2x."""
    from ringsuite.section import library_section, section_properties
    from ringsuite.study.kinds.sweep import truncation_check_size

    args = build_parser().parse_args(["sweep", *RING, "--rate", f"{rate}",
                                      "--check-truncation", f"{window}"])
    params, ring = sweep_params(args)
    section_properties(library_section("paper_table3"))
    floats, n_dof = truncation_check_size(ring, params)
    estimate = budget.sweep_bytes(10.0, rate, 2000.0) + budget.truncation_bytes(floats, n_dof)
    assert 1.0 < estimate / measured < 2.0


def test_a_budget_large_enough_runs(capsys):
    assert main(["modes", *RING, "--modes", "2", "--max-memory", "2GB"]) == 0
    assert main(["modes", *RING, "--modes", "2", "--max-memory", "10MB"]) == 2
    assert "above the memory budget of 10 MB" in capsys.readouterr().err


GRID = """[study]
name = "big"
kind = "euler_beam"

[defaults]
E = 180e9
I = 3.356e-13
rho = 7850.0
A = 3.461e-6
bc = "free-free"

[[grid]]
id = "g"
L = {{from = 0.1, to = 0.3, steps = {steps}}}
rho = {{from = 7000, to = 8000, steps = 1000}}
"""


@pytest.mark.parametrize("steps, words", [(10_000, ["10,000,000 cases", "grid 'g'"]),
                                          (10_000_000, ["10,000,000 steps", "'L'"])])
def test_a_study_of_ten_million_cases_is_refused_before_it_runs(steps, words, tmp_path,
                                                                 monkeypatch, capsys):
    (tmp_path / "big.toml").write_text(GRID.format(steps=steps))
    monkeypatch.chdir(tmp_path)
    t0 = time.process_time()   # CPU, not wall: the refusal comes before the work
    assert main(["study", "big.toml", "--out", "out", "--quiet"]) == 2
    assert time.process_time() - t0 < 2.0
    errors = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "100,000" in errors[0], errors
    for w in words:
        assert w in errors[0], (w, errors[0])
    assert not (tmp_path / "out").exists()


def test_the_l_section_s_fine_mesh_is_refused_at_1_gb_before_its_assembly(tmp_path,
                                                                            monkeypatch,
                                                                            capsys):
    """``fea`` on the L (rung 3, 71 955 DOF: a 1.7-2.0 GB peak when solved) at 1 GB:
    refused from its mesh's counts and its factor's symbolic analysis, within 2 s of CPU
    and before it is assembled, with the estimate, the budget and the options; a fresh
    process doing it peaks far below the 1 GB (docs/resources.md: 0.35 GB). (One rung,
    --no-estimate: with the estimate's rungs, a test process already large may see a
    smaller rung refused first, its resident size being part of every estimate.)"""
    import os
    import subprocess
    import sys

    import ringsuite.solid.modes as modes_module

    argv = ["fea", "--section", "l_headland", "--radius", "44.5mm", "--gap", "12mm",
            "--mesh", "fine", "--no-estimate", "--max-memory", "1GB"]
    monkeypatch.setattr(modes_module, "assemble_upper",
                        lambda *a, **k: (_ for _ in ()).throw(AssertionError("assembled")))
    t0 = time.process_time()
    assert main(argv) == 2
    assert time.process_time() - t0 < 2.0
    errors = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1, errors
    for w in ("3D solid of 71,955 DOF", "would need about", "above the memory budget of 1 GB",
              "(--max-memory)", "--mesh", "--n-arc"):
        assert w in errors[0], (w, errors[0])
    # a fresh process's own VmHWM (not the child's ru_maxrss: after a fork it counts the
    # parent's resident pages, this test process's)
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    child = ("import sys; from ringsuite.cli.main import main; "
             "from ringsuite.resources.memory import peak_resident_bytes; "
             "rc = main(sys.argv[1:]); print(peak_resident_bytes()); sys.exit(rc)")
    proc = subprocess.run([sys.executable, "-c", child, *argv], env=env, capture_output=True,
                          text=True)
    assert proc.returncode == 2, proc.stderr
    assert float(proc.stdout.split()[-1]) < 0.6e9


def test_a_tolerance_no_mesh_can_meet_is_refused_before_any_solve(capsys, monkeypatch):
    """``--tol`` below the frequencies' round-off (solid.refine.TOL_FLOOR: two
    factorisations of one rung differ by up to 2.5e-9) is refused at once, naming the
    smallest tolerance, for fea and compare (fea climbed the ladder to the memory budget
    before, minutes, and could end in a native abort under ``ulimit -v``)."""
    import ringsuite.solid.refine as refine

    with pytest.raises(RingsuiteError, match="tol 1e-10 is below"):
        refine.converged_modes(None, tol=1e-10)  # (the library's, before the ring is read)
    monkeypatch.setattr(refine, "converged_modes",
                        lambda *a, **k: (_ for _ in ()).throw(AssertionError("climbed")))
    for command, tol in (("fea", "1e-300"), ("compare", "1e-12")):
        t0 = time.process_time()
        assert main([command, *RING, "--tol", tol]) == 2
        assert time.process_time() - t0 < 2.0
        errors = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
        assert len(errors) == 1, errors
        for w in (f"--tol {float(tol):g}", "below what any mesh can meet", "1e-09"):
            assert w in errors[0], (w, errors[0])


def test_a_solve_past_the_address_space_limit_is_refused_not_aborted():
    """Under ``ulimit -v`` (RLIMIT_AS 2.2 GB) with a memory budget far above it
    (``--max-memory 12GB``), the L's rung 3 (1.8 GB resident, 4.0 GB mapped when solved,
    docs/resources.md "Under an address-space limit") is refused at its plan, before the
    assembly, with one error line naming the limit: before, NumPy's allocation traceback
    (or an abort inside rslab, a native allocation failure)."""
    import os
    import resource
    import subprocess
    import sys

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (2_200_000_000, 2_200_000_000))

    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    argv = ["fea", "--section", "l_headland", "--radius", "44.5mm", "--gap", "12mm",
            "--mesh", "fine", "--no-estimate", "--max-memory", "12GB", "--quiet"]
    proc = subprocess.run([sys.executable, "-m", "ringsuite", *argv], env=env, text=True,
                          capture_output=True, preexec_fn=limit, timeout=120)
    assert proc.returncode == 2, proc.stderr[-2000:]
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:"), proc.stderr[-2000:]
    for w in ("3D solid of 71,955 DOF", "of address space", "ulimit -v", "--mesh"):
        assert w in lines[0], (w, lines[0])



@pytest.mark.parametrize("size, words", [
    ("1e400", ["--max-memory must be a positive finite size", "1e400"]),   # a traceback
    ("1TB", ["--max-memory 1TB is above this machine's memory", "give at most"]),
])
def test_a_budget_no_machine_here_has_is_refused(size, words, capsys):
    """``--max-memory`` above the machine's memory and swap (1TB: a step planned at 26 GiB
    was let through to a failed or OOM-killed allocation) or beyond the float range
    (1e400: an OverflowError traceback) is one error naming it."""
    assert main(["modes", *RING, "--modes", "2", "--max-memory", size]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and all(w in err[0] for w in words), err


def test_a_refusal_names_max_memory_only_where_the_command_has_it(capsys):
    """The default budget's words point to ``--max-memory`` only on a command that has the
    option: ``study --jobs`` is checked against the default budget and has none."""
    from tests.paths import STUDIES

    assert main(["study", str(STUDIES / "euler_check.toml"), "--jobs", "1000000",
                 "--out", "unused"]) == 2
    err = capsys.readouterr().err
    assert "1000000 worker processes" in err and "--max-memory" not in err
    assert main(["modes", *RING, "--nodes", "200000"]) == 2
    assert "--max-memory changes it" in capsys.readouterr().err
