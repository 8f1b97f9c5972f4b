"""The paper's shaker sweep (eq. 5, 0.5 -> 99.5 Hz in 10 s) on the clamped-free ring.

    python examples/paper_sweep.py [--duration 10s] [--damping zeta=0.005] [--out FOLDER]

A shorter --duration stops the sweep early (the frequency still rises at 9.9 Hz/s).
"""

import argparse

import ringsuite as rs
from ringsuite.report.plot_time import plot_scalogram
from ringsuite.units import parse_quantity

p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--duration", default="10s", help="record length (default 10s, the paper's)")
p.add_argument("--damping", default="none", help="modal damping, e.g. zeta=0.005")
p.add_argument("--out", default=".", help="folder for the scalograms")
args = p.parse_args()

ring = rs.Ring.from_section(rs.load_section("paper_table3"), "44.5mm", "11.8mm",
                            radius_is="outer")
modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=2000)
sweep = rs.sweep(modes, "both", duration=parse_quantity(args.duration, "time"),
                 damping=args.damping)
print(sweep.summary())
for name, sc in sweep.analysis.scalograms.items():
    plot_scalogram(sc, f"{args.out}/sweep-scalogram-{name}.png",
                   title=f"free-end {name} response", excitation_frequency=lambda t: (
                       rs.paper_sweep().instantaneous_frequency(t)),
                   peaks=[r for r in sweep.response_frequencies if r.direction == name])
