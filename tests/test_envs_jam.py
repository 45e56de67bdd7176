"""ToolHandling/FruitJam-v2 (sim/envs/jam.py): observation of jar and toast, and the
assessment of the physical scores (dip, coverage, success)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.envs.jam import FruitJamEnv
from sim.task import scoring
from sim.task.scoring import TaskOutcome


def outcome(dipped: bool, coverage: float, success: bool = False) -> TaskOutcome:
    return TaskOutcome("jam", success, {"dipped": dipped, "coverage": coverage,
                                        "touched_toast_before_dip": False})


def test_reset_observes_jar_and_toast_with_its_yaw() -> None:
    env = FruitJamEnv()
    yaws = []
    for seed in range(4):
        observation, info = env.reset(seed=seed)
        np.testing.assert_allclose(observation["object_poses"],
                                   [env.environment.objects["jar"],
                                    env.environment.objects["toast"]], atol=1e-9)
        yaws.append(observation["object_poses"][1, 3])
        assert info["scores"]["dipped"] is False
        np.testing.assert_array_equal(observation["progress"], [0.0, 0.0])
    assert np.ptp(yaws) > 0.01  # the toast's yaw varies


def test_assessment_potential_and_progress() -> None:
    env = FruitJamEnv()
    assert env._assess(outcome(False, 0.0)).potential == {"dipped": 0.0, "spread": 0.0}
    dipped = env._assess(outcome(True, 0.1))
    assert dipped.potential == pytest.approx(
        {"dipped": 0.5, "spread": 0.5 * 0.1 / scoring.JAM_MIN_COVERAGE})
    np.testing.assert_allclose(dipped.progress, [1.0, 0.1])
    done = env._assess(outcome(True, 0.8, success=True))
    assert done.success and done.potential == {"dipped": 0.5, "spread": 0.5}
