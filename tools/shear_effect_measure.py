"""What the shear term does, by order and thickness: closed rings, classical beam vs shear beam.

    python tools/shear_effect_measure.py            # Markdown table on stdout

A ring-like rectangle (radial depth h, axial 0.33 h: the paper rectangle's proportions)
closed at radius R, h/R from 0.01 to 0.15, orders n = 2–6 in and out of plane: the
classical (Euler-Bernoulli) beam's frequency over the shear-deformable one's, minus 1, and
beside it the model-error estimate's size of the shear term, ½ k² E I / (G A_s)
(ringsuite/beam/model_error.py), which a classical beam reports. Beam only, a second.
"""

from __future__ import annotations

from ringsuite.beam.model import build_model
from ringsuite.beam.model_error import model_error
from ringsuite.beam.modes import solve_modes
from ringsuite.ring import Ring
from ringsuite.section import Section

R = 50e-3
RATIOS = (0.01, 0.03, 0.05, 0.1, 0.15)


def by_order(result, plane: str) -> dict[int, int]:
    """Index of the lowest mode of ``plane`` of circumferential order n, for n = 2..6."""
    orders = result.centroid_line.circumferential_orders()
    out: dict[int, int] = {}
    for i, (k, n) in enumerate(zip(result.kinds, orders, strict=True)):
        if k == plane and 2 <= n <= 6 and n not in out:
            out[int(n)] = i
    return out


def main() -> int:
    print("| h/R | plane | n = 2 | n = 3 | n = 4 | n = 5 | n = 6 |")
    print("|---|---|---|---|---|---|---|")
    for ratio in RATIOS:
        h = ratio * R
        ring = Ring.from_section(Section.rectangle(h, 0.33 * h), R, 0.0)
        shear = solve_modes(build_model(ring, "closed", n=48), 40)
        model = build_model(ring, "closed", n=48, shear=False)
        classical = solve_modes(model, 40)
        est = model_error(model, classical.frequencies_hz, classical.kinds)
        for plane in ("in-plane", "out-of-plane"):
            ic, js = by_order(classical, plane), by_order(shear, plane)
            cells = []
            for n in range(2, 7):
                if n not in ic or n not in js:
                    cells.append("—")
                    continue
                fc, fs = classical.frequencies_hz[ic[n]], shear.frequencies_hz[js[n]]
                cells.append(f"{100 * (fc / fs - 1):.3f} % (est. {100 * est[ic[n]]:.3f} %)")
            print(f"| {ratio:g} | {plane} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
