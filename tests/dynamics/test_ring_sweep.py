"""The ring sweep: the beam model wired to the RKN12 base-excitation solver."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ringsuite.beam.model import build_model
from ringsuite.cli.main import main
from ringsuite.dynamics.excitation import LinearSweep
from ringsuite.dynamics.ring_sweep import free_end_outputs, run_ring_sweep
from ringsuite.errors import RingsuiteError
from ringsuite.ring import BeamSection, Ring
from ringsuite.study.store import open_study

TABLE3 = BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12)
RING = Ring(TABLE3, radius=44.5e-3, gap=10e-3)


@pytest.fixture(scope="module")
def model():
    return build_model(RING, "clamped-free")


def test_slow_clamp_motion_carries_the_ring_rigidly(model):
    """A 0.2 Hz clamp motion (far below the first mode at ~26 Hz) moves the free end with
    the clamp: axial w = z_f, radial u = z_f cos(L/R) (the rigid translation along e_X)."""
    slow = LinearSweep(f0_hz=0.2, f1_hz=0.2, duration=1.0, envelope=(1e-3,))
    for d, factor in (("axial", 1.0), ("radial", math.cos(RING.length / RING.radius))):
        sw = run_ring_sweep(model, d, excitation=slow, duration=1.0, rate=1000.0)
        res = sw.result
        z = res.excitation[d]
        absolute = res.displacement["axial" if d == "axial" else "radial"]
        np.testing.assert_allclose(absolute, factor * z, atol=2e-3 * 1e-3)
        # and the elastic (relative) part is small: quasi-static, (0.2/26)^2 ~ 6e-5
        assert np.abs(res.displacement_relative[d]).max() < 1e-3 * 1e-3


@pytest.mark.slow   # ~70 s of DOP853 on every mode; the default run keeps the chain and
# multimode DOP853 references (test_base_excitation, test_damped_propagator)
def test_rkn12_matches_independent_modal_dop853(model):
    """Relative free-end response over 0.4 s against the same modes integrated one by one
    with DOP853 (rtol 1e-13). The modal basis is shared: differently computed eigen solves
    of this model (λ_max/λ_1 ~ 1e9, membrane stiffness) differ by ~1e-8 in the
    frequencies, which is the eigen problem's uncertainty, not the integrator's."""
    from ringsuite.dynamics.base_excitation import run_base_excitation
    from ringsuite.modal.solve import solve_eigenproblem

    exc = LinearSweep(f0_hz=15.0, f1_hz=60.0, duration=0.4, envelope=(5e-4,))
    M, K = model.M.toarray(), model.K.toarray()
    basis = solve_eigenproblem(K, M, cutoff_hz=2000.0)
    phi, w2 = basis.shapes.T, (2 * np.pi * basis.frequencies_hz) ** 2
    load = sum(-model.base_forcing(d)[0] for d in ("axial", "radial"))
    r = {d: model.reduced(model.base_forcing(d)[1]) for d in ("axial", "radial")}
    loads = {d: -model.base_forcing(d)[0] for d in ("axial", "radial")}
    res = run_base_excitation(M, K, r, free_end_outputs(model), exc, duration=0.4,
                              rate=8000.0, loads=loads, basis=basis)
    t = res.t
    ml = phi.T @ load

    def mode(j):
        def rhs(tt, y):
            return [y[1], -w2[j] * y[0] - ml[j] * exc.acceleration(tt)]
        return solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], method="DOP853", t_eval=t, rtol=1e-13,
                         atol=1e-22).y[0]

    ys = np.array([mode(j) for j in range(w2.size)])
    outs = free_end_outputs(model)
    for name in ("axial", "radial"):
        ref = (outs[name] @ phi) @ ys
        got = res.displacement_relative[name]
        assert np.abs(got - ref).max() < 1e-8 * np.abs(ref).max()
    # and run_ring_sweep (the beam's modes) agrees to the eigen problem's uncertainty
    sw = run_ring_sweep(model, "both", excitation=exc, duration=0.4, static_correction=False)
    ref = (outs["axial"] @ phi) @ ys
    assert np.abs(sw.result.displacement_relative["axial"] - ref).max() < 1e-6 * np.abs(ref).max()


def test_sweep_finds_the_natural_frequencies(model):
    """Full paper sweep: every response frequency is a clamped-free natural frequency
    within the wavelet's resolution, and each natural frequency in the band is found."""
    from ringsuite.analysis.response_frequencies import response_frequencies

    sw = run_ring_sweep(model, "both")
    found = response_frequencies(sw.result, band=(1.0, 100.0))
    nat = sw.natural_frequencies_hz[sw.natural_frequencies_hz < 99.5]
    assert len(found) == len(nat)
    for r, f in zip(found, nat, strict=True):
        assert abs(r.frequency_hz - f) < 0.5 * r.frequency_resolution_hz


