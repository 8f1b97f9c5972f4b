import os
import platform
import subprocess
import sys

import pytest

from ringsuite.cli.main import main


def test_help_runs(capsys):
    assert main([]) == 1
    assert "ringsuite" in capsys.readouterr().out


def test_module_entry_point():
    out = subprocess.run([sys.executable, "-m", "ringsuite", "--version"],
                         capture_output=True, text=True, check=True)
    assert out.stdout.startswith("ringsuite ")


def test_help_and_version_do_not_import_the_models():
    """``ringsuite --help`` / ``--version`` start in about Python's own time: no numpy,
    no command module beyond the listing (each command's summary is its docstring); the
    parser class (cli/parser.py, argparse only) is not a command."""
    code = ("import sys\nfrom ringsuite.cli.main import main\n"
            "for a in (['--help'], ['--version']):\n"
            "    try:\n        main(a)\n    except SystemExit:\n        pass\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('numpy', 'scipy')"
            " or m.startswith('ringsuite.cli.')"
            " and m not in ('ringsuite.cli.main', 'ringsuite.cli.parser')))")
    out = _run_and_list(code)
    assert "modes" in out and "natural frequencies" in out


def _run_and_list(code: str) -> str:
    """Run ``code`` in a fresh interpreter; its last line (the modules it lists) must be
    ``[]``. Returns its whole output."""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"
    return out.stdout


def test_a_command_still_parses_its_own_options(capsys):
    assert main(["kinds", "--json"]) == 0
    assert "beam_modes" in capsys.readouterr().out


def test_fea_imports_only_what_it_runs():
    """A whole ``fea`` run (the coarse mesh, the cheapest solve) imports neither the
    figures' and the stores' libraries nor the rooms and commands it does not run: its
    process starts at the solid's own import cost (docs/solid_fea.md, "The process
    around the solve")."""
    code = ("import sys\nfrom ringsuite.cli.main import main\n"
            "assert main(['fea', '--rect', '3.244mm', '1.067mm', '--radius', '42.878mm',"
            " '--gap', '11.92mm', '--mesh', 'coarse', '--no-estimate', '--modes', '2',"
            " '--json', '--quiet']) == 0\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('matplotlib', 'h5py',"
            " 'dask', 'trimesh', 'PIL') or m.startswith(('ringsuite.beam', 'ringsuite.study',"
            " 'ringsuite.analysis', 'ringsuite.dynamics', 'ringsuite.bore', 'ringsuite.api'))"
            " or m.startswith('ringsuite.cli.') and m.split('.')[2] in"
            " ('section', 'modes', 'compare', 'sweep', 'study', 'report', 'analyse')))")
    assert '"frequency_hz"' in _run_and_list(code)  # the run printed its modes


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="glibc's malloc arenas")
def test_the_cli_allocates_from_one_malloc_arena():
    """Importing the CLI sets glibc's arena count to one, so its worker thread (and rslab's)
    allocate from the main arena (docs/solid_fea.md, "The process around the solve"):
    ``malloc_stats`` lists one arena after a thread has allocated; two when
    ``MALLOC_ARENA_MAX`` overrides it (the user's setting wins)."""
    code = ("import ctypes, sys, threading\nimport ringsuite.cli.main\nkeep = []\n"
            "t = threading.Thread(target=lambda: keep.extend(bytearray(1000)"
            " for _ in range(2000)))\nt.start(); t.join()\nsys.stderr.flush()\n"
            "ctypes.CDLL(None).malloc_stats()\n")
    counts = []
    for env in ({}, {"MALLOC_ARENA_MAX": "8"}):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True, env={**os.environ, **env})
        counts.append(sum(line.startswith("Arena ") for line in out.stderr.splitlines()))
    assert counts == [1, 2]


def test_an_allocation_that_fails_is_one_error_line(monkeypatch, capsys):
    """A MemoryError the estimates missed (NumPy's ArrayMemoryError, here raised by the
    section command itself) is one ``error:`` line naming it and what to ask for less of,
    exit 2, no traceback (it printed NumPy's traceback through the child before)."""
    import numpy as np

    from ringsuite.cli import section

    def oom(*_args, **_kwargs):
        np.empty(2**62, dtype=np.uint8)           # numpy refuses it: ArrayMemoryError

    monkeypatch.setattr(section, "section_properties", oom)
    assert main(["section", "paper_table3", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: out of memory (Unable to allocate")
    assert "Traceback" not in err[0]
