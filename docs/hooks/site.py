"""MkDocs hooks of the documentation site (``mkdocs.yml``): pages made from the repository.

* the home page is ``README.md`` and the shipped drawings' page ``sections/README.md``,
  each read at build time (the one copy of each stays where it is);
* each script of ``examples/`` becomes a page: its docstring and its source; those that
  draw figures (``FIGURE_EXAMPLES``) are run at build time into a temporary folder (in
  parallel, one process each, with their quick options), and their pages show what they
  print and the figures, unless ``RINGSUITE_DOCS_EXAMPLES=0``. ``tests/test_examples.py``
  runs every script and checks what it prints;
* a path written as code that names a page of the site (`` `docs/bore.md` ``,
  `` `sections/README.md` ``, `` `examples/quickstart.py` ``) becomes a link to it, so
  the chapters and the README keep their plain spelling and the build checks the links.

Nothing is fetched: the build runs offline.
"""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from mkdocs.structure.files import File, Files

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"

#: The examples that draw figures, run on the site with these arguments (besides
#: ``--out``): the quick forms (a 3.5 s sweep crosses the first mode only).
FIGURE_EXAMPLES: dict[str, list[str]] = {"section_to_frequencies.py": [],
                                         "paper_sweep.py": ["--duration", "3.5s"]}
#: How long one example may take before the build fails [s].
EXAMPLE_TIMEOUT_S = 300

#: Repository paths (as written in the text) -> site pages.
_PAGES = {"README.md": "index.md", "sections/README.md": "sections.md"}
_CODE_PATH = re.compile(r"`((?:docs/\w+\.md)|(?:sections/README\.md)|(?:examples/\w+\.py))`")


def _example_page(script: Path, run: tuple[str, list[Path]] | None) -> str:
    """Markdown of one example's page: docstring, source, output and figures."""
    source = script.read_text(encoding="utf-8")
    doc = ast.get_docstring(ast.parse(source)) or ""
    title, _, rest = doc.partition("\n")
    # the usage lines as code (the docstring's indentation is gone when they are alone)
    rest = "\n".join("    " + ln.strip() if ln.strip().startswith("python ") else ln
                      for ln in rest.strip("\n").split("\n"))
    lines = [f"# {title or script.stem.replace('_', ' ').capitalize()}", "", rest, "",
             f"The script (`python examples/{script.name}`):", "",
             "```python", source.rstrip(), "```", ""]
    if run is None:
        return "\n".join(lines)
    out, figures = run
    args = " ".join([*FIGURE_EXAMPLES[script.name], "--out", "FOLDER"])
    lines += ["## What it prints", "", f"Run when this site was built "
              f"(`python examples/{script.name} {args}`):", "", "```text", out.rstrip(), "```"]
    for png in figures:
        lines += ["", f"![{png.stem}](figures/{png.name})"]
    return "\n".join(lines) + "\n"


def _run_examples(scripts: list[Path], out: Path) -> dict[str, tuple[str, list[Path]]]:
    """Run every script at once (each into its own folder); their output and figures."""
    env = {**os.environ, "MPLBACKEND": "Agg", "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1"}
    procs = {}
    for s in scripts:
        (out / s.stem).mkdir()
        cmd = [sys.executable, str(s), *FIGURE_EXAMPLES[s.name], "--out", str(out / s.stem)]
        procs[s.name] = subprocess.Popen(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE,
                                         stderr=subprocess.PIPE, text=True)
    runs = {}
    for name, proc in procs.items():
        stdout, stderr = proc.communicate(timeout=EXAMPLE_TIMEOUT_S)
        if proc.returncode != 0:
            raise RuntimeError(f"examples/{name} failed ({proc.returncode}):\n{stderr}")
        runs[name] = (stdout, sorted((out / Path(name).stem).glob("*.png")))
    return runs


def on_files(files: Files, config) -> Files:
    """Add the home page, the drawings' page and the examples (with their figures)."""
    for src, page in _PAGES.items():
        files.append(File.generated(config, page,
                                    content=(REPO / src).read_text(encoding="utf-8")))
    scripts = sorted(EXAMPLES.glob("*.py"))
    runs: dict[str, tuple[str, list[Path]]] = {}
    if os.environ.get("RINGSUITE_DOCS_EXAMPLES", "1") != "0":
        with tempfile.TemporaryDirectory() as tmp:
            runs = _run_examples([s for s in scripts if s.name in FIGURE_EXAMPLES], Path(tmp))
            for _, figures in runs.values():
                for png in figures:
                    files.append(File.generated(config, f"examples/figures/{png.name}",
                                                content=png.read_bytes()))
    for s in scripts:
        files.append(File.generated(config, f"examples/{s.stem}.md",
                                    content=_example_page(s, runs.get(s.name))))
    return files


def _site_page(path: str) -> str:
    """The site page of a repository path written in the text."""
    if path in _PAGES:
        return _PAGES[path]
    if path.startswith("docs/"):
        return path.removeprefix("docs/")
    return f"examples/{Path(path).stem}.md"


def on_page_markdown(markdown: str, page, config, files: Files) -> str:
    """Link the code-spelled paths of site pages (outside fenced code blocks)."""
    depth = page.file.src_uri.count("/")
    out, fenced = [], False
    for line in markdown.split("\n"):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        elif not fenced:
            line = _CODE_PATH.sub(lambda m: _link(m, depth, files), line)
        out.append(line)
    return "\n".join(out)


def _link(m: re.Match, depth: int, files: Files) -> str:
    target = _site_page(m[1])
    if files.get_file_from_path(target) is None:
        return m[0]
    return f"[{m[0]}]({'../' * depth}{target})"
