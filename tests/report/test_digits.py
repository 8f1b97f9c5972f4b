"""Every printed digit is one the stored estimate determines (issue 20).

The rule (docs/reproducibility.md, "What the report's digits mean"): a value printed bare
has its stored error bound below half a unit of its last digit, so the last digit d of a
value x with bound e satisfies unit(d) ≥ 2 e; a value printed "x ± e" shows a ± at least the
stored bound, and x to the ±'s last digit.

The synthetic stores below give every bounded value a large bound (:data:`EPS` relative,
0.3 Hz at 100 Hz), so a renderer that ignores a bound prints digits finer than it and
fails. The check is table-driven: every registered renderer is either in :data:`STORES`
(a builder of its synthetic store) or in :data:`NOT_HERE` with the reason, and every
Markdown table a covered renderer prints must be in :data:`RULES`, every column of it
classified — a new renderer, table or column fails until it is.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from ringsuite.report.numbers import decimals_for, plus_minus, to_error
from ringsuite.report.writer import render_study, renderers
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.store import StoredCase, StudyHeader, open_study, write_store

#: The synthetic stores' relative error bound of every bounded value.
EPS = 3e-3

NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


# ----------------------------------------------------------------------------- the rule
def test_the_rule_on_cases_worked_by_hand():
    """Half a unit of the last digit holds the bound; a ± is rounded up, the value to it."""
    assert decimals_for(0.004, 2) == 2          # 0.004 ≤ 0.005
    assert decimals_for(0.006, 2) == 1          # 0.006 > 0.005, ≤ 0.05
    assert decimals_for(0.3, 2) == 0
    assert decimals_for(3.0, 2) == -1           # tens
    assert decimals_for(math.nan, 2) == 2       # no bound: the table's digits
    assert to_error(106.2048, 0.0021, 2) == "106.20"
    assert to_error(106.2048, 0.021, 2) == "106.2"
    assert to_error(106.2048, 0.21, 2) == "106"
    assert to_error(186.2, 3.0, 2) == "190"
    assert to_error(-0.4449, 0.0076, 2, sign=True) == "-0.4"
    assert plus_minus(188.63, 1.886, 5) == "188.6 ± 1.9"
    assert plus_minus(0.07729, 0.00078, 5) == "0.0773 ± 0.0008"
    assert plus_minus(1.0312, 0.0103, 3) == "1.031 ± 0.011"
    assert plus_minus(2.5, 1e-9, 2) == "2.50"


# ----------------------------------------------------------------------------- stores
def _case(case_id: str, kind: str, inputs: dict, result: CaseResult) -> StoredCase:
    return StoredCase(case_id=case_id, kind=kind, input_hash=case_id, code_version="test",
                      inputs=inputs, input_units={k: "" for k in inputs}, result=result,
                      elapsed_s=0.0)


def _write(path, name: str, kinds: tuple, cases: list, renderer: str = ""):
    write_store(path / f"{name}.h5", StudyHeader(name=name, kinds=kinds, renderer=renderer),
                cases)
    return open_study(path / f"{name}.h5")


MATERIAL = {"material": ("paper_steel", ""), "material_E": (180e9, "Pa"),
            "material_G": (69.8e9, "Pa"), "material_rho": (7850.0, "kg/m^3"),
            "material_nu": (0.3, "1")}
KINDS6 = ["out-of-plane", "out-of-plane", "in-plane", "out-of-plane", "in-plane",
          "out-of-plane"]


def _modes(f, eps: float, extra_attrs: dict | None = None, shapes: bool = False,
           error_name: str = "frequency_error") -> CaseResult:
    f = np.asarray(f, float)
    s = np.linspace(0.0, 0.26, 21)
    arrays = {"frequencies": (f, "Hz"), error_name: (eps * f, "Hz")}
    if shapes:
        arrays |= {"s": (s, "m"), "shapes": (1e-3 * np.sin(np.outer(np.arange(1, f.size + 1),
                                                                      s))[:, None, :]
                                             * np.ones((1, 4, 1)), "m")}
    attrs = {**MATERIAL, "R_centroid": (0.0429, "m"), "gap_used": (0.0119, "m"),
             "length": (0.2575, "m"), "free_shape": ("circle", ""), **(extra_attrs or {})}
    table = Table.from_columns([("mode", np.arange(1, f.size + 1), "1"),
                                ("frequency", f, "Hz"), ("kind", KINDS6[:f.size], "")])
    return CaseResult(attrs=attrs, arrays=arrays, tables={"modes": table})


CLAMPED = np.array([27.80, 45.89, 77.08, 106.2, 132.3, 279.5])
FREE = np.array([89.40, 184.2, 242.4, 416.3, 501.4, 834.6])


def free_shape_store(path, eps: float = EPS):
    cases = []
    for fs, scale in (("circle", 1.0), ("design uniform", 1.004)):
        extra = {"free_shape": (fs, "")}
        if fs != "circle":
            extra |= {"kappa_min": (22.9, "1/m"), "kappa_max": (24.4, "1/m")}
        for bc, f in (("free-free", FREE), ("clamped-free", CLAMPED)):
            cases.append(_case(f"{fs}-{bc}".replace(" ", "-"), "beam_modes", {"bc": bc},
                               _modes(scale * f, eps, extra)))
    return _write(path, "free_shape", ("beam_modes",), cases, "free_shape")


def identify_store(path):
    f = np.array([88.99, 183.67, 241.36])
    res = _modes(f, EPS, {"gap": (0.01186, "m"), "reading": ("outer", ""),
                          "rms_error": (0.0044, "1"), "gap_error": (EPS * 0.01186, "m"),
                          "gap_centroid": (0.01947, "m"), "gap_outer": (0.01186, "m"),
                          "rms_centroid": (0.0128, "1"), "rms_outer": (0.0044, "1")})
    fit = Table.from_columns([("mode", np.arange(1, 4), "1"),
                              ("target", np.array([88.9, 182.6, 242.5]), "Hz"),
                              ("fitted", f, "Hz"), ("fitted_error", EPS * f, "Hz")])
    res = CaseResult(attrs=res.attrs, arrays=res.arrays, tables={**res.tables, "fit": fit})
    inputs = {"section": "paper_rectangle", "R": 0.0445, "readings": ["centroid", "outer"]}
    return _write(path, "identify", ("beam_identify",),
                  [_case("table1-rectangle", "beam_identify", inputs, res)], "paper_identify")


def table1_store(path):
    cases = []
    for sec, k in (("paper_rectangle", 1.0), ("paper_table3", 1.005)):
        for form, scale in (("curved", 1.0), ("paper", 0.9)):
            cases.append(_case(f"beam-{sec}-{form}", "beam_modes",
                               {"section": sec, "formulation": form},
                               _modes(k * scale * FREE, EPS, shapes=True)))
        cases.append(_case(f"solid-{sec}", "solid_modes", {"section": sec},
                           _modes(0.999 * k * FREE, EPS)))
    return _write(path, "table1", ("beam_modes", "solid_modes"), cases, "paper_table1")


def table4_store(path):
    cases = [_case("paper-euler", "beam_modes", {"formulation": "paper"},
                   _modes([77.20, 212.81], EPS, {"length": (0.26225, "m")})),
             _case("curved-table3", "beam_modes", {"formulation": "curved"},
                   _modes(FREE[:2], EPS)),
             _case("solid-table3", "solid_modes", {}, _modes(0.999 * FREE[:2], EPS))]
    return _write(path, "table4", ("beam_modes", "solid_modes"), cases, "paper_table4")


def in_bore_store(path):
    f = np.array([66.85, 211.8, 455.7, 759.7, 1141.1, 1576.6])
    t = Table.from_columns([("mode", np.arange(1, 7), "1"), ("frequency", f, "Hz"),
                            ("kind", ["out-of-plane"] * 6, ""),
                            ("free_frequency", FREE, "Hz"), ("free_kind", KINDS6, "")])
    attrs = {"bore_diameter": (0.089, "m"), "liner_stiffness": (8.42e9, "N/m^2"),
             "groove_stiffness": (0.0, "N/m^2"), "gas_pressure": (0.0, "Pa"),
             "prestress": (1, "1"), "tangential_force": (8.5, "N"), "p0": (1.78e5, "Pa"),
             "largest_gap": (0.0, "m"), "contact_fraction": (0.999, "1"),
             "R_centroid": (0.0429, "m"), **MATERIAL}
    res = CaseResult(attrs=attrs, arrays={"frequencies": (f, "Hz"),
                                          "frequency_error": (EPS * f, "Hz"),
                                          "free_frequencies": (FREE, "Hz"),
                                          "free_frequency_error": (EPS * FREE, "Hz")},
                     tables={"modes": t})
    return _write(path, "in_bore", ("in_bore_modes",),
                  [_case("cold", "in_bore_modes", {}, res)], "in_bore")


def conformability_store(path):
    n = np.arange(2, 13)
    dun = 183e-6 / (n**2 - 1.0) ** 2 * 9
    worst = 1.03 * dun
    cols = [("order", n, "1"), ("dunaevsky", dun, "m")]
    for ph in ("crest", "trough"):
        cols += [(f"amplitude_{ph}", worst, "m"), (f"tip_arc_{ph}", 0 * n + 30.0, "deg"),
                 (f"tip_gap_{ph}", 0.1 * worst, "m")]
    cols += [("worst", worst, "m"), ("worst_to_dunaevsky", worst / dun, "1")]
    attrs = {"design": ("paper_table3: uniform, Ft 12 N", ""), "q0": (269.7, "N/m"),
             "tangential_force": (11.99, "N"), **MATERIAL}
    res = CaseResult(attrs=attrs, tables={"orders": Table.from_columns(cols)})
    return _write(path, "conformability", ("conformability",),
                  [_case("paper", "conformability", {"rtol": 0.05}, res)], "conformability")


def sections_store(path):
    cases = []
    for name, (w, h) in (("paper_rectangle", (3.244e-3, 1.067e-3)),
                         ("paper_table3", (3.2518e-3, 1.0717e-3))):
        A, ys, zs = w * h, 1.62e-3, 0.53e-3
        sc = (ys + 2e-4, zs + 1e-4)
        J = 1.04e-12
        attrs = {"area": (A, "m^2"), "centroid": (np.array([ys, zs]), "m"),
                 "Iyy": (w * h**3 / 12, "m^4"), "Izz": (h * w**3 / 12, "m^4"),
                 "Iyz": (0.0, "m^4"), "I11": (h * w**3 / 12, "m^4"),
                 "I22": (w * h**3 / 12, "m^4"), "principal_angle": (math.pi / 2, "rad"),
                 "J": (J, "m^4"), "J_error_estimate": (EPS * J, "m^4"),
                 "J_relative_error_estimate": (EPS, "1"),
                 "shear_centre": (np.array(sc), "m"),
                 "shear_centre_error_estimate": (EPS * np.array(sc), "m"),
                 "y_alpha": (2e-4, "m"), "z_alpha": (1e-4, "m"),
                 "Is": ((w * h**3 + h * w**3) / 12 + A * 5e-8, "m^4"),
                 "mesh_nodes": (7000, "1"), "description": ("", "")}
        arrays = {"outer": (np.array([[0, 0], [w, 0], [w, h], [0, h]]), "m"),
                  "holes": (np.zeros((0, 2)), "m"), "hole_sizes": (np.zeros(0, int), "1")}
        cases.append(_case(name, "section_properties", {"section": name},
                           CaseResult(attrs=attrs, arrays=arrays)))
    return _write(path, "sections", ("section_properties",), cases, "section_properties")


#: Renderer → the builder of its synthetic store.
STORES = {"free_shape": free_shape_store, "paper_identify": identify_store,
          "paper_table1": table1_store, "paper_table4": table4_store,
          "in_bore": in_bore_store, "conformability": conformability_store,
          "section_properties": sections_store}

#: Renderers not checked here, and why.
NOT_HERE = {
    "paper_table5": "its sweeps are real short runs: tests/report/test_table5_damped.py "
                    "checks its printed response, ridge and natural frequencies against "
                    "their stored bounds; the clamp columns print sets (report/clamp.py)",
    "euler_beam": "closed forms: (βₙL)² from the exact roots, L from mode 1 in closed form; "
                  "nothing discretised, so no bound beyond round-off",
    "convergence": "prints errors and orders (estimates, to 2 figures and 0.1) and each "
                   "mesh's own frequencies; the solid's Richardson reference row is not "
                   "bounded (docs/reproducibility.md, 'Not checked')",
    "beam_convergence": "as 'convergence'",
    "section_convergence": "as 'convergence'",
    "solid_convergence": "as 'convergence'",
    "solid_modes": "the generic table of a solid study, not in the tracked report "
                   "(docs/reproducibility.md, 'Not checked')",
    "beam_vs_solid": "not in the tracked report; prints the solid's own ± beside it",
    "design_chart": "not in the tracked report (docs/reproducibility.md, 'Not checked')",
}


# ----------------------------------------------------------------------------- rules
def unit(token: str) -> float:
    """The unit of a printed number's last digit; an integer's trailing zeros count as
    possibly rounded away ('190' may be tens)."""
    mant = token.lstrip("+-").split("e")[0]
    if "." in mant:
        return 10.0 ** -len(mant.split(".")[1])
    return 10.0 ** (len(mant) - len(mant.rstrip("0"))) if mant.strip("0") else 1.0


def decimals(token: str) -> int:
    return len(token.split(".")[1]) if "." in token else 0


def numbers(cell: str) -> list[str]:
    return NUMBER.findall(cell)


def bare(*rel_errors: float):
    """A cell of numbers whose k-th has the bound rel_errors[k]·|value| (a callable: of
    the value); extra numbers in the cell are not bounded. The value is known only as
    printed: |value| ≥ |printed| − unit/2 gives the bound's lower end."""
    def check(cell: str) -> list[str]:
        bad = []
        for tok, rel in zip(numbers(cell), rel_errors, strict=False):
            x = max(abs(float(tok)) - 0.5 * unit(tok), 0.0)
            e = rel(x) if callable(rel) else rel * x
            if unit(tok) < 2 * e * (1 - 1e-9):
                bad.append(f"{tok} (bound {e:.3g})")
        return bad
    return check


