"""Griffe extension: the docstrings' Sphinx roles as cross-references of the site.

The docstrings name objects the Sphinx way (``:func:`~ringsuite.beam.model.build_model```),
which Markdown would print as it stands. Each role becomes an *optional* autorefs
reference: a link where the site renders the object (under its own path or, for a
re-exported name, the path it is defined at), its name in code type where it does not
(a private helper, a module without a page). A relative name (``:func:`load_section```)
is looked up the way Sphinx does, in the object, then its class and module, and an
imported name is followed to where it is defined. A required reference would make the
strict build fail on every such name; the links between the site's pages are checked
by the build itself.
"""

from __future__ import annotations

import html
import re
from typing import Any

import griffe

#: ``:role:`target``` and ``:role:`~target``` (``~``: show the last component only).
ROLE = re.compile(r":(?:py:)?(?:func|class|mod|meth|attr|data|exc|obj|const):`(~?)([^`<>]+)`")


def _canonical(obj: griffe.Object, target: str) -> str:
    """``target`` as a full path: looked up from ``obj`` outward, aliases followed."""
    head, *rest = target.split(".")
    scope: griffe.Object | None = obj
    while scope is not None:
        member = scope.members.get(head)
        if member is not None:
            base = member.target_path if member.is_alias else member.path
            return ".".join([base, *rest])
        scope = scope.parent
    return target


def roles_to_references(obj: griffe.Object, text: str) -> str:
    """``text`` (``obj``'s docstring) with every Sphinx role an optional autorefs reference."""

    def reference(m: re.Match) -> str:
        target = m[2].strip().removesuffix("()")
        shown = target.rsplit(".", 1)[-1] if m[1] else target
        return (f'<autoref identifier="{html.escape(_canonical(obj, target))}" optional>'
                f"<code>{html.escape(shown)}</code></autoref>")

    return ROLE.sub(reference, text)


class SphinxRoles(griffe.Extension):
    """Rewrite the roles of every docstring once the object tree is built."""

    def on_object(self, *, obj: griffe.Object, loader: griffe.GriffeLoader,
                  **kwargs: Any) -> None:
        """Rewrite ``obj``'s docstring in place (before it is parsed for rendering)."""
        if obj.docstring is not None and ":" in obj.docstring.value:
            obj.docstring.value = roles_to_references(obj, obj.docstring.value)
