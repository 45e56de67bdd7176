"""The held-tool contract (sim/robot/grasps.py): grasp offsets and tool/flange transforms."""

from __future__ import annotations

import numpy as np
import pytest

from sim.poses import (
    invert,
    matrix_to_pose,
    poses_to_matrices,
    quaternion_multiply,
    rotate,
)
from sim.robot import grasps
from sim.robot.grasps import tool_to_flange
from sim.robot.rv2a import JOINT_LOWER, JOINT_UPPER, forward_kinematics
from sim.world import props


def _random_poses(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return np.concatenate([rng.normal(size=(n, 3)), q], axis=1)


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(JOINT_LOWER, JOINT_UPPER, size=(count, 6))


def test_tool_to_flange_inverts_the_grasp_offset() -> None:
    rng = np.random.default_rng(6)
    q = _random_q(rng, 1)[0]
    flange = forward_kinematics(q)
    grasp = np.array([0.02, -0.01, 0.12, np.cos(0.3), np.sin(0.3), 0.0, 0.0])
    tool = matrix_to_pose(flange @ poses_to_matrices(grasp)[0])
    np.testing.assert_allclose(tool_to_flange(tool[None], grasp)[0], flange, atol=1e-12)


@pytest.mark.parametrize("task", grasps.TASKS)
def test_flange_and_tool_poses_round_trip(task: str) -> None:
    tool = grasps.held_tool(task)
    rng = np.random.default_rng(4)
    tool_poses = _random_poses(rng, 4)
    flange = grasps.flange_pose_from_tool(tool_poses, tool)
    back = grasps.tool_pose_from_flange(flange, tool)
    np.testing.assert_allclose(back[:, :3], tool_poses[:, :3], atol=1e-12)
    np.testing.assert_allclose(np.abs(np.sum(back[:, 3:] * tool_poses[:, 3:], axis=1)), 1.0)


def test_vessel_pour_axis_is_the_flange_axis() -> None:
    # Tilting the vessel about its own +y must be a rotation about the flange +z (joint 6).
    q = np.array(grasps.VESSEL_A.tool_in_flange.quaternion)
    np.testing.assert_allclose(rotate(q, [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0], atol=1e-12)
    # The vessel axis is perpendicular to the flange axis (held from the side).
    assert abs(rotate(q, [0.0, 0.0, 1.0])[2]) < 1e-12


def test_vessel_held_level_pours_to_minus_y_when_flange_points_forward() -> None:
    # Flange +z along world +x, flange +x up: the vessel stands upright and its lip faces -y.
    flange_q = np.array([np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0])  # flange z -> world x
    flange_q = quaternion_multiply(flange_q, [0.0, 0.0, 0.0, 1.0])  # flange x -> up
    flange = np.concatenate([[0.4, 0.0, 0.2], flange_q])
    np.testing.assert_allclose(rotate(flange_q, [0, 0, 1]), [1, 0, 0], atol=1e-12)
    tool = grasps.tool_pose_from_flange(flange, grasps.VESSEL_A)
    np.testing.assert_allclose(rotate(tool[3:], [0, 0, 1]), [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(rotate(tool[3:], [1, 0, 0]), [0, -1, 0], atol=1e-12)
    # The bottom centre is half a height below the flange axis.
    assert tool[2] == pytest.approx(0.2 - 0.5 * props.VESSEL.height)


@pytest.mark.parametrize(
    ("tool", "bend"),
    [(grasps.SPOON_TOOL, grasps.SPOON_HANDLE_BEND), (grasps.KNIFE_TOOL, grasps.KNIFE_HANDLE_BEND)],
)
def test_handled_tools_leave_the_hand_at_the_bend(tool: grasps.HeldTool, bend: float) -> None:
    pose = tool.tool_in_flange.as_array()
    flange_in_tool = invert(pose)
    axis = rotate(flange_in_tool[3:], [0.0, 0.0, 1.0])  # flange +z in tool axes
    np.testing.assert_allclose(axis, [-np.cos(bend), 0.0, -np.sin(bend)], atol=1e-12)
    # The fingertips (GRIPPER_DEPTH out along the flange axis) hold the handle near its end.
    grip = flange_in_tool[:3] + grasps.GRIPPER_DEPTH * axis
    assert 0.0 < tool.geometry.handle_end - grip[0] < 0.05
    assert abs(grip[1]) < 1e-12


def test_flat_knife_keeps_the_flange_above_the_blade() -> None:
    # Blade flat on the toast (its centre 15 mm over the table): the flange cylinder of
    # link 6 (radius 0.028 m, assets/rv2a/rv2a.xml) must clear the table; the in-line grasp
    # (no bend) does not.
    blade = np.array([0.5, 0, 0.015, 1, 0, 0, 0.0])
    flange = grasps.flange_pose_from_tool(blade, grasps.KNIFE_TOOL)
    assert flange[2] - 0.028 > 0.0
    in_line = grasps.HeldTool("knife", props.KNIFE, grasps._handle_grasp(
        props.KNIFE.handle_end - 0.02, props.KNIFE_HANDLE_Z, 0.0))
    assert grasps.flange_pose_from_tool(blade, in_line)[2] - 0.028 < 0.0


def test_grasp_offsets_keep_tools_close_to_the_flange() -> None:
    for tool in grasps.HELD_TOOLS.values():
        assert np.linalg.norm(tool.tool_in_flange.position) < 0.2  # m: reach is 0.621 m
        assert np.linalg.norm(tool.tool_in_flange.quaternion) == pytest.approx(1.0)


def test_unknown_task_names_the_known_ones() -> None:
    with pytest.raises(ValueError, match="pouring, coffee, jam"):
        grasps.held_tool("baking")
