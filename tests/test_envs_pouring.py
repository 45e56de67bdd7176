"""ToolHandling/Pouring-v2 (sim/envs/pouring.py): variants, the assessment of the physical
scores (shares, fill order, success), and a real tip of vessel A."""

from __future__ import annotations

import numpy as np
import pytest

from sim.envs.pouring import PouringEnv
from sim.task import scoring
from sim.task.scoring import TaskOutcome


def outcome(received: dict[str, int], in_a: int, success: bool = False) -> TaskOutcome:
    total = 150
    return TaskOutcome("pouring", success, {
        "targets": ["B", "C"], "received": {"B": 0, "C": 0, "D": 0, "E": 0, **received},
        "remaining_in_A": in_a, "spilled": total - in_a - sum(received.values()),
        "off_table": 0, "granules": total})


@pytest.fixture
def env() -> PouringEnv:
    environment = PouringEnv(cups=2)
    environment.reset(seed=0)
    return environment


def test_variants_are_checked_and_name_the_targets() -> None:
    assert PouringEnv(cups=3).targets == ("B", "C", "D")
    assert PouringEnv(cups=4, order="arbitrary").targets == ("B", "C", "D", "E")
    for bad in (0, 5, 2.0):
        with pytest.raises(ValueError, match="cups"):
            PouringEnv(cups=bad)
    with pytest.raises(ValueError, match="order"):
        PouringEnv(order="random")


def test_progress_shares_and_potential(env: PouringEnv) -> None:
    env._begin_episode(env.scene)
    assessment = env._assess(outcome({"B": 8, "E": 3}, in_a=120))
    np.testing.assert_allclose(assessment.progress, np.array([8, 0, 0, 3, 120, 19]) / 150)
    needed = scoring.POUR_MIN_SHARE * 150
    assert assessment.potential == pytest.approx(
        {"delivered": (min(8 / needed, 1) + 0) / 2, "stray": -3 / 150, "spilled": -19 / 150})
    assert assessment.scores["fill_order"] == ["B"] and not assessment.success


def test_same_order_needs_b_before_c(env: PouringEnv) -> None:
    env._begin_episode(env.scene)
    env._assess(outcome({"C": 10}, in_a=140))
    late = env._assess(outcome({"B": 10, "C": 10}, in_a=130, success=True))
    assert late.scores["fill_order"] == ["C", "B"] and not late.scores["in_order"]
    assert not late.success
    env._begin_episode(env.scene)
    env._assess(outcome({"B": 10}, in_a=140))
    assert env._assess(outcome({"B": 10, "C": 10}, in_a=130, success=True)).success


def test_arbitrary_order_takes_any_order() -> None:
    env = PouringEnv(order="arbitrary")
    env.reset(seed=0)
    env._assess(outcome({"C": 10}, in_a=140))
    assert env._assess(outcome({"B": 10, "C": 10}, in_a=130, success=True)).success


def test_the_monitor_decides_success(env: PouringEnv) -> None:
    env._begin_episode(env.scene)
    assert not env._assess(outcome({"B": 10, "C": 10}, in_a=130, success=False)).success


def test_without_granules_nothing_is_scored() -> None:
    env = PouringEnv(granules=False)
    observation, info = env.reset(seed=0)
    assert info["scores"]["scored"] is False and not info["success"]
    np.testing.assert_array_equal(observation["progress"], np.zeros(6))
    _, reward, terminated, _, _ = env.step(observation["joint_pos"])
    assert reward == 0.0 and not terminated


def test_granules_rest_in_vessel_a_after_reset() -> None:
    env = PouringEnv()
    in_a = [env.reset(seed=seed)[0]["progress"][4] for seed in range(6)]
    assert min(in_a) > 0.95, in_a


def test_tipping_vessel_a_pours_out_and_rewards_telescope() -> None:
    env = PouringEnv(action_type="tool_delta")
    observation, info = env.reset(seed=1)  # a seed whose granules settle (see above)
    assert observation["progress"][4] > 0.95  # the granules rest in A
    start = sum(env._assessment.potential.values())
    total = 0.0
    lift, tip, still = np.eye(6)[2], -np.eye(6)[4], np.zeros(6)
    for action in [lift] * 25 + [tip] * 200 + [still] * 40:  # up 0.1 m, tip 115 deg, wait
        observation, reward, terminated, _, info = env.step(action)
        total += reward
        assert info["reachable"] and not terminated
    assert observation["progress"][4] < 0.5  # most granules left A
    assert observation["progress"][5] > 0.3  # onto the table, not into the targets
    assert total == pytest.approx(sum(env._assessment.potential.values()) - start)
    assert total < 0.0


def test_same_seed_same_granules() -> None:
    first, second = PouringEnv(), PouringEnv()
    runs = []
    for env in (first, second):
        observation, _ = env.reset(seed=4)
        for _ in range(20):
            observation, *_ = env.step(observation["joint_pos"] + 0.002)
        runs.append(env.data.qpos.copy())
    np.testing.assert_array_equal(runs[0], runs[1])
