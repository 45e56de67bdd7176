"""Bad inputs of ``python -m sim.demonstrators``: each refused before any work with exit
status 2 and one ``error:`` line naming the argument or file."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from deduction import load_demonstrations
from deduction.io import FORMAT
from sim.demonstrators.__main__ import main

UNWRITABLE = "/proc/no-such-folder/out.npz"  # nothing can be created under /proc, even as root


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("demonstrators-cli")
    good = root / "jam.npz"
    assert main(["jam", "--count", "1", "--seed", "0", "--out", str(good)]) == 0
    (root / "empty.npz").write_bytes(b"")
    (root / "text.npz").write_text("t,x,y\n1,2,3\n")
    (root / "a-file").write_text("not a folder")
    (root / "folder").mkdir()
    return {"good": good, "root": root}


OUT = "{root}/new.npz"
SETTING = ["jam", "--count", "1"]
PNG = "{root}/p.png"
# (arguments with {root} the fixture folder and {good} a valid file, what the line names)
CASES = [
    (SETTING + ["--seed", "-1", "--out", OUT], "--seed"),
    (SETTING + ["--seed", "x", "--out", OUT], "--seed"),
    (["jam", "--count", "0", "--out", OUT], "--count"),
    (["jam", "--count", "-3", "--out", OUT], "--count"),
    (SETTING + ["--out", "{root}/folder"], "folder is a directory"),
    (SETTING + ["--out", "{root}/new.csv"], "new.csv"),
    (SETTING + ["--out", "{root}/new"], "without a suffix"),
    (SETTING + ["--out", UNWRITABLE], "/proc"),
    (SETTING + ["--out", "{root}/a-file/x.npz"], "a-file is a file"),
    (["pouring", "--cups", "5", "--order", "same", "--out", OUT], "--cups"),
    (["pouring", "--cups", "2", "--order", "backwards", "--out", OUT], "--order"),
    (["pouring", "--cups", "2", "--out", OUT], "--order"),
    (["coffee", "--coffee-task", "3", "--out", OUT], "--coffee-task"),
    (["redundant", "--mix", "9+9", "--out", OUT], "--mix"),
    (["jam", "--count", "1"], "--out"),
    (["plot", "{root}/missing.npz", "--out", PNG], "missing.npz"),
    (["plot", "{root}/folder", "--out", PNG], "folder is a directory"),
    (["plot", "{good}", "--index", "-1", "--out", PNG], "--index"),
    (["plot", "{good}", "--index", "7", "--out", PNG], "--index 7"),
    (["plot", "{good}", "--out", "{root}/p.txt"], "p.txt"),
    (["plot", "{good}", "--out", "{root}/folder"], "folder is a directory"),
    (["plot", "{root}/empty.npz", "--out", PNG], "empty.npz"),
    (["stats", "{root}/missing.npz"], "missing.npz"),
    (["stats", "{root}/empty.npz"], "empty.npz"),
    (["stats", "{root}/text.npz"], "text.npz"),
    (["stats", "{root}/folder"], "folder"),
    (["calibration", "--count", "0"], "--count"),
    (["calibration", "--seed", "-5"], "--seed"),
    ([], "command"),
    (["juggling"], "juggling"),
]


@pytest.mark.parametrize("arguments, culprit", CASES,
                         ids=[" ".join(a).replace("{root}/", "") or "none" for a, _ in CASES])
def test_a_bad_input_is_one_line_naming_it(files, capsys, arguments, culprit):
    root, good = files["root"], files["good"]
    before = sorted(p.name for p in root.iterdir())
    arguments = [a.format(root=root, good=good) for a in arguments]
    assert main(arguments) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert culprit in lines[0]
    assert sorted(p.name for p in root.iterdir()) == before  # nothing written


def _write_lengths(path: Path, lengths: list[int]) -> None:
    """A file of the npz layout (deduction.io) whose demonstrations have ``lengths``."""
    rng = np.random.default_rng(0)
    total = sum(lengths)
    poses = np.zeros((total, 7))
    poses[:, :3] = np.cumsum(rng.normal(0, 0.01, (total, 3)), axis=0)
    poses[:, 3] = 1.0
    np.savez(path, format=np.array(FORMAT), rate=np.array(30.0), object_names=np.array(["B"]),
             lengths=np.array(lengths), poses=poses, objects=np.zeros((len(lengths), 1, 4)),
             metadata=np.array(json.dumps({"task": "pouring"})))


def test_stats_never_averages_in_a_demonstration_without_samples(tmp_path, capsys):
    """A 0-sample demonstration: the file is refused naming it, never averaged in."""
    both = tmp_path / "both.npz"
    _write_lengths(both, [0, 10])
    assert main(["stats", str(both)]) == 2
    error = capsys.readouterr().err
    assert "demonstration 0" in error and "both.npz" in error and len(error.splitlines()) == 1


def test_stats_of_a_file_of_only_empty_demonstrations_is_refused(tmp_path, capsys):
    path = tmp_path / "none.npz"
    _write_lengths(path, [0, 1])
    assert main(["stats", str(path)]) == 2
    assert "none.npz" in capsys.readouterr().err


def test_stats_of_a_csv_file_dispatches_on_its_format(files, tmp_path, capsys):
    from deduction.io import save_demonstration_csv

    csv = save_demonstration_csv(tmp_path / "one.csv", load_demonstrations(files["good"])[0])
    assert main(["stats", str(csv)]) == 0
    assert capsys.readouterr().out.startswith(f"{csv}: 1 demonstration of")


def test_in_a_subprocess_no_traceback_and_nothing_written(tmp_path):
    out = tmp_path / "x.npz"
    done = subprocess.run([sys.executable, "-m", "sim.demonstrators", "jam", "--seed", "-1",
                           "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and not out.exists()
    assert done.stderr.startswith("error: argument --seed") and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
