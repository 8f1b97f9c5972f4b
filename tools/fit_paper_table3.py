"""Fit a plausible ring section to the paper's Table 3 (A, Jyy, Jzz, Jp).

    python tools/fit_paper_table3.py

Family (mm): rectangle a radial x h axial, 45 deg chamfers of leg c at both
inner corners, barrel running face of bulge b (circular arc). Residuals are
the relative errors of A, Iyy (=Jyy), Izz (=Jzz) and J (=Jp).

Finding: for every rectangle Iyy Izz / A^4 = 1/144, while Table 3 gives
1.043/144: the paper's section is 4 % "more spread" than any rectangle of its
area. Chamfers and a barrel face both lower that measure, so a free
least-squares fit over (a, h, c, b) collapses to a bare rectangle. We
therefore fix the features at realistic sizes (0.05 mm edge breaks at the
inner corners, 5 um barrel) and fit a, h by minimising the largest residual.
Prints the fit; paste it into TABLE3_FIT of make_sections.py.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

sys.path.insert(0, str(Path(__file__).resolve().parent))  # make_sections beside this file

from make_sections import paper_table3_outline

from ringsuite.section import Section, section_properties

TARGET = {"area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12, "J": 1.051e-12}


def residuals(x: np.ndarray, rtol: float = 1e-5) -> np.ndarray:
    a, h, c, b = x
    sec = Section.from_points(paper_table3_outline(a, h, c, b), units="mm")
    p = section_properties(sec, rtol=rtol)
    return np.array([getattr(p, k) / v - 1.0 for k, v in TARGET.items()])


CHAMFER, BULGE = 0.05, 0.005  # mm, fixed


def main() -> None:
    def worst(ah: np.ndarray) -> float:
        return float(np.max(np.abs(residuals(np.array([ah[0], ah[1], CHAMFER, BULGE])))))

    fit = minimize(worst, np.array([3.26, 1.071]), method="Nelder-Mead",
                   options={"xatol": 1e-5, "fatol": 1e-6})
    x = np.array([round(fit.x[0], 4), round(fit.x[1], 4), CHAMFER, BULGE])
    res = residuals(x, rtol=1e-7)
    print("a, h, c, bulge [mm] =", x.tolist())
    for k, r in zip(TARGET, res, strict=True):
        print(f"  {k:5s} residual {100 * r:+.3f} %")


if __name__ == "__main__":
    main()
