"""ToolHandling/Coffee-v2 (sim/envs/coffee.py): variants, granules in the jars, and the
assessment of the physical scores (scoop shares, stir, strays)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.envs.coffee import CoffeeEnv
from sim.task import scoring
from sim.task.scoring import TaskOutcome


def outcome(carried: dict[str, int], stir_turns: float, success: bool = False) -> TaskOutcome:
    return TaskOutcome("coffee", success, {
        "kinds": ["C", "D", "E"], "carried_into_B": {"C": 0, "D": 0, "E": 0, **carried},
        "stir_turns": stir_turns, "stirred": stir_turns >= 1.0})


def test_variants_name_the_kinds_scooped() -> None:
    assert CoffeeEnv(coffee_task=1).kinds == ("C", "D", "E")
    second = CoffeeEnv(coffee_task=2)
    assert second.scoops == ("C", "C", "D") and second.kinds == ("C", "D")
    with pytest.raises(ValueError, match="coffee_task"):
        CoffeeEnv(coffee_task=3)
    with pytest.raises(ValueError, match="granules_per_jar"):
        CoffeeEnv(granules_per_jar=-1)


def test_reset_fills_the_jars_and_b_is_empty() -> None:
    env = CoffeeEnv(granules_per_jar=4)
    observation, info = env.reset(seed=2)
    assert env.scene.granule_sources == ("C",) * 4 + ("D",) * 4 + ("E",) * 4
    assert info["scores"]["carried_into_B"] == {"C": 0, "D": 0, "E": 0}
    np.testing.assert_array_equal(observation["progress"], np.zeros(4))
    np.testing.assert_allclose(observation["object_poses"], [env.environment.objects["B"]])
    empty = CoffeeEnv(granules_per_jar=0)
    empty.reset(seed=2)
    assert empty.scene.granule_bodies.size == 0


def test_assessment_of_task_1() -> None:
    env = CoffeeEnv(granules_per_jar=60)
    least = scoring.COFFEE_MIN_GRANULES
    assessment = env._assess(outcome({"C": least, "D": 1}, stir_turns=0.5))
    np.testing.assert_allclose(assessment.progress, [least / 60, 1 / 60, 0.0, 0.5])
    mean_scoop = (1.0 + 1 / scoring.COFFEE_MIN_GRANULES + 0.0) / 3
    assert assessment.potential == pytest.approx(
        {"scooped": 0.5 * mean_scoop, "stirred": 0.25, "stray": 0.0})
    full = env._assess(outcome({"C": 5, "D": 5, "E": 5}, stir_turns=2.0, success=True))
    assert full.success and full.potential["scooped"] == 0.5 and full.potential["stirred"] == 0.5
    np.testing.assert_allclose(full.progress, [5 / 60, 5 / 60, 5 / 60, 1.0])


def test_task_2_penalises_creamer_in_b() -> None:
    env = CoffeeEnv(coffee_task=2, granules_per_jar=60)
    least = scoring.COFFEE_MIN_GRANULES
    assessment = env._assess(outcome({"C": 2 * least, "D": least, "E": 3}, stir_turns=0.0))
    assert assessment.potential == pytest.approx({"scooped": 0.5, "stirred": 0.0, "stray": -0.75})
    # task 2 scoops C twice: one scoop's worth of C is half of C's part
    half = env._assess(outcome({"C": least, "D": least, "E": 0}, stir_turns=0.0))
    assert half.potential["scooped"] == pytest.approx(0.5 * (0.5 + 1.0) / 2)
    assert not assessment.success


def test_stepping_without_granules_scores_only_the_stir() -> None:
    env = CoffeeEnv(granules_per_jar=0)
    observation, info = env.reset(seed=0)
    assert info["scores"]["scored_scoops"] is False
    _, reward, terminated, _, info = env.step(observation["joint_pos"])
    assert reward == 0.0 and not terminated
    assert info["reward_terms"] == {"scooped": 0.0, "stirred": 0.0, "stray": 0.0, "success": 0.0}
