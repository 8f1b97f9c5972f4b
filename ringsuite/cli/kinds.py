"""``ringsuite kinds``: list the case kinds study files can use, with their parameters."""

from __future__ import annotations

import json

from ringsuite.study.registry import case_kinds


def add_parser(subparsers) -> None:
    """Register ``kinds``."""
    p = subparsers.add_parser("kinds", help="list case kinds and their parameters (SI units)")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.set_defaults(func=run)


def _default(p) -> object:
    return "required" if p.required else p.default


def run(args) -> int:
    """Handler of ``ringsuite kinds``."""
    kinds = case_kinds()
    if args.json:
        print(json.dumps({name: {"doc": k.doc, "outputs": list(k.outputs), "params": {
            n: {"type": p.type, "unit": p.unit, "default": _default(p), "doc": p.doc,
                "choices": list(p.choices)} for n, p in k.params.items()}}
            for name, k in kinds.items()}))
        return 0
    for name, k in kinds.items():
        print(f"{name}: {k.doc}")
        for n, p in k.params.items():
            unit = f" [{p.unit}]" if p.unit else ""
            choices = f" one of {', '.join(p.choices)}" if p.choices else ""
            print(f"    {n} ({p.type}{unit}, default {_default(p)}){choices}: {p.doc}")
        if k.outputs:
            print(f"    outputs: {', '.join(k.outputs)}")
    return 0
