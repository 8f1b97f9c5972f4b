"""The design-chart path on a small grid: process pool and dask give identical stores; a
run killed with SIGKILL resumes computing only the missing cases; the chart obeys the
scaling laws it must."""

import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from ringsuite.cli.main import main
from ringsuite.report.design_chart import chart_points, render_design_chart
from ringsuite.study.file import load_study
from ringsuite.study.lock import LOCK_NAME
from ringsuite.study.runner import checkpoint_parts, run_study
from ringsuite.study.store import open_study
from tests.paths import STUDIES

CHART = STUDIES / "design_chart.toml"


def small_chart(tmp_path, diameters=2, sections=("paper_rectangle", "keystone"), solids=True):
    """studies/design_chart.toml with fewer sections, diameters and walls (D/a = 20, 30),
    one section's solid corners on coarse meshes."""
    text = CHART.read_text()
    text = text.replace('section = ["paper_rectangle", "keystone"]\nR = {from',
                        'section = ["keystone"]\nR = {from')           # the solid corners
    text = text.replace("wall_ratio = [20, 25, 30]", "wall_ratio = [20, 30]")
    text = re.sub(r'section = \["paper_rectangle", "paper_table3".*?\]',
                  "section = [" + ", ".join(f'"{s}"' for s in sections) + "]", text,
                  flags=re.S)
    text = text.replace("steps = 13", f"steps = {diameters}")
    text = text.replace('mesh = "medium"', 'mesh = "coarse"\nn_modes = 4')
    if not solids:
        text = text[:text.index('[[grid]]\nid = "solid"')]
    path = tmp_path / "chart.toml"
    path.write_text(text)
    return path


def test_the_shipped_chart_has_the_promised_size():
    spec = load_study(CHART)
    beams = [c for c in spec.cases if c.kind == "beam_modes"]
    solids = [c for c in spec.cases if c.kind == "solid_modes"]
    assert len(beams) == 7 * 13 * 3 * 2 * 2 >= 1000 and len(solids) == 8
    D = sorted({2 * c.params["R"] for c in beams})
    assert D[0] == pytest.approx(0.060) and D[-1] == pytest.approx(0.300)
    assert sorted({c.params["wall_ratio"] for c in beams}) == [20.0, 25.0, 30.0]   # a = D/ratio
    assert {c.params["radius_is"] for c in spec.cases} == {"outer"}              # D = 2R
    beam_keys = {(c.params["section"], c.params["R"], c.params["wall_ratio"],
                  c.params["material"], c.params["gap"], c.params["bc"]) for c in beams}
    from ringsuite.study.kinds.beam import material_of

    assert {c.params["material"] for c in beams} == {"paper_steel", "grey_cast_iron"}
    for c in spec.cases:     # the library's values, nothing overridden
        assert not {"E", "G", "rho", "nu"} & set(c.params)
        assert material_of(c.params).name == c.params["material"]
    iron = material_of({"material": "grey_cast_iron"})
    assert (iron.E, iron.rho, iron.nu) == (100e9, 7300.0, 0.26)
    assert iron.G == pytest.approx(100e9 / (2 * 1.26), rel=1e-12)   # E/2(1+nu): no G given
    for c in solids:     # every solid check sits on a beam grid point
        assert (c.params["section"], c.params["R"], c.params["wall_ratio"],
                c.params["material"], c.params["gap"], c.params["bc"]) in beam_keys


def _assert_identical(a, b):
    """Every input, hash, scalar output, array and table equal (bit for bit); only the
    wall-clock timings (case elapsed time, the solid's time_* outputs) may differ."""
    assert list(a.cases) == list(b.cases)
    assert a.header == b.header
    for cid, x in a.cases.items():
        y = b.cases[cid]
        assert (x.kind, x.input_hash, x.code_version) == (y.kind, y.input_hash, y.code_version)
        assert dict(x.inputs) == dict(y.inputs) and dict(x.input_units) == dict(y.input_units)
        assert set(x.result.attrs) == set(y.result.attrs)
        for k, q in x.result.attrs.items():
            if k.startswith("time_") and q.unit == "s":   # the solid's wall-clock timings
                continue
            assert q.value == y.result.attrs[k].value and q.unit == y.result.attrs[k].unit, \
                (cid, k)
        assert set(x.result.arrays) == set(y.result.arrays)
        for k, q in x.result.arrays.items():
            np.testing.assert_array_equal(q.value, y.result.arrays[k].value, err_msg=f"{cid} {k}")
        for k, t in x.result.tables.items():
            u = y.result.tables[k]
            assert t.columns == u.columns and dict(t.units) == dict(u.units)
            for col in t.columns:
                np.testing.assert_array_equal(t.data[col], u.data[col], err_msg=f"{cid} {k}")


@pytest.fixture(scope="module")
def pool_run(tmp_path_factory):
    """The small chart with its solid corners, run by the process pool (2 workers): the
    store both the executor comparison and the scaling laws read."""
    tmp = tmp_path_factory.mktemp("chart")
    study = small_chart(tmp)
    assert main(["study", str(study), "--out", str(tmp / "pool"), "--jobs", "2",
                 "--quiet"]) == 0
    return study, tmp / "pool" / "design_chart.h5"


def test_pool_and_dask_give_identical_stores(pool_run, tmp_path, capsys):
    study, pool_store = pool_run
    n = len(load_study(study).cases)
    assert main(["study", str(study), "--out", str(tmp_path / "dask"), "--jobs", "2",
                 "--executor", "dask"]) == 0
    err = capsys.readouterr().err
    assert "executor: dask LocalCluster, 2 worker process(es) at tcp://" in err
    assert f"design_chart [########################] {n}/{n} cases" in err   # progress
    pool = open_study(pool_store)
    dask = open_study(tmp_path / "dask" / "design_chart.h5")
    assert len(pool.cases) == n == 2 * 2 * 2 * 2 * 2 + 4
    _assert_identical(pool, dask)


