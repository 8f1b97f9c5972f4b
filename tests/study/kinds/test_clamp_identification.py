"""Case kind ``clamp_identification``: springs recovered from peaks the model itself made.

Synthetic measurement: the clamped beam with known clamp springs (rot_r, phi) gives
four peaks; every split whose fit peaks determine both springs must find them again and
predict the other peaks; a split that cannot (an in-plane peak depends on neither) must
say so, and its reported set of equally good fits must contain the true springs and peaks. A
coarse beam (6 elements) keeps it fast: the data come from the same model.
"""

import numpy as np
import pytest

from ringsuite.study.kinds.clamp_identification import (
    model_frequencies,
    run_clamp_identification,
    splits,
)
from ringsuite.study.registry import ParamError, get_case_kind, load_builtin_kinds

TRUE = {"rot_r": 5.0, "phi": 8.0}
FAMILIES = ["out-of-plane", "out-of-plane", "in-plane", "out-of-plane"]


@pytest.fixture(scope="module")
def kind():
    load_builtin_kinds()
    return get_case_kind("clamp_identification")


def _params(kind, **kw):
    return kind.normalise({"section": "paper_table3", "R": 42.878e-3, "gap": 11.92e-3,
                           "n": 6, **kw})


@pytest.fixture(scope="module")
def result(kind):
    from ringsuite.study.kinds import clamp_identification
    from ringsuite.study.kinds.beam import ring_of

    base = _params(kind)
    peaks = model_frequencies(ring_of(base), base, TRUE, FAMILIES, 10)
    params = _params(kind, peaks=[float(f) for f in peaks])
    # a 17 × 17 grid instead of 49 × 49 (0.375 decade apart, as tests/report/
    # test_perturbation.py): the same starts and set logic at a third of the model
    # evaluations; the sets are hulls of grid cells, so each check below holds at any grid
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(clamp_identification, "GRID_POINTS", 17)
        return peaks, run_clamp_identification(params)


def test_every_split_reported_and_identifiable_ones_recover_the_springs(result):
    peaks, res = result
    rows = list(res.tables["splits"].rows())
    assert [r["split"] for r in rows] == [label for label, _ in splits(4)]
    assert len(rows) == 6 + 4 + 1
    assert sum(r["identifiable"] == "yes" for r in rows) >= 5
    for r in rows:
        fit = [i for i in range(4) if r[f"role_{i + 1}"] == "fit"]
        f = np.array([r[f"f_{i + 1}"] for i in range(4)])
        lo = np.array([r[f"f_{i + 1}_lo"] for i in range(4)])
        hi = np.array([r[f"f_{i + 1}_hi"] for i in range(4)])
        if sorted(fit) in ([0, 2], [1, 2], [2, 3]):
            # the in-plane peak (3) fixes neither spring: with one other peak it cannot work
            assert r["identifiable"] == "no", r
        # the true springs are in every split's set of equally good fits: each stiffness
        # in its interval (to the bisection's 0.023 decade), each peak in its range
        for q in TRUE:
            lo_k, hi_k = np.log10(r[f"k_{q}_lo"]), np.log10(r[f"k_{q}_hi"])
            assert lo_k - 0.025 <= np.log10(TRUE[q]) <= hi_k + 0.025, (q, r)
        if r["identifiable"] == "yes":
            np.testing.assert_allclose([r["k_rot_r"], r["k_phi"]],
                                       [TRUE["rot_r"], TRUE["phi"]], rtol=2e-3, err_msg=r)
            np.testing.assert_allclose(f, peaks, rtol=1e-4, err_msg=r["split"])
            assert np.all((lo <= peaks) & (peaks <= hi)), r
            assert r["k_rot_r_open"] == r["k_phi_open"] == "no"
        else:
            # their peaks lie in the sampled range (to 0.3 %: the profiles sample 9 values
            # over six decades each, the ends bisected)
            assert np.all((lo <= peaks * 1.003) & (peaks * 0.997 <= hi)), r
            assert np.any(hi[r_pred(r)] - lo[r_pred(r)] > 0.0), r  # a spread is reported


def r_pred(r):
    return [i for i in range(4) if r[f"role_{i + 1}"] == "predict"]


@pytest.mark.parametrize(("kw", "key"), [
    ({"families": ["in-plane"]}, "families"),
    ({"compliances": ["rot_r", "rot_r"]}, "compliances"),
    ({"headline_split": "best"}, "headline_split"),
    ({"log10_bounds": [3.0, 1.0]}, "log10_bounds"),
    ({"foundation_u": 1e9}, "foundation_u"),
])
def test_bad_parameters_are_named(kind, kw, key):
    with pytest.raises(ParamError) as exc:
        _params(kind, **kw)
    assert exc.value.key == key
