"""Actions to joint commands: speed limits and tool-pose deltas through the IK
(sim/envs/actions.py)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.envs.actions import (
    COMMAND_PERIOD,
    TOOL_STEP,
    TOOL_TURN,
    action_space,
    apply_tool_delta,
    limit_speed,
)
from sim.envs.jam import FruitJamEnv
from sim.poses import matrix_to_pose, quaternion_multiply
from sim.robot import grasps
from sim.robot.rv2a import HOME, JOINT_LOWER, JOINT_UPPER, MAX_JOINT_SPEED, forward_kinematics

TOOL = grasps.KNIFE_TOOL


def tool_pose_of(q: np.ndarray) -> np.ndarray:
    return grasps.tool_pose_from_flange(matrix_to_pose(forward_kinematics(q)), TOOL)


def test_spaces() -> None:
    joints = action_space("joint_position")
    np.testing.assert_array_equal(joints.low, JOINT_LOWER)
    np.testing.assert_array_equal(joints.high, JOINT_UPPER)
    delta = action_space("tool_delta")
    assert delta.shape == (6,) and np.all(delta.low == -1.0) and np.all(delta.high == 1.0)
    with pytest.raises(ValueError, match="action_type must be one of"):
        action_space("torque")


def test_limit_speed_clips_each_joint_to_its_table_speed() -> None:
    previous = np.zeros(6)
    reach = MAX_JOINT_SPEED * COMMAND_PERIOD
    target = np.array([1.0, -1.0, 0.5 * reach[2], 0.0, 1.0, -0.5 * reach[5]])
    command, clipped = limit_speed(target, previous)
    np.testing.assert_allclose(command, [reach[0], -reach[1], 0.5 * reach[2], 0.0, reach[4],
                                         -0.5 * reach[5]])
    assert clipped
    command, clipped = limit_speed(0.5 * reach, previous)
    np.testing.assert_array_equal(command, 0.5 * reach)
    assert not clipped


Q = HOME + np.radians([10.0, 20.0, -10.0, 5.0, -20.0, 10.0])


def test_a_tool_delta_moves_the_tool_by_the_step_and_turn() -> None:
    pose = tool_pose_of(Q)
    command = apply_tool_delta(np.array([0.5, -0.25, 0.0, 0.0, 0.0, 1.0]), pose, Q, TOOL)
    assert command.reachable
    np.testing.assert_allclose(command.tool_pose[:3] - pose[:3],
                               [0.5 * TOOL_STEP, -0.25 * TOOL_STEP, 0.0], atol=1e-12)
    achieved = tool_pose_of(command.q)
    np.testing.assert_allclose(achieved[:3], command.tool_pose[:3], atol=1e-9)
    relative = quaternion_multiply(achieved[3:], pose[3:] * [1, -1, -1, -1])
    assert 2 * np.arcsin(abs(relative[3])) == pytest.approx(TOOL_TURN, abs=1e-9)  # about z
    assert np.all(np.abs(command.q - Q) <= MAX_JOINT_SPEED * COMMAND_PERIOD)


def test_a_delta_too_fast_for_the_joints_is_shortened() -> None:
    pose = tool_pose_of(Q)
    command = apply_tool_delta(np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), pose, Q, TOOL)
    assert command.reachable  # at this pose 4 mm along x needs J3 ~14 % over its speed
    step = command.tool_pose[:3] - pose[:3]
    assert 0.8 * TOOL_STEP < step[0] < TOOL_STEP and abs(step[1]) < 1e-12 and abs(step[2]) < 1e-12
    assert np.all(np.abs(command.q - Q) <= MAX_JOINT_SPEED * COMMAND_PERIOD)


def test_an_unreachable_delta_keeps_the_previous_command() -> None:
    q = HOME.copy()
    far = tool_pose_of(q)
    far[:3] = [3.0, 0.0, 0.5]  # 3 m out: beyond the 0.621 m reach
    command = apply_tool_delta(np.ones(6), far, q, TOOL)
    assert not command.reachable
    np.testing.assert_array_equal(command.q, q)
    np.testing.assert_array_equal(command.tool_pose, far)


def test_tool_delta_environment_lifts_the_knife() -> None:
    env = FruitJamEnv(action_type="tool_delta")
    observation, _ = env.reset(seed=0)
    start = observation["tool_pose"].copy()
    for _ in range(40):
        observation, _, _, _, info = env.step(np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]))
        assert info["reachable"]
    lift = observation["tool_pose"][:3] - start[:3]
    assert lift[2] == pytest.approx(40 * TOOL_STEP, abs=0.01)
    assert np.hypot(lift[0], lift[1]) < 0.01
