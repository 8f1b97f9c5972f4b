"""The documentation site builds in strict mode, and every public name has an entry.

``mkdocs build --strict`` (``mkdocs.yml``) turns every warning into a failure: a link to
a missing page or anchor, a cross-reference to no object, a docstring section that
does not match its signature. The public names are taken from the running package
(``ringsuite.__all__``, ``ringsuite.api.__all__`` and each room's ``__all__``, the lazy
ones as ``lazy_exports`` makes them), not from the site's configuration, and each must
be the id of a heading in the built API reference.
"""

import importlib
import os
import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import ringsuite
from tests.paths import REPO

ENV = {**os.environ, "NO_MKDOCS_2_WARNING": "1", "OPENBLAS_NUM_THREADS": "1",
       "OMP_NUM_THREADS": "1"}


def _build(config: Path, out: Path, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f",
                           str(config), "-d", str(out)], cwd=REPO, env={**ENV, **env},
                          capture_output=True, text=True, timeout=600)


def public_names() -> set[str]:
    """``module.name`` of every public name: the package's, the front door's, each room's."""
    names = {f"ringsuite.{n}" for n in ringsuite.__all__}
    names |= {f"ringsuite.api.{n}" for n in importlib.import_module("ringsuite.api").__all__}
    for info in pkgutil.walk_packages(ringsuite.__path__, "ringsuite."):
        if info.ispkg:
            room = importlib.import_module(info.name)
            names |= {f"{info.name}.{n}" for n in getattr(room, "__all__", ())}
    return names


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    proc = _build(REPO / "mkdocs.yml", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out


def test_every_public_name_has_an_entry(site):
    ids = set()
    for page in (site / "api").rglob("*.html"):
        ids |= set(re.findall(r'id="(ringsuite[\w.]*)"', page.read_text(encoding="utf-8")))
    names = public_names()
    # the rooms with an __all__ (section, free_shape, modal, beam, solid, dynamics, analysis)
    assert len(names) > 100 and {"ringsuite.beam.build_model", "ringsuite.api.sweep",
                                 "ringsuite.__version__"} <= names
    assert not names - ids, sorted(names - ids)


def test_readme_chapters_and_examples_are_pages(site):
    home = (site / "index.html").read_text(encoding="utf-8")
    assert "A tour" in home and 'href="architecture/"' in home  # `docs/architecture.md` linked
    assert "Formats" in (site / "sections" / "index.html").read_text(encoding="utf-8")
    for chapter in (REPO / "docs").glob("*.md"):
        assert (site / chapter.stem / "index.html").exists(), chapter.name
    for script in (REPO / "examples").glob("*.py"):
        assert (site / "examples" / script.stem / "index.html").exists(), script.name
    page = (site / "examples" / "section_to_frequencies" / "index.html").read_text("utf-8")
    # what the script prints (tests/test_examples.py checks the same line) and its figures
    assert "beam modes, free-free: 8 elastic (6 rigid-body split off)" in page
    for png in ("bevel-section", "bevel-free-free-modes", "bevel-clamped-free-modes"):
        assert f'src="../figures/{png}.png"' in page
        assert (site / "examples" / "figures" / f"{png}.png").read_bytes()[:4] == b"\x89PNG"


def _small_site(tmp_path: Path, page: str, module: str = "") -> Path:
    """A copy of the configuration over one page (the chapters and API pages left out,
    the examples not run; the home page and example pages are the hook's), and a module
    ``scratch`` beside it for the page to render."""
    config = yaml.safe_load((REPO / "mkdocs.yml").read_text(encoding="utf-8"))
    docs = tmp_path / "docs"
    docs.mkdir(parents=True)
    (docs / "page.md").write_text(page, encoding="utf-8")
    (tmp_path / "scratch.py").write_text(module, encoding="utf-8")
    config.pop("nav")
    config.pop("validation")  # pages left out of a nav: there is no nav here
    config["docs_dir"] = str(docs)
    config["hooks"] = [str(REPO / h) for h in config["hooks"]]
    python = config["plugins"][1]["mkdocstrings"]["handlers"]["python"]
    python["paths"] = [str(REPO), str(tmp_path)]
    python["options"]["extensions"] = [str(REPO / e) for e in python["options"]["extensions"]]
    path = tmp_path / "mkdocs.yml"
    path.write_text(yaml.safe_dump(config), encoding="utf-8")
    return path


#: A module whose docstring documents a parameter the function does not have.
MISDOCUMENTED = '''"""Scratch."""


def scale(x: float) -> float:
    """Twice ``x``.

    Parameters
    ----------
    y : float
        A parameter that is not in the signature.
    """
    return 2 * x
'''


def test_a_broken_link_reference_or_docstring_fails_the_strict_build(tmp_path):
    config = _small_site(tmp_path, "# Page\n\nSee [the home page](index.md), "
                         "[a chapter](no_such_chapter.md) and [a name][ringsuite.no_such_name]."
                         "\n\n::: scratch\n", MISDOCUMENTED)
    proc = _build(config, tmp_path / "site", RINGSUITE_DOCS_EXAMPLES="0")
    assert proc.returncode != 0
    warnings = [ln for ln in proc.stderr.splitlines() if ln.startswith("WARNING")]
    text = "\n".join(warnings)
    # the broken targets and the docstring, and nothing else (the good link and the
    # pages the hook makes pass)
    assert "no_such_chapter.md" in text and "ringsuite.no_such_name" in text
    assert "Parameter 'y' does not appear in the function signature" in text
    assert all("page.md" in w or "scratch.py" in w for w in warnings), warnings
