"""``ringsuite materials``: the shipped material library, with sources."""

from __future__ import annotations

import argparse
import json


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("materials", help="list the shipped materials (E, G, rho, nu, source)",
                       description="The material library that --material NAME and study "
                       "files' material = \"NAME\" read (SI units).")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ringsuite.materials import material_entry, material_from, material_names

    rows = {n: {**material_from(n).to_dict(), "G_given": "G" in material_entry(n),
                "description": material_entry(n)["description"],
                "source": material_entry(n)["source"]} for n in material_names()}
    if args.json:
        print(json.dumps(rows))
        return 0
    print(f"{'name':<16} {'E [GPa]':>8} {'G [GPa]':>8} {'rho [kg/m3]':>11} {'nu':>5}  description")
    for n, r in rows.items():
        g = f"{r['G'] / 1e9:.2f}" + ("" if r["G_given"] else "*")
        print(f"{n:<16} {r['E'] / 1e9:>8.1f} {g:>8} {r['rho']:>11.0f} {r['nu']:>5.2f}  "
              f"{r['description']}")
    print("* G = E/2(1+nu); sources: ringsuite materials --json")
    return 0
