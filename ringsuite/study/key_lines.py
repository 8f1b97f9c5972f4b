"""Where each key of a TOML text sits: line numbers for the study file's error messages.

:mod:`tomllib` reports positions only for syntax errors; the study file's semantic errors
(an unknown key, a bad value) find the offending key's line with this small scan of the
text. It is a position finder, not a TOML parser.
"""

from __future__ import annotations

import re
from typing import Any

from ringsuite.errors import RingsuiteError

_HEADER_RE = re.compile(r"^\s*(\[\[?)\s*([^\[\]]+?)\s*\]\]?\s*(#.*)?$")
_KEY_RE = re.compile(r"""^\s*((?:[A-Za-z0-9_\-]+|"[^"]*"|'[^']*')"""
                     r"""(?:\s*\.\s*(?:[A-Za-z0-9_\-]+|"[^"]*"|'[^']*'))*)\s*=""")
_STRING_RE = re.compile(r'"(?:[^"\\]|\\.)*"|\'[^\']*\'')


def _split_key(key: str) -> tuple[str, ...]:
    parts = re.findall(r'"[^"]*"|\'[^\']*\'|[^.\s]+', key)
    return tuple(p.strip("\"'") for p in parts)


def key_lines(text: str) -> dict[tuple, int]:
    """Map key paths of a TOML text to their 1-based line numbers.

    Paths are tuples: a table header ``[study]`` is ``("study",)``, the n-th
    ``[[case]]`` (0-based) is ``("case", n)``, a key ``L`` in it
    ``("case", n, "L")``; dotted keys extend the path. A plain ``[sweep]`` (or
    ``[grid]``) table is reported as ``("sweep", 0)`` too, so one lookup serves
    both spellings.
    Lines inside multi-line strings and multi-line arrays are skipped. This is
    a position finder for error messages, not a TOML parser.
    """
    lines: dict[tuple, int] = {}
    table: tuple = ()
    counts: dict[tuple, int] = {}
    in_string: str | None = None
    depth = 0
    for lineno, raw in enumerate(text.splitlines(), start=1):
        if in_string:
            if raw.count(in_string) % 2 == 1:
                in_string = None
            continue
        if depth == 0:
            m = _HEADER_RE.match(raw)
            if m and not _KEY_RE.match(raw):
                name = _split_key(m.group(2))
                if m.group(1) == "[[":
                    idx = counts.get(name, 0)
                    counts[name] = idx + 1
                    table = (*name, idx)
                else:
                    table = (*name, 0) if name in (("sweep",), ("grid",)) else name
                lines.setdefault(table, lineno)
                continue
            m = _KEY_RE.match(raw)
            if m:
                lines.setdefault((*table, *_split_key(m.group(1))), lineno)
                rest = raw[m.end():]
            else:
                rest = raw
        else:
            rest = raw
        for quote in ('"""', "'''"):
            if rest.count(quote) % 2 == 1:
                in_string = quote
                break
        if in_string:
            continue
        bare = _STRING_RE.sub('""', rest).split("#", 1)[0]
        depth = max(0, depth + bare.count("[") + bare.count("{") - bare.count("]")
                    - bare.count("}"))
    return lines


class Locator:
    """``path:line: message`` errors for the keys of one study file's text."""

    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.lines = key_lines(text)
        self.warned: set[tuple] = set()    # the warnings given (once per line and value)

    def warn(self, keys: tuple, message: str) -> None:
        """Print ``warning: path:line: message`` on stderr, once per line and message."""
        import sys

        where = (self.line(*keys), message)
        if where not in self.warned:
            self.warned.add(where)
            print(f"warning: {self.path}:{where[0]}: {message}", file=sys.stderr)

    def line(self, *keys: Any) -> int:
        path = tuple(keys)
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return 1

    def error(self, keys: tuple, message: str) -> RingsuiteError:
        return RingsuiteError(f"{self.path}:{self.line(*keys)}: {message}")
