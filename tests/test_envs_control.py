"""The ToolHandling tasks as dm_env environments (sim/envs/control.py): dm_env's own interface
tests, and the same spaces, physics, rewards and seeding as the gymnasium environments."""

from __future__ import annotations

import dataclasses

import dm_env
import gymnasium
import mujoco
import numpy as np
import pytest
from absl.testing import absltest
from dm_env import test_utils

import sim  # noqa: F401
from sim.envs import control

# Both run the same code on the same compiled model, so they agree to rounding (measured:
# bit-identical); the tolerance only keeps the comparison a float one.
_SAME = 1e-12
_SHORT = 8  # commands per episode in the interface tests: their 20 actions reach LAST twice


class _Interface(test_utils.EnvironmentTestMixin):
    """dm_env.test_utils' checks (reset, FIRST/MID/LAST order, specs of every step)."""

    kwargs: dict = {}

    def make_object_under_test(self) -> control.Environment:
        return control.load(seed=0, max_steps=_SHORT, **self.kwargs)


class PouringInterfaceTest(_Interface, absltest.TestCase):
    kwargs = {"task": "pouring", "granules": False, "cups": 3}


class CoffeeInterfaceTest(_Interface, absltest.TestCase):
    kwargs = {"task": "ToolHandling/Coffee-v2", "granules_per_jar": 0, "coffee_task": 2}


class JamInterfaceTest(_Interface, absltest.TestCase):
    kwargs = {"task": "jam"}


class JamToolDeltaInterfaceTest(_Interface, absltest.TestCase):
    kwargs = {"task": "jam", "action_type": "tool_delta"}

    def make_action(self) -> np.ndarray:  # a turn and a move, not the spec's corner
        return np.array([0.5, -0.3, 0.2, 0.4, 0.0, -0.6])


class FlatObservationInterfaceTest(_Interface, absltest.TestCase):
    kwargs = {"task": "jam", "flat_observation": True}


def test_specs_are_the_gymnasium_spaces() -> None:
    env = control.load("pouring", seed=0, granules=False, action_type="tool_delta")
    gym_env = gymnasium.make("ToolHandling/Pouring-v2", granules=False, action_type="tool_delta")
    spec, space = env.action_spec(), gym_env.action_space
    assert spec.shape == space.shape and spec.dtype == space.dtype
    np.testing.assert_array_equal(spec.minimum, space.low)
    np.testing.assert_array_equal(spec.maximum, space.high)
    observation_spec = env.observation_spec()
    assert list(observation_spec) == list(gym_env.observation_space.spaces)
    for key, box in gym_env.observation_space.spaces.items():
        assert observation_spec[key].shape == box.shape and observation_spec[key].dtype == box.dtype
        np.testing.assert_array_equal(observation_spec[key].minimum, box.low)
        np.testing.assert_array_equal(observation_spec[key].maximum, box.high)
    env.close()


def _assert_same_observation(dm_observation: dict, gym_observation: dict) -> None:
    assert set(dm_observation) == set(gym_observation)
    for key, value in gym_observation.items():
        np.testing.assert_allclose(dm_observation[key], value, rtol=0.0, atol=_SAME)


def test_pouring_runs_the_gymnasium_episode_rewards_and_terms_included() -> None:
    # Turning vessel A full of granules spills some (at command 17 on this table with
    # mujoco 4.0.1, at 84 with 4.2.0): compared until 5 commands after the first
    # reward that is not zero, so the reward terms are compared, not only the joints.
    env = control.load("pouring", seed=5, action_type="tool_delta")
    gym_env = gymnasium.make("ToolHandling/Pouring-v2", action_type="tool_delta")
    timestep = env.reset()
    gym_observation, _ = gym_env.reset(seed=5)
    _assert_same_observation(timestep.observation, gym_observation)
    action = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])  # turn about world x, 0.01 rad/command
    first_paid = None  # the command whose reward is first not zero
    for command in range(300):
        timestep = env.step(action)
        gym_observation, reward, terminated, truncated, info = gym_env.step(action)
        assert timestep.step_type is dm_env.StepType.MID and timestep.discount == 1.0
        _assert_same_observation(timestep.observation, gym_observation)
        assert timestep.reward == pytest.approx(reward, abs=_SAME)
        assert env.task.info["reward_terms"] == pytest.approx(info["reward_terms"], abs=_SAME)
        np.testing.assert_allclose(env.task.info["command"], info["command"], atol=_SAME)
        if first_paid is None and timestep.reward != 0.0:
            first_paid = command
            assert env.task.info["reward_terms"]["spilled"] < 0.0  # granules on the table
        if first_paid is not None and command >= first_paid + 5:
            break
    assert first_paid is not None, "no granule left vessel A in 300 commands"
    env.close()


def test_generator_seed_draws_the_gymnasium_tables_episode_after_episode() -> None:
    env = control.load("coffee", seed=np.random.default_rng(11), granules_per_jar=0)
    gym_env = gymnasium.make("ToolHandling/Coffee-v2", granules_per_jar=0)
    gym_env.unwrapped.np_random = np.random.default_rng(11)
    tables = []
    for _ in range(2):
        observation = env.reset().observation
        gym_observation, _ = gym_env.reset()
        _assert_same_observation(observation, gym_observation)
        tables.append(observation["object_poses"])
    assert not np.allclose(tables[0], tables[1])  # the generator goes on, a new table
    env.close()


