"""Helper of the case-kind tests: run a study given as text and open its store."""

from ringsuite.study.file import parse_study
from ringsuite.study.runner import run_study
from ringsuite.study.store import open_study


def run_study_text(tmp_path_factory, text: str, name: str):
    """Parse the study file ``text``, run it serially in a fresh folder, open its store."""
    out = tmp_path_factory.mktemp(name)
    spec = parse_study(text, str(out / f"{name}.toml"))
    return open_study(run_study(spec, out, jobs=1, progress=False).store)
