"""``ringsuite modes --in-bore``: the JSON records the resolved in-bore inputs, the liner
default is the shell formula, the free frequencies are the plain ``modes`` run's."""

import json
import math

import pytest

from ringsuite.cli.main import main

RING = ["--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm",
        "--free-shape", "uniform", "--modes", "3"]


def run_json(argv, capsys) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_in_bore_json_records_what_it_used(capsys):
    doc = run_json(["modes", *RING, "--in-bore", "89mm", "--gas-pressure", "2bar", "--json"],
                   capsys)
    inp, res = doc["inputs"], doc["results"]
    # the liner estimate: a 6 mm grey cast-iron wall, k = 2 E t / (R² β)
    E, nu, t, R = 110e9, 0.26, 6e-3, 44.5e-3
    beta = (3 * (1 - nu**2) / (R * t) ** 2) ** 0.25
    assert inp["liner_stiffness_N_per_m2"] == pytest.approx(2 * E * t / (R**2 * beta),
                                                            rel=1e-12)
    assert inp["bore_contact_stiffness_N_per_m2"] == inp["liner_stiffness_N_per_m2"]
    assert inp["bore_diameter_m"] == pytest.approx(0.089)
    assert inp["bore_gas_pressure_Pa"] == pytest.approx(2e5)
    assert inp["groove_stiffness_N_per_m2"] == 0.0 and inp["prestress"] is True
    assert res["rigid_body_modes"] == 1
    assert res["installed"]["tangential_force_N"] > 0 and "curves" not in res["installed"]
    # the free shape is designed for the bore it goes in (not the one its length closes into)
    free = run_json(["modes", *RING, "--bore", "89mm", "--json"], capsys)["results"]
    assert res["free_frequencies_hz"] == pytest.approx(
        [m["frequency_hz"] for m in free["modes"]], rel=1e-9)
    f = [m["frequency_hz"] for m in res["modes"]]
    assert all(math.isfinite(x) and x > 0 for x in f)


def test_contact_stiffness_overrides_the_liner_estimate(capsys):
    doc = run_json(["modes", *RING, "--in-bore", "89mm", "--contact-stiffness", "1e10",
                    "--json"], capsys)
    assert doc["inputs"]["liner_stiffness_N_per_m2"] == 1e10
