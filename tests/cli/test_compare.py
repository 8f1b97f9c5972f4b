"""``ringsuite compare``: beam and solid of one ring, side by side."""

import itertools
import json
import math

import numpy as np
import pytest

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.cli.main import main
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section

ARGS = ["compare", "--section", "paper_rectangle", "--radius", "44.5mm", "--radius-is",
        "outer", "--gap", "12mm", "--mesh", "coarse", "--modes", "3"]


def test_json_pairs_every_beam_mode_with_the_isotropic_beam_of_the_same_ring(capsys):
    assert main([*ARGS, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ring"]["radius_m"] == pytest.approx(44.5e-3 - 3.244e-3 / 2, rel=1e-12)
    assert out["inputs"]["radius_m"] == pytest.approx(44.5e-3)
    assert out["inputs"]["radius_is"] == "outer"
    beam_hz = [p["beam_hz"] for p in out["results"]["pairs"]]
    # independent: the beam of the same ring with G = E/2(1+ν), solved directly
    ring = Ring.from_section(library_section("paper_rectangle"), 44.5e-3, 12e-3,
                             radius_is="outer")
    mat = ring.material
    ref = solve_modes(build_model(ring.with_material(Material(E=mat.E, G=mat.G_isotropic,
                                                              rho=mat.rho, nu=mat.nu))), 3)
    np.testing.assert_allclose(beam_hz, ref.frequencies_hz, rtol=1e-9)
    for p in out["results"]["pairs"]:
        assert p["mac"] > 0.95 and abs(p["solid_hz"] / p["beam_hz"] - 1) < 0.02
        assert p["difference"] == pytest.approx(p["beam_hz"] / p["solid_hz"] - 1, rel=1e-12)


def test_text_table_and_errors(capsys):
    assert main(ARGS) == 0
    out = capsys.readouterr().out
    assert "R_centroid = 42.8780 mm" in out
    assert out.count("| out-of-plane |") + out.count("| in-plane |") == 3
    assert main(["compare", "--section", "no_such_section", "--radius", "44.5mm",
                 "--gap", "12mm"]) == 2
    assert "not a shipped section" in capsys.readouterr().err
    # a properties file cannot make a solid: a usage error is one error line too
    assert main(["compare", "--props", "x.json", "--radius", "44.5mm", "--gap", "12mm"]) == 2
    assert "--section is required" in capsys.readouterr().err


def test_estimate_prints_the_solid_error_of_each_paired_mode(capsys):
    assert main([*ARGS, "--estimate", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    est = out["results"]["solid_error_estimate"]
    rungs = est["rungs"]
    assert len(rungs) >= 2 and rungs[-1]["n_dof"] == out["results"]["solid_n_dof"]
    assert len(out["timings_s"]["rungs"]) == len(rungs)
    for p in out["results"]["pairs"]:
        j = p["solid_mode"] - 1
        f = [r["frequencies_hz"][j] for r in rungs]
        assert p["solid_hz"] == pytest.approx(f[-1], rel=1e-12)  # the finest rung's
        # nested p-ladder: frequencies fall rung by rung (min-max), and the estimate
        # is at least the last step when two rungs are all there is
        assert all(a >= b for a, b in itertools.pairwise(f))
        if len(f) == 2:
            assert p["solid_error_hz"] == pytest.approx(f[0] - f[1], rel=1e-9)
        assert p["solid_relative_error"] == pytest.approx(p["solid_error_hz"] / p["solid_hz"])
    assert main([*ARGS, "--estimate"]) == 0
    text = capsys.readouterr().out
    assert "solid ± (est.)" in text and "error estimate by" in text
    # the solid ± its estimate, the difference to the same relative decimal: no digit the
    # estimate does not determine (a coarse solid ± 8.9 % printed "-1.692 %" before)
    for row in (ln.split("|")[1:-1] for ln in text.splitlines() if ln.startswith("| ")
                and "plane" in ln):
        value, _, err = row[4].strip().partition(" ± ")
        rel = float(row[5].strip(" %")) / 100
        diff = row[6].strip(" %")
        assert err and len(value.partition(".")[2]) == len(err.partition(".")[2]), row
        assert len(diff.partition(".")[2]) <= max(0, 1 - math.floor(math.log10(100 * rel))), row


def test_bad_modes_is_one_error_line(capsys):
    assert main([*ARGS[:-2], "--modes", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "--modes" in err


def test_shear_beam_against_the_same_solid(capsys):
    """The default (shear-deformable) beam and --no-shear's classical one, echoed in
    inputs, pair with the same solid."""
    assert main([*ARGS, "--no-shear", "--json"]) == 0
    eb = json.loads(capsys.readouterr().out)
    assert main([*ARGS, "--json"]) == 0
    sh = json.loads(capsys.readouterr().out)
    assert sh["inputs"]["shear"] is True and eb["inputs"]["shear"] is False
    for a, b in zip(eb["results"]["pairs"], sh["results"]["pairs"], strict=True):
        assert b["solid_hz"] == pytest.approx(a["solid_hz"], rel=1e-9)   # one solid
        assert b["beam_hz"] < a["beam_hz"]                                # shear softens


def test_closed_ring_pairs_each_beam_pair_with_a_solid_pair(capsys):
    """``--bc closed``: the beam's closed ring beside the closed solid. Each double beam mode
    meets the solid's double mode as a subspace: the two members of a beam pair take the
    two distinct members of one solid pair, with subspace MAC ≈ 1."""
    assert main(["compare", "--section", "paper_rectangle", "--radius", "44.5mm", "--gap",
                 "0", "--bc", "closed", "--mesh", "medium", "--modes", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    pairs = out["results"]["pairs"]
    assert out["results"]["bc"] == "closed"
    assert [p["solid_mode"] for p in pairs] == [1, 2, 3, 4]
    for p in pairs:
        assert p["mac"] > 0.999 and abs(p["difference"]) < 0.01
    assert pairs[0]["beam_hz"] == pytest.approx(pairs[1]["beam_hz"], rel=1e-8)


def _installed_isotropic_rectangle():
    """The beam installation of ARGS's ring with ``--free-shape uniform --in-bore 89mm``, as
    compare builds it (G = E/2(1+ν)), built here directly."""
    from ringsuite.bore.install import Installation

    mat = Material()
    ring = Ring.from_section(library_section("paper_rectangle"), 44.5e-3, 12e-3,
                             radius_is="outer",
                             material=Material(E=mat.E, G=mat.G_isotropic, rho=mat.rho,
                                               nu=mat.nu)).with_free_shape("uniform", 0.3e-3,
                                                                           89e-3)
    return Installation(ring, 89e-3)


def test_in_bore_pairs_the_installed_beam_with_the_installed_solid(capsys):
    """``--in-bore``: the beam's frequencies are the in-bore beam's of the same ring with
    G = E/2(1+ν), solved directly; on the contact line with the groove the solid's pair
    with them by MAC > 0.99 within 3 % (coarse rung; docs/bore.md)."""
    from ringsuite.bore.bore import Bore
    from ringsuite.bore.modes import in_bore_modes, liner_stiffness

    args = [*ARGS, "--free-shape", "uniform", "--in-bore", "89mm", "--solid-contact", "line",
            "--groove-stiffness", "1e10", "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["inputs"]["solid_contact"] == "line"
    assert out["inputs"]["groove_stiffness_N_per_m2"] == 1e10
    res = out["results"]
    assert res["installed"]["closed_gap_m"] > 0 and len(res["solid_rigid_frequencies_hz"]) == 1
    inst = _installed_isotropic_rectangle()
    state = inst.solve(Bore(89e-3, contact_stiffness=liner_stiffness(89e-3)))
    ref = in_bore_modes(inst, state, 3, groove_stiffness=1e10, liner="point")  # like for like
    np.testing.assert_allclose([p["beam_hz"] for p in res["pairs"]], ref.frequencies_hz,
                               rtol=1e-9)
    for p in res["pairs"]:
        assert p["mac"] > 0.99 and abs(p["solid_hz"] / p["beam_hz"] - 1) < 0.03


def test_in_bore_takes_the_gas_pressure_in_the_bores_vocabulary(capsys):
    """``--gas-pressure 5bar`` with ``--in-bore``: echoed as the bore command's
    ``bore_gas_pressure_Pa``; the installed state carries it (Ft is the ring's, p0 too) and
    the beam's frequencies are its in-bore modes with that gas (solved directly)."""
    from ringsuite.bore.bore import Bore
    from ringsuite.bore.modes import in_bore_modes, liner_stiffness

    args = [*ARGS, "--free-shape", "uniform", "--in-bore", "89mm", "--groove-stiffness",
            "1e10", "--gas-pressure", "5bar", "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["inputs"]["bore_gas_pressure_Pa"] == 5e5
    assert out["results"]["installed"]["bore"]["gas_pressure_Pa"] == 5e5
    inst = _installed_isotropic_rectangle()
    bore = Bore(89e-3, contact_stiffness=liner_stiffness(89e-3), gas_pressure=5e5)
    ref = in_bore_modes(inst, inst.solve(bore, groove_stiffness=1e10), 3,
                        groove_stiffness=1e10)
    np.testing.assert_allclose([p["beam_hz"] for p in out["results"]["pairs"]],
                               ref.frequencies_hz, rtol=1e-9)
