"""Measure the wavelet-ridge bias against damping ratio and sweep rate.

Writes ``docs/figures/ridge_bias.png`` and ``docs/ridge_bias_table.md`` (run from the
repository root: ``python tools/ridge_bias.py``). One-mode records, no noise, 1 kHz,
a linear clamp sweep from 0.5 Hz to 100 Hz at each rate (constant amplitude), analysed
as ``ringsuite analyse`` does (Morlet, n_cycles = 12).
"""

from __future__ import annotations

import sys
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ringsuite.analysis.ridge_bias import measure_bias

FREQUENCIES_HZ = (24.5, 42.1, 76.2)
ZETAS = (0.002, 0.004, 0.007, 0.010, 0.015, 0.020)
RATES_HZ_PER_S = (2.5, 5.0, 9.9, 20.0)
READINGS = (("wavelet", "analyse (hybrid)"), ("wavelet_mean", "time-mean ridge"),
            ("wavelet_max", "time-max ridge"), ("h1_peak", "Welch H1 peak"),
            ("lscf", "LSCF"))


def main(root: Path) -> None:
    res = {(f, z, r): measure_bias(f, z, r) for f in FREQUENCIES_HZ for z in ZETAS
           for r in RATES_HZ_PER_S}
    lines = ["<!-- written by tools/ridge_bias.py; do not edit -->", ""]
    same = all(b.wavelet == b.wavelet_mean for b in res.values())
    for key, label in READINGS[:1] + (() if same else READINGS[1:2]):
        lines.append(f"**{label}**: (f_read − f_n)/f_n in %, rows ζ, columns sweep rate "
                     "(Hz/s)" + (" (the time-mean ridge reads the same on every record)"
                                 if same else ""))
        lines.append("")
        for f in FREQUENCIES_HZ:
            lines.append(f"f_n = {f} Hz | " + " | ".join(f"{r:g}" for r in RATES_HZ_PER_S))
            lines.append("--- | " + " | ".join("---" for _ in RATES_HZ_PER_S))
            for z in ZETAS:
                vals = [100 * getattr(res[(f, z, r)], key) for r in RATES_HZ_PER_S]
                lines.append(f"ζ = {100 * z:.1f} % | " + " | ".join(f"{v:+.2f}" for v in vals))
            lines.append("")
    lines.append("**At the paper's rate (9.9 Hz/s)**, every reading, % (LSCF ζ error last)")
    lines.append("")
    lines.append("f_n [Hz] | ζ [%] | " + " | ".join(lab for _, lab in READINGS)
                 + " | LSCF ζ error")
    lines.append("--- | --- | " + " | ".join("---" for _ in READINGS) + " | ---")
    for f in FREQUENCIES_HZ:
        for z in ZETAS:
            b = res[(f, z, 9.9)]
            vals = [100 * getattr(b, key) for key, _ in READINGS] + [100 * b.lscf_damping]
            lines.append(f"{f} | {100 * z:.1f} | " + " | ".join(f"{v:+.3f}" for v in vals))
    (root / "docs" / "ridge_bias_table.md").write_text("\n".join(lines) + "\n", "utf-8")

    fig = Figure(figsize=(10.0, 3.6 * len(FREQUENCIES_HZ)), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(FREQUENCIES_HZ), 2, sharex=True, squeeze=False)
    for i, f in enumerate(FREQUENCIES_HZ):
        for j, (key, label) in enumerate((READINGS[0], READINGS[2])):
            ax = axes[i, j]
            for r in RATES_HZ_PER_S:
                ax.plot([100 * z for z in ZETAS],
                        [100 * getattr(res[(f, z, r)], key) for z in ZETAS], "o-",
                        label=f"{r:g} Hz/s" + (" (paper)" if r == 9.9 else ""))
            ax.plot([100 * z for z in ZETAS],
                    [100 * res[(f, z, 9.9)].h1_peak for z in ZETAS], "k--", lw=0.8,
                    label="Welch H1 peak, 9.9 Hz/s")
            ax.axhline(0, color="0.5", lw=0.5)
            ax.set_title(f"{label}, f_n = {f} Hz")
            ax.set_ylabel("(f_read − f_n) / f_n [%]")
            if i == len(FREQUENCIES_HZ) - 1:
                ax.set_xlabel("damping ratio ζ [%]")
            if i == 0 and j == 0:
                ax.legend(fontsize=8)
    out = root / "docs" / "figures"
    out.mkdir(exist_ok=True)
    fig.savefig(out / "ridge_bias.png", dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main(Path(__file__).resolve().parents[1])