def plus_minus_pairs(rel: float):
    """Cells of 'x ± e' pairs: e at least rel·x and x to e's decimals."""
    def check(cell: str) -> list[str]:
        bad = []
        for x, e in re.findall(rf"({NUMBER.pattern}) ± ({NUMBER.pattern})", cell):
            if float(e) < rel * float(x) * (1 - 1e-6) or decimals(x) != decimals(e):
                bad.append(f"{x} ± {e}")
        return bad
    return check


FREQ = bare(EPS)
#: A frequency and its % against a value without a bound: 100·EPS·x/ref ≥ 100·EPS·0.9.
FREQ_PCT = bare(EPS, lambda _: 90 * EPS)
#: A percentage between a bounded value and a reference (≥ 0.9 of the relative bound).
PCT = bare(lambda _: 90 * EPS)
#: Columns with no bound to respect, and why.
EXACT = "an input, a label, the paper's number or an exact polygon integral"
UNBOUNDED = "no stored bound (docs/reproducibility.md, 'Not checked')"

MODE_ROW = {"ring": EXACT, "ends": EXACT, "κ [1/m]": UNBOUNDED,
            **{f"mode {i}": FREQ_PCT for i in range(1, 7)}}
RULES = {
    # free_shape
    ("ring", "ends", "κ [1/m]", *(f"mode {i}" for i in range(1, 7))): MODE_ROW,
    ("Experiment (Hz)", "model mode family", "circle with a gap", "uniform"): {
        "Experiment (Hz)": EXACT, "model mode family": EXACT,
        "circle with a gap": FREQ_PCT, "uniform": FREQ_PCT},
    # identify
    ("Reading of R", "Fitted gap (mm)", "RMS error (%)"): {
        "Reading of R": EXACT, "Fitted gap (mm)": EXACT,   # by row, below
        "RMS error (%)": UNBOUNDED},
    ("Mode", "Target (Hz)", "Fitted model (Hz)", "Diff (%)"): {
        "Mode": EXACT, "Target (Hz)": EXACT, "Fitted model (Hz)": FREQ, "Diff (%)": PCT},
    # Table 4
    ("Mode", "paper Euler (Hz)", "ours, eqs. 1–4 (Hz)", "% vs paper Euler", "paper FEA (Hz)",
     "paper Euler vs FEA %", "ours, curved (Hz)", "% vs paper FEA", "ours, 3D solid (Hz)",
     "curved vs solid %"): {
        "Mode": EXACT, "paper Euler (Hz)": EXACT, "ours, eqs. 1–4 (Hz)": FREQ,
        "% vs paper Euler": PCT, "paper FEA (Hz)": EXACT, "paper Euler vs FEA %": EXACT,
        "ours, curved (Hz)": FREQ, "% vs paper FEA": PCT, "ours, 3D solid (Hz)": FREQ,
        "curved vs solid %": PCT},
    # in_bore
    ("case", "Ft [N]", "p0 [MPa]", "gas [bar]", "liner [N/m²]", "groove [N/m²]",
     "in contact [%]", "pre-stress"): {
        "case": EXACT, "Ft [N]": UNBOUNDED, "p0 [MPa]": UNBOUNDED, "gas [bar]": EXACT,
        "liner [N/m²]": EXACT, "groove [N/m²]": EXACT, "in contact [%]": UNBOUNDED,
        "pre-stress": EXACT},
    ("case", "mode", "free-free [Hz]", "kind", "in the bore [Hz]", "kind"): {
        "case": EXACT, "mode": EXACT, "free-free [Hz]": FREQ, "kind": EXACT,
        "in the bore [Hz]": FREQ},
    ("mode", "f [Hz]", "engine orders crossing it (speed [rpm])"): {
        "mode": EXACT, "f [Hz]": FREQ,
        # order k (exact) then the speed 60 f / k, bound 60 e / k = EPS × speed
        "engine orders crossing it (speed [rpm])": bare(*([0.0, EPS] * 30))},
    # conformability: the limits ± their bracket rtol/(1 − rtol), rtol = 0.05
    ("n", "paper_table3: uniform, Ft 12 N [µm] (/ Dunaevsky)"): {
        "n": EXACT, "paper_table3: uniform, Ft 12 N [µm] (/ Dunaevsky)":
        plus_minus_pairs(0.05 / 0.95)},
}


