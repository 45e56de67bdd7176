"""Tests of live viewing (sim/world/viewer.py): refused without a display, and under Xvfb
(software OpenGL) the passive viewer of ``render_mode="human"`` and ``python -m sim view``.

The viewer runs in a subprocess under ``xvfb-run`` (a GL crash must not take the test
session with it); those tests skip when Xvfb is not installed (Debian: ``xvfb xauth``, with
Mesa's ``libgl1-mesa-dri``; ``.ci/run`` installs them).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from deduction import save_demonstrations
from sim.world import viewer

ROOT = Path(__file__).resolve().parents[1]
XVFB = shutil.which("xvfb-run")
needs_xvfb = pytest.mark.skipif(XVFB is None, reason="xvfb-run is not installed (Debian "
                                "packages xvfb and xauth); the interactive viewer needs a display")


def _no_display() -> dict[str, str]:
    environment = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    environment["PYTHONPATH"] = str(ROOT)
    return environment


def _under_xvfb(argv: list[str], timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([XVFB, "-a", "-s", "-screen 0 1024x768x24", *argv], cwd=ROOT,
                          env=_no_display(), capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def jam_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from sim.demonstrators.jam import jam

    path = tmp_path_factory.mktemp("view") / "jam.npz"
    save_demonstrations(path, jam(count=1, rng=np.random.default_rng(0)),
                        metadata={"task": "jam"})
    return path


def test_no_display_is_refused_in_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(viewer.DisplayUnavailable, match="no display") as caught:
        viewer.require_display()
    assert "\n" not in str(caught.value)
    from sim.envs.jam import FruitJamEnv

    with pytest.raises(viewer.DisplayUnavailable):
        FruitJamEnv(render_mode="human")


def test_sim_view_without_a_display_exits_2_with_one_line(jam_file: Path) -> None:
    result = subprocess.run([sys.executable, "-m", "sim", "view", str(jam_file)], cwd=ROOT,
                            env=_no_display(), capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.startswith("error: no display") and result.stderr.count("\n") == 1
    assert "Traceback" not in result.stderr


@needs_xvfb
def test_human_render_mode_shows_every_step_and_reopens_at_reset() -> None:
    code = textwrap.dedent("""
        import gymnasium, numpy as np, sim
        from sim.envs import FRUIT_JAM_ID
        env = gymnasium.make(FRUIT_JAM_ID, render_mode="human")
        observation, _ = env.reset(seed=0)
        for _ in range(20):
            observation, *_ = env.step(observation["joint_pos"])
        shown = env.unwrapped._viewer
        frames, running = shown.frames, shown.is_running
        env.reset(seed=1)
        again = env.unwrapped._viewer
        env.close()
        print(frames, running, again is not shown, again.is_running)
    """)
    result = _under_xvfb([sys.executable, "-c", code])
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.split() == ["21", "True", "True", "False"]  # reset + 20 steps


@needs_xvfb
def test_sim_view_plays_a_demonstration_on_the_robot(jam_file: Path) -> None:
    result = _under_xvfb([sys.executable, "-m", "sim", "view", str(jam_file), "--demo", "0",
                          "--speed", "0"])
    assert result.returncode == 0, result.stderr[-2000:]
    assert json.loads(result.stdout)["success"]
