"""Pose and rotation algebra (sim/poses.py): products, inverses, exp/log maps, tool
orientations, slerp, matrices, signs."""

from __future__ import annotations

import numpy as np
import pytest

from sim.poses import (
    axis_angle,
    compose,
    continuous,
    exp_map,
    invert,
    log_map,
    matrix_to_pose,
    poses_to_matrices,
    quaternion_multiply,
    rotate,
    same_hemisphere,
    slerp,
    tilt_angle,
    tool_axis,
    tool_pose,
    tool_quaternion,
    yaw_angle,
    yaw_quaternion,
)
from sim.robot.rv2a import JOINT_LOWER, JOINT_UPPER


def _rotation_matrix(q: np.ndarray) -> np.ndarray:
    columns = [rotate(q, axis) for axis in np.eye(3)]
    return np.stack(columns, axis=1)


def _random_poses(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return np.concatenate([rng.normal(size=(n, 3)), q], axis=1)


def test_quaternion_product_matches_rotation_matrices() -> None:
    rng = np.random.default_rng(1)
    a, b = _random_poses(rng, 2)[:, 3:]
    product = quaternion_multiply(a, b)
    np.testing.assert_allclose(
        _rotation_matrix(product), _rotation_matrix(a) @ _rotation_matrix(b), atol=1e-12
    )


def test_q_and_minus_q_rotate_alike() -> None:
    rng = np.random.default_rng(2)
    q = _random_poses(rng, 5)[:, 3:]
    v = rng.normal(size=(5, 3))
    np.testing.assert_allclose(rotate(q, v), rotate(-q, v), atol=1e-12)


def test_invert_composes_to_identity() -> None:
    rng = np.random.default_rng(3)
    poses = _random_poses(rng, 6)
    identity = compose(poses, invert(poses))
    np.testing.assert_allclose(identity[:, :3], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(identity[:, 3]), 1.0, atol=1e-12)


def test_tool_quaternion_composes_yaw_then_pitch_then_roll():
    yaw, pitch, roll = 0.3, -0.7, 1.1
    expected = quaternion_multiply(
        quaternion_multiply(axis_angle((0, 0, 1), yaw), axis_angle((0, 1, 0), pitch)),
        axis_angle((1, 0, 0), roll),
    )
    np.testing.assert_allclose(tool_quaternion(yaw, pitch, roll), expected, atol=1e-12)


def test_positive_pitch_tips_the_opening_towards_the_lip():
    # Vessel A at yaw pi pours towards world -x: its +z must lean towards -x.
    z_axis = tool_axis(tool_quaternion(np.pi, np.radians(30.0)), 2)
    assert z_axis[0] < -0.49 and z_axis[2] == pytest.approx(np.cos(np.radians(30.0)))


@pytest.mark.parametrize("angle", [0.0, 0.4, 1.9, 3.0])
def test_tilt_angle_of_a_pitch_is_the_pitch(angle):
    assert tilt_angle(tool_quaternion(1.2, angle)) == pytest.approx(angle)


def test_exp_and_log_are_inverse_on_random_rotations():
    rng = np.random.default_rng(5)
    vectors = rng.normal(size=(200, 3))
    vectors *= (rng.uniform(0.0, 3.1, 200) / np.linalg.norm(vectors, axis=1))[:, None]
    np.testing.assert_allclose(log_map(exp_map(vectors)), vectors, atol=1e-10)
    q = exp_map(vectors)
    np.testing.assert_allclose(log_map(-q), vectors, atol=1e-10)  # q and -q: one rotation
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)


def test_exp_of_zero_is_identity():
    np.testing.assert_allclose(exp_map(np.zeros(3)), [1, 0, 0, 0])
    np.testing.assert_allclose(log_map(np.array([1.0, 0, 0, 0])), [0, 0, 0])


def test_continuous_flips_sign_jumps_only():
    q = np.array([tool_quaternion(a) for a in np.linspace(0, 1, 5)])
    flipped = q.copy()
    flipped[2:] *= -1.0
    np.testing.assert_allclose(continuous(flipped), q)


def test_tool_pose_is_position_then_quaternion():
    pose = tool_pose([1.0, 2.0, 3.0], 0.5)
    np.testing.assert_allclose(pose, [1, 2, 3, *tool_quaternion(0.5)])


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(JOINT_LOWER, JOINT_UPPER, size=(count, 6))


def test_matrix_to_pose_round_trips_through_quaternions() -> None:
    rng = np.random.default_rng(7)
    quaternions = rng.normal(size=(200, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
    poses = np.concatenate([rng.normal(size=(200, 3)), quaternions], axis=1)
    for pose, matrix in zip(poses, poses_to_matrices(poses), strict=True):
        back = matrix_to_pose(matrix)
        np.testing.assert_allclose(back[:3], pose[:3])
        assert abs(abs(np.dot(back[3:], pose[3:])) - 1.0) < 1e-12  # q and -q: same rotation


def test_same_hemisphere_flips_only_an_opposite_quaternion() -> None:
    reference = np.array([0.0, 0.0, 0.0, 0.6, 0.8, 0.0, 0.0])
    pose = np.array([0.1, 0.2, 0.3, -0.6, -0.8, 0.0, 0.0])
    flipped = same_hemisphere(pose, reference)
    np.testing.assert_array_equal(flipped, [0.1, 0.2, 0.3, 0.6, 0.8, 0.0, 0.0])
    np.testing.assert_array_equal(same_hemisphere(flipped, reference), flipped)
    assert pose[3] == -0.6  # the input is not changed


def _z_turn(angle: float) -> np.ndarray:
    return np.array([np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)])


def test_slerp_takes_the_short_way_between_q_and_minus_q() -> None:
    start = np.tile(_z_turn(0.3), (5, 1))
    result = slerp(start, -start, np.linspace(0.0, 1.0, 5))
    np.testing.assert_allclose(result, start, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_exp_map_is_the_turn_about_the_axis(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rotation = rng.normal(0.0, 1.0, 3)
    rotation *= rng.uniform(0.1, 3.0) / np.linalg.norm(rotation)  # angle below pi
    quaternion = exp_map(rotation)
    assert np.linalg.norm(quaternion) == pytest.approx(1.0)
    axis = rotation / np.linalg.norm(rotation)
    np.testing.assert_allclose(rotate(quaternion, axis), axis, atol=1e-12)  # axis fixed
    other = np.cross(axis, rng.normal(0.0, 1.0, 3))
    other /= np.linalg.norm(other)
    turned = rotate(quaternion, other)
    angle = np.arccos(np.clip(np.dot(turned, other), -1.0, 1.0))
    assert angle == pytest.approx(np.linalg.norm(rotation), abs=1e-7)
    assert np.dot(np.cross(other, turned), axis) > 0.0  # right-handed about the axis
    np.testing.assert_array_equal(exp_map(np.zeros(3)), [1.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize("yaw", [-3.0, -0.4, 0.0, 1.2, 3.1])
def test_yaw_angle_inverts_yaw_quaternion_and_ignores_a_tip(yaw: float) -> None:
    assert yaw_angle(yaw_quaternion(yaw)) == pytest.approx(yaw)
    assert yaw_angle(-yaw_quaternion(yaw)) == pytest.approx(yaw)  # q and -q alike
    tipped = quaternion_multiply(yaw_quaternion(yaw), axis_angle((1.0, 0.0, 0.0), 0.3))
    assert yaw_angle(tipped) == pytest.approx(yaw, abs=1e-12)