def _sections_rules():
    from ringsuite.report.section import SECTION_HEADER

    rules = {h: EXACT for h in SECTION_HEADER}
    rules |= {"J (mm⁴)": FREQ, "J est. rel. error": "an estimate, to its own 2 figures",
              "y_s (mm)": FREQ, "z_s (mm)": FREQ, "P2 nodes": EXACT,
              # y_α = y_s − y_c: the shear centre's bound, EPS × y_s, on a smaller value
              "y_α (mm)": bare(lambda _: EPS * 1.82), "z_α (mm)": bare(lambda _: EPS * 0.63),
              # Is = Iyy + Izz + A(y_α² + z_α²): its bound 2A(|y_α| e_y + |z_α| e_z) [mm⁴]
              "Is (mm⁴)": bare(lambda _: 2 * 3.46 * (0.2 * EPS * 1.82 + 0.1 * EPS * 0.63))}
    RULES[tuple(SECTION_HEADER)] = rules
    RULES[("Property", "paper Table 3", "`paper_table3`", "Δ (%)", "`paper_rectangle`",
           "Δ (%)")] = {"Property": EXACT, "paper Table 3": EXACT,
                        "`paper_table3`": _by_row({"Jp": FREQ}),
                        "`paper_rectangle`": _by_row({"Jp": FREQ}),
                        "Δ (%)": _by_row({"Jp": PCT})}