def test_int_seed_is_the_gymnasium_reset_seed_and_repeats() -> None:
    first, second = control.load("jam", seed=4), control.load("jam", seed=4)
    gym_env = gymnasium.make("ToolHandling/FruitJam-v2")
    gym_observation, _ = gym_env.reset(seed=4)
    for env in (first, second):
        _assert_same_observation(env.reset().observation, gym_observation)
    gym_observation, _ = gym_env.reset()
    _assert_same_observation(first.reset().observation, gym_observation)


def test_the_time_limit_ends_with_discount_one_after_max_steps() -> None:
    env = control.load("jam", seed=1, max_steps=5)
    timestep = env.reset()
    hold = timestep.observation["joint_pos"]
    types = [env.step(hold).step_type for _ in range(5)]
    assert types == [dm_env.StepType.MID] * 4 + [dm_env.StepType.LAST]
    last = env.step(hold)  # dm_env: the step after LAST starts the next episode
    assert last.step_type is dm_env.StepType.FIRST


def test_success_ends_the_episode_with_discount_zero_and_the_success_reward() -> None:
    env = control.load("jam", seed=1, success_reward=2.5)
    gym_env = env.task.env
    assess = gym_env._assess
    commands = {"count": 0}

    def succeed_at_third(outcome):  # the physics need not dip and spread for the protocol
        commands["count"] += 1
        assessment = assess(outcome)
        return dataclasses.replace(assessment, success=commands["count"] > 3)

    gym_env._assess = succeed_at_third
    hold = env.reset().observation["joint_pos"]
    assert env.step(hold).step_type is dm_env.StepType.MID
    assert env.step(hold).step_type is dm_env.StepType.MID
    last = env.step(hold)
    assert last.step_type is dm_env.StepType.LAST and last.discount == 0.0
    assert env.task.info["success"] and env.task.info["reward_terms"]["success"] == 2.5
    assert last.reward == pytest.approx(sum(env.task.info["reward_terms"].values()), abs=_SAME)


def test_flat_observation_is_gymnasiums_flattening() -> None:
    flat = control.load("jam", seed=2, flat_observation=True)
    gym_env = gymnasium.make("ToolHandling/FruitJam-v2")
    gym_observation, _ = gym_env.reset(seed=2)
    expected = gymnasium.spaces.flatten(gym_env.observation_space, gym_observation)
    np.testing.assert_allclose(flat.reset().observation["observations"], expected, atol=_SAME)


def test_physics_is_the_episodes_model_and_data_with_named_indexing() -> None:
    env = control.load("jam", seed=3)
    observation = env.reset().observation
    physics, gym_env = env.physics, env.task.env
    assert physics.model.ptr is gym_env.model and physics.data.ptr is gym_env.data
    named = [physics.named.data.qpos[f"joint{i}"][0] for i in range(1, 7)]
    np.testing.assert_allclose(named, observation["joint_pos"], atol=_SAME)
    env.reset()  # a new table: a new compiled model, the physics follows
    assert physics.model.ptr is gym_env.model


def test_render_is_the_gymnasium_episodes_scene() -> None:
    # The gymnasium frames carry the figures' colours and a floor (sim/envs/frames.py, issue
    # 28); dm_control's physics.render draws the model as it is: the same episode's model
    # and state rendered plainly from the same camera.
    from sim.world.render import FrameRecorder

    env = control.load("jam", seed=6)
    env.reset()
    frame = env.physics.render(height=48, width=64, camera_id="front")
    gym_env = gymnasium.make("ToolHandling/FruitJam-v2", width=64, height=48)
    gym_env.reset(seed=6)
    plain = FrameRecorder(gym_env.unwrapped.model, 64, 48, "front", max_extent=2.0)
    mujoco.mj_camlight(gym_env.unwrapped.model, gym_env.unwrapped.data)
    expected = plain.render(gym_env.unwrapped.data)
    plain.close()
    assert frame.shape == expected.shape == (48, 64, 3)
    assert np.abs(frame.astype(int) - expected).mean() < 1.0  # grey levels, same GL
    assert frame.std() > 5.0  # a scene, not a blank frame
    gym_env.close()
    env.close()


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"task": "stacking"}, ValueError, "task must be one of"),
    ({"task": "jam", "max_steps": 0}, ValueError, "max_steps must be a positive int"),
    ({"task": "jam", "seed": 1.5}, TypeError, "seed must be an int"),
    ({"task": "jam", "seed": np.random.RandomState(0)}, TypeError, "RandomState"),
    ({"task": "jam", "cups": 2}, TypeError, "cups"),
    ({"task": "jam", "frame_skip": 5}, ValueError, "frame_skip=5: a dm_env step is one"),
])
def test_bad_arguments_are_refused_naming_them(kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        control.load(**kwargs)


def test_a_bad_action_and_a_wrong_substep_count_are_refused() -> None:
    env = control.load("jam", seed=0)
    env.reset()
    with pytest.raises(ValueError, match="action must be a finite array of shape"):
        env.step(np.full(6, np.nan))
    with pytest.raises(ValueError, match="the joint command must be 6 finite angles"):
        env.physics.set_control(np.zeros(7))
    env.physics.set_control(env.task.env._command)
    with pytest.raises(ValueError, match="a ToolHandling command is 4 substeps; got 1"):
        env.physics.step(1)
