"""A small design study: first in-plane and out-of-plane frequencies against the gap.

    python examples/design_study.py [--out FOLDER]

A study file (TOML) declares the cases; ringsuite runs them into one HDF5 store (reusing
unchanged cases on a second run) and the store is read back as a table.
"""

import argparse
from pathlib import Path

import ringsuite as rs


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default=".", help="folder for the study file and its store")
    args = p.parse_args()

    study = Path(args.out) / "gap_study.toml"
    study.write_text('''
[study]
name = "gap_study"
kind = "beam_modes"
description = "paper_table3 ring, outer radius 44.5 mm, gap 4 to 20 mm"

[defaults]
section = "paper_table3"
R = "44.5mm"
radius_is = "outer"
bc = "free-free"
n_modes = 4

[[grid]]
id = "gap"
gap = {from = "4mm", to = "20mm", steps = 5}
''')
    summary = rs.run_study(study, args.out)
    store = rs.open_study(summary.store)
    print(f"{'gap [mm]':>9}  {'f1 [Hz]':>8}  {'f2 [Hz]':>8}  {'f3 [Hz]':>8}  {'f4 [Hz]':>8}")
    for case in store.cases.values():
        f = case.result.arrays["frequencies"].value
        print(f"{case.inputs['gap'] * 1e3:>9.2f}  " + "  ".join(f"{x:>8.2f}" for x in f))


if __name__ == "__main__":   # the study runs its cases in worker processes
    main()
