"""Outputs written whole or not at all.

A file the user asked for (a figure, a mesh export, an analysis deck) is written to a
temporary name beside it and moved over its path only when the writer has finished: a
Ctrl-C or a failed write in the middle leaves the previous file (or none), never half of
one (issue 20, "leaves nothing half-written"). The study stores and the report do the
same on their own (:mod:`ringsuite.study.store`, :mod:`ringsuite.report.writer`).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def written_whole(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (its extension kept, for writers that read the
    format from it) to write to; moved over ``path`` when the block ends, removed when it
    raises (KeyboardInterrupt included)."""
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.part-{os.getpid()}{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


__all__ = ["written_whole"]