def _by_row(rules: dict):
    """A column whose rule depends on the row's label (first cell): ``{label start: rule}``;
    other rows exact."""
    def pick(row):
        return next((r for k, r in rules.items() if row[0].startswith(k)), EXACT)
    pick.by_row = True
    return pick


_sections_rules()
# the identify table's gap: bounded for the chosen reading ('outer') only
RULES[("Reading of R", "Fitted gap (mm)", "RMS error (%)")]["Fitted gap (mm)"] = _by_row(
    {"outer": FREQ, "centroid": UNBOUNDED})


def tables(md: str) -> list[list[list[str]]]:
    """The Markdown tables of ``md``: rows of cells, the header first."""
    out, cur = [], []
    for ln in [*md.splitlines(), ""]:
        if ln.startswith("|"):
            cur.append([c.strip() for c in re.split(r"(?<!\\)\|", ln)[1:-1]])
        elif cur:
            out.append([cur[0], *cur[2:]])
            cur = []
    return out


def _table1_rules(header):
    """Table 1's header repeats its seven columns per section."""
    rules = {"Mode": EXACT}
    for h in header[1:]:
        rules[h] = (EXACT if h.startswith("paper FEA") else
                    PCT if h == "%" else FREQ)
    return rules


def check_report(md: str) -> list[str]:
    bad = []
    for t in tables(md):
        header, body = tuple(t[0]), t[1:]
        rules = RULES.get(header) or (_table1_rules(header) if header[0] == "Mode" and
                                      "3D solid" in header else None)
        assert rules is not None, f"a table with no digit rule: {header}"
        for i, h in enumerate(header):
            assert h in rules, f"column {h!r} of {header[:3]}... has no digit rule"
            for row in body:
                rule = rules[h]
                if callable(rule) and getattr(rule, "by_row", False):
                    rule = rule(row)
                if callable(rule):
                    bad += [f"{h}: {b}" for b in rule(row[i])]
    return bad


