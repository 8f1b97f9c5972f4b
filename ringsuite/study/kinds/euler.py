"""Case kind ``euler_beam``: the paper's "Euler ring model" (Table 4).

The paper's Table 4 "Euler ring model" frequencies (77.2 and 212.8 Hz) are the
first two free-free Euler–Bernoulli bending frequencies (E·Jyy) of a straight
beam: the developed ring without curvature. A case either takes the length
``L`` or fits it to a target first frequency ``f1_target``; with the fit, the
second mode is a genuine prediction because f₂/f₁ = (β₂L/β₁L)² does not
depend on L (nor on E, I, ρ, A).
"""

from __future__ import annotations

import math

import numpy as np

from ringsuite import paper
from ringsuite.beam.euler import (
    BOUNDARY_CONDITIONS,
    bending_frequencies,
    beta_l_roots,
    length_for_frequency,
)
from ringsuite.materials import PAPER_MATERIAL
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.registry import Param, ParamError, register_case_kind

#: The paper's Table 3 section: area [m²] and Jyy [m⁴] (the defaults).
PAPER_A = paper.TABLE3["area"]
PAPER_JYY = paper.TABLE3["Iyy"]

PARAMS = {
    "E": Param("float", "Pa", PAPER_MATERIAL.E, "Young's modulus", positive=True),
    "I": Param("float", "m^4", PAPER_JYY, "second moment about the bending axis (Jyy)",
               positive=True),
    "rho": Param("float", "kg/m^3", PAPER_MATERIAL.rho, "density", positive=True),
    "A": Param("float", "m^2", PAPER_A, "cross-section area", positive=True),
    "L": Param("float", "m", None, "beam length (give L or f1_target)", positive=True),
    "f1_target": Param("float", "Hz", None, "fit L so that mode 1 has this frequency",
                       positive=True),
    "bc": Param("str", "", "free-free", "end conditions", choices=BOUNDARY_CONDITIONS),
    "n_modes": Param("int", "1", 4, "number of elastic modes", min=1, max=50),
}


def _check(params: dict) -> None:
    if ("L" in params) == ("f1_target" in params):
        raise ParamError("case kind 'euler_beam' needs exactly one of 'L' or 'f1_target'")


def run_euler_case(params: dict) -> CaseResult:
    """Run one ``euler_beam`` case (see :data:`PARAMS` for the inputs, SI)."""
    E, I, rho, A, bc, n = (params[k] for k in ("E", "I", "rho", "A", "bc", "n_modes"))
    fitted = "f1_target" in params
    L = length_for_frequency(params["f1_target"], 1, E, I, rho, A, bc) if fitted else params["L"]
    freqs = bending_frequencies(E, I, rho, A, L, bc, n)
    beta = beta_l_roots(bc, n)
    modes = Table.from_columns([("mode", np.arange(1, n + 1), "1"), ("beta_L", beta, "1"),
                                ("frequency", freqs, "Hz")])
    return CaseResult(
        attrs={"L": (float(L), "m"), "fitted": (fitted, ""),
               "bending_speed": (math.sqrt(E * I / (rho * A)), "m^2/s")},
        arrays={"frequencies": (freqs, "Hz"), "beta_L": (beta, "1")},
        tables={"modes": modes},
    )


register_case_kind("euler_beam", run_euler_case, PARAMS, validate=_check,
                   outputs=("modes", "frequencies", "beta_L", "L", "fitted", "bending_speed"),
                   doc="closed-form Euler–Bernoulli bending frequencies of a straight beam")
