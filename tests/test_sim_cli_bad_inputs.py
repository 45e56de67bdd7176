"""Bad inputs of ``python -m sim replay``: each refused before the simulation with exit
status 2 and one ``error:`` line naming the argument or file; a CSV file replays with
``--task``/``--targets``; a missing video extra costs only the video."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from hidden_imports import hide

from deduction import save_demonstrations
from deduction.io import save_demonstration_csv
from sim import extras
from sim.__main__ import main
from sim.demonstrators.jam import jam
from sim.demonstrators.pouring import pouring


@pytest.fixture(scope="module")
def root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("replay-cli")
    save_demonstrations(folder / "jam.npz", jam(count=1, rng=np.random.default_rng(0)),
                        metadata={"task": "jam"})
    poured = pouring(("B", "C"), "same", 1, np.random.default_rng(1))
    save_demonstration_csv(folder / "one.csv", poured[0])
    (folder / "empty.npz").write_bytes(b"")
    (folder / "text.npz").write_text("t,x,y\n0,1,2\n")
    (folder / "a-file").write_text("not a folder")
    (folder / "folder").mkdir()
    return folder


GOOD = ["replay", "{root}/jam.npz", "--demo", "0"]
CSV = ["replay", "{root}/one.csv", "--demo", "0"]
CASES = [
    (["replay", "{root}/missing.npz", "--demo", "0"], "missing.npz: no such file"),
    (["replay", "{root}/folder", "--demo", "0"], "folder is a directory"),
    (["replay", "{root}/empty.npz", "--demo", "0"], "empty.npz"),
    (["replay", "{root}/text.npz", "--demo", "0"], "text.npz"),
    (["replay", "{root}/jam.npz", "--demo", "-1"], "--demo"),
    (["replay", "{root}/jam.npz", "--demo", "9"], "--demo 9"),
    (["replay", "{root}/jam.npz", "--demo", "x"], "--demo"),
    (["replay", "{root}/jam.npz"], "--demo"),
    (GOOD + ["--seed", "-1"], "--seed"),
    (GOOD + ["--video", "{root}/folder"], "folder is a directory"),
    (GOOD + ["--video", "{root}/v.avi"], "v.avi"),
    (GOOD + ["--video", "{root}/a-file/v.mp4"], "a-file is a file"),
    (GOOD + ["--video", "/proc/no-such-folder/v.mp4"], "/proc"),
    (GOOD + ["--task", "cooking"], "--task"),
    (GOOD + ["--task", "jam", "--targets", "jar"], "--targets jar"),
    (GOOD + ["--task", "pouring"], "has objects jar, toast"),
    (CSV, "--task"),
    (CSV + ["--task", "pouring", "--targets", "B,Z"], "--targets B,Z"),
    (CSV + ["--task", "pouring", "--targets", "B,,C"], "--targets"),
    (CSV + ["--task", "coffee"], "has objects B, C, D, E"),
    ([], "command"),
    (["replay"], "file"),
    (["rewind", "x.npz"], "rewind"),
]


@pytest.mark.parametrize("arguments, culprit", CASES,
                         ids=[" ".join(a).replace("{root}/", "") or "none" for a, _ in CASES])
def test_a_bad_input_is_one_line_naming_it(root: Path, capsys, arguments, culprit) -> None:
    before = sorted(p.name for p in root.iterdir())
    assert main([a.format(root=root) for a in arguments]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert culprit in lines[0]
    assert sorted(p.name for p in root.iterdir()) == before


def test_a_csv_file_replays_with_task_and_targets(root: Path, capsys) -> None:
    status = main(CSV[:1] + [str(root / "one.csv"), "--demo", "0", "--task", "pouring",
                             "--targets", "B,C", "--no-robot"])
    result = json.loads(capsys.readouterr().out)
    assert status == 0 and result["task"] == "pouring" and result["targets"] == ["B", "C"]
    assert result["file"] == str(root / "one.csv") and set(result["objects"]) == set("BCDE")


def test_without_the_video_extra_the_run_is_scored_and_no_video_claimed(
        root: Path, tmp_path: Path, capsys, monkeypatch) -> None:
    monkeypatch.setattr(extras, "_warned", set())
    hide(monkeypatch, "imageio", "imageio_ffmpeg")
    video = tmp_path / "run.mp4"
    with pytest.warns(extras.MissingExtraWarning, match="no video .*run.mp4.*'video' extra"):
        status = main(["replay", str(root / "jam.npz"), "--demo", "0", "--no-robot",
                       "--video", str(video)])
    result = json.loads(capsys.readouterr().out)
    assert status == 0 and "coverage" in result and "dipped" in result
    assert "video" not in result["execution"] and not video.exists()


def test_in_a_subprocess_without_the_video_extra_one_warning_line(root: Path, tmp_path) -> None:
    import subprocess

    from hidden_imports import BLOCKER, hidden_env

    code = "import sys; from sim.__main__ import main; sys.exit(main(sys.argv[1:]))"
    video = tmp_path / "run.mp4"
    done = subprocess.run([sys.executable, "-c", BLOCKER + "\n" + code, "replay",
                           str(root / "jam.npz"), "--demo", "0", "--no-robot", "--video",
                           str(video)], env=hidden_env("imageio", "imageio_ffmpeg", "moviepy"),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stderr.strip().splitlines() == [
        f"warning: no video {video}: the 'video' extra (mp4 videos of executions and "
        "gymnasium's RecordVideo) is not installed (imageio, imageio_ffmpeg, moviepy not "
        "importable): pip install -e '.[video]'"]
    assert json.loads(done.stdout)["task"] == "jam" and not video.exists()
