"""Hide installed packages from a test, as if an optional extra were not installed.

CI installs every extra, so a test of "works without X" must hide X itself:
:func:`hide` in this process (``sys.modules[name] = None`` makes ``import name`` raise
ImportError, for the package and every submodule), :data:`BLOCKER` in a subprocess (a
meta-path finder that refuses the names in ``TOOL_HANDLING_HIDE``).
"""

from __future__ import annotations

import sys

import pytest

BLOCKER = """
import importlib.abc, os, sys
_hidden = tuple(n for n in os.environ.get("TOOL_HANDLING_HIDE", "").split(",") if n)
class _Hide(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in _hidden:
            raise ModuleNotFoundError(f"No module named {name!r} (hidden by the test)", name=name)
        return None
sys.meta_path.insert(0, _Hide())
"""


def hide(monkeypatch: pytest.MonkeyPatch, *names: str) -> None:
    """Make ``import name`` (and of its submodules) fail for the rest of the test."""
    for name in names:
        for loaded in [m for m in sys.modules if m == name or m.startswith(name + ".")]:
            monkeypatch.setitem(sys.modules, loaded, None)
        monkeypatch.setitem(sys.modules, name, None)


def run_hidden(code: str) -> list[str]:
    """``python -c`` arguments that run ``code`` with the names of :func:`hidden_env` hidden."""
    return [sys.executable, "-c", BLOCKER + "\n" + code]


def hidden_env(*names: str) -> dict[str, str]:
    """The environment of a subprocess of :func:`run_hidden` hiding ``names``."""
    import os

    return {**os.environ, "TOOL_HANDLING_HIDE": ",".join(names)}
