"""Closed-form inverse kinematics of the RV-2A (sim/robot/inverse_kinematics.py): round trips,
branches, singularities and the joint limit that blocks a pose."""

from __future__ import annotations

import numpy as np
import pytest

from sim.poses import matrix_to_pose
from sim.robot import inverse_kinematics as ik
from sim.robot.rv2a import A1, D1, D6, HOME, JOINT_LOWER, JOINT_UPPER, forward_kinematics

_POSITION_TOLERANCE = 1e-3  # m, the brief: at most 1 mm off
_ANGLE_TOLERANCE = np.deg2rad(0.5)  # rad, the brief: at most 0.5 degrees off


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(JOINT_LOWER, JOINT_UPPER, size=(count, 6))


def _rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return float(np.arccos(np.clip(cos, -1.0, 1.0)))


def test_inverse_kinematics_round_trip_on_random_reachable_poses() -> None:
    rng = np.random.default_rng(2)
    for q in _random_q(rng, 1000):
        target = forward_kinematics(q)
        solution = ik.inverse_kinematics(matrix_to_pose(target), seed=HOME)
        reached = forward_kinematics(solution)
        assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) <= _POSITION_TOLERANCE
        assert _rotation_angle(reached, target) <= _ANGLE_TOLERANCE
        assert np.all(solution >= JOINT_LOWER) and np.all(solution <= JOINT_UPPER)


def test_inverse_kinematics_returns_the_solution_nearest_the_seed() -> None:
    rng = np.random.default_rng(3)
    for q in _random_q(rng, 300):
        seed = q + rng.normal(0.0, 0.02, 6)
        solution = ik.inverse_kinematics(forward_kinematics(q), seed=seed)
        np.testing.assert_allclose(solution, q, atol=1e-7)


def test_other_branches_are_found_and_all_solve_the_pose() -> None:
    rng = np.random.default_rng(4)
    branch_counts = []
    for q in _random_q(rng, 200):
        target = forward_kinematics(q)
        solutions, reason = ik.ik_candidates(target, q)
        assert reason == ""
        assert any(np.allclose(s, q, atol=1e-7) for s in solutions)
        for solution in solutions:
            np.testing.assert_allclose(forward_kinematics(solution), target, atol=1e-9)
        branch_counts.append(len(solutions))
    assert max(branch_counts) >= 2  # the wrist flip (q4 + pi, -q5, q6 + pi) is found


def test_wrist_singularity_keeps_the_seed_joint4() -> None:
    q = np.deg2rad([10.0, 20.0, 100.0, 30.0, 0.0, -20.0])
    seed = np.deg2rad([10.0, 20.0, 100.0, 25.0, 0.0, -15.0])
    solution = ik.inverse_kinematics(forward_kinematics(q), seed=seed)
    np.testing.assert_allclose(
        forward_kinematics(solution), forward_kinematics(q), atol=1e-9
    )
    assert solution[3] == pytest.approx(seed[3])


def test_batch_marks_singular_samples_and_agrees_with_single_pose_ik() -> None:
    rng = np.random.default_rng(9)
    q = _random_q(rng, 40)
    q[::10, 4] = 0.0  # wrist singularity
    flanges = forward_kinematics(q)
    batch = ik.ik_batch(flanges, HOME)
    np.testing.assert_array_equal(batch.singular, np.arange(40) % 10 == 0)
    for index in range(40):
        solutions, reason = ik.ik_candidates(flanges[index], HOME)
        np.testing.assert_allclose(np.array(solutions), batch.q[index][batch.valid[index]])
        assert reason == batch.reasons[index] == ""


def test_pose_far_away_is_reported_out_of_reach() -> None:
    far = np.array([1.5, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0])
    with pytest.raises(ik.UnreachableError, match="out of reach"):
        ik.inverse_kinematics(far)


def test_pose_needing_elbow_beyond_joint3_limit_is_reported() -> None:
    # Wrist centre 12 cm from the shoulder axis, forward and down: the elbow would have to fold
    # to about 182 deg, beyond J3's 170 deg (the nearest the J3 limit allows is 17 cm).
    flange = forward_kinematics(np.deg2rad([0.0, 40.0, 160.0, 0.0, 30.0, 0.0]))
    wrist = np.array(
        [A1 + 0.12 * np.sin(np.pi * 0.75), 0.0, D1 + 0.12 * np.cos(np.pi * 0.75)]
    )
    flange[:3, 3] = wrist + D6 * flange[:3, 2]
    with pytest.raises(ik.UnreachableError, match="joint limit J3"):
        ik.inverse_kinematics(flange)


@pytest.mark.parametrize(
    ("position", "reason"),
    [
        ([-0.3, -0.02, 0.3], "joint limit J1"),  # behind the base: J1 would pass -160 deg
        ([0.3, 0.0, -0.2], "joint limit J2"),  # under the table top: J2 would pass 135 deg
        ([0.05, 0.0, 0.2], "joint limit J3"),  # against the column: the elbow folds too far
    ],
)
def test_the_limit_that_blocks_a_pose_is_named(position: list[float], reason: str) -> None:
    flange = np.eye(4)
    flange[:3, :3] = np.diag([1.0, -1.0, -1.0])  # pointing down
    flange[:3, 3] = position
    with pytest.raises(ik.UnreachableError, match=reason):
        ik.inverse_kinematics(flange)
