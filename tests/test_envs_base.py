"""The shared ToolHandling environment: seeding, the servo step, speed limits, observations,
rewards and rendering (sim/envs/base.py), on the light FruitJam and granule-free Coffee."""

from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
import pytest

import sim  # noqa: F401
from sim.envs.actions import COMMAND_PERIOD
from sim.envs.base import ToolHandlingEnv
from sim.envs.coffee import CoffeeEnv
from sim.envs.jam import FruitJamEnv
from sim.robot import grasps
from sim.robot.rv2a import MAX_JOINT_SPEED, forward_kinematics


def test_same_seed_same_episode_other_seed_other_table() -> None:
    first, second = FruitJamEnv(), FruitJamEnv()
    a, _ = first.reset(seed=7)
    b, _ = second.reset(seed=7)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    action = a["joint_pos"] + 0.01
    for _ in range(5):
        a, ra, *_ = first.step(action)
        b, rb, *_ = second.step(action)
    np.testing.assert_array_equal(a["joint_pos"], b["joint_pos"])
    assert ra == rb
    c, _ = second.reset(seed=8)
    assert not np.allclose(c["object_poses"], a["object_poses"])


def test_reset_samples_the_demonstrators_table_and_holds_the_tool_at_rest() -> None:
    env = FruitJamEnv()
    observation, info = env.reset(seed=3)
    rest = env.environment.rest_pose
    np.testing.assert_allclose(observation["tool_pose"][:3], rest[:3], atol=0.005)
    assert abs(abs(np.dot(observation["tool_pose"][3:], rest[3:])) - 1.0) < 1e-3
    np.testing.assert_allclose(observation["object_poses"],
                               [env.environment.objects[n] for n in ("jar", "toast")], atol=1e-9)
    assert info["success"] is False and info["reward_terms"] == {}


def test_holding_the_command_keeps_the_robot_still() -> None:
    env = FruitJamEnv()
    observation, info = env.reset(seed=1)
    start = observation["joint_pos"].copy()
    for _ in range(50):
        observation, reward, terminated, truncated, info = env.step(info["command"])
    np.testing.assert_allclose(observation["joint_pos"], start, atol=np.radians(0.5))
    assert np.abs(observation["joint_vel"]).max() < 0.05
    assert reward == 0.0 and not terminated and not truncated
    assert info["time"] == pytest.approx(50 * COMMAND_PERIOD)


def test_a_far_command_is_limited_to_the_joint_speeds() -> None:
    env = FruitJamEnv()
    observation, info = env.reset(seed=1)
    previous = info["command"]
    target = np.clip(previous + 1.0, env.action_space.low, env.action_space.high)
    _, _, _, _, info = env.step(target)
    assert info["speed_limited"]
    np.testing.assert_allclose(np.abs(info["command"] - previous),
                               np.minimum(np.abs(target - previous),
                                          MAX_JOINT_SPEED * COMMAND_PERIOD), rtol=1e-12)
    free = FruitJamEnv(joint_speed_limit=False)
    free.reset(seed=1)
    _, _, _, _, info = free.step(target)
    assert not info["speed_limited"]
    np.testing.assert_array_equal(info["command"], target)


def test_the_servos_follow_a_slow_joint_motion() -> None:
    env = FruitJamEnv()
    observation, info = env.reset(seed=2)
    start = info["command"]
    for k in range(1, 101):  # J1 at 20 deg/s
        observation, *_ = env.step(start + np.array([np.radians(20.0) * k * COMMAND_PERIOD,
                                                     0, 0, 0, 0, 0]))
    assert observation["joint_pos"][0] - start[0] == pytest.approx(np.radians(20.0) * 100 / 141,
                                                                   abs=np.radians(0.5))


def test_tool_pose_is_the_held_tool_frame() -> None:
    env = FruitJamEnv()
    observation, _ = env.reset(seed=4)
    flange = forward_kinematics(observation["joint_pos"])
    position = flange[:3, 3] + flange[:3, :3] @ np.array(grasps.KNIFE_TOOL.tool_in_flange.position)
    np.testing.assert_allclose(observation["tool_pose"][:3], position, atol=1e-6)


def test_action_space_is_the_position_actuators_ctrlrange() -> None:
    env = CoffeeEnv(granules_per_jar=0)
    env.reset(seed=0)
    model = env.model
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"joint{i}") for i in range(1, 7)]
    np.testing.assert_allclose(model.actuator_ctrlrange[ids, 0], env.action_space.low)
    np.testing.assert_allclose(model.actuator_ctrlrange[ids, 1], env.action_space.high)


