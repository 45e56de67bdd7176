"""The joint trajectory container (sim/robot/joint_trajectory.py)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.robot.joint_trajectory import JointTrajectory


def test_joint_trajectory_refuses_bad_values() -> None:
    times = np.arange(5) / 141.0
    with pytest.raises(ValueError, match="shape"):
        JointTrajectory(times=times, q=np.zeros((5, 5)), qd=np.zeros((5, 6)))
    q = np.zeros((5, 6))
    q[3, 2] = np.inf
    with pytest.raises(ValueError, match="sample 3"):
        JointTrajectory(times=times, q=q, qd=np.zeros((5, 6)))
    with pytest.raises(ValueError, match="increase"):
        JointTrajectory(times=times[::-1], q=np.zeros((5, 6)), qd=np.zeros((5, 6)))
    frozen = JointTrajectory(times=times, q=np.zeros((5, 6)), qd=np.zeros((5, 6)))
    with pytest.raises(ValueError):
        frozen.q[0, 0] = 1.0
