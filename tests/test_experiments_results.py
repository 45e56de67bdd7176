import json
import math
from pathlib import Path

import pytest

from experiments.outcome import Outcome, Table
from experiments.results import (
    CacheWarning,
    PartialCache,
    atomic_write,
    atomic_write_text,
    code_fingerprint,
    lock_report,
    locked_versions,
    package_versions,
    read_config,
    read_table_csv,
    table_csv,
    table_markdown,
    write_outcome,
)
from experiments.tasks import Task, run_task


def test_atomic_write_keeps_the_old_file_when_writing_fails(tmp_path: Path):
    target = atomic_write_text(tmp_path / "a.txt", "old")

    def broken(tmp: Path) -> None:
        tmp.write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError):
        atomic_write(target, broken)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_csv_round_trip_at_full_precision(tmp_path: Path):
    table = Table(("name", "x", "missing"), (("a", 0.1 + 0.2, None), ("b", math.nan, 3)))
    path = atomic_write_text(tmp_path / "t.csv", table_csv(table))
    back = read_table_csv(path)
    assert back.columns == table.columns
    assert back.rows[0] == ("a", 0.1 + 0.2, None)
    assert math.isnan(back.rows[1][1]) and back.rows[1][2] == 3.0


def test_markdown_shows_na_and_notes():
    text = table_markdown(Table(("a",), ((None,),)), "Title", "a note")
    assert "| n/a |" in text and text.startswith("# Title") and "a note" in text


def test_partial_cache_round_trip_and_refuses_other_digests(tmp_path: Path):
    task = Task("toy-draws", "k", "experiments_toy:draw",
                {"index": 0, "draws": 2, "fail_marker": ""}, 3)
    cache = PartialCache(tmp_path, "code1")
    assert cache.load(task) is None
    result = run_task(task)
    cache.store(task, result)
    assert cache.load(task).value["sum"] == result.value["sum"]
    other = Task("toy-draws", "k", "experiments_toy:draw",
                 {"index": 0, "draws": 2, "fail_marker": ""}, 4)
    assert cache.load(other) is None
    assert PartialCache(tmp_path, "code2").load(task) is None  # results of other code
    (tmp_path / "_partial" / "code1" / f"{task.digest}.pkl").write_bytes(b"garbage")
    with pytest.warns(CacheWarning, match="task 'k'.*recomputing"):
        assert cache.load(task) is None


def test_code_fingerprint_follows_the_sources(tmp_path: Path):
    for package in ("experiments", "deduction", "baselines", "sim"):
        (tmp_path / package).mkdir()
        (tmp_path / package / "a.py").write_text("x = 1\n")
    before = code_fingerprint(tmp_path)
    assert code_fingerprint(tmp_path) == before
    (tmp_path / "deduction" / "a.py").write_text("x = 2\n")
    changed = code_fingerprint(tmp_path)
    assert changed != before
    (tmp_path / "baselines" / "a.py").write_text("x = 2\n")  # the compared methods count too
    assert code_fingerprint(tmp_path) != changed


def test_config_json_is_written_last_and_lists_the_files(tmp_path: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, _ = plt.subplots()
    outcome = Outcome(Table(("a",), ((1.0,),)), {"fig": figure}, "notes", {"k": 1})
    write_outcome(tmp_path, "T", outcome, {"seed": 5})
    record = json.loads((tmp_path / "config.json").read_text())
    assert record["files"] == ["fig.png", "table.csv", "table.md"]
    assert record["seed"] == 5 and record["summary"] == {"k": 1}
    assert read_config(tmp_path)["seed"] == 5
    (tmp_path / "fig.png").unlink()
    assert read_config(tmp_path) is None  # incomplete: a listed file is missing


def test_package_versions_name_the_simulator():
    from importlib import metadata

    versions = package_versions()
    assert versions["mujoco"] == metadata.version("mujoco") and "python" in versions


def test_lock_file_lines_parse_and_bad_lines_are_named(tmp_path: Path):
    lock = tmp_path / "constraints.txt"
    lock.write_text("# made by pip freeze\nNumPy==2.4.6\nimageio_ffmpeg==0.6.0 ; python_version>'3'"
                    "\n\nscipy==1.17.1  # rotations\n")
    assert locked_versions(lock) == {"numpy": "2.4.6", "imageio-ffmpeg": "0.6.0",
                                     "scipy": "1.17.1"}
    lock.write_text("numpy==2.4.6\nscipy>=1.14\n")
    with pytest.raises(ValueError, match="line 2"):
        locked_versions(lock)


def test_lock_report_names_each_difference(tmp_path: Path):
    from importlib import metadata

    lock = tmp_path / "constraints.txt"
    numpy_version = metadata.version("numpy")
    lock.write_text(f"numpy=={numpy_version}\npytest==0.0.1\nno-such-package-here==1.0\n")
    report = lock_report(lock)
    assert report["matches"] is False
    assert set(report["differences"]) == {"pytest", "no-such-package-here"}
    assert report["differences"]["no-such-package-here"]["installed"] == "not installed"
    lock.write_text(f"numpy=={numpy_version}\n")
    assert lock_report(lock) == {"file": "constraints.txt", "matches": True, "differences": {}}
    assert lock_report(tmp_path / "absent.txt")["missing"] is True


def test_the_repository_lock_pins_every_dependency():
    """constraints.txt names an exact version of every package pyproject.toml depends on."""
    import re
    import tomllib

    root = Path(__file__).resolve().parents[1]
    project = tomllib.loads((root / "pyproject.toml").read_text())["project"]
    wanted = list(project["dependencies"])
    for extra in project["optional-dependencies"].values():
        wanted += extra
    names = {re.split(r"[\[<>=!~ ;]", spec, maxsplit=1)[0].lower().replace("_", "-")
             for spec in wanted}
    locked = locked_versions(root / "constraints.txt")
    assert names - set(locked) == set(), "constraints.txt misses these"


def test_versions_and_lock_report_every_locked_package(tmp_path: Path):
    from experiments.results import versions_and_lock

    lock = tmp_path / "constraints.txt"
    lock.write_text("numpy==0.0.1\nno-such-package-here==1.0\n")
    versions, report = versions_and_lock(lock)
    assert {"numpy", "no-such-package-here", "python"} <= set(versions)
    assert report["differences"]["numpy"] == {"locked": "0.0.1", "installed": versions["numpy"]}
    assert report == lock_report(lock)
