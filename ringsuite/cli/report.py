"""``ringsuite report results/``: re-render REPORT.md and figures from the stores alone."""

from __future__ import annotations

import json
import sys

from ringsuite.report.writer import provenance_lines, write_report


def add_parser(subparsers) -> None:
    """Register ``report``."""
    p = subparsers.add_parser(
        "report", help="re-render results/REPORT.md and figures from the HDF5 stores",
        description="Render every study store in DIR into DIR/REPORT.md and PNG figures "
                    "(nothing is recomputed).")
    p.add_argument("dir", nargs="?", default="results", help="results directory (default results/)")
    p.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    p.set_defaults(func=run)


def run(args) -> int:
    """Handler of ``ringsuite report``."""
    from pathlib import Path

    from ringsuite.cli.outputs import check_folder_writable
    from ringsuite.report.writer import find_stores

    found = find_stores(args.dir)
    # REPORT.md and the figures go into the folder: one that takes no file is refused
    # before any figure is drawn (a probe that writes, right for root too)
    check_folder_writable(Path(args.dir), "report", args.dir)
    print(f"report: {len(found)} store(s) in {args.dir}: "
          + ", ".join(p.name for p in found), file=sys.stderr)
    path = write_report(args.dir)
    for line in provenance_lines(args.dir):
        print(line, file=sys.stderr)
    print(json.dumps({"report": str(path)}) if args.json else f"wrote {path}")
    return 0
