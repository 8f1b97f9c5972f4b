"""Compare two result folders (``ringsuite reproduce --out A`` and ``--out B``): every store
scalar, array, table and input, and the bytes of REPORT.md and of every figure.

    python tools/compare_results.py A B [--rtol 0]

Prints one line per difference and a summary; exit status 1 when a value present in both
differs (wall times, ``time_*`` and provenance are not compared: they differ run to run).
Datasets present in one folder only are listed apart (a store gaining a dataset is not a
changed number). Default rtol 0: bit-identical.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ringsuite.study.store import open_study

#: Attributes that measure the run, not the result.
TIMING = ("wall_time", "eigen_time", "elapsed", "seconds")


def _timing(name: str) -> bool:
    key = name.rsplit(".", 1)[-1]    # a table cell is "row.column"
    return (key in TIMING or key.startswith("time_") or key.endswith("_time")
            or "per_solve" in key)


def _same(a, b, rtol: float) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return False
    if a.dtype.kind in "fc" and b.dtype.kind in "fc":
        return bool(np.allclose(a, b, rtol=rtol, atol=0.0, equal_nan=True))
    return bool(np.array_equal(a, b))


def _compare_mapping(where: str, a: dict, b: dict, rtol: float, out: dict) -> None:
    for key in sorted(set(a) | set(b)):
        if _timing(key):
            continue
        if key not in b or key not in a:
            out["only"].append(f"{where}/{key}: only in {'A' if key in a else 'B'}")
            continue
        out["compared"] += 1
        if not _same(a[key], b[key], rtol):
            out["differ"].append(f"{where}/{key}: {a[key]!r:.80} != {b[key]!r:.80}")


def compare_stores(path_a: Path, path_b: Path, rtol: float, out: dict) -> None:
    """Compare two stores of one study, case by case."""
    sa, sb = open_study(path_a), open_study(path_b)
    for cid in sorted(set(sa.cases) | set(sb.cases)):
        where = f"{path_a.name}:{cid}"
        if cid not in sa.cases or cid not in sb.cases:
            out["only"].append(f"{where}: case only in {'A' if cid in sa.cases else 'B'}")
            continue
        ca, cb = sa.cases[cid].result, sb.cases[cid].result
        _compare_mapping(where + "/attrs", {k: v.value for k, v in ca.attrs.items()},
                         {k: v.value for k, v in cb.attrs.items()}, rtol, out)
        _compare_mapping(where + "/arrays", {k: v.value for k, v in ca.arrays.items()},
                         {k: v.value for k, v in cb.arrays.items()}, rtol, out)
        _compare_mapping(where + "/inputs", dict(sa.cases[cid].inputs),
                         dict(sb.cases[cid].inputs), rtol, out)
        for name in sorted(set(ca.tables) | set(cb.tables)):
            if name not in ca.tables or name not in cb.tables:
                out["only"].append(f"{where}/tables/{name}: only in one")
                continue
            ta, tb = list(ca.tables[name].rows()), list(cb.tables[name].rows())
            _compare_mapping(f"{where}/tables/{name}",
                             {f"{i}.{k}": v for i, r in enumerate(ta) for k, v in r.items()},
                             {f"{i}.{k}": v for i, r in enumerate(tb) for k, v in r.items()},
                             rtol, out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a", type=Path)
    p.add_argument("b", type=Path)
    p.add_argument("--rtol", type=float, default=0.0)
    args = p.parse_args(argv)
    out = {"compared": 0, "differ": [], "only": []}
    for store in sorted(args.a.glob("*.h5")):
        other = args.b / store.name
        if not other.exists():
            out["only"].append(f"{store.name}: only in A")
            continue
        compare_stores(store, other, args.rtol, out)
    files = sorted({p.relative_to(args.a) for p in args.a.rglob("*")
                    if p.suffix in (".md", ".png")})
    same_files = 0
    for rel in files:
        other = args.b / rel
        if not other.exists():
            out["only"].append(f"{rel}: only in A")
        elif (args.a / rel).read_bytes() != other.read_bytes():
            out["differ"].append(f"{rel}: bytes differ")
        else:
            same_files += 1
    for line in out["only"]:
        print("only:  ", line)
    for line in out["differ"]:
        print("DIFFER:", line)
    print(f"{out['compared']} stored values compared, {len(out['differ'])} differ; "
          f"{same_files} of {len(files)} report files byte-identical; "
          f"{len(out['only'])} present in one folder only")
    return 1 if out["differ"] else 0


if __name__ == "__main__":
    sys.exit(main())
