"""The example script (sim/envs/example.py): deduce from demonstrations, play N episodes."""

from __future__ import annotations

import numpy as np
import pytest

from sim.envs import example


def test_demonstrate_makes_the_task_variant() -> None:
    demos = example.demonstrate("pouring", 2, np.random.default_rng(0), cups=3)
    assert len(demos) == 2 and set(demos[0].objects) == {"B", "C", "D", "E"}
    poured = {label.split(":")[1] for label in demos[0].labels if label.startswith("pour:")}
    assert poured == {"B", "C", "D"}
    with pytest.raises(ValueError, match="unknown task"):
        example.demonstrate("tea", 2, np.random.default_rng(0))


def test_run_reports_one_result_per_episode(capsys) -> None:
    results = example.run("jam", demos=2, episodes=2, seed=3, progress=False)
    assert len(results) == 2 and len({r.seed for r in results}) == 2
    for result in results:
        assert result.success == (result.reason == "")
        assert set(result.scores) >= {"dipped", "coverage"}
        assert result.steps > 0 or result.reason.startswith("not executable")
    successes = sum(r.success for r in results)
    assert f"Success rate: {successes}/2" in capsys.readouterr().out


def test_command_line_refuses_too_few_demonstrations(capsys) -> None:
    assert example.main(["--task", "jam", "--demos", "1"]) == 2
    assert capsys.readouterr().err.startswith("error: argument --demos: 1")
