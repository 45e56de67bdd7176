"""Tests of the tool and prop geometry contract (sim/tools.py)."""

from __future__ import annotations

import numpy as np
import pytest

from sim import tools


def _rotation_matrix(q: np.ndarray) -> np.ndarray:
    columns = [tools.rotate(q, axis) for axis in np.eye(3)]
    return np.stack(columns, axis=1)


def _random_poses(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return np.concatenate([rng.normal(size=(n, 3)), q], axis=1)


def test_quaternion_product_matches_rotation_matrices() -> None:
    rng = np.random.default_rng(1)
    a, b = _random_poses(rng, 2)[:, 3:]
    product = tools.quaternion_multiply(a, b)
    np.testing.assert_allclose(
        _rotation_matrix(product), _rotation_matrix(a) @ _rotation_matrix(b), atol=1e-12
    )


def test_q_and_minus_q_rotate_alike() -> None:
    rng = np.random.default_rng(2)
    q = _random_poses(rng, 5)[:, 3:]
    v = rng.normal(size=(5, 3))
    np.testing.assert_allclose(tools.rotate(q, v), tools.rotate(-q, v), atol=1e-12)


def test_invert_composes_to_identity() -> None:
    rng = np.random.default_rng(3)
    poses = _random_poses(rng, 6)
    identity = tools.compose(poses, tools.invert(poses))
    np.testing.assert_allclose(identity[:, :3], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(identity[:, 3]), 1.0, atol=1e-12)


@pytest.mark.parametrize("task", tools.TASKS)
def test_flange_and_tool_poses_round_trip(task: str) -> None:
    tool = tools.held_tool(task)
    rng = np.random.default_rng(4)
    tool_poses = _random_poses(rng, 4)
    flange = tools.flange_pose_from_tool(tool_poses, tool)
    back = tools.tool_pose_from_flange(flange, tool)
    np.testing.assert_allclose(back[:, :3], tool_poses[:, :3], atol=1e-12)
    np.testing.assert_allclose(np.abs(np.sum(back[:, 3:] * tool_poses[:, 3:], axis=1)), 1.0)


def test_vessel_pour_axis_is_the_flange_axis() -> None:
    # Tilting the vessel about its own +y must be a rotation about the flange +z (joint 6).
    q = np.array(tools.VESSEL_A.tool_in_flange.quaternion)
    np.testing.assert_allclose(tools.rotate(q, [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0], atol=1e-12)
    # The vessel axis is perpendicular to the flange axis (held from the side).
    assert abs(tools.rotate(q, [0.0, 0.0, 1.0])[2]) < 1e-12


def test_vessel_held_level_pours_to_minus_y_when_flange_points_forward() -> None:
    # Flange +z along world +x, flange +x up: the vessel stands upright and its lip faces -y.
    flange_q = np.array([np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0])  # flange z -> world x
    flange_q = tools.quaternion_multiply(flange_q, [0.0, 0.0, 0.0, 1.0])  # flange x -> up
    flange = np.concatenate([[0.4, 0.0, 0.2], flange_q])
    np.testing.assert_allclose(tools.rotate(flange_q, [0, 0, 1]), [1, 0, 0], atol=1e-12)
    tool = tools.tool_pose_from_flange(flange, tools.VESSEL_A)
    np.testing.assert_allclose(tools.rotate(tool[3:], [0, 0, 1]), [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(tools.rotate(tool[3:], [1, 0, 0]), [0, -1, 0], atol=1e-12)
    # The bottom centre is half a height below the flange axis.
    assert tool[2] == pytest.approx(0.2 - 0.5 * tools.VESSEL.height)


@pytest.mark.parametrize(
    ("tool", "bend"),
    [(tools.SPOON_TOOL, tools.SPOON_HANDLE_BEND), (tools.KNIFE_TOOL, tools.KNIFE_HANDLE_BEND)],
)
def test_handled_tools_leave_the_hand_at_the_bend(tool: tools.HeldTool, bend: float) -> None:
    pose = tool.tool_in_flange.as_array()
    flange_in_tool = tools.invert(pose)
    axis = tools.rotate(flange_in_tool[3:], [0.0, 0.0, 1.0])  # flange +z in tool axes
    np.testing.assert_allclose(axis, [-np.cos(bend), 0.0, -np.sin(bend)], atol=1e-12)
    # The fingertips (GRIPPER_DEPTH out along the flange axis) hold the handle near its end.
    grip = flange_in_tool[:3] + tools.GRIPPER_DEPTH * axis
    assert 0.0 < tool.geometry.handle_end - grip[0] < 0.05
    assert abs(grip[1]) < 1e-12


def test_flat_knife_keeps_the_flange_above_the_blade() -> None:
    # Blade flat on the toast (its centre 15 mm over the table): the flange cylinder of
    # link 6 (radius 0.028 m, assets/rv2a/rv2a.xml) must clear the table; the in-line grasp
    # (no bend) does not.
    blade = np.array([0.5, 0, 0.015, 1, 0, 0, 0.0])
    flange = tools.flange_pose_from_tool(blade, tools.KNIFE_TOOL)
    assert flange[2] - 0.028 > 0.0
    in_line = tools.HeldTool("knife", tools.KNIFE, tools._handle_grasp(
        tools.KNIFE.handle_end - 0.02, tools.KNIFE_HANDLE_Z, 0.0))
    assert tools.flange_pose_from_tool(blade, in_line)[2] - 0.028 < 0.0


def test_grasp_offsets_keep_tools_close_to_the_flange() -> None:
    for tool in tools.HELD_TOOLS.values():
        assert np.linalg.norm(tool.tool_in_flange.position) < 0.2  # m: reach is 0.621 m
        assert np.linalg.norm(tool.tool_in_flange.quaternion) == pytest.approx(1.0)


def test_dimensions_follow_the_shared_conventions() -> None:
    assert tools.VESSEL.outer_radius == 0.035 and tools.VESSEL.height == 0.09
    assert tools.VESSEL.inner_radius == pytest.approx(0.031)
    assert tools.JAR.radius == 0.04 and tools.JAR.height == 0.08
    assert tools.SPOON.length == 0.16 and tools.SPOON.bowl_radius == 0.018
    assert tools.KNIFE.blade_length == 0.10 and tools.KNIFE.handle_length == 0.10
    assert (tools.TOAST.size_x, tools.TOAST.size_y, tools.TOAST.thickness) == (0.1, 0.1, 0.012)
    assert tools.GRANULE.radius < tools.VESSEL.inner_radius / 4


def test_unknown_task_names_the_known_ones() -> None:
    with pytest.raises(ValueError, match="pouring, coffee, jam"):
        tools.held_tool("baking")
