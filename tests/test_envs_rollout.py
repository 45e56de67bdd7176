"""Tests of the policies by name and the episode loop (sim/envs/rollout.py)."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

from sim.envs import COFFEE_ID, FRUIT_JAM_ID, rollout


def test_the_person_demonstrates_on_the_table_reset_drew() -> None:
    env = gymnasium.make(FRUIT_JAM_ID)
    policy = rollout.PersonPolicy(env, "jam", {})
    episode = rollout.run_episode(env, policy, 3)
    table = env.unwrapped.environment
    # the person's recording measures the table's objects through the tracker (Table 4.1)
    assert list(policy.demonstration.objects) == list(table.objects)
    for name, pose in table.objects.items():
        measured = np.asarray(policy.demonstration.objects[name])
        assert np.abs(measured[:2] - np.asarray(pose[:2])).max() < 0.005  # 6.5 sigma
        assert abs(measured[3] - pose[3]) < np.radians(1.0) and measured[2] == pose[2]
    assert np.allclose(policy.demonstration.poses[0, :3], table.rest_pose[:3], atol=0.02)
    assert episode.success and episode.ended == "terminated"
    first = policy.demonstration.poses.copy()
    rollout.run_episode(env, policy, 3, max_steps=5)
    assert np.array_equal(policy.demonstration.poses, first)  # the seed fixes the person
    env.close()


def test_variants_and_seeds() -> None:
    assert rollout.variant("pouring", cups=3, order="arbitrary") == {"cups": 3,
                                                                     "order": "arbitrary"}
    assert rollout.variant("jam") == {}
    with pytest.raises(ValueError, match="unknown task"):
        rollout.variant("juggling")
    a = rollout.stream(7, rollout.PERSON_STREAM).random(3)
    assert np.array_equal(a, rollout.stream(7, rollout.PERSON_STREAM).random(3))
    assert not np.array_equal(a, rollout.stream(7, rollout.RANDOM_STREAM).random(3))


def test_random_and_callable_policies_run_until_max_steps() -> None:
    env = gymnasium.make(COFFEE_ID, granules_per_jar=0)
    random_policy = rollout.make_policy("random", env, "coffee", {"coffee_task": 1})
    episode = rollout.run_episode(env, random_policy, 0, max_steps=4)
    assert (episode.steps, episode.ended, episode.success) == (4, "truncated", False)
    first = random_policy(None)
    random_policy.seed(0)
    again = rollout.make_policy("random", env, "coffee", {})
    again.seed(0)
    assert np.array_equal(again(None), random_policy(None)) and env.action_space.contains(first)
    hold = rollout.make_policy("sim.envs.rollout:hold_still", env, "coffee", {})
    episode = rollout.run_episode(env, hold, 1, max_steps=3)
    assert episode.steps == 3 and episode.episode_return == pytest.approx(0.0, abs=1e-9)
    env.close()


@pytest.mark.parametrize(("spec", "message"), [
    ("nothing", "nor module:function"), ("no_such_module:f", "cannot import"),
    ("sim.envs.rollout:nope", "has no nope"), ("sim.envs.rollout:ENV_IDS", "not callable")])
def test_bad_policy_names_are_refused_in_one_line(spec: str, message: str) -> None:
    with pytest.raises(ValueError, match=message) as caught:
        rollout.load_callable(spec)
    assert "\n" not in str(caught.value)


def test_the_deduction_needs_two_demonstrations() -> None:
    with pytest.raises(ValueError, match="at least 2"):
        rollout.training_deduction("jam", 1, 0)
