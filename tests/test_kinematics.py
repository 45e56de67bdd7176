"""Reachability of tool trajectories (sim/robot/kinematics.py), and the names it re-exports."""

from __future__ import annotations

import numpy as np
import pytest

from sim.poses import matrix_to_pose, poses_to_matrices
from sim.robot.kinematics import BELOW_TABLE, reachable
from sim.robot.rv2a import (
    ARM_POINT_RADII,
    HOME,
    JOINT_LOWER,
    JOINT_UPPER,
    arm_points,
    forward_kinematics,
)


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(JOINT_LOWER, JOINT_UPPER, size=(count, 6))


def test_reachable_reports_each_failing_sample_and_its_reason() -> None:
    rng = np.random.default_rng(5)
    grasp = np.array([0.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0])  # tool 10 cm out along the flange
    flange_in_tool = np.linalg.inv(poses_to_matrices(grasp)[0])
    tool_poses = np.array(
        [
            matrix_to_pose(forward_kinematics(q) @ np.linalg.inv(flange_in_tool))
            for q in _random_q(rng, 20)
        ]
    )
    tool_poses[7, :3] = [2.0, 0.0, 0.0]
    report = reachable(tool_poses, grasp)
    assert report.failing_samples.tolist() == [7]
    assert report.reasons[7] == "out of reach"
    assert not report.all_reachable
    assert "sample 7" in report.summary()


def test_bad_poses_are_refused_with_the_sample_named() -> None:
    poses = np.tile([0.3, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0], (4, 1))
    poses[2, 1] = np.nan
    with pytest.raises(ValueError, match="sample 2"):
        reachable(poses, [0, 0, 0, 1, 0, 0, 0])
    with pytest.raises(ValueError, match="shape"):
        reachable(np.zeros((4, 6)), [0, 0, 0, 1, 0, 0, 0])


def test_table_clearance_rejects_poses_that_put_the_wrist_on_the_table() -> None:
    low_q = np.deg2rad([0.0, 100.0, 120.0, 0.0, 30.0, 0.0])  # wrist centre 3 cm above the table
    low = forward_kinematics(low_q)
    high = forward_kinematics(HOME)
    poses = np.array([matrix_to_pose(low), matrix_to_pose(high)])
    identity = [0, 0, 0, 1, 0, 0, 0]
    wrist_z = arm_points(low_q[None])[0, 3, 2]
    assert wrist_z < ARM_POINT_RADII[3]  # the wrist housing reaches into the table
    assert reachable(poses, identity).all_reachable
    report = reachable(poses, identity, table_clearance=0.01)
    assert report.reachable.tolist() == [False, True]
    assert report.reasons[0] == BELOW_TABLE

