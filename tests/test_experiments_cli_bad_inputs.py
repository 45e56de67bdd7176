"""Bad inputs of ``python -m experiments``: each refused before any work (no executor, no
task) with exit status 2 and one ``error:`` line naming the argument; without ray (hidden)
``--executor ray`` is refused and everything else runs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from experiments_toy import NAME, ensure_registered
from hidden_imports import BLOCKER, hidden_env, hide

from experiments import cli

UNWRITABLE = "/proc/no-such-folder/results"  # nothing can be created under /proc, even as root


@pytest.fixture(autouse=True)
def toy():
    return ensure_registered()


@pytest.fixture
def root(tmp_path: Path) -> Path:
    (tmp_path / "a-file").write_text("not a folder")
    return tmp_path


def _refuse(*args, **kwargs):
    raise AssertionError("work started before the arguments were checked")


def _no_work(monkeypatch) -> None:
    """Fail the test if anything is computed or an executor made."""
    for name in ("make_executor", "run_experiment", "run_all"):
        monkeypatch.setattr(cli, name, _refuse)
    monkeypatch.setattr("experiments.quickstart.quickstart", _refuse)


RUN = ["run", NAME, "--no-progress"]
CASES = [
    (["run", "table-0.0", "--workers", "1"], "table-0.0"),
    (RUN + ["--workers", "0"], "--workers"),
    (RUN + ["--workers", "-2"], "--workers"),
    (RUN + ["--workers", "two"], "--workers"),
    (RUN + ["--out", "{root}/a-file"], "a-file is a file"),
    (RUN + ["--out", "{root}/a-file/deeper"], "a-file is a file"),
    (RUN + ["--out", UNWRITABLE], "/proc"),
    (RUN + ["--executor", "slurm"], "--executor"),
    (RUN + ["--address", "ray://head:10001"], "--address"),
    (["all", "--quick", "--out", UNWRITABLE], "/proc"),
    (["all", "--quick", "--out", "{root}/a-file"], "a-file is a file"),
    (["all", "--workers", "0"], "--workers"),
    (["check", "table-0.0"], "table-0.0"),
    (["check", NAME, "--out", "{root}/a-file"], "a-file is a file"),
    (["list", "--tag", "no-such-tag"], "--tag no-such-tag"),
    (["quickstart", "--seed", "-1"], "--seed"),
    (["quickstart", "--out", "{root}/a-file"], "a-file is a file"),
    (["quickstart", "--out", UNWRITABLE], "/proc"),
    ([], "command"),
    (["everything"], "everything"),
]


@pytest.mark.parametrize("arguments, culprit", CASES,
                         ids=[" ".join(a).replace("{root}/", "") or "none" for a, _ in CASES])
def test_a_bad_input_is_refused_before_any_work(root: Path, capsys, monkeypatch, arguments,
                                                culprit) -> None:
    _no_work(monkeypatch)
    before = sorted(p.name for p in root.iterdir())
    assert cli.main([a.format(root=root) for a in arguments]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert culprit in lines[0]
    assert sorted(p.name for p in root.iterdir()) == before


def test_ray_executor_without_ray_is_refused_naming_the_extra(capsys, monkeypatch) -> None:
    from sim import extras

    hide(monkeypatch, "ray")
    _no_work(monkeypatch)
    assert cli.main(RUN + ["--executor", "ray"]) == 2
    line = capsys.readouterr().err.strip()
    assert line.startswith("error: --executor ray") and "'distributed' extra" in line
    from experiments.executors import make_executor

    with pytest.raises(extras.MissingExtraError, match="pip install -e '.\\[distributed\\]'"):
        make_executor("ray")


def test_without_ray_the_local_executor_still_runs(tmp_path: Path, capsys, monkeypatch) -> None:
    hide(monkeypatch, "ray")
    assert cli.main(RUN + ["--quick", "--workers", "1", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "_quick" / NAME / "config.json").is_file()
    assert "3 tasks run" in capsys.readouterr().out


def test_without_ray_in_a_fresh_interpreter_list_works_and_ray_is_refused() -> None:
    code = ("import sys; from experiments.cli import main; "
            "sys.exit(main(sys.argv[1:]))")
    env = hidden_env("ray")
    listed = subprocess.run([sys.executable, "-c", BLOCKER + "\n" + code, "list"], env=env,
                            capture_output=True, text=True, timeout=120)
    assert listed.returncode == 0 and "table-4.4" in listed.stdout, listed.stderr
    refused = subprocess.run([sys.executable, "-c", BLOCKER + "\n" + code, "run", "table-4.4",
                              "--executor", "ray"], env=env, capture_output=True, text=True,
                             timeout=120)
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert refused.stderr.strip().startswith("error: --executor ray")


def test_without_the_baselines_extra_run_refuses_it_and_all_skips_it(tmp_path: Path, capsys,
                                                                     monkeypatch) -> None:
    from experiments import runner
    from sim import extras

    hide(monkeypatch, "gmr", "movement_primitives", "hmmlearn")
    monkeypatch.setattr(extras, "_warned", set())
    assert cli.main(["list"]) == 0 and "baselines" in capsys.readouterr().out
    assert cli.main(["run", "baselines", "--quick", "--out", str(tmp_path)]) == 2
    line = capsys.readouterr().err.strip()
    assert line.startswith("error: experiment baselines") and "'baselines' extra" in line
    assert not (tmp_path / "_quick" / "baselines").exists()  # refused before any work
    with pytest.warns(extras.MissingExtraWarning, match="experiment baselines is skipped"):
        records = runner.run_all(["baselines", NAME], quick=True, root=tmp_path, progress=False)
    assert [r.skipped for r in records] == [True, False]
