"""Tests of the evaluation protocol (sim/envs/evaluate.py)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from sim.envs import COFFEE_ID, ENVIRONMENTS, FRUIT_JAM_ID, POURING_ID, evaluate


def _wilson(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


@pytest.mark.parametrize(("k", "n"), [(0, 10), (5, 10), (10, 10), (87, 100), (3, 5)])
def test_the_interval_is_wilsons(k: int, n: int) -> None:
    assert evaluate.wilson_interval(k, n) == pytest.approx(_wilson(k, n), abs=1e-9)


def test_no_episodes_give_no_interval() -> None:
    assert all(math.isnan(bound) for bound in evaluate.wilson_interval(0, 0))


def test_every_environment_has_its_fixed_named_table() -> None:
    assert set(evaluate.EVALUATION_TABLES) == set(ENVIRONMENTS) == {POURING_ID, COFFEE_ID,
                                                                     FRUIT_JAM_ID}
    for env_id, table in evaluate.EVALUATION_TABLES.items():
        assert table.env_id == env_id and len(table.seeds) == evaluate.TABLE_SIZE == 100
        assert len(set(table.seeds)) == 100 and min(table.seeds) >= evaluate.FIRST_SEED
        assert table.name == f"{env_id.split('/')[-1]}:eval-100"  # e.g. Pouring-v2:eval-100


def test_an_evaluation_reports_success_interval_and_return(tmp_path: Path, capsys) -> None:
    out = tmp_path / "report.json"
    status = evaluate.main(["jam", "--policy", "people", "--count", "2", "--json", str(out)])
    printed = capsys.readouterr().out
    assert status == 0
    report = json.loads(out.read_text())
    assert report["episodes"] == 2
    assert report["table"] == evaluate.EVALUATION_TABLES[FRUIT_JAM_ID].name
    assert [r["seed"] for r in report["results"]] == [evaluate.FIRST_SEED,
                                                      evaluate.FIRST_SEED + 1]
    assert report["interval"] == pytest.approx(list(_wilson(report["successes"], 2)))
    returns = [r["episode_return"] for r in report["results"]]
    assert report["mean_return"] == pytest.approx(sum(returns) / 2)
    assert "Wilson interval" in printed and f"success {report['successes']}/2" in printed


def test_a_callable_policy_and_bad_input(capsys) -> None:
    report = evaluate.evaluate("coffee", "sim.envs.rollout:hold_still", episodes=1,
                               max_steps=3, env_kwargs={"granules_per_jar": 0}, progress=False)
    assert report.successes == 0 and report.results[0].steps == 3
    assert report.interval[0] == 0.0 and 0.7 < report.interval[1] < 0.8
    assert evaluate.main(["jam", "--count", "101"]) == 2
    assert "from 1 to 100" in capsys.readouterr().err
    assert evaluate.main(["jam", "--policy", "nope:f", "--count", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: policy 'nope:f'") and err.count("\n") == 1
