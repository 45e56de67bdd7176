"""The command line: protocol settings to files, plot, stats; same seed, same file."""

import pytest

from deduction import load_demonstrations, load_metadata
from sim.demonstrators.__main__ import main
from sim.demonstrators.labels import actions


def test_pouring_setting_file_round_trips_with_labels_and_metadata(tmp_path):
    out = tmp_path / "pour3-arbitrary.npz"
    assert main(["pouring", "--cups", "3", "--order", "arbitrary", "--count", "3", "--seed",
                 "5", "--out", str(out)]) == 0
    demos = load_demonstrations(out)
    meta = load_metadata(out)
    assert len(demos) == 3 and all(d.labels is not None for d in demos)
    assert meta["task"] == "pouring" and meta["targets"] == ["B", "C", "D"]
    assert meta["order"] == "arbitrary" and meta["seed"] == 5 and meta["count"] == 3
    assert meta["actions"] == [[f"{a}:{t}" for a, t in actions(d)] for d in demos]


def test_same_seed_gives_an_identical_file(tmp_path):
    first, second, other = tmp_path / "a.npz", tmp_path / "b.npz", tmp_path / "c.npz"
    for path, seed in ((first, "1"), (second, "1"), (other, "2")):
        main(["jam", "--count", "2", "--seed", seed, "--out", str(path)])
    assert first.read_bytes() == second.read_bytes()
    assert first.read_bytes() != other.read_bytes()


@pytest.mark.parametrize("arguments, task, targets", [
    (["coffee", "--coffee-task", "2"], "coffee", ["B"]),
    (["redundant", "--mix", "1+1"], "pouring", ["B", "C"]),
])
def test_other_settings(tmp_path, arguments, task, targets):
    out = tmp_path / "setting.npz"
    count = "4" if arguments[0] == "redundant" else "1"
    assert main(arguments + ["--count", count, "--out", str(out)]) == 0
    meta = load_metadata(out)
    assert meta["task"] == task and meta["targets"] == targets
    if task == "coffee":
        assert meta["scoops"] == ["C", "C", "D"] and meta["coffee_task"] == 2
    else:
        assert sorted(len(t) for t in meta["demonstration_targets"]) == [2, 2, 3, 4]


def test_plot_and_stats(tmp_path, capsys):
    data = tmp_path / "pour.npz"
    main(["pouring", "--cups", "2", "--order", "same", "--count", "2", "--out", str(data)])
    assert main(["plot", str(data), "--index", "1", "--out", str(tmp_path / "p.png")]) == 0
    assert (tmp_path / "p.png").stat().st_size > 10_000
    assert main(["plot", str(data), "--index", "2", "--out", str(tmp_path / "q.png")]) == 2
    assert "no demonstration 2" in capsys.readouterr().err
    assert main(["stats", str(data)]) == 0
    assert "path length" in capsys.readouterr().out


def test_bad_arguments_are_refused(tmp_path):
    assert main(["pouring", "--cups", "5", "--order", "same", "--out",
                 str(tmp_path / "x.npz")]) == 2
    assert main(["jam", "--count", "0", "--out", str(tmp_path / "x.npz")]) == 2


def test_calibration_prints_every_setting_of_table_4_6(capsys):
    assert main(["calibration", "--count", "2", "--seed", "3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 7 and lines[1].startswith("2 cups same") and "1.017" in lines[1]