@pytest.mark.parametrize("name", sorted(STORES))
def test_no_printed_digit_is_finer_than_its_bound(name, tmp_path):
    store = STORES[name](tmp_path)
    md = "\n\n".join(r.markdown for r in render_study(store))
    assert tables(md), f"{name} rendered no table"
    assert check_report(md) == []


def test_every_renderer_is_checked_or_says_why_not():
    missing = set(renderers()) - set(STORES) - set(NOT_HERE)
    assert not missing, f"renderers with no digit check: {sorted(missing)}"
    assert not set(STORES) & set(NOT_HERE)


def test_a_large_bound_prints_fewer_digits(tmp_path):
    """The same free-shape frequencies with a relative bound of 1e-9 print to 0.01 Hz; with
    3e-3 (0.083 Hz at 27.8 Hz: above 0.05, below 0.5) to whole Hz, 279.5 Hz (bound 0.84 Hz)
    to tens."""
    fine = render_study(free_shape_store(tmp_path / "a", eps=1e-9))[0].markdown
    coarse = render_study(free_shape_store(tmp_path / "b"))[0].markdown
    row = next(r for r in tables(fine)[0] if r[:2] == ["circle with a gap", "clamped-free"])
    assert row[3:] == ["27.80", "45.89", "77.08", "106.20", "132.30", "279.50"]
    row = next(r for r in tables(coarse)[0] if r[:2] == ["circle with a gap", "clamped-free"])
    assert row[3:] == ["28", "46", "77", "106", "132", "280"]
    assert check_report(coarse) == []
