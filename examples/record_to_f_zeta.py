"""A measured record to natural frequencies f and damping ratios ζ.

    python examples/record_to_f_zeta.py [RECORD.csv] [--out FOLDER]

A record is a CSV with a header row: time [s], the clamp (shaker) displacement and the
responses. Without a file, one is made first: the damped model's response to a 10 -> 60 Hz
sweep (ζ = 0.5 % in every mode), written to FOLDER/record.csv as a measurement would be.
"""

import argparse

import numpy as np

import ringsuite as rs

p = argparse.ArgumentParser(description=__doc__)
p.add_argument("record", nargs="?", help="CSV record (columns t, exc, axial, radial)")
p.add_argument("--out", default=".", help="folder for the made record")
args = p.parse_args()

path = args.record
if path is None:                                    # make a record to analyse
    ring = rs.Ring.from_section(rs.load_section("paper_table3"), "44.5mm", "11.8mm",
                                radius_is="outer")
    modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=1000)
    shaker = rs.LinearSweep(f0_hz=10.0, f1_hz=60.0, duration=5.0, envelope=(2e-4,))
    run = rs.sweep(modes, duration=5.0, rate=1000.0, band=(10, 60), excitation=shaker,
                   damping="zeta=0.005").sweep.result
    path = f"{args.out}/record.csv"
    rel = run.displacement_relative
    np.savetxt(path, np.column_stack([run.t, run.excitation["axial"], rel["axial"],
                                      rel["radial"]]),
               delimiter=",", header="t,exc,axial,radial", comments="")
    print("natural frequencies of the model:",
          ", ".join(f"{f:.2f}" for f in modes.frequencies_hz if f < 60), "Hz")

rec = rs.read_record(path, "t", {"exc": ("exc", "m"), "axial": ("axial", "m"),
                                 "radial": ("radial", "m")})
responses = {k: v for k, v in rec.columns.items() if k != "exc"}
result = rs.analyse_record(responses, rec.sample_rate, excitation=rec.columns["exc"],
                           band=(12, 58))
print(result.table())