def test_sweep_cli_json_and_store(tmp_path, capsys):
    props = tmp_path / "p.json"
    props.write_text(json.dumps({"area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12,
                                 "J": 1.051e-12}))
    out = tmp_path / "sweep.h5"
    assert main(["sweep", "--props", str(props), "--radius", "44.5mm", "--gap", "10mm",
                 "--duration", "2", "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["results"]["integrator"]["nfev"] > 0 and data["results"]["integrator"]["steps"] > 0
    assert all(r["direction"] in ("axial", "radial")
               for r in data["results"]["response_frequencies"])
    # a response tagged "mode" lies within 3 resolutions of a natural frequency; the rest
    # are marked (never matched with a measured peak)
    nat = np.asarray(data["results"]["natural_frequencies_hz"])
    for r in data["results"]["response_frequencies"]:
        assert r["kind"] in ("mode", "end_of_sweep", "edge", "other")
        if r["kind"] == "mode":
            assert np.min(np.abs(nat - r["frequency_hz"])) < 0.1 * r["frequency_hz"]
    store = open_study(out)
    case = store.case("sweep")
    assert case.result.arrays["axial"].value.shape == (16000,)
    assert case.result.arrays["axial"].unit == "m"
    assert case.inputs["gap"] == pytest.approx(0.01)


def test_sweep_cli_bad_input(tmp_path, capsys):
    props = tmp_path / "p.json"
    props.write_text(json.dumps({"area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12,
                                 "J": 1.051e-12}))
    out = tmp_path / "s.h5"
    assert main(["sweep", "--props", str(props), "--radius", "44.5mm", "--gap", "10mm",
                 "--duration", "0", "--out", str(out)]) == 2
    assert "positive" in capsys.readouterr().err
    assert not out.exists()


def test_truncation_check_and_static_correction(model):
    """Dropping the modes above 2 kHz: the measured error against the full model is small,
    and the static correction of the dropped modes makes it smaller."""
    exc = LinearSweep(f0_hz=20.0, f1_hz=60.0, duration=0.3, envelope=(5e-4,))
    errs = {}
    for sc in (False, True):
        sw = run_ring_sweep(model, "axial", excitation=exc, duration=0.3, rate=8000.0,
                            truncation_window=0.3, static_correction=sc)
        errs[sc] = sw.result.truncation.relative_error["axial"]
    assert errs[True] < errs[False] < 1e-3


def test_sweep_and_modes_read_the_geometry_alike(tmp_path, capsys):
    """Both commands share one reading of --section/--radius-is/--gap: the sweep's natural
    frequencies below 100 Hz are the clamped-free modes of `ringsuite modes`."""
    geo = ["--section", "keystone", "--radius", "44.5mm", "--radius-is", "outer",
           "--gap", "12mm"]
    assert main(["modes", *geo, "--bc", "clamped-free", "--json"]) == 0
    modes = [m["frequency_hz"] for m in json.loads(capsys.readouterr().out)["results"]["modes"]]
    assert main(["sweep", *geo, "--duration", "1", "--out", str(tmp_path / "s.h5"),
                 "--json"]) == 0
    nat = json.loads(capsys.readouterr().out)["results"]["natural_frequencies_hz"]
    np.testing.assert_allclose(nat, [f for f in modes if f <= 100.0], rtol=1e-6)


def test_the_sweep_reuses_the_modes_it_is_given(model, monkeypatch):
    """run_ring_sweep solves no eigenproblem when given the modes; the study kind solves
    exactly one (none for the truncation reference, which is a full solve of its own)."""
    from ringsuite.beam.modes import solve_modes
    from ringsuite.modal import solve as modal_solve
    from ringsuite.study.kinds.sweep import run_sweep_case

    modes = solve_modes(model, cutoff_hz=2000.0)
    calls = []
    real = modal_solve.solve_eigenproblem

    def spy(K, M, **kw):
        calls.append(kw)
        return real(K, M, **kw)

    for where in ("ringsuite.modal.solve", "ringsuite.beam.modes",
                  "ringsuite.dynamics.base_excitation"):
        monkeypatch.setattr(f"{where}.solve_eigenproblem", spy)
    exc = LinearSweep(f0_hz=20.0, f1_hz=40.0, duration=0.1, envelope=(5e-4,))
    sw = run_ring_sweep(model, "axial", excitation=exc, duration=0.1, modes=modes)
    assert calls == []
    assert sw.modes is modes
    np.testing.assert_array_equal(sw.natural_frequencies_hz, modes.frequencies_hz)
    # without modes: one solve, by cut-off
    run_ring_sweep(model, "axial", excitation=exc, duration=0.1)
    assert [c.get("cutoff_hz") for c in calls] == [2000.0]
    # the study kind: one solve for the sweep, and one of the model with twice the elements
    # for the natural frequencies' error bound (docs/reproducibility.md), by mode count
    calls.clear()
    params = {"area": TABLE3.area, "Iyy": TABLE3.Iyy, "Izz": TABLE3.Izz, "J": TABLE3.J,
              "R": RING.radius, "gap": RING.gap, "duration": 0.2, "rate": 2000.0}
    from ringsuite.study.registry import get_case_kind, load_builtin_kinds

    load_builtin_kinds()
    res = run_sweep_case(get_case_kind("ring_sweep").normalise(params))
    assert len(calls) == 2 and calls[0]["cutoff_hz"] == 2000.0
    assert calls[1]["n_modes"] == modes.n_modes and calls[1]["cutoff_hz"] is None
    assert res.arrays["natural_frequencies"].value.size == modes.n_modes


def test_given_modes_must_be_of_the_model(model):
    other = build_model(RING, "clamped-free", "curved", "hermite5", 8)
    from ringsuite.beam.modes import solve_modes

    with pytest.raises(RingsuiteError, match="ModalResult of this very model"):
        run_ring_sweep(model, "axial", duration=0.01, modes=solve_modes(other, 4))
    four = solve_modes(model, 4)
    # modes by number are complete only to their highest frequency: a higher cut-off is
    # refused by name, and the modes' own cut-off is the default
    with pytest.raises(RingsuiteError, match="cutoff_hz = 2000 Hz is above"):
        run_ring_sweep(model, "axial", duration=0.01, modes=four, cutoff_hz=2000.0)
    with pytest.raises(RingsuiteError, match="give the modes once"):
        run_ring_sweep(four, "axial", duration=0.01, modes=solve_modes(model, 4))
    with pytest.raises(RingsuiteError, match="needs a BeamModel or its ModalResult"):
        run_ring_sweep("model", "axial", duration=0.01)


def test_a_sweep_from_the_modes_alone(model):
    """The modes carry their model and cut-off: run_ring_sweep(modes) equals the sweep of
    the model given the same modes and cut-off, sample for sample."""
    from ringsuite.beam.modes import solve_modes

    exc = LinearSweep(f0_hz=20.0, f1_hz=40.0, duration=0.1, envelope=(5e-4,))
    modes = solve_modes(model, cutoff_hz=500.0)
    alone = run_ring_sweep(modes, "axial", excitation=exc, duration=0.1)
    both = run_ring_sweep(model, "axial", excitation=exc, duration=0.1, modes=modes,
                          cutoff_hz=500.0)
    assert alone.result.truncation.cutoff_hz == 500.0
    np.testing.assert_array_equal(alone.result.displacement_relative["axial"],
                                  both.result.displacement_relative["axial"])
