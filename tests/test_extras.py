"""sim.extras: which optional extras are installed; one warning when one is missing."""

import subprocess
import warnings

import pytest
from hidden_imports import hidden_env, hide, run_hidden

from sim import extras


@pytest.fixture(autouse=True)
def fresh_warnings(monkeypatch):
    monkeypatch.setattr(extras, "_warned", set())


def test_every_extra_of_pyproject_is_known():
    import tomllib
    from pathlib import Path

    pyproject = tomllib.loads((Path(__file__).parent.parent / "pyproject.toml").read_text())
    declared = set(pyproject["project"]["optional-dependencies"]) - {"test"}
    assert declared == set(extras.EXTRAS)


@pytest.mark.parametrize("extra, module", [("video", "imageio"), ("video", "imageio_ffmpeg"),
                                           ("distributed", "ray")])
def test_a_hidden_module_makes_its_extra_missing(monkeypatch, extra, module):
    pytest.importorskip(module)  # CI has every extra; this test then hides it
    assert extras.available(extra)
    hide(monkeypatch, module)
    assert not extras.available(extra)
    assert extras.missing_modules(extra) == [module]
    assert f"pip install -e '.[{extra}]'" in extras.message(extra)
    with pytest.raises(extras.MissingExtraError, match=f"--feature.*'{extra}' extra"):
        extras.require(extra, "--feature")


def test_the_missing_extra_warning_comes_once(monkeypatch):
    hide(monkeypatch, "imageio")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for _ in range(3):
            extras.warn_missing("video", "no video x.mp4")
    assert len(caught) == 1 and issubclass(caught[0].category, extras.MissingExtraWarning)
    assert "no video x.mp4" in str(caught[0].message) and "imageio" in str(caught[0].message)


def test_the_subprocess_blocker_hides_a_package():
    pytest.importorskip("imageio")
    code = "from sim import extras; print(extras.available('video'))"
    done = subprocess.run(run_hidden(code), env=hidden_env("imageio"),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[0] == "False"
