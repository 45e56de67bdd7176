import json
from pathlib import Path

import pytest
from experiments_toy import NAME, ensure_registered

from experiments import catalog
from experiments.cli import build_parser, main


@pytest.fixture(autouse=True)
def toy():
    return ensure_registered()


def test_list_shows_every_experiment(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in catalog.names():
        assert name in out
    assert main(["list", "--tag", "timing"]) == 0
    assert "fig-4.9" in capsys.readouterr().out.split("\n")[0]


def test_run_quick_writes_under_quick_and_all_resumes(tmp_path: Path, capsys):
    assert main(["run", NAME, "--quick", "--workers", "1", "--out", str(tmp_path),
                 "--no-progress"]) == 0
    config = json.loads((tmp_path / "_quick" / NAME / "config.json").read_text())
    assert config["size"] == "quick" and config["executor"] == "local"
    assert "3 tasks run" in capsys.readouterr().out


def test_unknown_experiment_exits_2_and_names_the_known(tmp_path: Path, capsys):
    assert main(["run", "table-0.0", "--out", str(tmp_path), "--workers", "1"]) == 2
    assert "table-4.4" in capsys.readouterr().err


def test_check_reports_missing_results_without_failing(tmp_path: Path, capsys):
    assert main(["check", NAME, "--out", str(tmp_path), "--workers", "1",
                 "--no-progress"]) == 0
    assert "skipped" in capsys.readouterr().out


def test_parser_knows_the_ray_options():
    args = build_parser().parse_args(["run", "table-4.4", "--executor", "ray", "--address",
                                      "ray://head:10001"])
    assert (args.executor, args.address, args.quick) == ("ray", "ray://head:10001", False)
    with pytest.raises(SystemExit):
        build_parser().parse_args(["run", "x", "--executor", "slurm"])
