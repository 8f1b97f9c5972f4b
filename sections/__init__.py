"""The shipped section drawings, installed as ``ringsuite.section.drawings``.

This folder is the one copy of the drawings (see ``README.md`` beside this file);
``pyproject.toml`` maps the package ``ringsuite.section.drawings`` to it, and
:mod:`ringsuite.section.library` finds them through :mod:`importlib.resources`.
"""