def test_reward_is_the_sum_of_its_terms_and_observations_stay_in_space() -> None:
    env = CoffeeEnv(granules_per_jar=0)
    observation, _ = env.reset(seed=5)
    rng = np.random.default_rng(0)
    for _ in range(20):
        action = observation["joint_pos"] + rng.normal(0.0, 0.05, 6)
        observation, reward, _, _, info = env.step(action)
        assert observation in env.observation_space
        assert reward == pytest.approx(sum(info["reward_terms"].values()))
        assert set(info["reward_terms"]) == {"scooped", "stirred", "stray", "success"}


def test_bad_actions_and_calls_before_reset_are_refused() -> None:
    env = FruitJamEnv()
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(np.zeros(6))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape \\(6,\\)"):
        env.step(np.zeros(5))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.full(6, np.nan))
    with pytest.raises(ValueError, match="render_mode"):
        FruitJamEnv(render_mode="ascii")


def test_rgb_array_frames_show_the_scene_also_with_granules() -> None:
    from sim.envs.pouring import PouringEnv

    env = PouringEnv(render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    # The far-parked granules once made the near plane cut the table away (a black frame).
    assert frame.mean() > 30.0
    env.close()
    env.close()
    with pytest.warns(UserWarning, match="without a render_mode"):
        assert FruitJamEnv().render() is None


def test_the_base_class_is_abstract_in_its_assessment() -> None:
    with pytest.raises(NotImplementedError):
        ToolHandlingEnv._assess(FruitJamEnv(), None)


def test_a_step_is_a_command_of_sim_execution() -> None:
    from sim.robot.execution import execute
    from sim.robot.joint_trajectory import JointTrajectory

    env = FruitJamEnv()
    _, info = env.reset(seed=3)
    times = np.arange(142) * COMMAND_PERIOD  # 1 s, each joint out 10 deg and back
    offsets = np.radians(10.0) * 0.5 * (1.0 - np.cos(2.0 * np.pi * times / times[-1]))
    q = info["command"] + offsets[:, None] * np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
    achieved = []
    for command in q[1:]:
        observation, *_ = env.step(command)
        achieved.append(observation["joint_pos"])
    data = mujoco.MjData(env.model)
    reference = execute(env.model, data, JointTrajectory(times, q, np.gradient(q, times, axis=0)))
    # Only the velocity feed-forward differs: the env knows no future command, so it feeds
    # the backward difference where sim.robot.execution interpolates central differences.
    np.testing.assert_allclose(np.array(achieved), reference.q[1:], atol=np.radians(0.1))
    # Both really moved: at mid-trajectory every joint is ~10 deg out (tracking quality itself
    # is sim.robot.execution's concern and tested there).
    middle = len(times) // 2
    np.testing.assert_allclose(np.abs(np.degrees(achieved[middle - 1] - q[0])), 10.0, atol=1.0)


def test_the_dict_observation_flattens_for_vector_learners() -> None:
    env = gymnasium.wrappers.FlattenObservation(gymnasium.make("ToolHandling/FruitJam-v2"))
    observation, _ = env.reset(seed=0)
    assert observation.shape == (6 + 6 + 7 + 2 * 4 + 2,)
    assert observation in env.observation_space
    env.close()


def test_reset_on_a_given_table() -> None:
    from sim import demonstrators

    table = demonstrators.sample_environment("jam", np.random.default_rng(11))
    env = FruitJamEnv()
    observation, _ = env.reset(seed=0, options={"environment": table})
    assert env.environment is table
    np.testing.assert_allclose(observation["object_poses"],
                               [table.objects["jar"], table.objects["toast"]], atol=1e-9)


def test_a_frame_skip_step_is_its_commands_along_the_line_to_the_action() -> None:
    skipping, single = FruitJamEnv(frame_skip=5), FruitJamEnv()
    a, info = skipping.reset(seed=4)
    b, _ = single.reset(seed=4)
    start = info["command"]
    target = start + np.radians([3.0, -2.0, 2.0, 4.0, -3.0, 5.0])
    a, reward_a, *_, info_a = skipping.step(target)
    rewards = 0.0
    for k in range(1, 6):
        b, reward_b, *_, info_b = single.step(start + k / 5 * (target - start))
        rewards += reward_b
    for key in a:
        np.testing.assert_allclose(a[key], b[key], atol=1e-12, err_msg=key)
    assert reward_a == pytest.approx(rewards, abs=1e-12)
    assert info_a["time"] == pytest.approx(info_b["time"]) and info_a["commands"] == 5
    assert skipping.dt == pytest.approx(5 * COMMAND_PERIOD)
    assert skipping.control_rate == pytest.approx(141.0 / 5)


def test_the_speed_limit_of_a_frame_skip_step_allows_its_commands() -> None:
    env = FruitJamEnv(frame_skip=4)
    _, info = env.reset(seed=1)
    start = info["command"]
    _, _, _, _, info = env.step(start + 1.0)
    assert info["speed_limited"]
    np.testing.assert_allclose(info["command"] - start, 4 * MAX_JOINT_SPEED * COMMAND_PERIOD,
                               rtol=1e-12)