def test_chart_obeys_dimensional_analysis_and_renders(pool_run):
    """All lengths ∝ D at fixed D/a and gap/D, same material: f·D is the same at every D;
    in-plane modes depend on E/ρ and, through the curved beam's first-order Poisson hoop term
    alone, on ν: f_ip(iron)/f_ip(steel) = sqrt(E_i ρ_s / (E_s ρ_i)) to 1e-4. On the pool's
    store (two diameters, 60 and 300 mm: a factor 5 in every length)."""
    store = open_study(pool_run[1])
    pts = chart_points(store, "beam_modes")
    assert len(pts) == 2 * 2 * 2 * 2 * 2
    groups = {}
    for p in pts:
        groups.setdefault((p.section, p.wall_ratio, p.E, p.bc), []).append(p)
    for g in groups.values():
        assert len(g) == 2 and g[0].D != g[1].D
        np.testing.assert_allclose([p.f_ip * p.D for p in g], g[0].f_ip * g[0].D, rtol=1e-6)
        np.testing.assert_allclose([p.f_op * p.D for p in g], g[0].f_op * g[0].D, rtol=1e-6)
    ratio = np.sqrt(100e9 * 7850.0 / (180e9 * 7300.0))
    for (sec, wr, E, bc), g in groups.items():
        if E == 100e9:
            steel = groups[(sec, wr, 180e9, bc)]
            np.testing.assert_allclose([p.f_ip for p in g], [ratio * p.f_ip for p in steel],
                                       rtol=1e-4)
    r = render_design_chart(store)
    assert sorted(r.figures) == ["chart-E100GPa", "chart-E180GPa"]
    assert r.markdown.startswith("32 beam cases: 2 sections × 2 outer diameters (60–300 mm)")


def _children(pid):
    """Pids of the live descendants of ``pid`` (from /proc): the pool's workers are the
    fork server's children, the owner's grandchildren."""
    parent = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            parent[int(d)] = int(fields[1])
    out, frontier = [], [pid]
    while frontier:
        kids = [p for p, pp in parent.items() if pp in frontier]
        out += kids
        frontier = kids
    return out


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except OSError:
        return False


def _checkpointed(out):
    ids = []
    for p in checkpoint_parts(out, "design_chart"):
        try:
            ids += list(open_study(p).cases)
        except (OSError, ValueError):
            pass
    return ids


def test_sigkill_halfway_then_rerun_computes_only_the_missing_cases(tmp_path):
    study = small_chart(tmp_path, solids=False)
    n = len(load_study(study).cases)
    out = tmp_path / "r"
    proc = subprocess.Popen([sys.executable, "-m", "ringsuite.cli.main", "study", str(study),
                             "--out", str(out), "--jobs", "2", "--checkpoint-seconds", "0",
                             "--quiet"], stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 240
        while len(_checkpointed(out)) < n // 3 and proc.poll() is None:
            assert time.monotonic() < deadline, "the run made no progress"
            time.sleep(0.1)
        workers = _children(proc.pid)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == -signal.SIGKILL, proc.stderr.read().decode()[-2000:]
    kept = set(_checkpointed(out))
    assert n // 3 <= len(kept) < n
    assert len(workers) >= 2                # the pool's two workers...
    deadline = time.monotonic() + 10        # ...orphaned, exit by themselves
    while any(_alive(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not [w for w in workers if _alive(w)]
    assert not (out / "design_chart.h5").exists()
    assert (out / LOCK_NAME).exists()                  # left behind by the killed run
    s = run_study(study, out, jobs=2, progress=False)
    assert set(s.resumed) == set(s.reused) == kept     # nothing recomputed that was kept
    assert set(s.computed) == {c.case_id for c in load_study(study).cases} - kept
    assert len(s.computed) + len(s.reused) == n
    assert not (out / LOCK_NAME).exists() and not checkpoint_parts(out, "design_chart")
    assert len(open_study(s.store).cases) == n


def test_ctrl_c_of_a_process_pool_run_stops_keeps_and_resumes(tmp_path):
    """SIGINT to the run's process group (what a terminal's Ctrl-C sends): exit 130 with
    the note, the finished cases in the checkpoint, no lock and no worker left."""
    study = small_chart(tmp_path, solids=False)
    n = len(load_study(study).cases)
    out = tmp_path / "r"
    err = tmp_path / "err.txt"
    with open(err, "w") as f:
        proc = subprocess.Popen(
            [sys.executable, "-m", "ringsuite.cli.main", "study", str(study), "--out",
             str(out), "--jobs", "2", "--checkpoint-seconds", "0"], stderr=f,
            stdout=subprocess.DEVNULL, start_new_session=True,
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 240
        while err.read_text().count(" cases ") < n // 4 and proc.poll() is None:
            assert time.monotonic() < deadline, "the run made no progress"
            time.sleep(0.1)
        workers = _children(proc.pid)
        os.killpg(proc.pid, signal.SIGINT)
        assert proc.wait(timeout=60) == 130
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert f"interrupted: the finished cases are kept in {out / 'design_chart.partial'}" in \
        err.read_text()
    kept = set(_checkpointed(out))
    assert n // 4 <= len(kept) < n and not (out / LOCK_NAME).exists()
    time.sleep(0.5)
    assert not [w for w in workers if _alive(w)]
    s = run_study(study, out, jobs=2, progress=False)
    assert set(s.resumed) == kept and len(s.computed) == n - len(kept)
