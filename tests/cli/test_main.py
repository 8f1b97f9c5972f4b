import subprocess
import sys

from ringsuite.cli.main import main


def test_help_runs(capsys):
    assert main([]) == 1
    assert "ringsuite" in capsys.readouterr().out


def test_module_entry_point():
    out = subprocess.run([sys.executable, "-m", "ringsuite", "--version"],
                         capture_output=True, text=True, check=True)
    assert out.stdout.startswith("ringsuite ")
