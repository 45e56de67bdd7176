"""The console scripts of pyproject.toml: one prefix, each the ``main`` of a command line."""

import subprocess
import sys
import tomllib
from importlib import import_module
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
PREFIX = "tool-handling-"


def test_every_script_has_the_common_prefix():
    assert SCRIPTS, "pyproject.toml declares no console scripts"
    assert all(name.startswith(PREFIX) for name in SCRIPTS), sorted(SCRIPTS)


@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_script_names_a_main_that_answers_help(name, capsys):
    module, _, function = SCRIPTS[name].partition(":")
    main = getattr(import_module(module), function)
    assert main(["--help"]) == 0
    assert "usage:" in capsys.readouterr().out


def test_installed_script_runs():
    """The script pip made (beside this interpreter) runs the command line."""
    script = Path(sys.executable).with_name("tool-handling-experiments")
    if not script.exists():
        pytest.skip(f"{script} not installed (pip install -e . makes it)")
    done = subprocess.run([str(script), "list"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "table-4.4" in done.stdout


def test_quiet_flag_silences_the_log(capsys):
    from sim.demonstrators.__main__ import main

    assert main(["stats", str(ROOT / "tests" / "data" / "tidy" / "jam.npz")]) == 0
    assert "jam" in capsys.readouterr().out
    assert main(["jam", "--count", "1", "--out", "/dev/null/x.npz", "-q"]) == 2
    out = capsys.readouterr()
    assert "error:" in out.err


def test_logged_lines_reach_the_stream_of_the_moment(tmp_path, capsys):
    from sim.demonstrators.__main__ import main

    out = tmp_path / "jam.npz"
    assert main(["jam", "--count", "1", "--out", str(out)]) == 0
    assert f"wrote 1 demonstrations to {out}" in capsys.readouterr().out
    assert main(["jam", "--count", "1", "--out", str(out), "--quiet"]) == 0
    assert "wrote" not in capsys.readouterr().out
