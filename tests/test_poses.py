"""Poses as 7-vectors and homogeneous transforms, and the grasp offset (sim/poses.py)."""

from __future__ import annotations

import numpy as np

from sim.poses import matrix_to_pose, poses_to_matrices, same_hemisphere, tool_to_flange
from sim.rv2a import JOINT_LOWER, JOINT_UPPER, forward_kinematics


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(JOINT_LOWER, JOINT_UPPER, size=(count, 6))


def test_tool_to_flange_inverts_the_grasp_offset() -> None:
    rng = np.random.default_rng(6)
    q = _random_q(rng, 1)[0]
    flange = forward_kinematics(q)
    grasp = np.array([0.02, -0.01, 0.12, np.cos(0.3), np.sin(0.3), 0.0, 0.0])
    tool = matrix_to_pose(flange @ poses_to_matrices(grasp)[0])
    np.testing.assert_allclose(tool_to_flange(tool[None], grasp)[0], flange, atol=1e-12)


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
